"""``reservoir-slosh spectrum``: response spectrum of a ground-motion record."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .common import console, echo_json, handle_errors, plot_path


@handle_errors
def spectrum(
    record_file: Path = typer.Argument(..., metavar="RECORD", help="Record file (K-NET/KiK-net, AT2, columns)."),
    format: str = typer.Option("auto", "--format", help="auto | knet | at2 | columns"),
    units: Optional[str] = typer.Option(None, "--units", help="g | gal | m/s2 (required for column files; a K-NET or AT2 file states its own)."),
    dt: Optional[float] = typer.Option(None, "--dt", help="Time step [s] of a column file without a time column."),
    column: Optional[int] = typer.Option(None, "--column", help="0-based acceleration column of a column file."),
    damping: float = typer.Option(0.005, "--damping", help="Damping ratio (of critical)."),
    periods: Optional[str] = typer.Option(None, "--periods", help="Comma-separated periods [s] (default 0.02-200 s, 300 log-spaced)."),
    json_out: bool = typer.Option(False, "--json", help="Print the spectrum as JSON."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="Write a PNG of the spectrum."),
):
    """Exact (Nigam-Jennings) response spectrum of a record, free vibration included."""
    from ..errors import InputError
    from ..motion.readers import read_record
    from ..motion.record import MAX_PGA_G
    from ..units import G
    from ..motion.spectra import response_spectrum

    if plot is not None:
        plot = plot_path(plot)
    T = None
    if periods:
        try:
            T = [float(x) for x in periods.split(",") if x.strip()]
        except ValueError:
            raise InputError("--periods", periods, "comma-separated numbers [s]") from None
    rec = read_record(record_file, format, units, dt, None, column)
    try:
        rec.plausible()
    except InputError:  # assess and screen refuse such a record; here the spectrum is only looked at
        console(stderr=True).print(f"warning: PGA {rec.pga / G:.3g} g is beyond any recorded ground motion (about 4 g; assess refuses more than "
                                   f"{MAX_PGA_G:g} g): check --units", style="yellow")  # fmt: skip
    rs = response_spectrum(rec, T, damping)
    d = {"record": rec.describe(), **rs.to_dict()}
    if plot is not None:
        from ..render.plots import plot_record_spectrum

        plot_record_spectrum(rs, rec, plot)
    if json_out:
        echo_json(d)
        return
    from rich.table import Table

    con = console()
    con.print(f"{rec.source}: {rec.n} samples, dt {rec.dt:g} s, PGA {rec.pga:.4g} m/s2 ({rec.pga / G:.4f} g)")
    t = Table(title=f"response spectrum, damping {100 * damping:g} %")
    for c in ("T [s]", "Sd [m]", "PSa [m/s2]", "Sa [m/s2]"):
        t.add_column(c, justify="right")
    idx = range(len(rs.period_s)) if len(rs.period_s) <= 25 else range(0, len(rs.period_s), max(1, len(rs.period_s) // 25))
    for i in idx:
        t.add_row(f"{rs.period_s[i]:.3g}", f"{rs.sd_m[i]:.4g}", f"{rs.psa_m_s2[i]:.4g}", f"{rs.sa_m_s2[i]:.4g}")
    con.print(t)
