"""``DIR/report.html`` of a screen: an office summary of an inventory (docs/screening.md).

The counts by verdict and tier, the ranked worst ponds, every pond queued for Tier 2 with the
reason it was escalated and its status, the spectra the inventory uses (each, with its count and
peak band), the plots (pond ids on the ranked ones), and the run's settings; one self-contained
page in the assessment reports' style (A4 print included).
"""

from __future__ import annotations

import html
from pathlib import Path

from .. import __version__
from ..limits import duration_text
from ..runfolder import write_text_atomic
from .report import _figures, _page, _table

CAPTION = {
    "utilisation_hist.png": "Distribution of the Tier 1 utilisation, with the MARGINAL and EXCEEDS thresholds.",
    "period_vs_utilisation.png": "Tier 1 utilisation against the first-mode period; the ranked ponds labelled by id.",
    "map.png": "The ponds by verdict (ranked ponds labelled by id).",
    "tier1_vs_tier2.png": "Tier 1 against Tier 2 utilisation of the escalated ponds.",
}


def write_screen_report(s, out: Path, figures: list[Path]) -> Path:
    """``out/report.html`` of a :class:`~reservoir_slosh.batch.outputs.ScreenResult` with its plots."""
    e = html.escape
    out = Path(out)
    st = s.settings
    vt = s.verdicts_by_tier or {"tier1": s.verdicts}
    counts = _table([(tier.replace("tier", "Tier "), *(str(vt[tier].get(v, 0)) for v in ("PASS", "MARGINAL", "EXCEEDS"))) for tier in vt],
                    ["verdicts", "PASS", "MARGINAL", "EXCEEDS"])  # fmt: skip
    worst = _table([(w["id"], w["name"], f"{w['period_s']:.2f}", f"{w['wave_height_m']:.3f}", f"{w['freeboard_m']:.2f}",
                     _u(w["utilisation"]), w["verdict"]) for w in s.worst],
                   ["id", "name", "T1 [s]", "wave height [m]", "freeboard [m]", "utilisation", "Tier 1 verdict"])  # fmt: skip
    queue = _table([(q["rank"], q["id"], _u(q["utilisation"]), q["verdict"], f"{3600 * q['est_cost_h']:.0f}", q["status"], q.get("reason", ""))
                    for q in s.queue], ["rank", "id", "Tier 1 utilisation", "verdict", "estimate [s]", "status", "why escalated"]) if s.queue else "<p>No pond was escalated.</p>"  # fmt: skip
    spectra = _table([(ref, n) for ref, n in s.spectra.items()], ["spectrum reference", "ponds"]) if s.spectra else ""
    figs = {Path(p).name: p for p in figures}
    t2 = ""
    if s.tier2_runs or s.tier2_skipped_resume:
        t2 = (f"<p>Tier 2: {s.tier2_complete} run, {s.tier2_failed} failed, {s.tier2_skipped_resume} already done; {s.tier2_wall_time_s:.0f} s "
              f"of Tier 2 (SPH or the shallow-water model: results.csv tier2_model) against the runs' own plans' estimate of {s.tier2_estimate_s:.0f} s "
              f"(the queue's, from Tier 1: {duration_text(3600 * s.tier2_queue_estimate_hours)}). "
              "Each run's report is in <code>tier2/&lt;id&gt;/report.html</code>.</p>")
    body = f"""<h1>Screening of an inventory: {e(Path(s.out).name)}</h1>
<p>{s.screened} ponds screened ({s.skipped_resume} already in the store), {s.failed_rows} rows rejected or failed (errors.csv, with each
row's pond id); {s.wall_time_s:.1f} s. Damping {100 * st.damping:g} % of critical; MARGINAL from utilisation {st.marginal:g}, EXCEEDS above
1.0; Tier 2 candidates from the screen's threshold (tier2_queue.csv says why each). reservoir-slosh {e(__version__)}.</p>
<h2>Verdicts</h2>{counts}{t2}
<h2>The worst ponds (Tier 1)</h2>{worst}
<h2>Escalated to Tier 2</h2>{queue}
<h2>Spectra used</h2>{spectra}
<h2>Figures</h2>{_figures(figs, CAPTION)}
<h2>Assumptions</h2><p>Each pond is one 2D cross-section shaken along its azimuth, assessed as an assessment's Tier 1 would
(docs/reports.md, docs/tier1.md); the ponds escalated to Tier 2 are assessed in their own run folders.</p>"""
    return write_text_atomic(out / "report.html", _page(f"Screening: {Path(s.out).name}", body))


def _u(v) -> str:
    return "inf" if v is None or v == float("inf") else f"{v:.2f}"
