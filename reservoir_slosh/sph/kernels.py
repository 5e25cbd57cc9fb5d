r"""Numba kernels of the SPH engine (one module: see package docstring).

Scheme (``docs/sph.md``):

* kernel: Wendland C2 (Wendland 1995; 2D normalisation ``7 / (4 pi h^2)``),
  support ``2h``; or the cubic spline (Monaghan 1992, ``10 / (7 pi h^2)``);
* density by continuity with the delta-SPH diffusion term (Molteni & Colagrossi
  2009) using the dynamic density (Fourtakas et al. 2019: the hydrostatic part
  ``rho0 b . (x_j - x_i) / c0^2`` is removed before diffusing), everywhere or
  (``Params.delta_surface`` false) only between particles whose kernel support is
  complete (:func:`_support_pass`); or by summation (the paper scheme of Ono et al. 2008);
* Tait equation of state ``p = B ((rho/rho0)^gamma - 1)``, ``B = rho0 c0^2 / gamma``;
* momentum: symmetric pressure gradient, Monaghan artificial viscosity
  (``alpha`` fluid-fluid, ``alpha_w`` fluid-wall), body force ``b(t)`` in the tank
  frame ``(-a_g(t), -g - a_v(t))``;
* walls: dummy particles with pressure extrapolated from the fluid including the
  body force (Adami, Hu & Adams 2012, eq. 27), fixed in the tank frame;
* neighbours: a cell-list traversal builds each particle's Verlet list (pairs within
  ``2h + skin``; a wall's list holds only fluid particles), reused until a particle has moved
  ``skin / 2``;
* integrator: kick-drift-kick (velocity Verlet) in which the density is a position-like
  variable: ``v`` is kicked by half steps with the accelerations at full steps, ``x`` and
  ``rho`` drift over a full step with the half-step velocity. The acoustic pair (rho, v) is
  then integrated by leapfrog, which is non-dissipative; kicking rho with v at the same time,
  as a one-pass scheme must, is Heun's method for that oscillator, which grows
  (``docs/sph.md`` has the stability map).

(Numba note: inside a parallel pass each array is bound to a local name first, one assignment
each: in the parallel build a write inside a ``prange`` loop through an attribute of the
``Arrays`` tuple, or through a name bound by unpacking several attributes at once, is lost
(numba 0.68; the serial-against-parallel test catches it).)

Layout and passes. Particles are stored fluid first (``[0, nf)``) and walls after
(``[nf, n)``), so every loop runs over one kind and a pair's kind is ``j >= nf``, not a mask.
A step is four passes over the particles, each one parallel loop: (1) kick and drift the fluid,
(2) the fluid's new density and pressure (into a second density buffer: the rates read the
old densities), (3) the walls' pressure, (4) the fluid's accelerations; plus the neighbour
lists when they are rebuilt. Each pass is written once, as an ``inline="always"`` function,
inlined into the entry points :func:`advance_wendland` and :func:`advance_cubic` (the kernel is
passed to the passes as a function, so each is specialised at compile time); the density
scheme is chosen once per run. Every particle's arithmetic is the same whatever the
number of threads, so results do not depend on it (tested bit for bit) and the solver may
change it between blocks (``sph.threads``). Pair loops have no data-dependent branches
(``min``/``max`` and 0/1 factors), which lets the compiler vectorise them.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

WENDLAND = 0
CUBIC = 1


#: "no constraint here" / "farther than any distance that matters" [m]: a finite marker, since the
#: entry points are compiled with fastmath, under which LLVM may assume that no value is infinite
FAR = 1.0e30


class Params(NamedTuple):
    """Every scalar of a run, in one struct (``sph.solver.Simulation`` builds it, by keyword)."""

    h: float  # smoothing length [m]
    kind: int  # WENDLAND or CUBIC
    c0: float  # speed of sound [m/s]
    rho0: float  # rest density [kg/m^3]
    B: float  # Tait stiffness rho0 c0^2 / gamma [Pa]
    gamma: float
    alpha: float  # artificial viscosity, fluid-fluid
    alpha_w: float  # artificial viscosity, fluid-wall
    delta: float  # delta-SPH coefficient
    delta_surface: bool  # the diffusion also where the free surface cuts a particle's kernel (else only between complete supports)
    p_min: float  # pressure floor [Pa]
    wall_gap: float  # no-penetration gap to the bed polyline and the lid [m] (0: off; :func:`_bed_distance`)
    g: float  # gravity [m/s^2]
    dt: float  # time step [s]
    skin: float  # Verlet-list skin [m]
    summation: bool  # summation density (paper scheme) instead of continuity
    x0: float  # cell grid origin and size [m], cells per row and column
    z0: float
    cell: float
    nx: int
    nz: int
    nu: float  # laminar kinematic viscosity [m^2/s] (Monaghan-Cleary-Gingold form; 0: inviscid)
    no_slip: bool  # walls hold the fluid's tangential velocity at zero (Adami et al. 2012); else free slip
    max_neighbours: int  # the neighbour table may grow to this many columns; more is a blow-up (status NEIGHBOURS)
    sg_x0: float  # the bed's segment index (:func:`bed_index`): grid origin, cell size [m], cells per row and column
    sg_z0: float
    sg_cell: float
    sg_nx: int
    sg_nz: int
    lid_z: float  # the lid's underside [m] (FAR: no lid): fluid between lid_x0 and lid_x1 is kept wall_gap below it
    lid_x0: float
    lid_x1: float
    sink_x0: float  # fluid left of sink_x0 or right of sink_x1 has left the basin [m] (removed after the block): never constrained
    sink_x1: float


class Arrays(NamedTuple):
    """The particle and work arrays of a run (fluid first, then walls; ``n`` entries unless noted)."""

    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    rho: np.ndarray
    rho_next: np.ndarray  # the density buffer the density pass writes
    p: np.ndarray
    m: np.ndarray
    ax: np.ndarray
    az: np.ndarray
    xb: np.ndarray  # positions at the last neighbour build
    zb: np.ndarray
    nnb: np.ndarray  # neighbour counts
    c_order: np.ndarray  # cell list: particles by cell, the cells' ranges, each particle's cell
    c_start: np.ndarray  # (nx nz,)
    c_end: np.ndarray  # (nx nz,)
    c_cid: np.ndarray
    c_count: np.ndarray  # (nx nz,)
    bed_x: np.ndarray  # the bed polyline's vertices, left to right, fluid above (the no-penetration wall)
    bed_z: np.ndarray
    seg_start: np.ndarray  # the segment index: (sg_nx sg_nz + 1,) offsets into seg_list for each cell
    seg_list: np.ndarray  # the segments near each cell
    col_start: np.ndarray  # (sg_nx + 1,) offsets into col_list for each column of the index's grid
    col_list: np.ndarray  # the segments whose x-range overlaps each column (the side of a far point, :func:`bed_distances`)
    near: np.ndarray  # 1 where a fluid particle may reach the gap before the next neighbour build (uint8)
    full: np.ndarray  # 1.0 where a fluid particle's kernel support is complete, else 0.0 (:func:`_support_pass`; 1.0 while unused)


#: a particle's kernel support is complete where the determinant of its first-moment matrix is above this
#: (1 on a full lattice; about 0.25 on a flat free surface; :func:`_support_pass`)
SUPPORT_FULL = 0.9

#: status of :func:`advance`: 0 done; NEIGHBOURS: a particle had more neighbours than ``max_neighbours``
#: (particles clumped: a blow-up), the block stopped there
OK = 0
NEIGHBOURS = 1


# ---------------------------------------------------------------------- smoothing kernels
@nb.njit(inline="always", cache=True, fastmath=True)
def _wendland_grad(r2, cw, inv2h):
    """Wendland C2 ``dW/dr / r`` from the squared distance; ``cw = -35 / (4 pi h^4)``, ``inv2h = 1 / (2h)``.

    ``dW/dr = a (-5 q / h) t^3`` with ``t = 1 - q/2``: divided by ``r = q h`` the ``r`` cancels; 0 beyond ``2h``."""
    t = max(1.0 - inv2h * math.sqrt(r2), 0.0)
    return cw * t * t * t


@nb.njit(inline="always", cache=True, fastmath=True)
def _cubic_grad(r2, h, unused):
    """Cubic spline ``dW/dr / r`` (``10 / (7 pi h^2)`` normalisation); 0 beyond ``2h``."""
    r = math.sqrt(r2)
    q = r / h
    a = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return a * (-3.0 * q + 2.25 * q * q) / (h * r + 1e-300)
    if q < 2.0:
        t = 2.0 - q
        return a * (-0.75 * t * t) / (h * r + 1e-300)
    return 0.0


@nb.njit(inline="always", cache=True, fastmath=True)
def _wendland_w(r, h):
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return 7.0 / (4.0 * math.pi * h * h) * t * t * t * t * (1.0 + 2.0 * q)


@nb.njit(inline="always", cache=True, fastmath=True)
def _cubic_w(r, h):
    q = r / h
    a = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return a * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return a * 0.25 * t * t * t
    return 0.0


@nb.njit(inline="always", cache=True)
def _grad_constants(h, kind):
    """The two constants the kernel gradient takes (Wendland: ``cw``, ``1 / 2h``; cubic: ``h``)."""
    if kind == WENDLAND:
        return -35.0 / (4.0 * math.pi * h * h * h * h), 0.5 / h
    return h, 0.0


@nb.njit(cache=True)
def kernel_values(r, h, kind):
    """Vectorised W(r) and dW/dr (for tests)."""
    w = np.empty(r.size)
    d = np.empty(r.size)
    c1, c2 = _grad_constants(h, kind)
    for i in range(r.size):
        if kind == WENDLAND:
            w[i] = _wendland_w(r[i], h)
            d[i] = _wendland_grad(r[i] * r[i], c1, c2) * r[i]
        else:
            w[i] = _cubic_w(r[i], h)
            d[i] = _cubic_grad(r[i] * r[i], c1, c2) * r[i]
    return w, d


# ---------------------------------------------------------------------- cell lists and neighbour lists
@nb.njit(cache=True)
def build_cells(x, z, x0, z0, cell, nx, nz):
    """Cell list: particles sorted by cell; returns (order, start, end, cid) with start/end per cell."""
    n = x.size
    cid = np.empty(n, np.int64)
    for i in range(n):
        ix = int((x[i] - x0) / cell)
        iz = int((z[i] - z0) / cell)
        ix = min(max(ix, 0), nx - 1)
        iz = min(max(iz, 0), nz - 1)
        cid[i] = iz * nx + ix
    order = np.argsort(cid)
    start = np.full(nx * nz, -1, np.int64)
    end = np.full(nx * nz, -1, np.int64)
    for k in range(n):
        c = cid[order[k]]
        if start[c] < 0:
            start[c] = k
        end[c] = k + 1
    return order, start, end, cid


@nb.njit(cache=True)
def counting_cells(x, z, x0, z0, cell, nx, nz, order, start, end, cid, count):
    """O(N) cell list (counting sort); fills order/start/end/cid in place."""
    n = x.size
    ncell = nx * nz
    for c in range(ncell):
        count[c] = 0
    for i in range(n):
        ix = int((x[i] - x0) / cell)
        iz = int((z[i] - z0) / cell)
        ix = min(max(ix, 0), nx - 1)
        iz = min(max(iz, 0), nz - 1)
        c = iz * nx + ix
        cid[i] = c
        count[c] += 1
    acc = 0
    for c in range(ncell):
        start[c] = acc
        acc += count[c]
        end[c] = start[c]  # fill pointer
    for i in range(n):
        c = cid[i]
        order[end[c]] = i
        end[c] += 1
    for c in range(ncell):
        if count[c] == 0:
            start[c] = -1
            end[c] = -1


@nb.njit(inline="always", cache=True)
def _neighbour_pass(x, z, nf, order, start, end, cid, nx, nz, radius, nbr, nnb):
    """Neighbours within ``radius`` of every particle (itself excluded), in cell-traversal order;
    a wall's list (``i >= nf``) holds only fluid particles, and its scan of a cell stops at the
    cell's first wall particle (:func:`counting_cells` fills a cell in index order: its fluid
    first). Fills ``nbr[i, :nnb[i]]``; candidates are written unconditionally and the count
    advanced by the test (no branch), so the last column is scratch and a count of
    ``nbr.shape[1]`` or more means it was too small."""
    n = x.size
    cap = nbr.shape[1]
    r2max = radius * radius
    for i in nb.prange(n):
        c = cid[i]
        cx = c % nx
        cz = c // nx
        xi = x[i]
        zi = z[i]
        wall_row = i >= nf
        k = 0
        for dzc in range(-1, 2):
            jz = cz + dzc
            if jz < 0 or jz >= nz:
                continue
            for dxc in range(-1, 2):
                jx = cx + dxc
                if jx < 0 or jx >= nx:
                    continue
                cc = jz * nx + jx
                if wall_row:
                    # a wall's list holds fluid only, and a cell lists its fluid first (counting_cells fills it in index
                    # order, the fluid's indices below nf): the scan stops at the cell's first wall particle
                    for kk in range(start[cc], end[cc]):
                        j = order[kk]
                        if j >= nf:
                            break
                        rx = xi - x[j]
                        rz = zi - z[j]
                        nbr[i, min(k, cap - 1)] = j
                        k += rx * rx + rz * rz < r2max
                else:
                    for kk in range(start[cc], end[cc]):  # empty cells have start = end = -1
                        j = order[kk]
                        rx = xi - x[j]
                        rz = zi - z[j]
                        nbr[i, min(k, cap - 1)] = j
                        k += (rx * rx + rz * rz < r2max) and (j != i)
        nnb[i] = k


@nb.njit(inline="always", cache=True)
def _neighbours(a, nbr, nf, prm):
    """Cell list and neighbour lists for the current positions; returns ``(nbr, ok)``: the table,
    enlarged if needed up to ``prm.max_neighbours`` columns, and False where more were needed."""
    radius = 2.0 * prm.h + prm.skin
    x = a.x
    z = a.z
    xb = a.xb
    zb = a.zb
    nnb = a.nnb
    order = a.c_order
    start = a.c_start
    end = a.c_end
    cid = a.c_cid
    counting_cells(x, z, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz, order, start, end, cid, a.c_count)
    _neighbour_pass(x, z, nf, order, start, end, cid, prm.nx, prm.nz, radius, nbr, nnb)
    most = nnb.max() if x.size > 0 else 0
    if most >= nbr.shape[1]:  # the last column is the branch-free writer's scratch slot
        if most + 16 > prm.max_neighbours:
            return nbr, False  # particles clumped far beyond any sound arrangement: never a memory blow-up
        nbr = np.empty((x.size, most + 16), np.int32)
        _neighbour_pass(x, z, nf, order, start, end, cid, prm.nx, prm.nz, radius, nbr, nnb)
    for i in range(x.size):
        xb[i] = x[i]
        zb[i] = z[i]
    _near_pass(a, nf, prm)
    return nbr, True


@nb.njit(parallel=True, cache=True)
def neighbours(x, z, nf, x0, z0, cell, nx, nz, radius, order, start, end, cid, count, nbr, nnb, max_neighbours):
    """Cell list and neighbour lists within ``radius`` for the fluid count ``nf`` (packing, tests);
    returns ``(nbr, ok)`` (enlarged if needed, up to ``max_neighbours`` columns; ``ok`` False beyond)."""
    counting_cells(x, z, x0, z0, cell, nx, nz, order, start, end, cid, count)
    _neighbour_pass(x, z, nf, order, start, end, cid, nx, nz, radius, nbr, nnb)
    most = nnb.max() if x.size > 0 else 0
    if most >= nbr.shape[1]:
        if most + 16 > max_neighbours:
            return nbr, False
        nbr = np.empty((x.size, most + 16), np.int32)
        _neighbour_pass(x, z, nf, order, start, end, cid, nx, nz, radius, nbr, nnb)
    return nbr, True


@nb.njit(cache=True, fastmath=True)
def max_displacement2(x, z, xb, zb, nf):
    """Largest squared displacement of a fluid particle since the positions ``xb, zb`` of the last build."""
    v = 0.0
    for i in range(nf):
        dx = x[i] - xb[i]
        dz = z[i] - zb[i]
        v = max(v, dx * dx + dz * dz)
    return v


# ---------------------------------------------------------------------- the bed as an exact wall
# numba copies an inlined function at every call site and compiles each copy: the passes inline the
# cheap pieces once each (the near test :func:`_near_bed` in the near pass, :func:`_bed_distance` in the
# kick-drift pass), and call the every-segment fallback, which only points outside the index's grid need.
@nb.njit(inline="always", cache=True)
def _nearest_on_segment(px, pz, bx, bz, s):
    """Squared distance from ``(px, pz)`` to segment ``s`` of the polyline and the parameter ``t`` in [0, 1] of the nearest point."""
    ex = bx[s + 1] - bx[s]
    ez = bz[s + 1] - bz[s]
    t = ((px - bx[s]) * ex + (pz - bz[s]) * ez) / (ex * ex + ez * ez)
    t = min(max(t, 0.0), 1.0)
    rx = px - (bx[s] + t * ex)
    rz = pz - (bz[s] + t * ez)
    return rx * rx + rz * rz, t


@nb.njit(inline="always", cache=True)
def _signed(px, pz, bx, bz, bs, bt, best):
    """The signed distance and its direction from the nearest point (segment ``bs``, parameter
    ``bt``, squared distance ``best``); see :func:`_bed_distance`."""
    ns = bx.size - 1
    if (bs == 0 and bt <= 0.0) or (bs == ns - 1 and bt >= 1.0):
        return FAR, 0.0, 0.0
    if 0.0 < bt < 1.0:
        ex = bx[bs + 1] - bx[bs]
        ez = bz[bs + 1] - bz[bs]
        L = math.sqrt(ex * ex + ez * ez)
        nx_ = -ez / L
        nz_ = ex / L
        return (px - bx[bs]) * nx_ + (pz - bz[bs]) * nz_, nx_, nz_
    v = bs if bt <= 0.0 else bs + 1  # an interior vertex, between segments v - 1 and v
    e1x = bx[v] - bx[v - 1]
    e1z = bz[v] - bz[v - 1]
    e2x = bx[v + 1] - bx[v]
    e2z = bz[v + 1] - bz[v]
    l1 = math.sqrt(e1x * e1x + e1z * e1z)
    l2 = math.sqrt(e2x * e2x + e2z * e2z)
    pnx = -e1z / l1 - e2z / l2
    pnz = e1x / l1 + e2x / l2
    rx = px - bx[v]
    rz = pz - bz[v]
    sgn = 1.0 if rx * pnx + rz * pnz >= 0.0 else -1.0
    d = math.sqrt(best)
    if d > 0.0:
        return sgn * d, sgn * rx / d, sgn * rz / d
    pl = math.sqrt(pnx * pnx + pnz * pnz)  # never 0: a profile that turns back on itself is refused (geometry)
    return 0.0, pnx / pl, pnz / pl


@nb.njit(cache=True)
def _bed_distance_all(px, pz, bx, bz):
    """:func:`_bed_distance` by testing every segment (the segment index's oracle and set-up)."""
    ns = bx.size - 1
    if ns < 1:
        return FAR, 0.0, 0.0
    best = FAR
    bs = 0
    bt = 0.0
    for s in range(ns):
        d2, t = _nearest_on_segment(px, pz, bx, bz, s)
        if d2 < best:
            best = d2
            bs = s
            bt = t
    return _signed(px, pz, bx, bz, bs, bt, best)


@nb.njit(inline="always", cache=True)
def _bed_distance(px, pz, a, prm):
    """Signed distance [m] from ``(px, pz)`` to the open polyline ``(a.bed_x, a.bed_z)`` (vertices
    left to right, the fluid above: positive on the fluid side) and the unit direction in which it
    grows.

    The nearest point is on a segment (the sign from that segment's normal) or at an interior
    vertex (the sign from the sum of the two segments' normals, the angle-weighted pseudo-normal
    of Baerentzen & Aanaes 2005, exact in 2D for convex and concave corners alike). Nearest to an
    end vertex (beyond a crest, where overflowing water leaves), the point is not constrained:
    ``(FAR, 0, 0)``.

    Only the segments the index (:func:`bed_index`) lists for the point's cell are tested: every
    segment within the index's reach of the cell. Where none of them is within that reach, the
    point is farther from the bed than it, on a side the passes need not know: ``(FAR, 0, 0)`` (not
    near, not in the gap; the solver's check, :func:`bed_distances`, tests every segment for such a
    point's exact side). Outside the index's grid every segment is tested."""
    bx = a.bed_x
    bz = a.bed_z
    ns = bx.size - 1
    if ns < 1:
        return FAR, 0.0, 0.0
    ix = int(math.floor((px - prm.sg_x0) / prm.sg_cell))
    iz = int(math.floor((pz - prm.sg_z0) / prm.sg_cell))
    if ix < 0 or iz < 0 or ix >= prm.sg_nx or iz >= prm.sg_nz:
        return _bed_distance_all(px, pz, bx, bz)
    c = iz * prm.sg_nx + ix
    best = FAR
    bs = -1
    bt = 0.0
    for k in range(a.seg_start[c], a.seg_start[c + 1]):
        s = a.seg_list[k]
        d2, t = _nearest_on_segment(px, pz, bx, bz, s)
        if d2 < best:
            best = d2
            bs = s
            bt = t
    if bs < 0 or best > prm.sg_cell * prm.sg_cell * 2.0:  # nothing within the reach (the cell's diagonal, :func:`bed_index`)
        return FAR, 0.0, 0.0
    return _signed(px, pz, bx, bz, bs, bt, best)


@nb.njit(inline="always", cache=True)
def _near_bed(px, pz, a, prm, reach):
    """Is the bed within ``reach`` [m] of ``(px, pz)`` (the index's reach or less), on either side?
    Through the segment index, with no sign: the near pass's test (a particle within the reach
    of an end vertex, where nothing is constrained, is marked near too; the constraint then
    finds it unconstrained)."""
    bx = a.bed_x
    bz = a.bed_z
    if bx.size < 2:
        return False
    ix = int(math.floor((px - prm.sg_x0) / prm.sg_cell))
    iz = int(math.floor((pz - prm.sg_z0) / prm.sg_cell))
    if ix < 0 or iz < 0 or ix >= prm.sg_nx or iz >= prm.sg_nz:
        return _bed_distance_all(px, pz, bx, bz)[0] < reach
    c = iz * prm.sg_nx + ix
    r2 = reach * reach
    for k in range(a.seg_start[c], a.seg_start[c + 1]):
        if _nearest_on_segment(px, pz, bx, bz, a.seg_list[k])[0] <= r2:
            return True
    return False


@nb.njit(cache=True)
def _fill_index(bx, bz, x0, z0, cell, nx, nz, start, seg, count_only):
    """Count (``count_only``) or list, cell by cell, the segments within ``1.5 x the cell diagonal``
    of the cell's centre (so within one diagonal of every point of it). Each segment visits only
    the cells of its bounding box widened by that distance: the work is the bed's length in cells."""
    ns = bx.size - 1
    lim = 1.5 * math.sqrt(2.0) * cell
    lim2 = lim * lim
    fill = start[:-1].copy()
    for s in range(ns):
        ia = max(int(math.floor((min(bx[s], bx[s + 1]) - lim - x0) / cell)), 0)
        ib = min(int(math.floor((max(bx[s], bx[s + 1]) + lim - x0) / cell)), nx - 1)
        ja = max(int(math.floor((min(bz[s], bz[s + 1]) - lim - z0) / cell)), 0)
        jb = min(int(math.floor((max(bz[s], bz[s + 1]) + lim - z0) / cell)), nz - 1)
        for jz in range(ja, jb + 1):
            for jx in range(ia, ib + 1):
                d2, _t = _nearest_on_segment(x0 + (jx + 0.5) * cell, z0 + (jz + 0.5) * cell, bx, bz, s)
                if d2 <= lim2:
                    c = jz * nx + jx
                    if count_only:
                        start[c + 1] += 1
                    else:
                        seg[fill[c]] = s
                        fill[c] += 1


@nb.njit(cache=True)
def _fill_columns(bx, x0, cell, nx, start, seg, count_only):
    """Count or list, column by column, the segments whose x-range overlaps the column."""
    for s in range(bx.size - 1):
        ia = max(int(math.floor((min(bx[s], bx[s + 1]) - x0) / cell)), 0)
        ib = min(int(math.floor((max(bx[s], bx[s + 1]) - x0) / cell)), nx - 1)
        for jx in range(ia, ib + 1):
            if count_only:
                start[jx + 1] += 1
            else:
                seg[start[jx]] = s
                start[jx] += 1


def bed_index(bx, bz, reach: float, x0: float, z0: float, x1: float, z1: float):
    """The segment index of the bed polyline ``(bx, bz)`` over the box ``[x0, x1] x [z0, z1]`` [m]:
    a grid of cells of diagonal ``reach`` (so that a bed passing through a cell is within ``reach``
    of all of it), each listing the segments within one diagonal of any of its points (in segment
    order), and each column of the grid listing the segments its x-range overlaps.
    :func:`_bed_distance` then tests a few segments per query instead of all of them, and
    :func:`bed_distances` finds the side of a far point from the segments of its column: the cost
    of the watertight wall does not grow with the length of a surveyed profile. Returns
    ``((seg_start, seg_list, col_start, col_list), (sg_x0, sg_z0, sg_cell, sg_nx, sg_nz))``."""
    bx = np.ascontiguousarray(bx, float)
    bz = np.ascontiguousarray(bz, float)
    cell = max(reach / math.sqrt(2.0), 1e-12)
    nx = max(1, int(math.ceil((x1 - x0) / cell)))
    nz = max(1, int(math.ceil((z1 - z0) / cell)))
    start = np.zeros(nx * nz + 1, np.int64)
    seg = np.zeros(0, np.int64)
    if bx.size > 1:
        _fill_index(bx, bz, x0, z0, cell, nx, nz, start, seg, True)
        start[1:] = np.cumsum(start[1:])
        seg = np.empty(int(start[-1]), np.int64)
        _fill_index(bx, bz, x0, z0, cell, nx, nz, start, seg, False)
    cstart = np.zeros(nx + 1, np.int64)
    col = np.zeros(0, np.int64)
    if bx.size > 1:
        _fill_columns(bx, x0, cell, nx, cstart, col, True)
        cstart[1:] = np.cumsum(cstart[1:])
        col = np.empty(int(cstart[-1]), np.int64)
        fill = cstart.copy()
        _fill_columns(bx, x0, cell, nx, fill, col, False)
    return (start, seg, cstart, col), (float(x0), float(z0), float(cell), nx, nz)


def bed_distances_indexed(x, z, a, prm):
    """:func:`_bed_distance` of every point [m], as the passes see it (``FAR`` beyond the index's reach; tests)."""
    return bed_distances(x, z, a, prm, False)


@nb.njit(cache=True)
def bed_distances(x, z, a, prm, side_beyond=True):
    """The signed distance of every point to the bed [m]: the solver's check, once per block, that
    no particle is on the wrong side of it. Exact where the bed is within the index's reach (through
    :func:`_bed_distance`: ``FAR`` where the nearest point is an end of the polyline); beyond it
    ``-FAR`` for a point below the bed (:func:`_below_bed`, from the segments of its column) and
    ``FAR`` otherwise; outside the index's grid, exact by every segment. (``side_beyond = False``:
    the passes' view, ``FAR`` beyond the reach.)"""
    out = np.empty(x.size)
    bx = a.bed_x
    bz = a.bed_z
    for i in range(x.size):
        d = _bed_distance(x[i], z[i], a, prm)[0]
        if side_beyond and d >= 0.5 * FAR:
            ix = int(math.floor((x[i] - prm.sg_x0) / prm.sg_cell))
            if ix < 0 or ix >= prm.sg_nx or z[i] < prm.sg_z0 or z[i] >= prm.sg_z0 + prm.sg_nz * prm.sg_cell:
                d = _bed_distance_all(x[i], z[i], bx, bz)[0]
            elif _below_bed(x[i], z[i], bx, bz, a.col_list, a.col_start[ix], a.col_start[ix + 1]):
                d = -FAR  # farther than the index's reach inside the bed: a defect whatever the distance
        out[i] = d
    return out


@nb.njit(inline="always", cache=True)
def _below_bed(px, pz, bx, bz, col, k0, k1):
    """Is ``(px, pz)`` below the bed? An odd number of the bed's segments in its column cross the
    vertical line above it (each segment's x-range half-open, so a vertex counts once)."""
    crossings = 0
    for k in range(k0, k1):
        s = col[k]
        xa = bx[s]
        xb = bx[s + 1]
        if min(xa, xb) <= px < max(xa, xb):
            zs = bz[s] + (px - xa) * (bz[s + 1] - bz[s]) / (xb - xa)
            if zs > pz:
                crossings += 1
    return crossings % 2 == 1


@nb.njit(cache=True)
def bed_distances_all(x, z, bx, bz):
    """:func:`_bed_distance_all` of every point [m] (every segment tested: the index's oracle)."""
    out = np.empty(x.size)
    for i in range(x.size):
        out[i] = _bed_distance_all(x[i], z[i], bx, bz)[0]
    return out


@nb.njit(inline="always", cache=True)
def _near_pass(a, nf, prm):
    """Mark the fluid particles closer to the bed than ``wall_gap + skin + h`` (or to the lid):
    between two neighbour builds a particle moves less than ``skin / 2`` plus one step, so only
    these can reach the gap, and only these are tested by :func:`_kick_drift_pass`. Water beyond
    the sinks has left the basin and is never marked (it was pushed back through the wall before)."""
    x = a.x
    z = a.z
    near = a.near
    reach = prm.wall_gap + prm.skin + prm.h
    on = prm.wall_gap > 0.0 and a.bed_x.size > 1
    lid = prm.wall_gap > 0.0 and prm.lid_z < FAR
    for i in nb.prange(nf):
        inside = prm.sink_x0 <= x[i] <= prm.sink_x1  # beyond a sink the water has left: it falls freely (and is removed)
        close = on and inside and _near_bed(x[i], z[i], a, prm, reach)
        close = close or (lid and z[i] > prm.lid_z - reach and prm.lid_x0 <= x[i] <= prm.lid_x1)
        near[i] = 1 if close else 0


# ---------------------------------------------------------------------- pair terms
@nb.njit(inline="always", cache=True, fastmath=True)
def _continuity_pair(rx, rz, r2, g, j, nf, ui, wi, ri, u, w, rho, m, dcoef, hyd, bx, bz, eta2, fdiff):
    """(Called by keyword: its arguments' names are its contract, tests/test_sph.py checks.) Pair term of the continuity equation with delta-SPH diffusion (``g = dW/dr / r``):
    ``m_j v_ij . grad W_ij - 2 delta h c0 (m_j / rho_j) psi_ij r^2 g / (r^2 + eta^2)`` with the
    dynamic density difference ``psi_ij = rho_j - rho_i + rho0 b.(x_i - x_j) / c0^2`` (the
    hydrostatic part removed, Fourtakas et al. 2019). A wall neighbour enters with its zero
    velocity and takes no part in the diffusion. ``fdiff``: the pair's share of the diffusion (1;
    with ``delta_surface`` off, 1 only between two complete supports, :func:`_support_pass`)."""
    fl = 1.0 if j < nf else 0.0
    rj = rho[j]
    mg = m[j] * g
    psi = (rj - ri) + hyd * (bx * rx + bz * rz)
    return mg * ((ui - fl * u[j]) * rx + (wi - fl * w[j]) * rz) - fl * fdiff * dcoef * psi * mg * r2 / ((r2 + eta2) * rj)


@nb.njit(inline="always", cache=True, fastmath=True)
def _momentum_pair(rx, rz, r2, g, j, nf, ui, wi, ri, pi_r2, u, w, rho, p, m, h, c0, alpha, alpha_w, eta2):
    """(Called by keyword.) ``m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) dW/dr / r`` for one pair (``g = dW/dr / r``).

    A wall pushes but never pulls: for a fluid-wall pair the pressure term is clipped at 0
    (above the water line the extrapolated wall pressure is negative, and a net attraction
    sucks surface particles through gently sloping banks). The Monaghan viscosity ``Pi_ij``
    acts on approaching pairs only (``min(v.r, 0)``), with ``alpha`` between fluid particles and
    ``alpha_w`` against walls."""
    rj = rho[j]
    wall = j >= nf
    fl = 0.0 if wall else 1.0
    coef = pi_r2 + p[j] / (rj * rj)
    coef = max(coef, 0.0) if wall else coef
    vr = min((ui - fl * u[j]) * rx + (wi - fl * w[j]) * rz, 0.0)
    a = alpha_w + fl * (alpha - alpha_w)
    coef -= a * c0 * h * vr / ((r2 + eta2) * 0.5 * (ri + rj))
    return m[j] * coef * g


# ---------------------------------------------------------------------- passes (each one parallel loop)
@nb.njit(inline="always", cache=True)
def _kick_drift_pass(a, nf, prm, kick_dt, drift_dt, gap):
    """Fluid: ``v += kick_dt a`` then ``x += drift_dt v``; then the no-penetration constraint.

    A particle marked near the bed (:func:`_near_pass`) that ends the drift closer to the bed
    polyline than ``gap`` [m] (or beyond it) is put back on the fluid side at ``gap`` along the
    direction of increasing distance, and the velocity component into the bed is removed (the
    walls are fixed in the tank frame); twice, for a concave corner. Water at rest and a sheet
    over a crest are farther from the bed than ``gap`` and are not touched. Under a lid
    (``prm.lid_z``) a particle that rises closer than ``gap`` to it is put back below it and its
    upward velocity removed: the lid is part of the watertight wall. Returns how many times a
    particle was put back."""
    x = a.x
    z = a.z
    u = a.u
    w = a.w
    ax = a.ax
    az = a.az
    near = a.near
    lid_top = prm.lid_z - gap
    for_lid = prm.lid_z < FAR
    hits = 0
    for i in nb.prange(nf):
        u[i] += kick_dt * ax[i]
        w[i] += kick_dt * az[i]
        x[i] += drift_dt * u[i]
        z[i] += drift_dt * w[i]
        c = 0
        if gap > 0.0 and near[i] != 0 and prm.sink_x0 <= x[i] <= prm.sink_x1:
            for it in range(2):
                d, nx_, nz_ = _bed_distance(x[i], z[i], a, prm)
                if d >= gap:
                    break
                x[i] += (gap - d) * nx_
                z[i] += (gap - d) * nz_
                vn = min(u[i] * nx_ + w[i] * nz_, 0.0)
                u[i] -= vn * nx_
                w[i] -= vn * nz_
                c += 1
            if for_lid and z[i] > lid_top and prm.lid_x0 <= x[i] <= prm.lid_x1:  # the lid: a horizontal wall above
                z[i] = lid_top
                w[i] = min(w[i], 0.0)
                c += 1
        hits += c  # a reduction at the loop's top level (an increment nested deeper was lost)
    return hits


@nb.njit(inline="always", cache=True)
def _kick_pass(a, nf, kick_dt):
    u = a.u
    w = a.w
    ax = a.ax
    az = a.az
    for i in nb.prange(nf):
        u[i] += kick_dt * ax[i]
        w[i] += kick_dt * az[i]


@nb.njit(inline="always", cache=True, fastmath=True, error_model="numpy")
def _density_pass(a, nbr, nf, prm, rho_in, rho_out, dt, bx, bz, kgrad, kw, c1, c2):
    """Fluid: the new density into ``rho_out`` (continuity with delta-SPH over ``dt`` from
    ``rho_in``, or summation) and the pressure (Tait, clipped at ``p_min``)."""
    h = prm.h
    eta2 = 0.01 * h * h
    dcoef = prm.delta * h * prm.c0 * 2.0
    hyd = prm.rho0 / (prm.c0 * prm.c0)
    x = a.x
    z = a.z
    u = a.u
    w = a.w
    m = a.m
    p = a.p
    nnb = a.nnb
    full = a.full
    seven = prm.gamma == 7.0
    for i in nb.prange(nf):
        xi = x[i]
        zi = z[i]
        if prm.summation:
            s = m[i] * kw(0.0, h)
            for k in range(nnb[i]):
                j = nbr[i, k]
                rx = xi - x[j]
                rz = zi - z[j]
                s += m[j] * kw(math.sqrt(rx * rx + rz * rz), h)
            ri_new = s
        else:
            ui = u[i]
            wi = w[i]
            ri = rho_in[i]
            dr = 0.0
            fi = full[i]  # full: all 1 unless delta_surface is off (then _support_pass wrote it this step)
            for k in range(nnb[i]):
                j = nbr[i, k]
                rx = xi - x[j]
                rz = zi - z[j]
                r2 = rx * rx + rz * rz
                dr += _continuity_pair(rx=rx, rz=rz, r2=r2, g=kgrad(r2, c1, c2), j=j, nf=nf, ui=ui, wi=wi, ri=ri, u=u, w=w, rho=rho_in, m=m,
                                       dcoef=dcoef, hyd=hyd, bx=bx, bz=bz, eta2=eta2, fdiff=fi * full[j])  # fmt: skip
            ri_new = ri + dt * dr
        rho_out[i] = ri_new
        r = ri_new / prm.rho0
        if seven:
            r2_ = r * r
            rg = r2_ * r2_ * r2_ * r  # r**7 by multiplication (pow costs more than the rest of the pass)
        else:
            rg = r**prm.gamma
        p[i] = max(prm.B * (rg - 1.0), prm.p_min)


@nb.njit(inline="always", cache=True, fastmath=True, error_model="numpy")
def _support_pass(a, nbr, nf, prm, rho, kgrad, c1, c2):
    """Fluid: ``full[i] = 1`` where the particle's kernel support is complete, else 0, by the
    determinant of its first-moment matrix ``M_i = -sum_j V_j (x_i - x_j) (x) grad W_ij`` over every
    neighbour, fluid and wall (the identity on a complete support; a free surface through the
    support takes about half of it in the normal direction; a wall's particles complete it),
    against :data:`SUPPORT_FULL`. The diffusion that ``Params.delta_surface = False`` keeps away
    from the free surface: next to it the Molteni-Colagrossi term is not consistent (Antuono et
    al. 2010, Comput. Phys. Commun. 181) and, measured, it pulls still water off the rest state
    that the symmetric pressure gradient needs there (docs/sph.md, "Surveyed beds")."""
    x = a.x
    z = a.z
    m = a.m
    nnb = a.nnb
    full = a.full
    for i in nb.prange(nf):
        xi = x[i]
        zi = z[i]
        mxx = 0.0
        mxz = 0.0
        mzz = 0.0
        for k in range(nnb[i]):
            j = nbr[i, k]
            rx = xi - x[j]
            rz = zi - z[j]
            c = kgrad(rx * rx + rz * rz, c1, c2) * m[j] / rho[j]
            mxx -= c * rx * rx
            mxz -= c * rx * rz
            mzz -= c * rz * rz
        full[i] = 1.0 if mxx * mzz - mxz * mxz > SUPPORT_FULL else 0.0


@nb.njit(inline="always", cache=True, fastmath=True, error_model="numpy")
def _wall_pass(a, nbr, nf, prm, rho, bx, bz, kw):
    """Walls: Adami et al. (2012) eq. 27, the pressure from the fluid neighbours with the body
    force, ``p_w = sum_f (p_f + rho_f b.(x_w - x_f)) W_wf / sum_f W_wf``, and the density of
    that pressure. Not clipped: above the water line the extrapolated (negative) pressure is
    what holds the contact line (clipping it let the water creep up a vertical wall).

    No-slip walls (``prm.no_slip``, with a viscosity): the wall particle's velocity for the viscous
    term is ``-sum_f v_f W_wf / sum_f W_wf`` (Adami et al. 2012 eq. 22-23, the wall at rest in the
    tank frame), so the velocity interpolated at the wall is zero; otherwise it stays 0."""
    n = a.x.size
    h = prm.h
    x = a.x
    z = a.z
    p = a.p
    u = a.u
    w = a.w
    nnb = a.nnb
    ns = prm.no_slip and prm.nu > 0.0
    for i in nb.prange(nf, n):
        sw = 0.0
        sp = 0.0
        su = 0.0
        sv = 0.0
        xi = x[i]
        zi = z[i]
        for k in range(nnb[i]):
            j = nbr[i, k]
            rx = xi - x[j]
            rz = zi - z[j]
            wt = kw(math.sqrt(rx * rx + rz * rz), h)
            sw += wt
            sp += (p[j] + rho[j] * (bx * rx + bz * rz)) * wt
            su += u[j] * wt
            sv += w[j] * wt
        pw = sp / sw if sw > 0.0 else 0.0
        if ns:
            u[i] = -su / sw if sw > 0.0 else 0.0
            w[i] = -sv / sw if sw > 0.0 else 0.0
        p[i] = pw
        rho[i] = prm.rho0 * (max(pw / prm.B + 1.0, 1e-6)) ** (1.0 / prm.gamma)


@nb.njit(inline="always", cache=True, fastmath=True, error_model="numpy")
def _acceleration_pass(a, nbr, nf, prm, rho, bx, bz, kgrad, c1, c2):
    """Fluid: pressure gradient, artificial viscosity, laminar viscosity and body force. (The
    walls' hold on a particle that no pressure pushes back, a film at ``p = 0``, is the
    no-penetration constraint of :func:`_kick_drift_pass`.)

    Laminar viscosity (``prm.nu`` > 0): the Monaghan-Cleary-Gingold form, in 2D
    ``sum_j m_j 8 nu / rho_ij (v_ij . r_ij) / (r^2 + eta^2) grad_i W_ij`` with ``rho_ij`` the mean
    density (Monaghan 2005, its continuum limit is ``nu lap v`` for incompressible flow); it
    dissipates a standing wave's energy at the rate of the continuum, free surface included
    (Colagrossi et al. 2013 explain why the Morris et al. 1997 form does not; docs/sph.md has the
    measurements). Wall neighbours take part with their no-slip velocity (:func:`_wall_pass`) when
    ``prm.no_slip``, and not at all otherwise (free slip)."""
    h = prm.h
    eta2 = 0.01 * h * h
    x = a.x
    z = a.z
    u = a.u
    w = a.w
    p = a.p
    m = a.m
    nnb = a.nnb
    ax = a.ax
    az = a.az
    c0 = prm.c0
    alpha = prm.alpha
    alpha_w = prm.alpha_w
    nu = prm.nu
    visc = nu > 0.0
    wf = 1.0 if prm.no_slip else 0.0
    for i in nb.prange(nf):
        xi = x[i]
        zi = z[i]
        ui = u[i]
        wi = w[i]
        ri = rho[i]
        pi_r2 = p[i] / (ri * ri)
        fx = 0.0
        fz = 0.0
        for k in range(nnb[i]):
            j = nbr[i, k]
            rx = xi - x[j]
            rz = zi - z[j]
            r2 = rx * rx + rz * rz
            c = _momentum_pair(rx=rx, rz=rz, r2=r2, g=kgrad(r2, c1, c2), j=j, nf=nf, ui=ui, wi=wi, ri=ri, pi_r2=pi_r2, u=u, w=w, rho=rho, p=p, m=m,
                               h=h, c0=c0, alpha=alpha, alpha_w=alpha_w, eta2=eta2)  # fmt: skip
            fx -= c * rx
            fz -= c * rz
        if visc:  # a loop of its own, so that the inviscid pair loop above stays as it vectorises best
            for k in range(nnb[i]):
                j = nbr[i, k]
                rx = xi - x[j]
                rz = zi - z[j]
                r2 = rx * rx + rz * rz
                f = (1.0 if j < nf else wf) * 16.0 * nu * m[j] * ((ui - u[j]) * rx + (wi - w[j]) * rz) * kgrad(r2, c1, c2) / ((ri + rho[j]) * (r2 + eta2))
                fx += f * rx
                fz += f * rz
        ax[i] = fx + bx
        az[i] = fz + bz


@nb.njit(inline="always", cache=True)
def interp(tab, dt_tab, t):
    """Tabulated excitation at time ``t``: linear between samples, 0 after the table ends."""
    if tab.size == 0:
        return 0.0
    s = t / dt_tab
    k = int(s)
    if k >= tab.size - 1:
        return 0.0  # after the record: no ground motion
    f = s - k
    return (1.0 - f) * tab[k] + f * tab[k + 1]


@nb.njit(cache=True)
def excitation_at(tab, dt_tab, t):
    """:func:`interp` for Python callers."""
    return interp(tab, dt_tab, t)


# ---------------------------------------------------------------------- one step, and the entry points
@nb.njit(inline="always", cache=True)
def _advance(a, nbr, nf, t, n_steps, dt, prm, ag_tab, av_tab, dt_tab, kgrad, kw):
    """``n_steps`` kick-drift-kick steps of ``dt`` [s] (see module docstring); on entry ``ax, az``
    hold the accelerations at ``t``. Returns the new time, the (possibly enlarged) neighbour
    array, the number of neighbour builds, the number of times the no-penetration constraint
    acted (:func:`_kick_drift_pass`) and the status (``OK``, or ``NEIGHBOURS``: the neighbour table
    would have grown past ``prm.max_neighbours``, and the block stopped). The neighbour lists are rebuilt on entry (the
    caller re-sorts the particles between blocks) and whenever a particle has moved ``skin / 2``.

    One step of ``dt = 0`` is the set-up: it moves nothing and leaves the state's pressures,
    wall pressures and accelerations at ``t`` (the paper scheme's summation densities too).
    Each pass is called once here: numba copies an inlined function at every call site, and
    the compile time grows with the copies."""
    c1, c2 = _grad_constants(prm.h, prm.kind)
    lim2 = 0.25 * prm.skin * prm.skin
    builds = 0
    hits = 0
    status = OK
    _near_pass(a, nf, prm)  # the caller re-sorts the particles between blocks
    cur = a.rho
    nxt = a.rho_next
    swapped = False
    for k in range(n_steps):
        # the end-of-step half kick of the previous step and this step's half kick, then the drift
        hits += _kick_drift_pass(a, nf, prm, 0.5 * dt if k == 0 else dt, dt, prm.wall_gap)
        t_half = t + 0.5 * dt
        t = t + dt
        if k == 0 or prm.skin <= 0.0 or max_displacement2(a.x, a.z, a.xb, a.zb, nf) > lim2:
            nbr, ok = _neighbours(a, nbr, nf, prm)
            builds += 1
            if not ok:
                status = NEIGHBOURS
                break
        bx = -interp(ag_tab, dt_tab, t_half)
        bz = -prm.g - interp(av_tab, dt_tab, t_half)
        out = cur if prm.summation else nxt  # summation reads no density: in place
        if not prm.delta_surface and not prm.summation:
            _support_pass(a, nbr, nf, prm, cur, kgrad, c1, c2)
        _density_pass(a, nbr, nf, prm, cur, out, dt, bx, bz, kgrad, kw, c1, c2)
        if not prm.summation:
            cur, nxt = nxt, cur
            swapped = not swapped
        bx = -interp(ag_tab, dt_tab, t)
        bz = -prm.g - interp(av_tab, dt_tab, t)
        _wall_pass(a, nbr, nf, prm, cur, bx, bz, kw)
        _acceleration_pass(a, nbr, nf, prm, cur, bx, bz, kgrad, c1, c2)
    _kick_pass(a, nf, 0.5 * dt)
    if swapped:  # an odd number of swaps: the newest densities are in the other buffer
        rho = a.rho
        for i in range(rho.size):
            rho[i] = cur[i]
    return t, nbr, builds, hits, status


# The entry points, one per kernel (only the kernel a run uses is compiled). The passes are
# inlined into them at numba's IR level, so the entry's flags (fastmath, the numpy error model
# that lets the pair loops vectorise) are the ones that apply. They are parallel builds; run on
# one thread (``numba.set_num_threads(1)``) they are also the fastest serial code: a serial
# build of the same passes vectorised worse (docs/sph.md).
@nb.njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def advance_wendland(a, nbr, nf, t, n_steps, dt, prm, ag_tab, av_tab, dt_tab):
    """:func:`_advance` with the Wendland C2 kernel, on ``numba.get_num_threads()`` threads."""
    return _advance(a, nbr, nf, t, n_steps, dt, prm, ag_tab, av_tab, dt_tab, _wendland_grad, _wendland_w)


@nb.njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def advance_cubic(a, nbr, nf, t, n_steps, dt, prm, ag_tab, av_tab, dt_tab):
    """:func:`_advance` with the cubic spline (the paper scheme)."""
    return _advance(a, nbr, nf, t, n_steps, dt, prm, ag_tab, av_tab, dt_tab, _cubic_grad, _cubic_w)


def advance(a, nbr, nf, t, n_steps, prm, ag_tab, av_tab, dt_tab):
    """``n_steps`` steps of ``prm.dt`` (the entry point of the run's kernel)."""
    step = advance_wendland if prm.kind == WENDLAND else advance_cubic
    return step(a, nbr, nf, t, n_steps, prm.dt, prm, ag_tab, av_tab, dt_tab)


def prepare(a, nbr, nf, t, prm, ag_tab, av_tab, dt_tab):
    """Neighbour lists, pressures and accelerations at ``t`` (one step of ``dt = 0``): what
    :func:`advance` expects on entry. Returns the neighbour array and the status."""
    step = advance_wendland if prm.kind == WENDLAND else advance_cubic
    r = step(a, nbr, nf, t, 1, 0.0, prm, ag_tab, av_tab, dt_tab)  # dt = 0: nothing moves
    return r[1], r[4]


@nb.njit(cache=True, fastmath=True, error_model="numpy")
def density_step(a, nbr, nf, prm, dt, bx, bz):
    """One density pass of ``dt`` [s] under the body force ``(bx, bz)``: new densities into
    ``a.rho_next`` and pressures into ``a.p`` (the neighbour lists must be built; for tests)."""
    c1, c2 = _grad_constants(prm.h, prm.kind)
    if prm.kind == WENDLAND:
        if not prm.delta_surface:
            _support_pass(a, nbr, nf, prm, a.rho, _wendland_grad, c1, c2)
        _density_pass(a, nbr, nf, prm, a.rho, a.rho_next, dt, bx, bz, _wendland_grad, _wendland_w, c1, c2)
    else:
        if not prm.delta_surface:
            _support_pass(a, nbr, nf, prm, a.rho, _cubic_grad, c1, c2)
        _density_pass(a, nbr, nf, prm, a.rho, a.rho_next, dt, bx, bz, _cubic_grad, _cubic_w, c1, c2)


# ---------------------------------------------------------------------- particle packing and probes
@nb.njit(parallel=True, cache=True, fastmath=True)
def zeroth_moment_gradient(x, z, nf, nbr, nnb, h, vol, ax, az):
    """``-sum_j V_j grad W_ij`` (Wendland) for the fluid particles ``[0, nf)``: the residual
    that particle packing (``scene.pack``) moves the particles down; zero on a uniform
    arrangement that fills its walls."""
    cw, inv2h = _grad_constants(h, WENDLAND)
    for i in nb.prange(nf):
        xi = x[i]
        zi = z[i]
        fx = 0.0
        fz = 0.0
        for k in range(nnb[i]):
            j = nbr[i, k]
            rx = xi - x[j]
            rz = zi - z[j]
            c = vol * _wendland_grad(rx * rx + rz * rz, cw, inv2h)
            fx -= c * rx
            fz -= c * rz
        ax[i] = fx
        az[i] = fz


@nb.njit(cache=True)
def column_height(x, z, rho, m, is_wall, xp, hw):
    """Water column height [m] at stations ``xp``: sum of particle areas weighted by a 1D Wendland C2 in x."""
    out = np.zeros(xp.size)
    a = 5.0 / (8.0 * hw)  # 1D Wendland C2 normalisation on support 2 hw
    for k in range(xp.size):
        s = 0.0
        for i in range(x.size):
            if is_wall[i]:
                continue
            q = abs(x[i] - xp[k]) / hw
            if q < 2.0:
                t = 1.0 - 0.5 * q
                s += a * t * t * t * (1.5 * q + 1.0) * m[i] / rho[i]
        out[k] = s
    return out
