r"""Exact linear sloshing modes of any cross-section by quadratic finite elements.

The linear potential-flow sloshing problem (e.g. Ibrahim 2005, *Liquid
Sloshing Dynamics*, ch. 2) for a velocity potential ``phi(x, z)`` in the wet
region ``Omega`` is the Steklov eigenproblem

.. math::
    \nabla^2 \phi = 0 \ \text{in}\ \Omega, \qquad
    \partial_n \phi = 0 \ \text{on the bed}, \qquad
    \partial_z \phi = \lambda \phi \ \text{on}\ z = 0, \qquad
    \lambda = \omega^2 / g .

Weak form: find ``phi`` with ``a(phi, v) = lambda m(phi, v)`` for all ``v``, where
``a(phi, v) = \int_\Omega \nabla\phi\cdot\nabla v`` and ``m(phi, v) = \int_S \phi v dx``.

Discretisation (``docs/theory.md``): Shewchuk's Triangle (via the ``triangle``
package) meshes the wet polygon with quality triangles; we assemble P2
(6-node) Lagrange elements with scipy.sparse. Because ``m`` lives only on the
free surface, the interior unknowns are condensed out exactly (Schur complement,
the discrete Dirichlet-to-Neumann map ``S``) and the small dense problem
``S phi_s = lambda M_s phi_s`` is solved with LAPACK. The first eigenvalue
(``lambda = 0``, the constant potential) is discarded.

Two exact transformations keep the mesh small for extreme aspect ratios:

* wide, shallow sections are meshed in a stretched coordinate ``x' = x / s``
  (``s = W / (12 h)`` when ``W > 12 h``, at most 80); the stiffness then carries the
  anisotropic tensor ``diag(1/s^2, 1)`` and the surface mass is taken in ``x'``.
  The transformation is exact, but isotropic triangles in ``x'`` pollute the
  eigenvalue by ``O(s^2 (k dx)^4)`` (the interpolation error of a shallow-water
  mode has a z-gradient that the tensor does not scale down), so the stretch is
  kept moderate: aspect 12 and ``s <= 80`` (``tests/test_exact_modes.py`` holds the
  error of modes 1-3 at the default resolution against resolution 40 up to ``W / h = 1000``);
* sections wider than ``longwave.ASPECT`` (2000) depths are solved in the long-wave limit, a
  1D problem over the depth ``h(x)`` whose error against potential theory is ``(k h)^2 / 6``
  (:mod:`.longwave`);
* deep, narrow sections are cut at depth ``3 W`` below the surface: every
  sloshing mode decays at least like ``exp(-pi |z| / W)``, so the cut changes
  ``omega`` by less than ``exp(-6 pi) ~ 1e-8`` relative.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import InputError, SolverError
from . import longwave
from ..geometry import Section
from ..polyline import max_deviation, simplify

#: default mesh resolution: elements across the smaller of (stretched) width and depth
DEFAULT_RESOLUTION = 5
#: stretch wide sections so that the meshed width is at most this many depths
MAX_ASPECT = 12.0
#: never stretch more than this (the stretch pollutes omega as s^2, see module docstring)
MAX_STRETCH = 80.0
#: cut deep narrow sections at this many surface widths below the surface
DEEP_CUT_WIDTHS = 3.0
#: surface columns of the Schur complement solved at a time (bounds the dense interior block)
SCHUR_BLOCK = 256
#: the meshed bed follows the section's bed within this many element sizes (a surveyed profile's
#: points closer together than that are not all mesh vertices: docs/theory.md, "Surveyed beds")
BED_TOLERANCE_ELEMENTS = 0.005


@dataclass(frozen=True)
class SurfaceModes:
    """Raw FE result: eigenvalues and free-surface eigenvectors.

    Attributes
    ----------
    lam: ``(n,)`` eigenvalues ``omega^2 / g`` [1/m], ascending, constant mode removed.
    x: ``(m,)`` free-surface node positions [m], ascending.
    shape: ``(n, m)`` free-surface potential of each mode (the surface elevation
        has the same shape), scaled so that ``max |shape| = 1`` and the right
        shoreline value is ``>= 0``.
    weights: ``(m, m)`` surface mass matrix [m] (``int_S u v dx`` in the FE basis).
    n_elements, n_nodes: mesh size.
    bed_points, bed_points_meshed: vertices of the wet polygon, and those the mesh goes through.
    bed_deviation_m: the largest distance [m] of a dropped vertex from the meshed boundary.
    """

    lam: np.ndarray
    x: np.ndarray
    shape: np.ndarray
    weights: np.ndarray
    n_elements: int
    n_nodes: int
    bed_points: int = 0
    bed_points_meshed: int = 0
    bed_deviation_m: float = 0.0


#: the cost model of :func:`estimate_cost`, fitted to measured meshes, fill and peak memory of trapezoids
#: from W/h = 0.1 to 20,000 and resolution 5 to 60 (``benchmarks/fe_cost.py`` prints estimate against measurement)
NODES_PER_AREA = 7.0  # P2 nodes per (element size)^2 of meshed area
SOLVE_S_PER_OP = 7e-9  # seconds per (surface node x LU non-zero) of the Schur solve, one core
EIGEN_S_PER_OP = 2e-10  # seconds per (surface nodes)^3 of the dense generalised eigenproblem


def _lu_fill_per_node(n_nodes: float) -> float:
    """Non-zeros of the sparse LU factors per node (grows slowly with the mesh size)."""
    return max(30.0, 8.0 * math.log2(max(n_nodes, 2.0)) - 64.0)


def estimate_cost(section: Section, n_modes: int = 3, resolution: int = DEFAULT_RESOLUTION):
    """The :class:`~reservoir_slosh.limits.CostEstimate` of :func:`solve_surface_modes` for these
    arguments, from the meshed area and surface length before anything is allocated."""
    from ..limits import CostEstimate

    if longwave.applies(section):  # the 1D long-wave problem: a few thousand unknowns, banded
        n = 2 * max(longwave.MIN_ELEMENTS, longwave.ELEMENTS_PER_HALF_WAVE * (int(n_modes) + 1)) + 2 * len(section.wet_polygon())
        return CostEstimate("the exact long-wave solve of the section", f"about {n:,} nodes on the free surface", 2e-6 * n, 2e-5 * n)
    poly, sx, d, size = _meshed_domain(section, int(n_modes), int(resolution))[:4]
    x, z = poly[:, 0], poly[:, 1]
    area = 0.5 * abs(float(np.dot(x, np.roll(z, -1)) - np.dot(z, np.roll(x, -1))))
    n_nodes = NODES_PER_AREA * area / size**2 + 2.0 * len(poly)
    n_surf = 2.0 * (x.max() - x.min()) / size + 1.0
    nnz = _lu_fill_per_node(n_nodes) * n_nodes
    # LU factors (3 x the values and indices, SuperLU's work space), the dense interior block of the
    # Schur solve (4 copies), the dense surface matrices (3 n_s^2), the element assembly
    memory = 48.0 * nnz + 32.0 * SCHUR_BLOCK * n_nodes + 24.0 * n_surf**2 + 500.0 * n_nodes
    time = SOLVE_S_PER_OP * n_surf * nnz + EIGEN_S_PER_OP * n_surf**3
    return CostEstimate("the exact FE solve of the section", f"about {n_nodes:,.0f} nodes, {n_surf:,.0f} on the free surface", memory / 1e9, time)


def solve_surface_modes(section: Section, n_modes: int = 3, resolution: int = DEFAULT_RESOLUTION, limits=None) -> SurfaceModes:
    """First ``n_modes`` sloshing modes of ``section`` (see module docstring).

    ``resolution`` is the number of elements across the smaller of the meshed
    width and depth (and at least ``8 (n_modes - 1)`` along the surface); the
    default converges omega of the first modes to better than 0.05 %
    (``tests/test_exact_modes.py::test_convergence_under_refinement``). The solve is refused
    (:class:`~reservoir_slosh.limits.CostError`) if its estimated cost is beyond ``limits``
    (:class:`~reservoir_slosh.limits.Limits`, default: the defaults).
    """
    if not (1 <= int(n_modes) <= 50):
        raise InputError("modes", n_modes, "an integer in [1, 50]")
    if int(resolution) < 2:
        raise InputError("resolution", resolution, "an integer >= 2")
    from ..limits import Limits, enforce

    enforce(estimate_cost(section, n_modes, resolution), Limits() if limits is None else limits, "tier1")
    if longwave.applies(section):  # wider than longwave.ASPECT depths: the long-wave limit is exact to (k h)^2 / 6
        lam, x, vec, M, ne = longwave.solve(section, n_modes)
        npts = len(section.wet_polygon())
        return SurfaceModes(lam, x, _normalised(vec.T), M, ne, x.size, npts, npts, 0.0)
    poly_s, sx, d_mesh, size, n_bed, dev = _meshed_domain(section, n_modes, resolution)
    verts, tris = _triangulate(poly_s, size)
    nodes, elems = _p2_mesh(verts, tris)
    K = _p2_stiffness(nodes, elems, dx=1.0 / sx**2, dz=1.0)
    surf_nodes, Ms = _surface_mass(nodes, elems, scale=1.0)
    lam, vec = _condensed_eigen(K, surf_nodes, Ms, n_modes + 1)
    if lam.size < n_modes + 1:
        raise SolverError(f"the mesh has only {lam.size - 1} surface modes; raise the resolution")
    lam, vec = lam[1:] / d_mesh, vec[:, 1:]
    x_phys = nodes[surf_nodes, 0] * sx * d_mesh
    return SurfaceModes(lam, x_phys, _normalised(vec.T), Ms * sx * d_mesh, len(tris), len(nodes), n_bed, len(poly_s), dev)


def _normalised(shapes: np.ndarray) -> np.ndarray:
    """Mode shapes (rows) scaled to ``max |shape| = 1`` with the right shoreline value ``>= 0``."""
    out = np.array(shapes, float)
    for s in out:
        s /= np.abs(s).max()
        if s[-1] < 0 or (s[-1] == 0 and s[0] < 0):
            s *= -1
    return out


# ---------------------------------------------------------------------- meshing
def _meshed_domain(section: Section, n_modes: int, resolution: int) -> tuple[np.ndarray, float, float, float, int, float]:
    """What is meshed: the wet polygon in dimensionless stretched coordinates
    ``x' = x / (sx d), z' = z / d`` (cut at ``DEEP_CUT_WIDTHS`` widths), the stretch ``sx``, the
    length scale ``d`` [m], the target element size (dimensionless), the polygon's vertex count
    before simplification and the largest distance [m] of a dropped vertex from the meshed
    boundary. The bed is simplified (Ramer-Douglas-Peucker) to ``BED_TOLERANCE_ELEMENTS`` element
    sizes: a vertex of a surveyed profile that close to the chord of its neighbours changes no mode
    the mesh resolves, and meshing through every survey point makes elements of the survey spacing."""
    poly = section.wet_polygon()
    W = section.surface_width
    depth = section.depth
    poly = _cut_deep(poly, DEEP_CUT_WIDTHS * W) if depth > DEEP_CUT_WIDTHS * W else poly
    d_mesh = min(depth, DEEP_CUT_WIDTHS * W)
    sx = min(max(1.0, W / (MAX_ASPECT * d_mesh)), MAX_STRETCH)
    poly_s = poly / d_mesh
    poly_s[:, 0] /= sx
    size = min(W / (sx * d_mesh), 1.0) / int(resolution)
    # higher modes: mode n has n half waves on the surface; keep >= ~7 P2 elements per half wave
    size = min(size, W / (sx * d_mesh) / (8.0 * max(n_modes - 1, 1)))
    n_bed = len(poly_s)
    keep = simplify(poly_s, BED_TOLERANCE_ELEMENTS * size)  # an open chain: the closing edge is the free surface
    dev = 0.0
    if keep.size < n_bed:
        dev = max_deviation(poly, keep)
        poly_s = poly_s[keep]
    return poly_s, sx, d_mesh, size, n_bed, dev


def _cut_deep(poly: np.ndarray, d: float) -> np.ndarray:
    """Clip the wet polygon to z >= -d (Sutherland-Hodgman on one half-plane)."""
    out = []
    n = len(poly)
    crossings = 0
    for k in range(n):
        a, b = poly[k], poly[(k + 1) % n]
        ina, inb = a[1] >= -d, b[1] >= -d
        if ina:
            out.append(a)
        if ina != inb:
            crossings += 1
            t = (-d - a[1]) / (b[1] - a[1])
            out.append(a + t * (b - a))
    if crossings != 2:  # a multi-lobed deep basin: do not cut
        return poly
    return np.array(out)


def _triangulate(poly: np.ndarray, size: float) -> tuple[np.ndarray, np.ndarray]:
    """Quality triangulation of a simple polygon with edge length about ``size``."""
    import triangle  # Shewchuk's Triangle; imported lazily (pure C, fast)

    pts = []
    n = len(poly)
    for k in range(n):
        a, b = poly[k], poly[(k + 1) % n]
        m = max(1, int(np.ceil(np.hypot(*(b - a)) / size)))
        t = np.arange(m)[:, None] / m
        pts.append(a + t * (b - a))
    pts = np.vstack(pts)
    segs = np.column_stack([np.arange(len(pts)), np.roll(np.arange(len(pts)), -1)])
    area = 0.5 * size * size
    mesh = triangle.triangulate({"vertices": pts, "segments": segs}, f"pq30a{area:.12f}Q")
    return np.asarray(mesh["vertices"], float), np.asarray(mesh["triangles"], np.int64)


def _p2_mesh(verts: np.ndarray, tris: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Add edge midpoints: returns nodes and ``(ne, 6)`` elements (v0 v1 v2 m01 m12 m20)."""
    nv = len(verts)
    e = np.vstack([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    e.sort(axis=1)
    uniq, inv = np.unique(e, axis=0, return_inverse=True)
    inv = inv.ravel()
    mid = 0.5 * (verts[uniq[:, 0]] + verts[uniq[:, 1]])
    nodes = np.vstack([verts, mid])
    ne = len(tris)
    elems = np.column_stack([tris, nv + inv[:ne], nv + inv[ne : 2 * ne], nv + inv[2 * ne :]])
    return nodes, elems


# ---------------------------------------------------------------------- assembly
# edge-midpoint quadrature (exact for degree 2) in barycentric coordinates
_QP = np.array([[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5]])


def _p2_stiffness(nodes: np.ndarray, elems: np.ndarray, dx: float, dz: float) -> sp.csr_matrix:
    """Stiffness ``int (dx phi_x v_x + dz phi_z v_z)`` for P2 triangles."""
    v = nodes[elems[:, :3]]  # (ne, 3, 2)
    x, z = v[..., 0], v[..., 1]
    det = (x[:, 1] - x[:, 0]) * (z[:, 2] - z[:, 0]) - (x[:, 2] - x[:, 0]) * (z[:, 1] - z[:, 0])
    if np.any(det <= 0):
        raise SolverError("the mesh has inverted triangles (wet polygon not counter-clockwise?)")
    area = 0.5 * det
    # gradients of barycentric coordinates: (ne, 3, 2)
    gl = np.empty((len(elems), 3, 2))
    gl[:, 0, 0] = (z[:, 1] - z[:, 2]) / det
    gl[:, 1, 0] = (z[:, 2] - z[:, 0]) / det
    gl[:, 2, 0] = (z[:, 0] - z[:, 1]) / det
    gl[:, 0, 1] = (x[:, 2] - x[:, 1]) / det
    gl[:, 1, 1] = (x[:, 0] - x[:, 2]) / det
    gl[:, 2, 1] = (x[:, 1] - x[:, 0]) / det
    ke = np.zeros((len(elems), 6, 6))
    aniso = np.array([dx, dz])
    for q in _QP:
        g = np.empty((len(elems), 6, 2))
        for i in range(3):
            g[:, i] = (4 * q[i] - 1) * gl[:, i]
        for k, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
            g[:, 3 + k] = 4 * (q[i] * gl[:, j] + q[j] * gl[:, i])
        ke += np.einsum("eia,a,eja->eij", g, aniso, g) * (area / 3.0)[:, None, None]
    rows = np.repeat(elems, 6, axis=1).ravel()
    cols = np.tile(elems, (1, 6)).ravel()
    n = len(nodes)
    return sp.csr_matrix((ke.ravel(), (rows, cols)), shape=(n, n))


def _surface_mass(nodes: np.ndarray, elems: np.ndarray, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Free-surface nodes (sorted by x) and the dense 1D P2 mass matrix on them."""
    tol = 1e-12 * scale
    on = np.abs(nodes[:, 1]) <= tol
    edges = []
    for a, b, m in ((0, 1, 3), (1, 2, 4), (2, 0, 5)):
        sel = on[elems[:, a]] & on[elems[:, b]]
        edges.append(elems[sel][:, [a, m, b]])
    edges = np.vstack(edges)
    surf = np.unique(edges)
    order = np.argsort(nodes[surf, 0])
    surf = surf[order]
    pos = np.full(len(nodes), -1)
    pos[surf] = np.arange(len(surf))
    le = np.abs(nodes[edges[:, 2], 0] - nodes[edges[:, 0], 0])
    me = np.array([[4.0, 2.0, -1.0], [2.0, 16.0, 2.0], [-1.0, 2.0, 4.0]]) / 30.0
    M = np.zeros((len(surf), len(surf)))
    loc = pos[edges]
    np.add.at(M, (loc[:, :, None], loc[:, None, :]), le[:, None, None] * me)
    return surf, M


def _condensed_eigen(K: sp.csr_matrix, surf: np.ndarray, Ms: np.ndarray, k: int):
    """Lowest ``k`` eigenpairs of the condensed problem ``S u = lam Ms u``."""
    n = K.shape[0]
    mask = np.ones(n, bool)
    mask[surf] = False
    inner = np.flatnonzero(mask)
    Ki = K[inner]
    Kii = Ki[:, inner].tocsc()
    Kis = Ki[:, surf]
    Ks = K[surf]
    Kss = Ks[:, surf].toarray()
    Ksi = Ks[:, inner].tocsr()
    lu = spla.splu(Kii, permc_spec="MMD_AT_PLUS_A")  # a symmetric ordering: less fill than COLAMD on these meshes
    # S = Kss - Ksi Kii^-1 Kis, a block of surface columns at a time: the dense interior solution
    # is never held whole (it is n_inner x n_surface)
    S = Kss
    Kis = Kis.tocsc()
    for j in range(0, S.shape[1], SCHUR_BLOCK):
        cols = slice(j, min(j + SCHUR_BLOCK, S.shape[1]))
        S[:, cols] -= Ksi @ lu.solve(np.asfortranarray(Kis[:, cols].toarray()))
    S = 0.5 * (S + S.T)
    k = min(k, len(surf))
    lam, vec = scipy.linalg.eigh(S, Ms, subset_by_index=[0, k - 1])
    return lam, vec
