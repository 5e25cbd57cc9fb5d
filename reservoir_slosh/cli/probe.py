"""``reservoir-slosh probe RUN_DIR``: recompute the Tier 2 probes from a run's snapshots."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import console, handle_errors


@handle_errors
def probe(run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="An SPH Tier 2 run folder (assess --tier 2 / simulate CONFIG; one record's folder of a suite).")):
    """Recompute run-up, elevations, exceedance and basin mass from the saved snapshots
    (the same code as during the run); writes probes_from_snapshots.csv."""
    import numpy as np

    from ..tier2.reprobe import reprobe

    path = reprobe(run_dir)
    d = np.genfromtxt(path, delimiter=",", names=True)
    con = console()
    con.print(f"{d.size} snapshots: max run-up left {np.nanmax(d['runup_left_m']):.3f} m, right {np.nanmax(d['runup_right_m']):.3f} m "
              f"(at the snapshot times; probes.csv has every block)")  # fmt: skip
    con.print(f"wrote {path}")
