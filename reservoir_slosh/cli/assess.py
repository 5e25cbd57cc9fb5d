"""``reservoir-slosh assess``: Tier 1 assessment of one reservoir from a YAML config."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .common import EXIT_EXCEEDS, console, handle_errors


@handle_errors
def assess(
    config_file: Path = typer.Argument(..., metavar="CONFIG", help="Assessment config (YAML)."),
    tier: str = typer.Option("1", "--tier", help="1 (linear, instant), 2 (SPH under the record) or auto (Tier 2 only when Tier 1 calls for it)."),
    json_out: bool = typer.Option(False, "--json", help="Print the full result as JSON."),
    out: Optional[Path] = typer.Option(None, "--out", help="Write result.json, plots and report.html here (Tier 2: the run folder)."),
    fail_on_exceed: bool = typer.Option(False, "--fail-on-exceed", help="Exit with code 3 when the verdict is EXCEEDS."),
    resume: bool = typer.Option(False, "--resume", help="Tier 2: continue the run in --out from its last checkpoint."),
    animate: bool = typer.Option(False, "--animate", help="Tier 2: also write animation.gif."),
    vtk: bool = typer.Option(False, "--vtk", help="Tier 2: also write the snapshots as VTK files."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out that is not a previous run (no file the tool did not write is touched)."),
):
    """Sloshing periods, resonance and freeboard check of a reservoir (Tier 1; Tier 2 runs SPH)."""
    from .. import api, config
    from ..errors import InputError
    from ..render.jsonout import dumps
    from ..runfolder import RunFolder

    if tier not in ("1", "2", "auto"):
        raise InputError("--tier", tier, "1, 2 or auto")
    cfg, base = config.load(config_file)
    if tier == "2" and out is None:
        raise InputError("--out", "missing", "a run folder for Tier 2 (summary, probes, snapshots, plots)")
    if resume and tier == "1":
        raise InputError("--resume", "with --tier 1", "used with --tier 2 or auto (Tier 1 has nothing to resume)")
    if tier == "2":
        from ..tier2.run import require_record

        require_record(cfg)  # before Tier 1 runs
    folder = RunFolder(out, "assess", force=force, resume=resume, resumable=_resumable) if out is not None else None
    result = api.assess(cfg, base)
    pub = api.public(result)
    run2 = tier == "2" or (tier == "auto" and pub["tier2_recommended"])
    if run2 and tier == "auto":
        if cfg["ground_motion"]["record"] is None:
            raise InputError("ground_motion.record", "missing", "a record: Tier 1 calls for Tier 2 (" + "; ".join(pub["tier2_reasons"]) + ")")
        if out is None:
            raise InputError("--out", "missing", "a run folder: Tier 1 calls for Tier 2 (" + "; ".join(pub["tier2_reasons"]) + ")")
    if run2:
        from .tier2 import render_summary, run_tier2

        if not json_out:
            _render(pub, None)
        summary = run_tier2(cfg, base, folder, config_file, json_out, animate, vtk, tier1=result)
        spub = api.public(summary)
        if json_out:
            typer.echo(dumps(spub))
        else:
            render_summary(spub, out)
        verdict = spub["verdict"]
    else:
        if folder is not None:
            from ..render.report import write_outputs

            with folder.staging() as stage:
                write_outputs(result, cfg, stage, config_file)
        if json_out:
            typer.echo(dumps(pub))
        else:
            _render(pub, out)
            if tier == "auto":
                console().print("Tier 2 not needed: Tier 1 raises no flag that calls for it (--tier 2 runs it anyway)")
        verdict = pub["verdict"]
    if fail_on_exceed and verdict == "EXCEEDS":
        raise typer.Exit(EXIT_EXCEEDS)


def _resumable(stage) -> bool:
    """A Tier 2 staging folder with a checkpoint can be continued with --resume."""
    return (stage / "checkpoint.npz").is_file()


def _render(r: dict, out) -> None:
    from rich.table import Table

    con = console()
    colour = {"PASS": "green", "MARGINAL": "yellow", "EXCEEDS": "red"}.get(r["verdict"], "white")
    sec = r["section"]
    con.print(f"[bold]{r['name'] or 'reservoir'}[/]: {sec['kind']}, surface width {sec['surface_width_m']:.4g} m, depth {sec['depth_m']:.4g} m")
    gm = r["ground_motion"]
    con.print("ground motion: " + (gm["spectrum"]["name"] if gm["kind"] == "spectrum" else f"record {gm['record']['source']} (PGA {gm['record']['pga_m_s2']:.3g} m/s2)"))
    t = Table(title=f"Tier 1 modes ({r['mode_method']}, damping {100 * r['damping']:.2g} %)")
    for c in ("mode", "period [s]", "symmetry", "Sa [m/s2]", "Sa [g]", "height L/R [m]", "T / T_peak"):
        t.add_column(c, justify="right")
    for m in r["modes"]:
        t.add_row(
            str(m["number"]),
            f"{m['period_s']:.3f}",
            m["symmetry"],
            f"{m['sa_m_s2']:.4g}" + ("*" if m["long_period_rule"] else ""),
            f"{m['sa_g']:.4f}",
            f"{m['wave_height_left_m']:.3f} / {m['wave_height_right_m']:.3f}",
            f"{m['ratio_to_peak_band_high']:.2f}",
        )
    con.print(t)
    pb = r["resonance"]["peak_band_s"]
    con.print(f"spectrum peak band: {pb[0]:.3g}-{pb[1]:.3g} s (T_peak = upper end); * = long-period rule")
    w, fb, ut, mg = r["wave_height_m"], r["freeboard_m"], r["utilisation"], r["margin_m"]
    s = Table(title="Freeboard check")
    for c in ("shoreline", "wave height [m]", "freeboard [m]", "utilisation", "margin [m]"):
        s.add_column(c, justify="right")
    for side in ("left", "right"):
        s.add_row(side, f"{w[side]:.3f}", f"{fb[side]:.3f}", f"{ut[side]:.2f}", f"{mg[side]:+.3f}")
    con.print(s)
    mc = r["method_comparison"]
    con.print(
        f"equivalent tank: T1 = {mc['equivalent_period_1_s']:.3f} s (exact {mc['period_1_s']:.3f} s, formula error "
        f"{mc['formula_error_omega_1_pct']:+.2f} % in omega), Sa {mc['sa_change_pct']:+.1f} %, verdict {mc['equivalent_verdict']}"
    )
    if "time_history" in r:
        th = r["time_history"]
        con.print(f"linear modal time history: peak {th['peak_left_m']:.3f} m (left) / {th['peak_right_m']:.3f} m (right)")
    con.print(f"[bold {colour}]verdict: {r['verdict']}[/] (utilisation {ut['max']:.2f}; MARGINAL from {r['marginal_utilisation']:g})")
    if r["tier2_recommended"]:
        con.print("[yellow]Tier 2 recommended:[/] " + "; ".join(r["tier2_reasons"]))
    for wmsg in r["warnings"]:
        con.print(f"[yellow]warning:[/] {wmsg}")
    if out is not None:
        con.print(f"wrote {out}/result.json, report.html and plots")
