"""The cost of the shallow-water answer (``swe.hybrid.assess``: two grids), for plans and screens.

The kernel's time step is ``cfl dx / max(|u| + sqrt(g h))``; with the flow's speed about a
quarter of ``sqrt(g h)`` at the deepest point (``SPEED_FACTOR``) a grid of ``n`` cells over the
width ``W`` takes ``duration * SPEED_FACTOR sqrt(g h) n / (cfl W)`` steps of ``n`` cells. The
throughput and start-up are measured by ``benchmarks/tier2_models.py`` (docs/swe.md holds the numbers).
"""

from __future__ import annotations

import numpy as np

from .hybrid import CELLS

EXPECTED_CELL_STEPS_PER_S = 1.0e7  # cell-steps/s of the kernel on one thread of the 2-core machine, probes included
STARTUP_S = 0.5  # loading the compiled kernels, the split and the two linear histories [s]
SPEED_FACTOR = 1.25  # max(|u| + c) / sqrt(g h) over a run (1.22 on the example tameike)
CFL = 0.45  # swe.model.run's default


def cost_s(depth_m, surface_width_m, duration_s, cells: int = CELLS, g: float = 9.81):
    """Estimated wall time [s] of the shallow-water answer (arrays welcome): grids of ``cells``
    and ``2 cells`` over ``duration_s`` [s] of simulated time."""
    h, W = np.asarray(depth_m, float), np.asarray(surface_width_m, float)
    per_cell2 = np.asarray(duration_s, float) * SPEED_FACTOR * np.sqrt(g * h) / (CFL * W)  # steps per cell of the grid, times n
    cell_steps = per_cell2 * (cells**2 + (2 * cells) ** 2)
    return STARTUP_S + cell_steps / EXPECTED_CELL_STEPS_PER_S
