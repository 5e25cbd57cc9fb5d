"""``reservoir-slosh assess``: Tier 1 assessment of one reservoir from a YAML config."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .common import EXIT_EXCEEDS, EXIT_FAILED, EXIT_INTERRUPTED, console, echo_json, handle_errors, model_setting, pdf_printer, threads_setting, verdict_style


@handle_errors
def assess(
    config_file: Path = typer.Argument(..., metavar="CONFIG", help="Assessment config (YAML)."),
    tier: str = typer.Option("1", "--tier", help="1 (linear, instant), 2 (SPH under the record) or auto (Tier 2 only when Tier 1 calls for it)."),
    json_out: bool = typer.Option(False, "--json", help="Print the full result as JSON."),
    out: Optional[Path] = typer.Option(None, "--out", help="Write tier1.json, plots and report.html here (Tier 2: the run folder, tier2.json too)."),
    fail_on_exceed: bool = typer.Option(False, "--fail-on-exceed", help="Exit with code 3 when the verdict is EXCEEDS."),
    resume: bool = typer.Option(False, "--resume", help="Tier 2: continue the run in --out from its last checkpoint."),
    animate: bool = typer.Option(False, "--animate", help="Tier 2: also write animation.gif."),
    vtk: bool = typer.Option(False, "--vtk", help="Tier 2: also write the snapshots as VTK files."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out that is not a previous run (no file the tool did not write is touched)."),
    threads: Optional[str] = typer.Option(None, "--threads", help="Tier 2: threads of the SPH run, auto or a number (overrides tier2.threads; docs/sph.md)."),
    model: Optional[str] = typer.Option(None, "--model", help="Tier 2: auto, sph, swe or both (overrides tier2.model; docs/swe.md)."),
    workers: Optional[int] = typer.Option(None, "--workers", help="A suite's Tier 2: records at a time (default: the cores); with --scheduler local, the LocalCluster's workers."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="A suite's Tier 2 on Dask: scheduler address (tcp://host:8786), scheduler file, or 'local'."),
    pdf: bool = typer.Option(False, "--pdf", help="Also write report.pdf, the report's A4 print (needs WeasyPrint: pip install 'reservoir-slosh[pdf]')."),
):
    """Sloshing periods, resonance and freeboard check of a reservoir (Tier 1; Tier 2 runs SPH)."""
    from .. import api, config
    from ..errors import InputError

    if tier not in ("1", "2", "auto"):
        raise InputError("--tier", tier, "1, 2 or auto")
    cfg, base = config.load(config_file)
    cfg["tier2"]["threads"] = threads_setting(threads, cfg["tier2"]["threads"])
    cfg["tier2"]["model"] = model_setting(model, cfg["tier2"]["model"])
    if tier == "2" and out is None:
        raise InputError("--out", "missing", "a run folder for Tier 2 (summary, probes, snapshots, plots)")
    if resume and tier == "1":
        raise InputError("--resume", "with --tier 1", "used with --tier 2 or auto (Tier 1 has nothing to resume)")
    if workers is not None and workers < 1:
        raise InputError("--workers", str(workers), "at least 1")
    on_print = pdf_printer(pdf, out)  # checked before any work
    if cfg["ground_motion"]["records"]:
        return _assess_suite(cfg, base, config_file, tier, json_out, out, force, fail_on_exceed, resume, workers, scheduler, on_print)
    if scheduler is not None or workers is not None:
        raise InputError("--scheduler" if scheduler is not None else "--workers", scheduler or str(workers),
                         "used with a record suite (ground_motion.records: its records run in parallel); one run uses --threads")
    if tier == "2":
        from ..tier2.run import require_record

        require_record(cfg)  # before Tier 1 runs
    from ..workflow import open_folder

    folder = open_folder(out, force=force, resume=resume) if out is not None else None
    if resume:
        api.check_resume(cfg, base, folder.stage)  # refused (saying what changed) before anything is computed or printed
    result = api.assess(cfg, base, config_file)
    run2 = tier == "2" or (tier == "auto" and result.tier2_recommended)
    if run2 and tier == "auto":
        why = "; ".join(result.tier2_reasons)
        if cfg["ground_motion"]["record"] is None:
            raise InputError("ground_motion.record", "missing", f"a record: Tier 1 calls for Tier 2 ({why})")
        if out is None:
            raise InputError("--out", "missing", f"a run folder: Tier 1 calls for Tier 2 ({why})")
    if run2:
        from .tier2 import render_summary, run_tier2

        if not json_out:
            render_tier1(result, None)
        summary = run_tier2(cfg, base, folder, config_file, json_out, animate, vtk, tier1=result, on_print=on_print)
        if json_out:
            echo_json(summary)
        else:
            render_summary(summary, out)
        verdict = summary.verdict
    else:
        if folder is not None:
            from ..render.pdf import print_report
            from ..render.report import write_report

            with folder.staging() as stage:
                print_report(write_report(stage, result, cfg, config_file), on_print)
        if json_out:
            echo_json(result)
        else:
            render_tier1(result, out)
            if tier == "auto":
                console().print("Tier 2 not needed: Tier 1 raises no flag that calls for it (--tier 2 runs it anyway)")
        verdict = result.verdict
    if fail_on_exceed and verdict == "EXCEEDS":
        raise typer.Exit(EXIT_EXCEEDS)


def _assess_suite(cfg, base, config_file, tier, json_out, out, force, fail_on_exceed, resume=False, workers=None, scheduler=None,
                  on_print=None) -> None:  # fmt: skip
    """``assess`` of a config with a record suite: Tier 1 over every record; with ``--tier 2`` (or
    ``auto`` when a record's Tier 1 calls for it) one Tier 2 run per record, in parallel: a local
    pool of ``workers`` processes, or on Dask at ``scheduler`` (batch.suite_tier2)."""
    from rich.table import Table

    from .. import api
    from ..errors import InputError

    s = api.assess_suite(cfg, base, config_file)
    run2 = tier == "2" or (tier == "auto" and any(r.tier2_recommended for r in s.records))
    if run2 and out is None:
        raise InputError("--out", "missing", "a run folder for Tier 2 over the suite (one run folder per record inside it)")
    if resume and not run2:
        raise InputError("--resume", "with Tier 1 only", "used with --tier 2 (Tier 1 has nothing to resume)")
    t2 = _suite_tier2(cfg, base, config_file, s, out, force, resume, json_out, workers, scheduler, on_print) if run2 else None
    if not run2 and out is not None:
        from ..render.pdf import print_report
        from ..render.report import write_suite_report
        from ..workflow import open_folder

        folder = open_folder(out, force=force)
        with folder.staging() as stage:
            print_report(write_suite_report(stage, s, cfg, config_file), on_print)
    if json_out:
        echo_json(s if t2 is None else {"tier1": s.to_json(), "tier2": t2.to_json()})
    else:
        con = console()
        r0 = s.first
        con.print(f"{s.name or 'reservoir'}: Tier 1 over {len(s.records)} records, T1 = {r0.period_1_s:.3f} s, damping "
                  f"{100 * r0.settings.damping:g} %", style="bold")  # fmt: skip
        t = Table(title=f"records (rule {s.rule}: {s.source})", collapse_padding=True)
        cols = ("record", "PGA [m/s2]", "PSa(T1) [m/s2]", "height L/R [m]", "utilisation", "verdict") + (
            ("Tier 2 run-up L/R [m]", "Tier 2") if t2 is not None else ())
        for col in cols:
            t.add_column(col, justify="right", overflow="fold")
        for k, (lab, r) in enumerate(zip(s.labels, s.records)):
            row = [Path(lab).name, f"{r.record.pga:.3g}", f"{r.modes[0].psa_m_s2:.4g}", f"{r.heights.left_m:.3f} / {r.heights.right_m:.3f}",
                   f"{r.check.utilisation:.2f}", r.verdict]  # fmt: skip
            if t2 is not None:
                o = t2.runs[k].outcome
                row += [f"{o.runup_m_by_side['left']:.3f} / {o.runup_m_by_side['right']:.3f}" if o.status == "complete" else "failed",
                        o.verdict or o.status]  # fmt: skip
            t.add_row(*row)
        con.print(t)
        colour = verdict_style(s.verdict)
        con.print(f"suite ({s.statistic} of {len(s.records)}): height {s.height_left_m:.3f} / {s.height_right_m:.3f} m (log dispersion "
                  f"{s.dispersion_left:.2f} / {s.dispersion_right:.2f}) against freeboard {s.check.freeboard_left_m:.3f} / "
                  f"{s.check.freeboard_right_m:.3f} m", markup=False)  # fmt: skip
        con.print(f"Tier 1 verdict: {s.verdict} (utilisation {s.check.utilisation:.2f})", style=f"bold {colour}")
        if t2 is not None:
            c2 = verdict_style(t2.verdict)
            ran = sum(r.ran for r in t2.runs)
            con.print(f"Tier 2 over the suite ({t2.statistic} of {len(t2.runs)}, {t2.models_text}): run-up {t2.runup_m['left']:.3f} / {t2.runup_m['right']:.3f} m, "
                      f"overflow {t2.overflow_m3_per_m:.4g} m3 per m; {ran} run now, {len(t2.runs) - ran} already complete; "
                      f"{t2.wall_time_s:.0f} s against an estimate of {t2.estimate_s:.0f} s")  # fmt: skip
            if t2.tier_discrepancy:
                con.print(f"tier discrepancy of the suite: {t2.tier_discrepancy['short']}")
            for r in t2.failed:
                con.print(f"failed: {r.label}: {r.outcome.error}", style="red")
            con.print(f"Tier 2 verdict: {t2.verdict} (run-up utilisation {t2.utilisation:.2f})", style=f"bold {c2}")
        if out is not None:
            con.print(f"wrote {out}: report.html, tier1.json" + (", tier2.json, records/" if t2 is not None else "") + ", spectra.png")
    verdict = s.verdict if t2 is None else t2.verdict
    if t2 is not None and t2.failed:
        raise typer.Exit(EXIT_FAILED)
    if fail_on_exceed and verdict == "EXCEEDS":
        raise typer.Exit(EXIT_EXCEEDS)


def _suite_tier2(cfg, base, config_file, s, out, force, resume, quiet, workers=None, scheduler=None, on_print=None):
    """Tier 2 over the suite ``s`` into ``out`` (batch.suite_tier2): the plan of every record that SPH
    will run (each under the cost guards, and their sum under ``limits.max_tier2_time_h``; under
    ``auto`` each record's model is chosen first), then the runs: ``workers`` at a time in a local
    pool (default: the cores), or as tasks on the Dask scheduler ``scheduler`` (an address, a
    scheduler file or ``local``; the tasks carry their input files, batch.tier2)."""
    import os

    from .. import api
    from ..batch import suite_tier2 as ST
    from ..batch.execution import dask_client
    from ..limits import CostEstimate, Limits, enforce
    from ..runfolder import RunFolder
    from ..swe.cost import cost_s
    from ..tier2.plan import make_plan, refinement_factor, refines
    from .workers import one_thread

    cfg = api.scaled_suite_config(cfg, s.scaling)  # the records scaled to the target, as Tier 1 took them
    model = cfg["tier2"]["model"]

    def swe_seconds(k, r):  # the shallow-water answer of record k: its cost model over the record and the plan's tail
        return float(cost_s(r.section.depth, r.section.surface_width, r.record.duration + make_plan(ST.record_config(cfg, k), r, r.record.duration).tail_s))

    if model == "swe":  # the shallow-water answer alone: its own cost, no SPH plan or guard
        seconds = [swe_seconds(k, r) for k, r in enumerate(s.records)]
        what = "of the shallow-water model"
    else:
        # under auto each record's model is chosen first (its shallow-water answer: about a second), so
        # that the guard holds the SPH runs that will be made, not one per record
        sph = [model != "auto" or api.model_for(ST.record_config(cfg, k), base, r).runs_sph for k, r in enumerate(s.records)]
        plans = {k: api.plan_tier2(ST.record_config(cfg, k), r) for k, r in enumerate(s.records) if sph[k]}
        # each SPH run with the refinements resolution auto is expected to add, by its record's Tier 1 utilisation (as a screen's estimate)
        auto = refines(cfg["tier2"])  # the records' configs differ from the suite's in their record and thread count only
        expected = {k: p.wall_time_estimate_s * (float(refinement_factor(s.records[k].check.utilisation, p.particles_per_depth, cfg["tier2"]))
                                                 if auto else 1.0) for k, p in plans.items()}  # fmt: skip
        seconds = [expected[k] if sph[k] else swe_seconds(k, r) for k, r in enumerate(s.records)]
        if plans:
            enforce(CostEstimate("Tier 2 over the suite", f"{len(plans)} SPH runs", max(p.memory_estimate_gb for p in plans.values()),
                                 sum(expected.values()), sum(p.disk_estimate_gb for p in plans.values())),
                    Limits.from_block(cfg.get("limits")), "tier2")  # fmt: skip
        n_swe = len(s.records) - len(plans)
        what = f"(SPH for {len(plans)}, the shallow-water model for {n_swe})" if model == "auto" else "of SPH"
    width = min(len(seconds), workers or os.cpu_count() or 1)
    err = console(stderr=True)
    RunFolder(out, ST.KIND, force=force, resume=resume)  # checked before connecting: a folder refused, nothing started
    client, owned = dask_client(scheduler, workers)  # none without a scheduler; an unreachable one is refused, nothing written
    where = f"on the Dask scheduler {scheduler}" if client is not None else f"{width} at a time"
    if not quiet:
        err.print(f"Tier 2 over {len(seconds)} records: estimated {sum(seconds):.0f} s {what} in all ({max(seconds):.0f} s "
                  f"the longest), {where}", markup=False)  # fmt: skip
    try:
        t2 = ST.into_folder(cfg, base, out, s, lambda k, rc: seconds[k], force=force, resume=resume, workers=width, client=client,
                            worker_init=one_thread, progress=None if quiet else (lambda k, n: err.print(f"  {k} of {n} records done")),
                            config_file=config_file, on_print=on_print)  # fmt: skip
    except KeyboardInterrupt:
        err.print(f"interrupted: the complete records are kept in {out}/{ST.FOLDER}; continue with the same command and --resume")
        raise typer.Exit(EXIT_INTERRUPTED) from None
    finally:
        if owned:
            client.close()
    return t2


def meshed_bed_note(info: dict) -> str | None:
    """One line saying how a surveyed bed was meshed, when the mesh does not go through every point."""
    if not info.get("bed_points_meshed"):
        return None
    return (f"surveyed bed: the FE mesh goes through {info['bed_points_meshed']:,} of its {info['bed_points']:,} wet points, within "
            f"{1000 * info['bed_tolerance_m']:.3g} mm of every point (docs/theory.md, 'Surveyed beds')")


def render_tier1(r, out) -> None:
    """The Tier 1 result as terminal tables (user text is printed literally, never as markup)."""
    from rich.table import Table

    con = console()
    colour = verdict_style(r.verdict)
    sec = r.section.describe()
    con.print(f"{r.name or 'reservoir'}: {sec['kind']}, surface width {sec['surface_width_m']:.4g} m, depth {sec['depth_m']:.4g} m", style="bold")
    d = r.demand
    con.print("ground motion: " + (d.name if d.kind == "spectrum" else f"{d.name} (PGA {d.record.pga:.3g} m/s2)"))
    t = Table(title=f"Tier 1 modes ({r.mode_method}, damping {100 * r.settings.damping:.2g} %)",
              caption="L, R: wave height at the left / right shoreline", caption_justify="left", collapse_padding=True)
    for c in ("mode", "T [s]", "symmetry", "PSa [m/s2]", "PSa [g]", "L [m]", "R [m]", "T/T_peak"):
        t.add_column(c, justify="right", overflow="fold", min_width=13 if c == "symmetry" else None)
    g = r.settings.g
    for m in r.modes:
        t.add_row(
            str(m.mode.number), f"{m.mode.period_s:.3f}", m.mode.symmetry, f"{m.psa_m_s2:.4g}" + ("*" if m.long_period_rule else ""),
            f"{m.psa_m_s2 / g:.4f}", f"{m.wave_height_left_m:.3f}", f"{m.wave_height_right_m:.3f}", f"{m.ratio_to_peak_band_high:.2f}",
        )  # fmt: skip
    con.print(t)
    note = meshed_bed_note(r.modal.info)
    if note:
        con.print(note)
    pb = d.peak_band_s
    con.print(f"spectrum peak band: {pb[0]:.3g}-{pb[1]:.3g} s (T_peak = upper end); PSa = pseudo-spectral acceleration; * = long-period rule")
    c, h = r.check, r.heights
    s = Table(title="Freeboard check")
    for col in ("shoreline", "wave height [m]", "freeboard [m]", "utilisation", "margin [m]"):
        s.add_column(col, justify="right")
    s.add_row("left", f"{h.left_m:.3f}", f"{c.freeboard_left_m:.3f}", f"{c.utilisation_left:.2f}", f"{c.freeboard_left_m - h.left_m:+.3f}")
    s.add_row("right", f"{h.right_m:.3f}", f"{c.freeboard_right_m:.3f}", f"{c.utilisation_right:.2f}", f"{c.freeboard_right_m - h.right_m:+.3f}")
    con.print(s)
    mc = r.comparison
    con.print(
        f"equivalent tank: T1 = {mc.equivalent_period_1_s:.3f} s (exact {mc.period_1_s:.3f} s, formula error "
        f"{mc.formula_error_omega_1_pct:+.2f} % in omega), PSa "
        + ("unchanged (no demand at T1)" if mc.psa_change_pct is None else f"{mc.psa_change_pct:+.1f} %")
        + f", verdict {mc.equivalent_verdict}"
    )
    if r.time_history is not None:
        pk = r.time_history.peaks()
        con.print(f"linear modal time history: peak {pk['left_m']:.3f} m (left) / {pk['right_m']:.3f} m (right)")
    con.print(f"verdict: {r.verdict} (utilisation {c.utilisation:.2f}; MARGINAL from {c.marginal_utilisation:g})", style=f"bold {colour}")
    if r.tier2_recommended:
        con.print("Tier 2 recommended: " + "; ".join(r.tier2_reasons), style="yellow")
    for wmsg in r.warnings:
        con.print(f"warning: {wmsg}", style="yellow")
    if out is not None:
        con.print(f"wrote {out}/tier1.json, report.html and plots")
