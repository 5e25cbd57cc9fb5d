"""``reservoir-slosh simulate``: run an SPH scene (free decay, harmonic or record) into a folder."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .common import console, echo_json, handle_errors, model_setting, threads_setting


@handle_errors
def simulate(
    scene_file: Path = typer.Argument(..., metavar="SCENE|CONFIG", help="SPH scene (docs/sph.md) or an assessment config (Tier 2, docs/tier2.md)."),
    out: Path = typer.Option(..., "--out", help="Run folder: a scene's summary.json and probes.csv; a config's Tier 2 folder (tier2.json, tier1.json, probes.csv, snapshots, plots, report.html)."),
    json_out: bool = typer.Option(False, "--json", help="Print the result as JSON (a scene's summary.json, a config's tier2.json)."),
    resume: bool = typer.Option(False, "--resume", help="Config: continue the run in --out from its last checkpoint."),
    animate: bool = typer.Option(False, "--animate", help="Config: also write animation.gif."),
    vtk: bool = typer.Option(False, "--vtk", help="Config: also write the snapshots as VTK files."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out that is not a previous run (no file the tool did not write is touched)."),
    threads: Optional[str] = typer.Option(None, "--threads", help="Threads of the SPH run, auto or a number (overrides the config's; docs/sph.md)."),
    model: Optional[str] = typer.Option(None, "--model", help="Tier 2: auto, sph, swe or both (overrides tier2.model; docs/swe.md)."),
):
    """Run the SPH engine on a scene, or Tier 2 on an assessment config; write the run folder."""

    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from .. import api, config
    from ..render.scene import write_scene
    from ..runfolder import RunFolder

    kind, cfg, base = config.load_any(scene_file)
    block = cfg["tier2" if kind == "assess" else "settings"]
    block["threads"] = threads_setting(threads, block["threads"])
    if kind == "assess":
        cfg["tier2"]["model"] = model_setting(model, cfg["tier2"]["model"])
        from ..workflow import open_folder
        from .tier2 import render_summary, run_tier2

        folder = open_folder(out, force=force, resume=resume)
        if resume:
            api.check_resume(cfg, base, folder.stage)
        summary = run_tier2(cfg, base, folder, scene_file, json_out, animate, vtk)
        if json_out:
            echo_json(summary)
        else:
            render_summary(summary, out)
        return
    if model is not None:
        from ..errors import InputError

        raise InputError("--model", model, "given with an assessment config (an SPH scene runs SPH)")
    scene = cfg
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
    with folder.staging() as stage:
        write_scene(result, scene, stage)
    if json_out:
        echo_json(result)
        return
    con = console()
    o = result.first_mode.omega_rad_s
    con.print(f"{result.particles} particles, {result.steps} steps, {result.wall_time_s:.1f} s wall; max density variation {100 * result.max_density_variation:.2f} %")
    if o is not None:
        con.print(f"omega_1: identified {o:.4f} rad/s vs exact {result.omega_exact_rad_s:.4f} ({100 * (o / result.omega_exact_rad_s - 1):+.2f} %), "
                  f"damping {100 * result.first_mode.damping_ratio:.3f} %")  # fmt: skip
    for fl in result.flags:
        con.print(f"flag: {fl}", style="yellow")
    con.print(f"wrote {out}/summary.json and probes.csv")
