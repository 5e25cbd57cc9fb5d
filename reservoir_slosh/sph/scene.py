"""Particles from a cross-section: fluid on a lattice, walls in layers along the bed.

* Fluid: lattice points ``((i + 1/2) dx, -(j + 1/2) dx)`` inside the wet polygon and
  at least ``dx / 2`` from the bed, so that a vertical or horizontal wall lies
  exactly half a spacing from the first fluid layer. An initial free-surface
  elevation ``eta0(x)`` is imposed by stretching each column vertically by
  ``1 + eta0(x) / d(x)`` (``d`` the local depth), with the particle volume
  stretched alike; densities are hydrostatic below the deformed surface.
* Walls: ``layers`` rows of dummy particles at ``(k + 1/2) dx`` outside each bed
  segment (spacing ``dx`` along it) up to the crest, plus arcs of radius ``(k + 1/2) dx``
  that close the wedge outside each convex corner; points closer than ``dx / 2`` to another
  wall particle are dropped, so corners have no gaps and no clumps.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import SolverError
from ..geometry import Section, distance_to_polyline, inside_polygon
from ..polyline import max_deviation, simplify
from .interrupt import uninterrupted

#: the neighbour table may hold this many times the neighbours of a regular lattice (more: the
#: particles have clumped, which a sound run never does; refused rather than grown without bound)
NEIGHBOUR_CAP = 4.0


def max_neighbours(radius: float, dx: float) -> int:
    """The most neighbours within ``radius`` [m] a particle of spacing ``dx`` [m] may have (:data:`NEIGHBOUR_CAP`)."""
    return int(NEIGHBOUR_CAP * math.pi * (radius / dx) ** 2) + 32


@dataclass
class Particles:
    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    rho: np.ndarray
    p: np.ndarray
    m: np.ndarray
    is_wall: np.ndarray
    dx: float
    vol: np.ndarray = None  # particle volume [m^2] (per metre of section)
    p0: np.ndarray = None  # initial (hydrostatic) pressure [Pa]
    bed: np.ndarray = None  # (k, 2) the bed polyline the walls line, left to right (the no-penetration wall; None: none)
    lid: tuple | None = None  # (z of its underside, x from, x to) [m] of a lid over the basin (part of the no-penetration wall)
    id: np.ndarray = None  # each particle's number at creation (kept through reordering: mass is checked by counting them)

    def __post_init__(self):
        if self.id is None:
            self.id = np.arange(self.x.size, dtype=np.int64)

    def init_density(self, rho0: float, B: float, gamma: float = 7.0) -> None:
        """Densities from the initial pressures for the run's equation of state; masses = rho x volume."""
        self.rho = rho0 * (1.0 + self.p0 / B) ** (1.0 / gamma)
        self.m = self.rho * self.vol

    @property
    def n_fluid(self) -> int:
        return int((~self.is_wall).sum())

    @property
    def n(self) -> int:
        return int(self.x.size)

    def reorder(self, idx) -> None:
        for k in ("x", "z", "u", "w", "rho", "p", "m", "is_wall", "vol", "p0", "id"):
            v = getattr(self, k)
            if v is not None:
                setattr(self, k, np.ascontiguousarray(v[idx]))


def _fill_gaps(px, pz, wet, bed, dx: float, n_add: int):
    """Add ``n_add`` points in the widest staircase gaps: half-offset lattice points inside the
    wet polygon that lie farthest from both the bed and the existing points.

    The greedy choice (the roomiest candidate, then the room of the others updated by it) is made
    with a lazy max-heap: a candidate's room only shrinks as points are added, so the top of the
    heap is taken once its room, brought up to date against the points added near it (a grid of
    cells ``dx`` wide), is still the largest. The same choices as rescanning every candidate after
    every addition, in ``O((n + n_add) log n)`` instead of ``O(n n_add)``."""
    import heapq

    if n_add <= 0:
        return px, pz
    xl, xr = wet[:, 0].min(), wet[:, 0].max()
    zb = wet[:, 1].min()
    sub = 0.25 * dx
    gx, gz = np.meshgrid(np.arange(xl + 0.5 * sub, xr, sub), np.arange(zb + 0.5 * sub, 0.0, sub))
    gx, gz = gx.ravel(), gz.ravel()
    ok = inside_polygon(gx, gz, wet)
    gx, gz = gx[ok], gz[ok]
    room = np.minimum(_min_dist(gx, gz, px, pz), distance_to_polyline(gx, gz, bed) + 0.5 * dx)
    roomy = np.flatnonzero(room > 0.25 * dx)  # the others can never be chosen
    heap = list(zip((-room[roomy]).tolist(), roomy.tolist()))  # ties: the lower index first, as argmax takes it
    heapq.heapify(heap)
    added: dict = {}  # cell -> indices of the added candidates in it
    ax, az = [], []
    while heap and len(ax) < n_add:
        r, k = heapq.heappop(heap)
        r = -r
        if r <= 0.25 * dx:
            break
        cx, cz = int(math.floor(gx[k] / dx)), int(math.floor(gz[k] / dx))
        reach = int(math.ceil(r / dx))
        for i in range(cx - reach, cx + reach + 1):
            for j in range(cz - reach, cz + reach + 1):
                for q in added.get((i, j), ()):
                    r = min(r, math.hypot(gx[k] - gx[q], gz[k] - gz[q]))
        if heap and (r < -heap[0][0] or (r == -heap[0][0] and heap[0][1] < k)):
            heapq.heappush(heap, (-r, k))  # no longer the roomiest: back into the heap with its room now
            continue
        if r <= 0.25 * dx:
            break
        ax.append(gx[k])
        az.append(gz[k])
        added.setdefault((cx, cz), []).append(k)
    return np.concatenate([px, ax]), np.concatenate([pz, az])


def build_particles(section: Section, dx: float, crest, eta0=None, rho0: float = 1000.0, g: float = 9.81, layers: int = 3,
                    fluid_x_max: float | None = None, platform=(0.0, 0.0), lid: float | None = None,
                    packed: bool = False, h_factor: float = 2.0, threads="auto") -> Particles:  # fmt: skip
    """Fluid and wall particles for ``section`` with spacing ``dx`` [m].

    ``crest`` [m above still water] (one value, or ``(left, right)``): the banks are walled up
    to it. ``platform = (w_left, w_right)`` [m]: a horizontal crest of that width outside
    each bank top (the overflow zone; water beyond it has left the reservoir). ``lid`` [m
    above still water]: a horizontal cover across the basin. ``fluid_x_max`` keeps only
    the fluid left of that x (a dam-break column). ``packed``: relax the fluid lattice
    against the walls and a temporary lid at the free surface (:func:`pack`) before the
    initial surface is imposed, so that no particle starts next to a staircase gap.
    """
    cl, cr = (crest, crest) if np.isscalar(crest) else crest
    wet = section.wet_polygon()
    bed = crest_bed(section, (cl, cr), platform, BED_TOLERANCE * dx)
    xl, xr = wet[:, 0].min(), wet[:, 0].max()
    zb = wet[:, 1].min()
    nx = int(math.ceil((xr - xl) / dx))
    nz = int(math.ceil(-zb / dx))
    ix, iz = np.meshgrid(np.arange(nx), np.arange(nz))
    px = xl + (ix.ravel() + 0.5) * dx
    pz = -(iz.ravel() + 0.5) * dx
    keep = inside_polygon(px, pz, wet) & (distance_to_polyline(px, pz, bed) >= 0.5 * dx - 1e-9 * dx)
    if fluid_x_max is not None:
        keep &= px < fluid_x_max
    px, pz = px[keep], pz[keep]
    extra = []
    lid_wall = None
    if lid is not None:
        xa, xb = _bank_x_at(bed, lid)
        nl = int(math.ceil((xb - xa) / dx)) + 2 * layers
        xs = xa - layers * dx + (np.arange(nl) + 0.5) * dx
        for k in range(layers):
            extra.append(np.column_stack([xs, np.full(nl, lid + (k + 0.5) * dx)]))
        lid_wall = (float(lid), float(xs[0] - 0.5 * dx), float(xs[-1] + 0.5 * dx))
    wx, wz = _wall_points(bed, dx, layers, extra)
    vol = np.full(px.size, dx * dx)
    if packed and fluid_x_max is None:
        # The lattice leaves staircase gaps along sloping banks, and packing spreads the particles
        # over the whole wet area: with volumes of dx^2 the SPH sums would see too few particles and
        # the pressure gradient of still water would be too steep (docs/sph.md, "Packing"). Particles
        # are added in the widest gaps to make up the area, and the volumes are the wet area /
        # particle count, so the water's mass is that of the section.
        area = section.area  # of the wet polygon
        px, pz = _fill_gaps(px, pz, wet, bed, dx, int(round(area / (dx * dx))) - px.size)
        px, pz = pack(px, pz, wx, wz, dx, h_factor, layers, threads=threads, enclosure=Enclosure(bed, dx))
        vol = np.full(px.size, area / px.size)
    ph = rho0 * g * (-pz)
    nw = wx.size
    x = np.concatenate([px, wx])
    z = np.concatenate([pz, wz])
    is_wall = np.concatenate([np.zeros(px.size, bool), np.ones(nw, bool)])
    vol_all = np.concatenate([vol, np.full(nw, dx * dx)])
    p0 = np.concatenate([ph, np.zeros(nw)])
    n = x.size
    P = Particles(x, z, np.zeros(n), np.zeros(n), np.full(n, rho0), np.zeros(n), rho0 * vol_all, is_wall, dx, vol_all, p0, bed, lid_wall)
    return P if eta0 is None else impose_surface(P, eta0, rho0, g)


def impose_surface(P: Particles, eta0, rho0: float = 1000.0, g: float = 9.81) -> Particles:
    """A copy of the still-water particles ``P`` (:func:`build_particles`) with the initial free
    surface ``eta0(x)`` [m]: each fluid column is stretched over its local depth, the volumes
    with it, and the pressures made hydrostatic below the new surface. The still arrangement
    stays the reference of a scene's elevation probes, so it is built (and packed) once."""
    f = ~P.is_wall
    px, pz, vol = P.x[f], P.z[f], P.vol[f]
    e = np.asarray(eta0(px), float)
    zbed = _bed_below(px, P.bed)  # bed elevation under the column: the local depth below still water is -zbed
    fac = 1.0 + e / np.maximum(-zbed, P.dx)
    z, vol_all, p0 = P.z.copy(), P.vol.copy(), P.p0.copy()
    z[f] = zbed + (pz - zbed) * fac
    vol_all[f] = vol * fac
    p0[f] = rho0 * g * (e - z[f])
    n = P.n
    return Particles(P.x.copy(), z, np.zeros(n), np.zeros(n), np.full(n, rho0), np.zeros(n), rho0 * vol_all, P.is_wall.copy(), P.dx, vol_all, p0, P.bed,
                     P.lid, P.id.copy())  # fmt: skip


class Enclosure:
    """Where packing may move a fluid particle: anywhere on the water's side of the bed (the
    banks walled to the crests, the crest platforms). The wall layers hold the particles in, but
    not everywhere: at 47 particles per depth a particle squeezed into the wedge at a 1:1.5 bank's
    shoreline (the acute corner of the bank and the temporary lid) was pushed through the layers
    into the embankment over the many iterations, and the run stopped at its first check ("a
    particle crossed the bed"; docs/sph.md, "Packing"). A step that would cross the bed is not
    taken. (A particle pushed up through the lid stays allowed: it is above the bed, and it falls
    back into the water as the run settles.)

    The polygon test is made every iteration only for the particles within ``NEAR`` spacings of
    the bed, a set made again every ``REFRESH`` iterations (packing moves a particle at most 0.02
    spacings per iteration, so no other can reach the bed in between)."""

    NEAR = 1.5
    REFRESH = 20

    def __init__(self, bed: np.ndarray, dx: float):
        top = float(bed[:, 1].max()) + 1e3 * dx
        self.region = np.vstack([bed, [[bed[-1, 0], top], [bed[0, 0], top]]])  # the bed closed high above it
        self.bed, self.dx = bed, dx
        self.near = None

    def allowed(self, x: np.ndarray, z: np.ndarray, iteration: int) -> np.ndarray:
        """Whether each of the positions ``(x, z)`` (all the fluid's) is on the water's side of the bed."""
        if self.near is None or iteration % self.REFRESH == 0:
            self.near = np.flatnonzero(distance_to_polyline(x, z, self.bed) < self.NEAR * self.dx)
        ok = np.ones(x.shape, bool)
        k = self.near
        ok[k] = inside_polygon(x[k], z[k], self.region)
        return ok


def pack(px, pz, wx, wz, dx: float, h_factor: float = 2.0, layers: int = 3, iterations: int = 1000, threads="auto",
         enclosure: Enclosure | None = None):  # fmt: skip
    """Relax fluid particles to a uniform arrangement against the walls (particle packing).

    The fluid is enclosed by the walls and a temporary lid of ``layers`` rows at
    ``z = (k + 1/2) dx`` above still water, and moved down the gradient of the zeroth-moment
    residual ``sum_j V_j grad W_ij`` (a uniform background pressure), the quantity whose
    non-zero value near a staircase gap drives spurious flow along sloping banks.
    Steps are limited to ``0.02 dx``; the walls and lid stay fixed; with an ``enclosure``
    (:class:`Enclosure`) a particle's step that would leave it is not taken. (Colagrossi et al.
    2012, "Particle packing algorithm for SPH schemes", CPC 183.)
    """
    from . import kernels as K  # numba: imported only when packing runs
    from .threads import Policy, set_numba_threads

    xl, xr = min(px.min(), wx.min()) - layers * dx, max(px.max(), wx.max()) + layers * dx
    nl = int(math.ceil((xr - xl) / dx))
    lx = np.concatenate([xl + (np.arange(nl) + 0.5) * dx for _ in range(layers)])
    lz = np.concatenate([np.full(nl, (k + 0.5) * dx) for k in range(layers)])
    far = _min_dist(lx, lz, wx, wz) > 0.5 * dx
    x = np.concatenate([px, wx, lx[far]])
    z = np.concatenate([pz, wz, lz[far]])
    nf = px.size  # fluid first, then the walls and the lid (fixed)
    n = x.size
    h = h_factor * dx
    cell = 2.0 * h
    x0, z0 = x.min() - cell, z.min() - cell
    nx, nz = int((x.max() + cell - x0) / cell) + 1, int((z.max() + cell - z0) / cell) + 1
    bufs = [np.empty(n, np.int64), np.empty(nx * nz, np.int64), np.empty(nx * nz, np.int64), np.empty(n, np.int64), np.empty(nx * nz, np.int64)]
    nnb = np.empty(n, np.int64)
    nbr = np.empty((n, int(1.5 * math.pi * (2 * h / dx) ** 2) + 16), np.int32)
    cap = max_neighbours(2 * h, dx)
    ax, az = np.zeros(n), np.zeros(n)
    policy = Policy(threads, n)  # the same thread policy as a run (sph.threads)
    for it in range(iterations):
        par = policy.variant()
        t0 = time.perf_counter()
        with uninterrupted():
            set_numba_threads(policy.threads if par else 1)
            nbr, ok = K.neighbours(x, z, nf, x0, z0, cell, nx, nz, 2 * h, *bufs, nbr, nnb, cap)
            if ok:
                K.zeroth_moment_gradient(x, z, nf, nbr, nnb, h, dx * dx, ax, az)
        if not ok:
            raise SolverError(f"particle packing failed: a particle has more than {cap} neighbours (the particles clumped); please report it")
        policy.record(par, time.perf_counter() - t0, 1)
        a = np.hypot(ax[:nf], az[:nf])
        step = np.minimum(0.02 * dx, 0.1 * dx * dx * a) / np.maximum(a, 1e-300)
        if enclosure is not None:
            step[~enclosure.allowed(x[:nf] + step * ax[:nf], z[:nf] + step * az[:nf], it)] = 0.0
        x[:nf] += step * ax[:nf]
        z[:nf] += step * az[:nf]
    return x[:nf].copy(), z[:nf].copy()


def _min_dist(px, pz, qx, qz):
    from scipy.spatial import cKDTree

    d, _ = cKDTree(np.column_stack([qx, qz])).query(np.column_stack([px, pz]))
    return d


def crest_bed(section: Section, crest, platform=(0.0, 0.0), tolerance: float = 0.0) -> np.ndarray:
    """The bed polyline with the banks extended up to ``crest = (left, right)`` [m] and a
    horizontal crest platform of width ``platform = (left, right)`` [m] outside each bank top.
    ``tolerance`` [m]: the section's bed simplified first (Ramer-Douglas-Peucker: no dropped point
    farther than this from the bed kept; the SPH models a surveyed profile within
    :data:`BED_TOLERANCE` particle spacings, :func:`modelled_bed`)."""
    bed = section.bed.copy()
    if tolerance > 0:
        bed = bed[simplify(bed, tolerance)]
    for (end, nb), c in zip(((0, 1), (-1, -2)), crest):
        a, b = bed[nb], bed[end]
        if b[1] < c:
            t = (c - a[1]) / (b[1] - a[1]) if b[1] != a[1] else 1.0
            bed[end] = a + t * (b - a) if b[1] > a[1] else np.array([b[0], c])
    pts = [bed]
    if platform[0] > 0:
        pts.insert(0, np.array([[bed[0, 0] - platform[0], bed[0, 1]]]))
    if platform[1] > 0:
        pts.append(np.array([[bed[-1, 0] + platform[1], bed[-1, 1]]]))
    return np.vstack(pts)


#: an SPH run follows a surveyed bed within this many particle spacings: finer detail is below
#: what the particles resolve (their wall layers are a spacing apart), and every bed segment
#: costs the watertight wall (kernels.bed_index) and the wall particles
BED_TOLERANCE = 0.02


def modelled_bed(section: Section, dx: float) -> tuple[int, int, float]:
    """How an SPH run of spacing ``dx`` [m] models the section's bed: (points of the bed, points
    kept, the largest distance [m] of a dropped point from the kept bed)."""
    kept = simplify(section.bed, BED_TOLERANCE * dx)
    return len(section.bed), len(kept), max_deviation(section.bed, kept)


def _bank_x_at(bed, zl):
    """x of the left and right bank at elevation ``zl`` (clipped to the bank tops)."""
    k = int(np.argmin(bed[:, 1]))
    left, right = bed[: k + 1][::-1], bed[k:]
    out = []
    for line in (left, right):
        x = line[-1, 0]
        for a, b in zip(line[:-1], line[1:]):
            if (a[1] - zl) * (b[1] - zl) <= 0 and a[1] != b[1]:
                x = a[0] + (zl - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
                break
        out.append(x)
    return out[0], out[1]


def _bed_below(px, bed):
    """Bed elevation under each x (lowest bed crossing of the vertical line)."""
    zb = np.full(px.shape, np.inf)
    for a, b in zip(bed[:-1], bed[1:]):
        lo, hi = min(a[0], b[0]), max(a[0], b[0])
        if hi - lo < 1e-12:
            continue
        sel = (px >= lo) & (px <= hi)
        t = (px[sel] - a[0]) / (b[0] - a[0])
        zb[sel] = np.minimum(zb[sel], a[1] + t * (b[1] - a[1]))
    return np.where(np.isfinite(zb), zb, 0.0)


#: a wall layer's wedge outside a corner narrower than this (x dx) is not filled: a point there would
#: sit dx / 2 from both segments' ends, and a surveyed bed's many gentle vertices would crowd its
#: wall (docs/sph.md, "Surveyed beds"). Trapezoid toes (banks up to 1:3) keep every fill: their
#: innermost layer's wedge is 0.16 dx or more.
WEDGE_MIN = 0.15


def _wall_points(bed, dx, layers, extra=()):
    pts = list(extra)
    segs = list(zip(bed[:-1], bed[1:]))
    normals = []
    for a, b in segs:
        t = (b - a) / np.hypot(*(b - a))
        nrm = np.array([t[1], -t[0]])  # outward (fluid on the left of a bed running left -> right)
        normals.append(nrm)
        L = np.hypot(*(b - a))
        ns = max(1, int(round(L / dx)))
        s = (np.arange(ns) + 0.5) / ns * L
        for k in range(layers):
            off = (k + 0.5) * dx
            pts.append(a + np.outer(s, t) + off * nrm)
    # close the wedge outside each corner that is convex from the fluid side: for each layer, points
    # on the arc of radius (k + 1/2) dx between the two segments' normals, about dx apart (a lattice
    # block aligned to one segment leaves a one-particle hole at the toe of steep banks)
    for k in range(1, len(segs)):
        n1, n2 = normals[k - 1], normals[k]
        a, c = segs[k - 1]
        t1 = (c - a) / np.hypot(*(c - a))
        t2 = (segs[k][1] - c) / np.hypot(*(segs[k][1] - c))
        if t1[0] * t2[1] - t1[1] * t2[0] <= 1e-12:  # not convex from the fluid side
            continue
        a1 = math.atan2(n1[1], n1[0])
        phi = math.atan2(n1[0] * n2[1] - n1[1] * n2[0], float(n1 @ n2))  # signed angle n1 -> n2
        for j in range(layers):
            # the layer's last point before the corner and first after it are dx/2 along the segments
            # from the arc's ends: m interior arc points leave gaps of about (dx + r phi) / (m + 1)
            r = (j + 0.5) * dx
            if abs(phi) * r < WEDGE_MIN * dx:  # a surveyed bed's gentle vertex: no wedge to fill
                continue
            m = max(1, int(math.ceil(abs(phi) * r / dx)))
            ang = a1 + phi * np.arange(1, m + 1) / (m + 1)
            pts.append(c + r * np.column_stack([np.cos(ang), np.sin(ang)]))
    P = np.vstack(pts)
    # drop near-duplicates (overlaps at concave corners)
    keep = np.ones(len(P), bool)
    from scipy.spatial import cKDTree

    tree = cKDTree(P)
    for i, j in sorted(tree.query_pairs(0.5 * dx)):
        if keep[i] and keep[j]:
            keep[j] = False
    P = P[keep]
    return P[:, 0].copy(), P[:, 1].copy()
