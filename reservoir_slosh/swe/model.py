"""The shallow-water model of a section: grid, initial still water, the run under a record, probes.

The grid (:class:`Grid`) covers the bed polyline from end to end in cells of one width: the basin
between the bank tops, and a crest platform beyond a bank top where one is given; the cell's bed
is the polyline's mean over the cell. An end whose bed rises vertically (a wall) is a reflecting
wall; any other end is a free outfall: the water that crosses a bank top (or the platform's end)
has left. The overflow of each side is the mass flux through the bank top's face (net, outward),
integrated by the kernel with the update's own weights (``kernels.advance``).

Probes, every ``output_interval_s`` (all elevations [m] above still water):

* **run-up** on each bank: the free surface ``eta`` of the last wet cell (``h > WET``), walking
  from the deepest cell up the bank; the surface meets the bed inside the next cell, whose bed
  is above it, so the shoreline's elevation is that cell's surface, not its bed step;
* **stations**: ``eta`` interpolated between wet cells;
* **crest exceedance** on each side: the larger of (run-up - crest height) and the depth on the
  platform's first cell;
* **basin volume** [m^3/m]: the water between the bank tops.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

WET = 1e-3  # x depth: a cell with less water than this is dry for the probes
H_DRY = 1e-9  # x depth: below this a cell's velocity is zero (kernels)


def _cell_means(bed: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The mean of the piecewise-linear ``bed`` (x increasing, vertical steps allowed) over each
    cell ``[edges[k], edges[k + 1]]``."""
    x, z = bed[:, 0], bed[:, 1]
    # a wall at an end (a vertical first or last segment) is no cell's bed: the bed starts at its foot
    if x.size > 2 and abs(x[1] - x[0]) <= 1e-12:
        x, z = x[1:], z[1:]
    if x.size > 2 and abs(x[-1] - x[-2]) <= 1e-12:
        x, z = x[:-1], z[:-1]
    keep = np.concatenate([[True], np.diff(x) > 1e-12])  # an interior vertical step: the polyline's point before it carries on
    x, z = x[keep], z[keep]
    # cumulative integral of z over x at the polyline's points, then interpolated at the edges
    area = np.concatenate([[0.0], np.cumsum(0.5 * (z[1:] + z[:-1]) * np.diff(x))])

    def integral(xe):
        k = np.clip(np.searchsorted(x, xe, side="right") - 1, 0, len(x) - 2)
        t = (xe - x[k]) / (x[k + 1] - x[k])
        ze = z[k] + t * (z[k + 1] - z[k])
        return area[k] + 0.5 * (z[k] + ze) * (xe - x[k])

    a = integral(edges)
    return np.diff(a) / np.diff(edges)


@dataclass(frozen=True)
class Grid:
    """Cells of width ``dx`` [m] over ``[x0, x0 + n dx]`` with bed ``z`` [m] at their centres; the
    ends' kinds (``kernels.WALL``/``OUTFALL``), the bank tops' faces and the crest heights [m]."""

    dx: float
    x0: float
    z: np.ndarray
    left: int
    right: int
    edge_left: int  # face index of the left bank top (0: the left end)
    edge_right: int
    crest_m: tuple
    depth: float

    @property
    def n(self) -> int:
        return self.z.size

    @property
    def x(self) -> np.ndarray:
        return self.x0 + (np.arange(self.n) + 0.5) * self.dx

    @staticmethod
    def for_section(section, cells: int, platform=(0.0, 0.0)) -> "Grid":
        """The grid of a :class:`~reservoir_slosh.geometry.Section` with about ``cells`` cells
        between its bank tops and crest platforms of ``platform`` [m] (left, right; 0: none, the
        bank top is the end)."""
        from ..sph.scene import crest_bed
        from .kernels import OUTFALL, WALL

        bed = np.asarray(section.bed, float)
        xl, xr = float(bed[0, 0]), float(bed[-1, 0])
        dx = (xr - xl) / cells
        walls = (abs(bed[1, 0] - bed[0, 0]) < 1e-9 * max(1.0, abs(xl)), abs(bed[-1, 0] - bed[-2, 0]) < 1e-9 * max(1.0, abs(xr)))
        k = tuple(0 if w else int(round(p / dx)) for p, w in zip(platform, walls))
        full = crest_bed(section, (section.freeboard_left, section.freeboard_right), (k[0] * dx, k[1] * dx))
        x0 = xl - k[0] * dx
        n = cells + k[0] + k[1]
        edges = x0 + np.arange(n + 1) * dx
        z = _cell_means(full, edges)
        return Grid(dx, x0, z, WALL if walls[0] else OUTFALL, WALL if walls[1] else OUTFALL, k[0], k[0] + cells,
                    (section.freeboard_left, section.freeboard_right), section.depth)  # fmt: skip

    @staticmethod
    def over(bed: np.ndarray, cells: int, left: int, right: int, depth: float, crest=(math.inf, math.inf)) -> "Grid":
        """``cells`` cells over a bed polyline ((N, 2), x increasing) with the given ends; the whole
        grid is the basin (validation cases)."""
        bed = np.asarray(bed, float)
        edges = np.linspace(bed[0, 0], bed[-1, 0], cells + 1)
        return Grid(float(edges[1] - edges[0]), float(bed[0, 0]), _cell_means(bed, edges), left, right, 0, cells, tuple(crest), float(depth))

    def still(self) -> np.ndarray:
        """Still water at z = 0: the depth of each cell [m]."""
        h = np.maximum(-self.z, 0.0)
        h[: self.edge_left] = 0.0
        h[self.edge_right :] = 0.0
        return h


@dataclass
class SWERun:
    """A shallow-water run's probes (``time_s``; ``runup_m``, ``exceedance_m`` and ``overflow_m3_per_m``
    of shape (n_t, 2), left and right; ``eta_m`` (n_t, stations)) and its accounts."""

    time_s: np.ndarray
    runup_m: np.ndarray
    exceedance_m: np.ndarray
    overflow_m3_per_m: np.ndarray
    eta_m: np.ndarray
    basin_m3_per_m: np.ndarray
    initial_m3_per_m: float
    cells: int
    dx: float
    steps: int
    wall_time_s: float
    stations_x_m: tuple = ()
    h: np.ndarray = field(repr=False, default=None)  # the final state
    q: np.ndarray = field(repr=False, default=None)

    @property
    def mass_error(self) -> float:
        """(basin + overflowed - initial) / initial at the end, the overflow counted by the kernel
        and the basin summed over its cells: two independent sums."""
        return float((self.basin_m3_per_m[-1] + self.overflow_m3_per_m[-1].sum() - self.initial_m3_per_m) / self.initial_m3_per_m)


def _shore_args(grid: Grid) -> tuple:
    """The grid's arguments of ``kernels.shore_probes``: the basin's cells, its deepest cell, the
    wet threshold [m] and the crests [m]."""
    lo, hi = grid.edge_left, grid.edge_right
    return lo, hi, lo + int(np.argmin(grid.z[lo:hi])), WET * grid.depth, float(grid.crest_m[0]), float(grid.crest_m[1])


def probes(grid: Grid, h: np.ndarray, stations_x) -> tuple:
    """(run-up (2,), exceedance (2,), stations' eta, basin volume) of a state (module docstring;
    the shoreline ones by ``kernels.shore_probes``)."""
    from . import kernels as K

    lo, hi = grid.edge_left, grid.edge_right
    out = np.empty(5)
    K.shore_probes(h, grid.z, *_shore_args(grid), out)
    if len(stations_x):
        wet = h > WET * grid.depth
        wet[:lo] = False
        wet[hi:] = False
        eta = h + grid.z
        st = np.interp(np.asarray(stations_x, float), grid.x[wet], eta[wet]) if wet.any() else np.zeros(len(stations_x))
    else:
        st = np.zeros(0)
    return out[0:2].copy(), out[2:4].copy(), st, float(out[4] * grid.dx)


def run(grid: Grid, acc: np.ndarray, dt_acc: float, duration_s: float, output_interval_s: float, stations_x=(), vertical=None,
        g: float = 9.81, cfl: float = 0.45, manning: float = 0.0, h0=None, q0=None, linear_drag: float = 0.0) -> SWERun:  # fmt: skip
    """The section under the horizontal ground acceleration ``acc`` [m/s^2] (sampled every ``dt_acc``
    [s]; ``vertical`` the same for the vertical one) for ``duration_s``, probed every
    ``output_interval_s``; from still water unless ``h0`` / ``q0`` (depth, discharge per cell) are
    given. ``manning``: Manning's n [s/m^(1/3)]; ``linear_drag``: c [1/s] of a drag ``-c q`` (a mode
    of angular frequency omega gets the damping ratio c / (2 omega))."""
    from . import kernels as K

    prm = K.Params(dx=grid.dx, g=g, cfl=cfl, h_dry=H_DRY * grid.depth, left=grid.left, right=grid.right, edge_left=grid.edge_left,
                   edge_right=grid.edge_right, manning=manning, linear_drag=linear_drag)  # fmt: skip
    h = grid.still() if h0 is None else np.asarray(h0, float).copy()
    q = np.zeros(grid.n) if q0 is None else np.asarray(q0, float).copy()
    # writeable C copies where needed: a read-only array (a record's samples) is another numba specialisation of the kernels
    ag = np.require(acc, np.float64, ["C", "W"])
    av = np.zeros(ag.size) if vertical is None else np.require(vertical, np.float64, ["C", "W"])
    flux = np.zeros(2)
    first = probes(grid, h, stations_x)
    initial = first[3]  # summed as every later basin volume is (the mass balance compares like sums)
    n_out = int(math.ceil(duration_s / output_interval_s - 1e-9))
    t_ends = np.minimum(np.arange(1, n_out + 1) * output_interval_s, duration_s)
    t0 = time.perf_counter()
    if not len(stations_x):  # the whole run in one kernel call
        times, shore, fluxes = np.zeros(n_out + 1), np.empty((n_out + 1, 5)), np.zeros((n_out + 1, 2))
        shore[0, :2], shore[0, 2:4], shore[0, 4] = first[0], first[1], initial / grid.dx
        steps = K.advance_probed(h, q, grid.z, 0.0, t_ends, prm, ag, av, float(dt_acc), flux, *_shore_args(grid), times, shore, fluxes)
        return SWERun(times, shore[:, 0:2].copy(), shore[:, 2:4].copy(), fluxes, np.zeros((n_out + 1, 0)), shore[:, 4] * grid.dx, initial, grid.n,
                      grid.dx, int(steps), time.perf_counter() - t0, (), h, q)  # fmt: skip
    times, rows, flux_rows = [0.0], [first], [flux.copy()]
    t, steps = 0.0, 0
    for t_end in t_ends:
        t, s = K.advance(h, q, grid.z, t, float(t_end), prm, ag, av, float(dt_acc), flux)
        steps += s
        times.append(t)
        rows.append(probes(grid, h, stations_x))
        flux_rows.append(flux.copy())
    wall = time.perf_counter() - t0
    return SWERun(np.array(times), np.array([r[0] for r in rows]), np.array([r[1] for r in rows]), np.array(flux_rows),
                  np.array([r[2] for r in rows]).reshape(len(rows), -1), np.array([r[3] for r in rows]), initial, grid.n, grid.dx, steps, wall,
                  tuple(stations_x), h, q)  # fmt: skip
