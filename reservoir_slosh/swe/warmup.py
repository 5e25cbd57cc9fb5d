"""Compile the shallow-water kernels into numba's cache ahead of use (``python -m reservoir_slosh.swe.warmup``):
two tiny runs of a trapezoid (with stations and without), so that test workers and batch processes load them instead of each compiling them."""

from __future__ import annotations


def warm() -> None:
    import numpy as np

    from ..geometry import Section
    from . import model as M

    grid = M.Grid.for_section(Section.trapezoid(1.0, 0.5, 30.0), 20)
    M.run(grid, np.zeros(3), 0.1, 0.05, 0.05)  # the whole run in one kernel (no stations)
    M.run(grid, np.zeros(3), 0.1, 0.05, 0.05, stations_x=(0.0,))  # block by block, with stations


if __name__ == "__main__":  # pragma: no cover - run as a script
    warm()
