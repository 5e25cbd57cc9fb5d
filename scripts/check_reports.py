"""Render reports in headless Chromium and check them as a reviewer would (docs/reports.md).

    python scripts/check_reports.py OUT/report.html [MORE/report.html ...] [--keep DIR]

For each report: a full-page screenshot (``<name>.png``), an A4 print (``<name>.pdf``) and two
checks, printed one line per report:

* no table is wider than the printed page's text width (182 mm, A4 less the print style's
  margins), measured in the laid-out page by Chromium itself;
* every printed page carries its page number ("page k of n", from the print style's footer).

Needs Debian's ``chromium`` and ``poppler-utils`` (``pdftotext``, ``pdfinfo``); no network (the
reports embed their figures). Exit code 1 if a check fails, 2 if a tool is missing.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

#: A4 less the print style's 14 mm side margins, in CSS pixels (96 per inch)
PRINT_WIDTH_PX = round((210 - 2 * 14) / 25.4 * 96)
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]  # fmt: skip
PROBE = """<script>
window.addEventListener('load', () => {
  const w = document.body.clientWidth;
  const wide = [...document.querySelectorAll('table')].filter(t => t.getBoundingClientRect().width > w + 1);
  const p = document.createElement('pre'); p.id = 'layout-check';
  p.textContent = 'CHECK tables=' + document.querySelectorAll('table').length + ' wider=' + wide.length + ' body=' + w;
  document.body.appendChild(p);
});
</script>"""


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")


def _run(cmd: list[str], timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def check(report: Path, keep: Path, browser: str) -> list[str]:
    """The problems of one report (empty: none); writes its screenshot and PDF into ``keep``."""
    problems = []
    name = report.parent.name or "report"
    with tempfile.TemporaryDirectory() as tmp:
        profile = ["--user-data-dir=" + str(Path(tmp) / "profile")]
        probe = Path(tmp) / "probe.html"
        html = report.read_text(encoding="utf-8")
        # the print style, applied on screen at the printed width
        html = html.replace("@media print{", "@media all{", 1).replace("</body>", PROBE + "</body>")
        probe.write_text(html, encoding="utf-8")
        dom = _run([browser, *FLAGS, *profile, f"--window-size={PRINT_WIDTH_PX},1200", "--virtual-time-budget=5000", "--dump-dom", probe.as_uri()]).stdout
        m = re.search(r"CHECK tables=(\d+) wider=(\d+) body=(\d+)", dom)
        if m is None:
            problems.append("the layout probe did not run")
        elif int(m.group(2)):
            problems.append(f"{m.group(2)} of {m.group(1)} tables are wider than the printed text width ({m.group(3)} px)")
        pdf = keep / f"{name}.pdf"
        _run([browser, *FLAGS, *profile, "--no-pdf-header-footer", f"--print-to-pdf={pdf}", report.as_uri()])
        png = keep / f"{name}.png"
        _run([browser, *FLAGS, *profile, "--window-size=1100,6000", f"--screenshot={png}", "--hide-scrollbars", report.as_uri()])
    if not pdf.is_file():
        return problems + ["no PDF was printed"]
    pages = int(re.search(r"Pages:\s+(\d+)", _run(["pdfinfo", str(pdf)]).stdout).group(1))
    for k in range(1, pages + 1):
        text = _run(["pdftotext", "-f", str(k), "-l", str(k), str(pdf), "-"]).stdout
        if f"page {k} of {pages}" not in text:
            problems.append(f"page {k} of {pages} has no page number")
    print(f"{report}: {pages} A4 pages, {m.group(1) if m else '?'} tables; screenshot {png}, print {pdf}")
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reports", nargs="+", type=Path)
    ap.add_argument("--keep", type=Path, default=Path("report_checks"), help="folder for the screenshots and PDFs")
    a = ap.parse_args(argv)
    browser = chromium()
    if browser is None or shutil.which("pdftotext") is None:
        print("needs chromium and poppler-utils (apt-get install chromium poppler-utils)", file=sys.stderr)
        return 2
    a.keep.mkdir(parents=True, exist_ok=True)
    bad = 0
    for r in a.reports:
        for p in check(r.resolve(), a.keep.resolve(), browser):
            print(f"  FAIL {p}")
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
