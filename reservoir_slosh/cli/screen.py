"""``reservoir-slosh screen``: screen a pond inventory with Tier 1 and run Tier 2 where it matters."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..limits import duration_text
from .common import EXIT_BAD_INPUT, EXIT_EXCEEDS, EXIT_INTERRUPTED, console, echo_json, handle_errors, pdf_printer


@handle_errors
def screen(
    inventory: Path = typer.Argument(..., metavar="INVENTORY.csv", help="Inventory CSV (docs/screening.md)."),
    out: Path = typer.Option(..., "--out", help="Output folder (results.sqlite, results.csv, errors.csv, plots, tier2/)."),
    spectrum: Optional[str] = typer.Option(None, "--spectrum", help="Default spectrum reference, e.g. jra:2-I:II:A."),
    tier2: str = typer.Option("auto", "--tier2", help="auto | never | all: which ponds get Tier 2 (auto: those Tier 1 escalates)."),
    record: Optional[Path] = typer.Option(None, "--record", help="Tier 2: the site accelerogram for every pond (else the inventory's record column)."),
    record_config: Optional[Path] = typer.Option(None, "--record-config", help="Tier 2: YAML of record fields (format, units, window_s, scale_to_pga_g, ...)."),
    records: Optional[Path] = typer.Option(None, "--records", help="Tier 2: a YAML record suite (records, suite_rule, scale) that every escalated pond runs, "
                                           "combined by its rule (docs/screening.md)."),
    tier2_config: Optional[Path] = typer.Option(None, "--tier2-config", help="Tier 2: YAML of tier2 fields for every pond (e.g. particles_per_depth)."),
    tier2_model: Optional[str] = typer.Option(None, "--tier2-model", help="Tier 2: auto (default: the shallow-water model where its validity rule "
                                              "holds and its verdict is clear, SPH otherwise), sph, swe or both (docs/swe.md)."),
    workers: Optional[int] = typer.Option(None, "--workers", help="Tier 2 processes (default: the cores); with --scheduler local, the LocalCluster's workers."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask: scheduler address (tcp://host:8786), scheduler file, or 'local' (a LocalCluster of --workers)."),
    resume: bool = typer.Option(False, "--resume", help="Skip ponds (and Tier 2 runs) already in the results store with the same inputs."),
    chunk_size: int = typer.Option(20_000, "--chunk-size", help="Ponds per Tier 1 task / per store transaction."),
    damping: float = typer.Option(0.005, "--damping", help="Sloshing damping ratio."),
    tier2_threshold: float = typer.Option(0.8, "--tier2-threshold", help="Utilisation from which a pond goes to Tier 2."),
    tier2_max: Optional[int] = typer.Option(None, "--tier2-max", help="At most this many Tier 2 runs."),
    tier2_budget_hours: Optional[float] = typer.Option(None, "--tier2-budget-hours", help="Total estimated Tier 2 hours allowed."),
    worst: int = typer.Option(10, "--worst", help="Rows in the ranked table."),
    no_plots: bool = typer.Option(False, "--no-plots", help="Skip the plots."),
    fail_on_exceed: bool = typer.Option(False, "--fail-on-exceed", help="Exit 3 when any pond EXCEEDS (final verdict)."),
    json_out: bool = typer.Option(False, "--json", help="Print the run summary as JSON."),
    encoding: Optional[str] = typer.Option(None, "--encoding", help="Text encoding of the inventory (default: UTF-8, UTF-16 or Shift-JIS/CP932, detected)."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out that is not a previous screen (no file the tool did not write is touched)."),
    excel: Optional[bool] = typer.Option(None, "--excel/--no-excel", help="results.csv with a UTF-8 byte-order mark for Excel (default: on for a CP932/Shift-JIS inventory)."),
    write_configs: bool = typer.Option(False, "--write-configs", help="Write DIR/configs/<id>.yaml for every pond queued for Tier 2, to assess it alone."),
    pdf: bool = typer.Option(False, "--pdf", help="Also write report.pdf, the summary's A4 print (needs WeasyPrint: pip install 'reservoir-slosh[pdf]')."),
):
    """Screen a whole inventory with Tier 1, rank it, and run Tier 2 (SPH under a record) for the
    ponds Tier 1 escalates; exit 2 if any row or Tier 2 run failed (see errors.csv)."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from ..batch.runner import ScreenOptions, run

    on_print = pdf_printer(pdf, out)  # checked before any work
    t2cfg = _tier2_block(tier2_config) if tier2_config is not None else None
    import os

    from .workers import one_thread

    delay = float(os.environ.get("RESERVOIR_SLOSH_TEST_CHUNK_DELAY", "0") or 0)  # a testing aid (the kill tests)
    opts = ScreenOptions(spectrum=spectrum, tier2=tier2, tier2_threshold=tier2_threshold, tier2_max=tier2_max, tier2_budget_hours=tier2_budget_hours,
                         record=None if record is None else str(record), record_config=None if record_config is None else str(record_config),
                         records=None if records is None else str(records),
                         tier2_config=t2cfg, tier2_model=tier2_model, workers=workers, chunk_size=chunk_size, damping=damping, worst_n=worst, encoding=encoding,
                         chunk_delay_s=delay, excel=excel, write_configs=write_configs)  # fmt: skip
    opts.check()  # before the progress display and any work
    err = console(stderr=True)
    bar = (BarColumn(), TextColumn("{task.completed}/{task.total} ponds"), TimeRemainingColumn())
    with Progress(TextColumn("{task.description}"), *bar, console=err, transient=True, disable=json_out) as prog:
        t1 = prog.add_task("Tier 1 screening", total=None)
        t2 = prog.add_task("Tier 2", total=None, visible=False)

        def tier2_progress(k, n):
            prog.update(t2, completed=k, total=n, visible=True)

        def tier2_start(st):
            where = f"{st.workers} workers" if st.workers else "the workers"
            done = f" ({st.already_done} already done)" if st.already_done else ""
            prog.console.print(f"Tier 2: {st.runs} ponds to run{done}, estimated {duration_text(st.estimate_s)} of one worker in all, on {where}")

        try:
            s = run(inventory, out, opts, scheduler=scheduler, resume=resume, force=force, tier2_progress=tier2_progress, worker_init=one_thread, tier2_start=tier2_start,
                    progress=lambda k, n: prog.update(t1, completed=k, total=n))  # fmt: skip
        except KeyboardInterrupt:
            if (Path(out) / "results.sqlite").is_file():
                err.print(f"interrupted: finished work is kept in {out}/results.sqlite; rerun with --resume", style="yellow")
            else:  # stopped before the store was made (reading or checking the inventory): nothing to resume
                err.print(f"interrupted before any result was stored: nothing was kept in {out}", style="yellow")
            raise typer.Exit(EXIT_INTERRUPTED) from None
    figures = []
    if not no_plots:
        from ..render.screening import plot_screening

        figures = plot_screening(s, out)
    from ..render.pdf import print_report
    from ..render.screen_report import write_screen_report

    print_report(write_screen_report(s, out, figures), on_print)
    if json_out:
        echo_json(s.to_dict())
    else:
        _render(s, plots=bool(figures))
    if s.failed_rows:
        raise typer.Exit(EXIT_BAD_INPUT)
    if fail_on_exceed and s.verdicts_by_tier.get("final", s.verdicts).get("EXCEEDS"):
        raise typer.Exit(EXIT_EXCEEDS)


def _tier2_block(path: Path) -> dict:
    """The fields a ``--tier2-config`` YAML sets (a mapping of tier2 fields, or a config with a tier2 block), validated."""
    from .. import config
    from ..errors import InputError, InputErrors

    data, _ = config.read_yaml(path, "--tier2-config")
    if isinstance(data, dict) and isinstance(data.get("tier2"), dict):
        data = data["tier2"]
    if not isinstance(data, dict):
        raise InputError("--tier2-config", str(path), "a YAML mapping of tier2 fields (docs/config.md)")
    errs: list = []
    full = config.validate_block(data, config.SCHEMA["tier2"].sub, "tier2", errs)
    if errs:
        raise InputErrors(errs)
    return {k: full[k] for k in data}


def _render(s, plots: bool = True) -> None:
    from rich.table import Table

    con = console()
    con.print(
        f"{s.screened} ponds screened ({s.skipped_resume} already done), {s.failed_rows} rows rejected or failed (errors.csv); "
        f"Tier 1: PASS {s.verdicts.get('PASS', 0)}, MARGINAL {s.verdicts.get('MARGINAL', 0)}, EXCEEDS {s.verdicts.get('EXCEEDS', 0)}; "
        f"{s.wall_time_s:.2f} s"
    )
    t = Table(title=f"worst {len(s.worst)} ponds (Tier 1)", collapse_padding=True)
    for c in ("id", "name", "T1 [s]", "wave [m]", "freeboard [m]", "utilisation", "verdict"):
        t.add_column(c, justify="right", overflow="fold")
    for w in s.worst:
        t.add_row(str(w["id"]), str(w["name"]), f"{w['period_s']:.2f}", f"{w['wave_height_m']:.3f}", f"{w['freeboard_m']:.2f}", f"{w['utilisation']:.2f}", w["verdict"])
    con.print(t)
    con.print(f"Tier 2: {s.tier2_candidates} candidates, {s.tier2_queued} in tier2_queue.csv (estimated from Tier 1 at {duration_text(3600 * s.tier2_queue_estimate_hours)})")
    if s.tier2_over_budget:
        which = "--tier2-budget-hours" if s.tier2_budget_given else "the default budget (--tier2-budget-hours to change it)"
        con.print(f"  {s.tier2_over_budget} candidate(s) not queued: about {duration_text(3600 * s.tier2_over_budget_hours)} more of Tier 2, over "
                  f"the {s.tier2_budget_hours:g} h of {which}", style="yellow", markup=False)  # fmt: skip
    if s.tier2_runs or s.tier2_skipped_resume:
        f = s.verdicts_by_tier.get("final", {})
        est = f" against the runs' own plans' estimate of {s.tier2_estimate_s:.0f} s" if s.tier2_estimate_s else ""
        con.print(f"  {s.tier2_complete} run, {s.tier2_failed} failed, {s.tier2_skipped_resume} already done; {s.tier2_wall_time_s:.0f} s of Tier 2{est}; "
                  f"final verdicts: PASS {f.get('PASS', 0)}, MARGINAL {f.get('MARGINAL', 0)}, EXCEEDS {f.get('EXCEEDS', 0)}")  # fmt: skip
    elif s.tier2_queued:
        failed = sum(1 for r in s.queue if str(r.get("status", "")).startswith("failed"))
        waiting = s.tier2_queued - failed
        said = ([f"{failed} of the queued ponds' records could not be used (errors.csv)"] if failed else []) + \
               ([f"give an accelerogram (--record, or a record column) for {'the other' if failed else 'the'} {waiting} queued ponds"] if waiting else [])
        con.print("  not run: " + "; ".join(said))
    for w in s.inventory_warnings:
        con.print(f"warning: {w}", style="yellow")
    if len(s.spectra) > 1:
        con.print("spectra: " + ", ".join(f"{ref} ({n} ponds)" for ref, n in s.spectra.items()))
    con.print(f"results: {s.out}/report.html, results.csv, results.sqlite" + (", plots" if plots else "") + (", tier2/<id>/" if s.tier2_runs else ""))
