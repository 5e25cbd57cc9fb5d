"""Tier 2 plumbing shared by ``assess --tier 2`` and ``simulate CONFIG``: plan display,
progress bar, Ctrl-C, outputs."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import EXIT_INTERRUPTED, console, verdict_style


def show_plan(plan, con, t2: dict | None = None) -> None:
    """The plan as a table; ``t2`` (the config's tier2 block) says which values the config set."""
    from rich.table import Table

    from ..sph.scene import BED_TOLERANCE
    from ..tier2.plan import EXPECTED_PPS, refinement_ladder, refines, with_defaults

    t = Table(title="Tier 2 plan (resolved; every value can be set in the config's tier2 block)")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    t.add_column("rule")
    t.add_row("particle spacing", f"{plan.spacing_m:.3g} m", plan.spacing_rule)
    t.add_row("particles over depth / freeboard", f"{plan.particles_per_depth:.1f} / {plan.particles_over_freeboard:.1f}", "")
    if plan.bed_points_modelled < plan.bed_points:
        t.add_row("surveyed bed modelled", f"{plan.bed_points_modelled:,} of {plan.bed_points:,} points", f"within {1000 * plan.bed_tolerance_m:.3g} mm "
                  f"({BED_TOLERANCE:g} spacings)")  # fmt: skip
    t.add_row("particles: fluid (estimate)", f"{plan.fluid_particles_estimate:,}", "surface width x depth / spacing^2, an upper bound")
    t2 = t2 or {}

    def rule(field: str, default: str, given=lambda v: v is not None) -> str:
        return "set by the config" if given(t2.get(field)) else default

    t.add_row("record + tail", f"{plan.record_duration_s:.1f} + {plan.tail_s:.1f} s", rule("tail_s", "tail: 2 T_1"))
    t.add_row("settling before the record", f"{plan.settle_s:.1f} s", rule("settle_s", "0.6 T_1, damped"))
    t.add_row("overflow zone left / right", " / ".join("yes" if z else "no" for z in plan.overflow_zone),
              rule("overflow_zone", "Tier 1 height >= freeboard / 2", lambda v: v not in (None, "auto")))  # fmt: skip
    t.add_row("speed of sound, time step", f"{plan.c0_m_s:.3g} m/s, {plan.dt_s:.3g} s",
              rule("c0", "max(10 x 2 sqrt(g f), sqrt(g h / 0.008))", lambda v: bool(v)))  # fmt: skip
    t.add_row("steps (estimate)", f"{plan.steps_estimate}", "")
    t.add_row("wall time (estimate)", f"{plan.wall_time_estimate_s:.0f} s", f"packing, settling and the run at {EXPECTED_PPS / 1e6:.1f} M particle-steps/s")
    full = with_defaults(t2)
    ladder = refinement_ladder(plan.particles_per_depth, full) if refines(full) else []
    if ladder:
        t.add_row("refinements it may add", ", ".join(f"{p:.3g}" for p, _ in ladder) + " per depth",
                  "resolution auto: each only while the verdict or the overflow volume is unsettled; about "
                  + ", ".join(f"{plan.wall_time_estimate_s * c:.0f} s" for _, c in ladder) + " more")  # fmt: skip
    con.print(t)
    for w in plan.warnings:
        con.print(f"warning: {w}", style="yellow")


def run_tier2(cfg, base, folder, config_file: Path, quiet: bool, animation: bool, vtk: bool, tier1=None, on_print=None):
    """Tier 2 into ``folder`` (``workflow.tier2``) with the plan shown and a progress bar. Ctrl-C
    keeps the checkpoint (``--resume`` continues) and exits 130. Returns the
    :class:`~reservoir_slosh.tier2.results.Tier2Result`."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from .. import workflow
    from ..sph.warmup import compiled

    err = console(stderr=True)
    try:
        with Progress(
            TextColumn("SPH t = {task.fields[t]:.1f} / {task.fields[T]:.1f} s"), BarColumn(), TextColumn("{task.fields[rate]:.0f} steps/s"),
            TimeRemainingColumn(), console=err, transient=True, disable=quiet,
        ) as prog:  # fmt: skip
            task = prog.add_task("sph", total=1.0, t=0.0, T=0.0, rate=0.0)

            def cb(t, duration, step, wall):
                prog.update(task, completed=t / duration, t=t, T=duration, rate=step / max(wall, 1e-9))

            def on_plan(plan):
                if not quiet:
                    show_plan(plan, err, cfg["tier2"])
                    if not compiled(cfg["tier2"].get("scheme") or "default"):
                        err.print("the SPH engine is not in numba's cache yet: this first run on the machine compiles it first "
                                  "(about a minute more, once; docs/sph.md)", style="yellow")  # fmt: skip

            def on_choice(choice):
                if not quiet and choice.requested != "sph" and choice.runs_sph:  # a shallow-water answer alone prints it with the result
                    err.print(choice.line())

            result = workflow.tier2(cfg, base, folder, tier1=tier1, progress=cb, on_plan=on_plan, animation=animation, vtk=vtk, config_file=config_file,
                                    on_choice=on_choice, on_print=on_print)  # fmt: skip
        asked = [w for w, on in (("animation.gif", animation or cfg["tier2"]["animation"]), ("VTK files", vtk or cfg["tier2"]["vtk"])) if on]
        if asked and result.model == "swe" and not quiet:  # they draw SPH snapshots, which a shallow-water answer has none of
            err.print(f"note: no {' and no '.join(asked)}: they draw the SPH run's snapshots, and the shallow-water model answered without one",
                      style="yellow")  # fmt: skip
        return result
    except KeyboardInterrupt:
        if (folder.stage / "checkpoint.npz").is_file():
            err.print(f"interrupted: the checkpoint is kept in {folder.out}; continue with the same command and --resume")
        else:
            err.print(f"interrupted before the first checkpoint: nothing was kept in {folder.out}")
        raise typer.Exit(EXIT_INTERRUPTED) from None


def render_summary(s, out: Path) -> None:
    """A Tier 2 result as terminal lines."""
    if s.model == "swe":
        return _render_shallow_water(s, out)
    con = console()
    ru = s.runup_max_m
    fb = s.freeboard_m
    con.print(f"{s.name or 'reservoir'}: Tier 2 SPH, particles fluid / wall / total {s.fluid_particles:,} / {s.particles - s.fluid_particles:,} / "
              f"{s.particles:,}, {s.steps:,} steps, {s.wall_time_s:.1f} s wall "
              f"({s.timing.total_s:.1f} s in all, estimate {s.timing.estimate_s:.0f} s), max density variation {100 * s.max_density_variation:.2f} %",
              style="bold")  # fmt: skip
    con.print(f"run-up: left {ru['left']:.3f} m / right {ru['right']:.3f} m against freeboard {fb['left']:.3f} / {fb['right']:.3f} m")
    for e in s.exceedance_events:
        con.print(f"  crest exceeded ({e['side']}): {e['start_s']:.1f}-{e['end_s']:.1f} s, peak {e['peak_exceedance_m']:.3f} m above the crest")
    v3 = s.overflow_m3
    con.print(f"overflow: {s.overflow_m3_per_m:.4g} m3 per m of embankment" + (f", {v3:.4g} m3 in total" if v3 is not None else ""))
    d = s.discrepancy
    ws = "n/a" if d.omega_sph is None else f"{d.omega_sph:.4f}"
    con.print(f"omega_1 (rad/s): equivalent tank {d.omega_equivalent_tank:.4f}, exact linear {d.omega_exact_linear:.4f}, SPH {ws}")
    con.print(f"peak height (m): Tier 1 spectral {d.height_tier1_spectral:.3f}, Tier 1 linear history {d.linear_height_text()}, "
              f"SPH {d.height_tier2_runup:.3f}")  # fmt: skip
    con.print(f"tier discrepancy: {d.statement}")
    w = s.shallow_water
    if w is not None:
        con.print(f"shallow water (long waves, kh < {w.cutoff_kh:.3g}) + linear modes (short): run-up left {w.runup_max_m['left']:.3f} / right "
                  f"{w.runup_max_m['right']:.3f} m +- {w.uncertainty_m:.3f}, {w.verdict}, {w.wall_time_s:.1f} s")  # fmt: skip
        con.print(f"model discrepancy: {d.swe_statement}")
    u = s.uncertainty
    if u is not None:
        lv = u.levels
        res = ", ".join(f"{v.particles_per_depth:.3g}" for v in lv)
        con.print(f"resolution{'s' if len(lv) > 1 else ''}: {res} particles per depth; {u.side} run-up {u.runup_m:.3f} +- {u.uncertainty_m:.3f} m "
                  f"({u.method}); utilisation {u.utilisation_band[0]:.2f}-{u.utilisation_band[1]:.2f}")  # fmt: skip
        if u.overflow_band_m3_per_m is not None and u.overflow_m3_per_m > 0:
            con.print(f"overflow volume {u.overflow_band_m3_per_m[0]:.4g}-{u.overflow_band_m3_per_m[1]:.4g} m3 per m")
        con.print(f"verdict {'stable' if u.verdict_stable else 'NOT stable'}: {u.reason}", style=None if u.verdict_stable else "yellow")
    _verdict_lines(con, s)
    con.print(f"wrote {out}: report.html, tier2.json, tier1.json, probes.csv, runup.png, snapshots.png, snapshots/")


def _render_shallow_water(s, out: Path) -> None:
    """A Tier 2 answer of the shallow-water model alone (tier2.results.ShallowWaterTier2) as terminal lines."""
    con = console()
    w, d, fb = s.swe, s.discrepancy, s.freeboard_m
    cells = " and ".join(str(lv.cells) for lv in w.levels)
    con.print(f"{s.name or 'reservoir'}: Tier 2 by the shallow-water model (long waves, kh < {w.cutoff_kh:.3g}; short waves by the linear modes), "
              f"{cells} cells, {s.wall_time_s:.1f} s wall; no SPH run", style="bold")  # fmt: skip
    con.print(s.model_choice.line())
    con.print(f"run-up: left {w.runup_max_m['left']:.3f} m / right {w.runup_max_m['right']:.3f} m +- {w.uncertainty_m:.3f} against freeboard "
              f"{fb['left']:.3f} / {fb['right']:.3f} m")  # fmt: skip
    v3 = s.overflow_m3
    con.print(f"overflow (long waves): {s.overflow_m3_per_m:.4g} m3 per m of embankment" + (f", {v3:.4g} m3 in total" if v3 is not None else ""))
    con.print(f"peak height (m): Tier 1 spectral {d.height_tier1_spectral:.3f}, Tier 1 linear history {d.linear_height_text()}, "
              f"shallow water {d.height_tier2_runup:.3f}")  # fmt: skip
    con.print(f"tier discrepancy: {d.statement}")
    _verdict_lines(con, s)
    con.print(f"wrote {out}: report.html, tier2.json, tier1.json, shallow_water.csv, runup.png")


def _verdict_lines(con, s) -> None:
    """The Tier 2 verdict and the warnings of a result of either model."""
    con.print(f"Tier 2 verdict: {s.verdict} (run-up utilisation {s.utilisation:.2f})", style=f"bold {verdict_style(s.verdict)}")
    for wmsg in s.warnings:
        con.print(f"warning: {wmsg}", style="yellow")
