r"""Sloshing modes of very wide, shallow sections in the long-wave limit (``docs/theory.md``).

Where the surface width is more than :data:`ASPECT` times the depth (beyond the shipped table's
range, which ends near 1000 depths), every mode Tier 1 uses has ``k h <= n pi h / W`` below
``0.0016 n``, and linear potential theory reduces to the linear
shallow-water eigenproblem over the bed's depth ``h(x)``:

    (g h(x) eta')' + omega^2 eta = 0  on the free surface [x_l, x_r],

with the natural conditions ``h eta' = 0`` at both ends (a shoreline, where ``h = 0``, or a
vertical wall). Its error against potential theory is ``(k h)^2 / 6`` in omega for a flat bed
(``omega^2 = g k tanh(k h)``): below ``4e-7 n^2`` here, far under the 0.05 % the 2D finite
elements are converged to. The 2D mesh, on the other hand, needs elements of the depth over a
width thousands of depths long (a 40 m pond 1 mm deep: 72 s and 231 s estimated; 100 m x 1 cm:
refused at 20 GB), so the 1D problem replaces it there.

The weak form ``int h eta' v' dx = lambda int eta v dx`` (``lambda = omega^2 / g``) is solved
with quadratic elements through every bed vertex; ``h`` is linear on each element and both
integrals are exact with three Gauss points. The forcing of a horizontal acceleration enters
the same weak form as ``int h v' dx`` (the wall's no-flux condition included), which by the
eigen equation equals ``lambda int x eta dx``: the participation factor is the projection of
``x`` on the mode over the surface, exactly as in the 2D model, so :class:`~.fem.SurfaceModes`
carries both (built by :func:`~.fem.solve_surface_modes`).
"""

from __future__ import annotations

import numpy as np

from ..errors import SolverError

#: the long-wave model replaces the 2D finite elements where surface width / depth exceeds this
ASPECT = 2000.0
#: quadratic elements per half-wave of the highest mode (and at least MIN_ELEMENTS in all)
ELEMENTS_PER_HALF_WAVE = 60
MIN_ELEMENTS = 400

_GAUSS_X = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
_GAUSS_W = np.array([5.0, 8.0, 5.0]) / 9.0


def applies(section) -> bool:
    """True where the long-wave model replaces the 2D one: a surface more than :data:`ASPECT`
    depths wide over a bed that is a function of x (no overhang)."""
    wet = section.wet_polygon()
    return bool(section.surface_width > ASPECT * section.depth and np.all(np.diff(wet[:, 0]) >= 0))


def depth_at(section, x: np.ndarray) -> np.ndarray:
    """Still-water depth [m] under the surface points ``x`` (inside the wet span)."""
    wet = section.wet_polygon()
    return np.maximum(-np.interp(x, wet[:, 0], wet[:, 1]), 0.0)


def solve(section, n_modes: int):
    """The first ``n_modes`` modes (see module docstring): ``(lam, x, vectors, M, n_elements)`` with
    ``lam = omega^2 / g`` [1/m], the surface nodes ``x`` [m], the eigenvectors (columns, not
    normalised) and the sparse surface mass matrix ``M`` [m]."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import eigsh

    wet = section.wet_polygon()
    xl, xr = float(wet[0, 0]), float(wet[-1, 0])
    W = xr - xl
    n_el = max(MIN_ELEMENTS, ELEMENTS_PER_HALF_WAVE * (int(n_modes) + 1))
    edges = np.unique(np.concatenate([np.linspace(xl, xr, n_el + 1), wet[(wet[:, 0] > xl) & (wet[:, 0] < xr), 0]]))
    ne = edges.size - 1
    a, b = edges[:-1], edges[1:]
    le = b - a
    # P2 nodes: the element ends and midpoints, numbered left to right
    nodes = np.empty(2 * ne + 1)
    nodes[0::2] = edges
    nodes[1::2] = 0.5 * (a + b)
    conn = np.stack([2 * np.arange(ne), 2 * np.arange(ne) + 1, 2 * np.arange(ne) + 2], axis=1)
    # shape functions on [-1, 1] at the Gauss points: N (3, 3) and dN/dxi (3, 3), [point, node]
    s = _GAUSS_X
    N = np.stack([0.5 * s * (s - 1), 1 - s**2, 0.5 * s * (s + 1)], axis=1)
    dN = np.stack([s - 0.5, -2 * s, s + 0.5], axis=1)
    xg = 0.5 * (a + b)[:, None] + 0.5 * le[:, None] * s[None, :]  # (ne, 3)
    hg = depth_at(section, xg)
    jac = 0.5 * le  # dx / dxi
    wk = _GAUSS_W[None, :] * hg / jac[:, None]  # stiffness weights: h (dN/dx)^2 dx = h dN dN / jac dxi
    wm = _GAUSS_W[None, :] * jac[:, None]
    Ke = np.einsum("eq,qi,qj->eij", wk, dN, dN)
    Me = np.einsum("eq,qi,qj->eij", wm, N, N)
    rows = np.repeat(conn, 3, axis=1).ravel()
    cols = np.tile(conn, (1, 3)).ravel()
    n = nodes.size
    K = sp.csc_matrix((Ke.ravel(), (rows, cols)), shape=(n, n))
    M = sp.csc_matrix((Me.ravel(), (rows, cols)), shape=(n, n))
    k = int(n_modes) + 1  # the constant mode (lambda = 0) comes first
    shift = -1e-3 * (np.pi / W) ** 2 * float(hg.max())  # below the constant mode: K - shift M is definite
    lam, vec = eigsh(K, k=k, M=M, sigma=shift, which="LM")
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    if lam.size < k or not np.all(np.isfinite(lam)):
        raise SolverError("the long-wave eigenproblem did not converge")
    return lam[1:], nodes, vec[:, 1:], M, ne
