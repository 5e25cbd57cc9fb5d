"""``reservoir-slosh simulate``: run an SPH scene (free decay, harmonic or record) into a folder."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import console, handle_errors


@handle_errors
def simulate(
    scene_file: Path = typer.Argument(..., metavar="SCENE|CONFIG", help="SPH scene (docs/sph.md) or an assessment config (Tier 2, docs/tier2.md)."),
    out: Path = typer.Option(..., "--out", help="Run folder: summary.json, probes.csv (and for a config: snapshots, plots)."),
    json_out: bool = typer.Option(False, "--json", help="Print summary.json."),
    resume: bool = typer.Option(False, "--resume", help="Config: continue the run in --out from its last checkpoint."),
    animate: bool = typer.Option(False, "--animate", help="Config: also write animation.gif."),
    vtk: bool = typer.Option(False, "--vtk", help="Config: also write the snapshots as VTK files."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out that is not a previous run (no file the tool did not write is touched)."),
):
    """Run the SPH engine on a scene, or Tier 2 on an assessment config; write the run folder."""
    import csv
    import json

    import yaml
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from .. import api, config
    from ..render.jsonout import dumps
    from ..runfolder import RunFolder

    try:
        raw = yaml.safe_load(scene_file.read_text(encoding="utf-8")) if scene_file.is_file() else None
    except yaml.YAMLError:
        raw = None
    if isinstance(raw, dict) and "reservoir" in raw:
        from .assess import _resumable
        from .tier2 import render_summary, run_tier2

        cfg, base = config.load(scene_file)
        folder = RunFolder(out, "assess", force=force, resume=resume, resumable=_resumable)
        summary = api.public(run_tier2(cfg, base, folder, scene_file, json_out, animate, vtk))
        if json_out:
            typer.echo(dumps(summary))
        else:
            render_summary(summary, out)
        return
    scene, base = config.load_scene(scene_file)
    folder = RunFolder(out, "simulate", force=force)
    err = console(stderr=True)
    with Progress(
        TextColumn("t = {task.fields[t]:.2f} s"), BarColumn(), TextColumn("{task.fields[rate]:.0f} steps/s"), TimeRemainingColumn(),
        console=err, transient=True, disable=json_out,
    ) as prog:  # fmt: skip
        task = prog.add_task("sph", total=1.0, t=0.0, rate=0.0)

        def cb(t, duration, step, wall):
            prog.update(task, completed=t / duration, t=t, rate=step / max(wall, 1e-9))

        result = api.simulate(scene, base, progress=cb)
    t, eta = result.pop("_probes")
    pub = json.loads(dumps(result))
    with folder.staging() as stage:
        (stage / "summary.json").write_text(json.dumps(pub, indent=2))
        (stage / "scene.resolved.json").write_text(dumps(scene))
        with (stage / "probes.csv").open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["time_s", "eta_left_m", "eta_right_m"])
            for k in range(len(t)):
                w.writerow([f"{t[k]:.6g}", f"{eta[k, 0]:.6g}", f"{eta[k, 1]:.6g}"])
    if json_out:
        typer.echo(json.dumps(pub, indent=2))
        return
    con = console()
    o = pub["omega_identified_rad_s"]
    con.print(f"{pub['particles']} particles, {pub['steps']} steps, {pub['wall_time_s']:.1f} s wall; max density variation {100 * pub['max_density_variation']:.2f} %")
    if o is not None:
        con.print(f"omega_1: identified {o:.4f} rad/s vs exact {pub['omega_exact_rad_s']:.4f} ({pub['omega_error_pct']:+.2f} %), damping {100 * pub['damping_ratio_identified']:.3f} %")
    for fl in pub["flags"]:
        con.print(f"[yellow]flag:[/] {fl}")
    con.print(f"wrote {out}/summary.json and probes.csv")
