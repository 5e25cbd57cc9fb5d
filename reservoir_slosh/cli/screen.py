"""``reservoir-slosh screen``: batch Tier 1 screening of a pond inventory."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .common import EXIT_BAD_INPUT, EXIT_EXCEEDS, console, handle_errors


@handle_errors
def screen(
    inventory: Path = typer.Argument(..., metavar="INVENTORY.csv", help="Inventory CSV (docs/screening.md)."),
    out: Path = typer.Option(..., "--out", help="Output folder (results.sqlite, results.csv, errors.csv, plots)."),
    spectrum: Optional[str] = typer.Option(None, "--spectrum", help="Default spectrum reference, e.g. jra:2-I:II:A."),
    tier2: str = typer.Option("auto", "--tier2", help="auto | never | all: which ponds are queued for Tier 2."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address (tcp://host:8786) or scheduler file."),
    resume: bool = typer.Option(False, "--resume", help="Skip ponds already in the results store with the same inputs."),
    chunk_size: int = typer.Option(20_000, "--chunk-size", help="Ponds per task / per store transaction."),
    damping: float = typer.Option(0.005, "--damping", help="Sloshing damping ratio."),
    tier2_threshold: float = typer.Option(0.8, "--tier2-threshold", help="Utilisation from which a pond goes to Tier 2."),
    tier2_max: Optional[int] = typer.Option(None, "--tier2-max", help="At most this many Tier 2 runs."),
    tier2_budget_hours: Optional[float] = typer.Option(None, "--tier2-budget-hours", help="Total estimated Tier 2 hours allowed."),
    worst: int = typer.Option(10, "--worst", help="Rows in the ranked table."),
    no_plots: bool = typer.Option(False, "--no-plots", help="Skip the plots."),
    fail_on_exceed: bool = typer.Option(False, "--fail-on-exceed", help="Exit 3 when any pond EXCEEDS."),
    json_out: bool = typer.Option(False, "--json", help="Print the run summary as JSON."),
    encoding: Optional[str] = typer.Option(None, "--encoding", help="Text encoding of the inventory (default: UTF-8, UTF-16 or Shift-JIS/CP932, detected)."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out that is not a previous screen (no file the tool did not write is touched)."),
):
    """Screen a whole inventory with Tier 1 and rank it; exit 2 if any row was invalid (see errors.csv)."""
    from ..batch.runner import run
    from ..errors import InputError
    from ..jsonio import dumps

    if tier2 not in ("auto", "never", "all"):
        raise InputError("--tier2", tier2, "auto, never or all")
    if chunk_size < 1:
        raise InputError("--chunk-size", chunk_size, ">= 1")
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    err = console(stderr=True)
    with Progress(TextColumn("screening"), BarColumn(), TextColumn("{task.completed}/{task.total} ponds"), TimeRemainingColumn(), console=err, transient=True, disable=json_out) as prog:
        task = prog.add_task("screen", total=None)
        try:
            s = run(
                inventory, out, spectrum, tier2, scheduler, resume, chunk_size, damping,
                tier2_threshold=tier2_threshold, tier2_max=tier2_max, tier2_budget_hours=tier2_budget_hours,
                progress=lambda k, n: prog.update(task, completed=k, total=n), worst_n=worst, force=force, encoding=encoding,
            )  # fmt: skip
        except KeyboardInterrupt:
            err.print(f"interrupted: finished chunks are kept in {out}/results.sqlite; rerun with --resume", style="yellow")
            raise typer.Exit(130) from None
    if not no_plots:
        from ..render.screening import plot_screening

        plot_screening(s, out)
    if json_out:
        typer.echo(dumps(s.to_dict()))
    else:
        _render(s)
    if s.failed_rows:
        raise typer.Exit(EXIT_BAD_INPUT)
    if fail_on_exceed and s.verdicts.get("EXCEEDS"):
        raise typer.Exit(EXIT_EXCEEDS)


def _render(s) -> None:
    from rich.table import Table

    con = console()
    con.print(
        f"{s.screened} ponds screened ({s.skipped_resume} already done), {s.failed_rows} rows rejected (errors.csv); "
        f"PASS {s.verdicts.get('PASS', 0)}, MARGINAL {s.verdicts.get('MARGINAL', 0)}, EXCEEDS {s.verdicts.get('EXCEEDS', 0)}; "
        f"{s.wall_time_s:.2f} s"
    )
    t = Table(title=f"worst {len(s.worst)} ponds")
    for c in ("id", "name", "T1 [s]", "wave [m]", "freeboard [m]", "utilisation", "verdict"):
        t.add_column(c, justify="right")
    for w in s.worst:
        t.add_row(str(w["id"]), str(w["name"]), f"{w['period_s']:.2f}", f"{w['wave_height_m']:.3f}", f"{w['freeboard_m']:.2f}", f"{w['utilisation']:.2f}", w["verdict"])
    con.print(t)
    con.print(
        f"Tier 2: {s.tier2_candidates} candidates, {s.tier2_queued} queued (est. {s.tier2_budget_hours:.1f} h) in tier2_queue.csv; "
        "each runs with `assess CONFIG --tier 2` and a site accelerogram"
    )
    for w in s.inventory_warnings:
        con.print(f"warning: {w}", style="yellow")
    con.print(f"results: {s.out}/results.csv, results.sqlite, plots")
