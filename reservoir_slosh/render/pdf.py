"""``report.pdf``: a report's A4 print rendered without a browser (``--pdf``; docs/reports.md).

The reports carry their own print style (``@page`` A4, a running title, "page k of n" in the
footer, tables and figures kept whole); WeasyPrint (https://weasyprint.org, BSD) lays them out with
the CSS paged-media rules a browser's print uses, through the system's Pango. It is an optional
dependency (``pip install 'reservoir-slosh[pdf]'``): :func:`require` says what is missing before
any work starts. :func:`write_pdf` also measures the printed layout (:class:`PrintLayout`): a box
that reaches past the page's text width is what a reader sees as a clipped table or line.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from ..runfolder import atomic_writer

#: how far [CSS px, 1/96 in] a box may reach past the text width before it counts as wide (rounding)
WIDE_TOLERANCE_PX = 0.5
INSTALL = "given where WeasyPrint renders: pip install 'reservoir-slosh[pdf]' (it needs the system's Pango 1.44 or newer)"


@dataclass(frozen=True)
class PrintLayout:
    """The A4 print of one report: ``pages``; ``page_mm`` (width, height) [mm]; ``wide``: a line per
    box that reaches past the text width (its tag and class, the page, by how much [mm]); empty
    when nothing is clipped; ``error``: why it could not be printed."""

    pdf: Path
    pages: int
    page_mm: tuple[float, float]
    wide: tuple[str, ...]
    error: str | None = None  # why no PDF was written (:func:`print_report`); then nothing else is set


def require() -> None:
    """Raise :class:`InputError` (``--pdf``: what to install) when WeasyPrint cannot render here."""
    try:
        import weasyprint  # noqa: F401  (imported here only to learn whether it can be)
    except ImportError:
        raise InputError("--pdf", "WeasyPrint is not installed", INSTALL) from None
    except OSError as e:  # WeasyPrint is there, the system's Pango is not
        raise InputError("--pdf", f"WeasyPrint cannot load its libraries ({str(e).splitlines()[0]})", INSTALL) from None


def write_pdf(html_file: Path) -> PrintLayout:
    """The A4 print of ``html_file`` as ``report.pdf`` beside it (written to a temporary name and
    renamed: never half-written), with its :class:`PrintLayout`."""
    require()
    import weasyprint

    html_file = Path(html_file)
    doc = weasyprint.HTML(filename=str(html_file), base_url=str(html_file.parent)).render()
    wide = tuple(w for k, page in enumerate(doc.pages, 1) for w in _wide_boxes(page, k))
    pdf = html_file.with_suffix(".pdf")
    with atomic_writer(pdf, binary=True) as f:
        doc.write_pdf(target=f)
    px_mm = 25.4 / 96
    return PrintLayout(pdf, len(doc.pages), (round(doc.pages[0].width * px_mm, 1), round(doc.pages[0].height * px_mm, 1)), wide)


def print_report(html_file: Path, on_print) -> None:
    """With ``on_print`` (a writer's ``--pdf`` callback), :func:`write_pdf` of ``html_file`` and its
    layout handed to ``on_print``; nothing without it. A print that fails (WeasyPrint raising on
    a report) writes no PDF and hands over a layout with its ``error``: the folder is published
    without it rather than lost (a Tier 2 run's hours with it)."""
    if on_print is None:
        return
    try:
        layout = write_pdf(html_file)
    except Exception as e:  # noqa: BLE001 -- the report stands without its print: a run is never lost to its PDF
        layout = PrintLayout(Path(html_file).with_suffix(".pdf"), 0, (0.0, 0.0), (), f"{type(e).__name__}: {str(e)[:300]}")
    on_print(layout)


def _wide_boxes(page, number: int) -> list[str]:
    """Boxes of ``page`` (a laid-out WeasyPrint page) reaching past its text width. The page's
    margin boxes (the running title and page number) lie in the margins by design and are not
    looked at."""
    root = page._page_box  # WeasyPrint's layout tree: the page box, its margin boxes and the document's boxes
    left = root.content_box_x()
    right = left + root.width
    out = []
    stack = [c for c in root.children if type(c).__name__ != "MarginBox"]
    while stack:
        b = stack.pop()
        x, w, tag = getattr(b, "position_x", None), b.margin_width() if hasattr(b, "margin_width") else None, getattr(b, "element_tag", None)
        over = max(x + w - right, left - x) if x is not None and w is not None else 0.0
        if over > WIDE_TOLERANCE_PX and tag and tag not in ("html", "body"):  # the outermost wide box names it: its insides are not listed
            cls = (b.element.get("class") if getattr(b, "element", None) is not None else None) or ""
            out.append(f"page {number}: <{tag}{' class=' + cls if cls else ''}> {over * 25.4 / 96:.1f} mm past the text width")
            continue
        stack.extend(getattr(b, "children", ()) or ())
    return sorted(set(out))
