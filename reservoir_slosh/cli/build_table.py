"""``reservoir-slosh build-table``: regenerate the shipped trapezoid table from the exact solver."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import console, handle_errors


@handle_errors
def build_table(
    out: Path = typer.Option(..., "--out", help="Output .npz file (the table Tier 1 ships is reservoir_slosh/data/trapezoid_table.npz: `make table` rebuilds it)."),
    workers: int = typer.Option(2, "--workers", help="Processes to use."),
    resolution: int = typer.Option(8, "--resolution", help="FE resolution of the exact solves (default 8)."),
):
    """Rebuild the dimensionless table of exact modes for symmetric trapezoids into --out (the tool never writes over its
    own shipped table unless --out names it)."""
    from rich.progress import Progress

    from ..rom import table

    path = table.check_build(out, resolution, workers)  # before the progress display and any solve
    with Progress(console=console(stderr=True)) as prog:
        task = prog.add_task("exact solves", total=None)
        table.build_checked(path, resolution, workers, progress=lambda k, n: prog.update(task, completed=k, total=n))
    console().print(f"wrote {out}")
