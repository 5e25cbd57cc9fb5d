"""``reservoir-slosh frequency``: natural sloshing periods of a cross-section."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from .common import console, echo_json, handle_errors, plot_path


@handle_errors
def frequency(
    bottom_width: Optional[float] = typer.Option(None, "--bottom-width", "-L", help="Bottom width L [m] (>= 0)."),
    depth: Optional[float] = typer.Option(None, "--depth", "-h", help="Still-water depth h [m] (> 0)."),
    slope: Optional[str] = typer.Option(None, "--slope", "-s", help="Wall angle: degrees from vertical (e.g. 40) or '1:n' (e.g. 1:2.5); default 0 (vertical)."),
    slope_right: Optional[str] = typer.Option(None, "--slope-right", help="Right wall if different from --slope."),
    profile: Optional[Path] = typer.Option(None, "--profile", help="Surveyed bed profile CSV (x, z in metres)."),
    water_level: Optional[float] = typer.Option(None, "--water-level", help="Water level for --profile [m, profile datum]."),
    method: str = typer.Option("exact", "--method", "-m", help="exact | table | equivalent | all"),
    modes: int = typer.Option(3, "--modes", "-n", help="Number of modes (1-20; table: 1-3)."),
    resolution: Optional[int] = typer.Option(None, "--resolution", help="FE resolution for exact (default 5)."),
    max_memory_gb: float = typer.Option(4.0, "--max-memory-gb", help="Refuse an exact FE solve estimated to need more memory [GB]."),
    max_tier1_time_s: float = typer.Option(600.0, "--max-tier1-time-s", help="Refuse an exact FE solve estimated to take longer [s]."),
    json_out: bool = typer.Option(False, "--json", help="Print the result as one JSON object."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="Write a PNG of the section and mode shapes."),
):
    """Natural sloshing frequencies and periods of a cross-section."""
    from .. import api
    from ..errors import InputError
    from ..geometry import Section
    from ..limits import Limits

    if plot is not None:
        plot = plot_path(plot)
    if profile is not None:
        if water_level is None:
            raise InputError("--water-level", None, "given with --profile")
        for flag, v in (("--bottom-width", bottom_width), ("--depth", depth), ("--slope", slope), ("--slope-right", slope_right)):
            if v is not None:  # the profile is the section: a trapezoid's dimension beside it would be ignored
                raise InputError(flag, v, "left out with --profile (the surveyed profile and --water-level give the section)")
        from ..profile_io import section_from_profile_file

        section = section_from_profile_file(profile, water_level)
    else:
        if water_level is not None:
            raise InputError("--water-level", water_level, "given only with --profile (a trapezoid's still water is at its --depth)")
        if depth is None:
            raise InputError("--depth", None, "given (or use --profile)")
        if bottom_width is None:
            raise InputError("--bottom-width", None, "given (or use --profile)")
        section = Section.trapezoid(bottom_width, depth, "0" if slope is None else slope, slope_right)
    for name, v in (("--max-memory-gb", max_memory_gb), ("--max-tier1-time-s", max_tier1_time_s)):
        if not (v > 0 and math.isfinite(v)):
            raise InputError(name, v, "a positive number")
    limits = Limits(max_memory_gb=max_memory_gb, max_tier1_time_s=max_tier1_time_s, via="cli")
    opts = {"limits": limits} if resolution is None else {"resolution": resolution, "limits": limits}
    result = api.frequency(section, method, modes, **opts)
    if plot is not None:
        from ..render.plots import plot_modes

        first = result if not isinstance(result, dict) else (result.get("exact") or next(iter(result.values())))
        plot_modes(first, plot)
    if json_out:
        echo_json(result)
        return
    _render(result)


def _render(result) -> None:
    from rich.table import Table

    con = console()
    results = result if isinstance(result, dict) else {result.method: result}
    first = next(r for r in results.values() if not isinstance(r, dict))
    s = first.section.describe()
    desc = f"{s['kind']}: surface width {s['surface_width_m']:.4g} m, depth {s['depth_m']:.4g} m"
    if s["kind"] == "trapezoid":
        desc += f", bottom {s['bottom_width_m']:.4g} m, theta {s['theta_left_deg']:.3g}/{s['theta_right_deg']:.3g} deg"
    con.print(desc)
    for name, r in results.items():
        if isinstance(r, dict):
            con.print(f"{name}: skipped ({r['skipped']})", style="yellow")
            continue
        t = Table(title=f"method: {name}")
        for col in ("mode", "omega [rad/s]", "period [s]", "symmetry", "wave-height factor L/R [m]", "formula error [%]"):
            t.add_column(col, justify="right")
        for m, fe in zip(r.modes, r.formula_error_pct):
            t.add_row(
                str(m.number),
                f"{m.omega_rad_s:.5g}",
                f"{m.period_s:.5g}",
                m.symmetry,
                f"{m.wave_height_factor_left_m:.4g} / {m.wave_height_factor_right_m:.4g}",
                f"{fe:+.2f}",
            )
        con.print(t)
        for w in r.warnings:
            con.print(f"warning: {w}", style="yellow")
