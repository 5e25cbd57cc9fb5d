"""Polylines of points ``(x, z)`` [m]: self-intersection, spikes and simplification, in
``O(n log n)`` for the surveyed profiles of real ponds (thousands of points).

* :func:`first_crossing`: two non-adjacent segments of a chain (open or closed) that touch.
  Segments are sorted by their left end; only pairs whose x-extents overlap are tested
  (a sweep over the sorted extents, vectorised in bounded chunks), and of those only pairs
  whose z-extents overlap get the exact test. A surveyed bed is close to a function of x,
  so each segment overlaps a few others and the work is ``O(n log n)``; a pathological
  profile (many points stacked over one abscissa) is refused once the pairs to test pass
  :data:`MAX_PAIRS`, with the count.
* :func:`first_spike`: an interior vertex where the chain turns back on itself (the two
  segments antiparallel): no outward normal exists there.
* :func:`simplify`: the Ramer-Douglas-Peucker subset of the vertices within a distance
  tolerance (the dropped points are all within ``tol`` of the kept chain).
"""

from __future__ import annotations

import numpy as np

from .errors import InputError

#: candidate segment pairs (overlapping x-extents) beyond which a polyline is refused as too convoluted
MAX_PAIRS = 20_000_000
_CHUNK = 1_000_000  # candidate pairs tested at a time (bounded memory)


def _segments(pts: np.ndarray, closed: bool) -> tuple[np.ndarray, np.ndarray]:
    p = np.asarray(pts, float)
    q = np.roll(p, -1, axis=0) if closed else p[1:]
    return (p if closed else p[:-1]), q


def _candidate_pairs(p: np.ndarray, q: np.ndarray, what: str):
    """Chunks of index pairs ``(i, j)`` (``i != j``) of segments whose x-extents overlap."""
    xmin = np.minimum(p[:, 0], q[:, 0])
    xmax = np.maximum(p[:, 0], q[:, 0])
    order = np.argsort(xmin, kind="stable")
    xs, xe = xmin[order], xmax[order]
    hi = np.searchsorted(xs, xe, side="right")  # sorted segments a+1 .. hi-1 start before segment a ends
    count = np.maximum(hi - np.arange(len(xs)) - 1, 0)
    total = int(count.sum())
    if total > MAX_PAIRS:
        raise InputError(what, f"{len(p)} segments with {total:,} overlapping pairs to test",
                         f"a profile whose segments overlap in x at most {MAX_PAIRS:,} times (many points stacked over the same abscissa)")  # fmt: skip
    start = 0
    cum = np.cumsum(count)
    while start < len(xs):
        base = cum[start - 1] if start else 0
        stop = int(np.searchsorted(cum, base + _CHUNK, side="right"))
        stop = max(stop, start + 1)
        c = count[start:stop]
        a = np.repeat(np.arange(start, stop), c)
        offs = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
        b = a + 1 + offs
        yield order[a], order[b]
        start = stop


def first_crossing(pts: np.ndarray, closed: bool = False, what: str = "profile") -> tuple[int, int] | None:
    """The first pair ``(i, j)``, ``i < j``, of segments ``pts[i]-pts[i+1]`` and ``pts[j]-pts[j+1]``
    (wrapping round when ``closed``) that are not neighbours in the chain and intersect (touching
    and collinear overlap included); ``None`` for a simple polyline. Neighbours share an end point
    and are not tested. "First" is the smallest ``i``, then ``j``, among the crossings found."""
    p, q = _segments(pts, closed)
    n = len(p)
    if n < 3:
        return None
    scale = max(1.0, float(np.abs(np.vstack([p, q])).max()))
    eps = 1e-12 * scale * scale
    found: list[tuple[int, int]] = []
    for a, b in _candidate_pairs(p, q, what):
        i, j = np.minimum(a, b), np.maximum(a, b)
        gap = j - i
        keep = gap > 1
        if closed:
            keep &= gap != n - 1
        i, j = i[keep], j[keep]
        zlo_i, zhi_i = np.minimum(p[i, 1], q[i, 1]), np.maximum(p[i, 1], q[i, 1])
        zlo_j, zhi_j = np.minimum(p[j, 1], q[j, 1]), np.maximum(p[j, 1], q[j, 1])
        keep = (zlo_j <= zhi_i) & (zlo_i <= zhi_j)
        i, j = i[keep], j[keep]
        if i.size == 0:
            continue
        hit = _intersect(p[i], q[i], p[j], q[j], eps)
        if hit.any():
            found.extend(zip(i[hit].tolist(), j[hit].tolist()))
    return min(found) if found else None


def _intersect(p1, q1, p2, q2, eps: float) -> np.ndarray:
    """Elementwise: do segments ``p1-q1`` and ``p2-q2`` touch (arrays ``(k, 2)``)?"""
    r = q1 - p1
    s = q2 - p2
    qp = p2 - p1
    rxs = r[:, 0] * s[:, 1] - r[:, 1] * s[:, 0]
    qpxr = qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0]
    qpxs = qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]
    proper = np.abs(rxs) > eps
    with np.errstate(divide="ignore", invalid="ignore"):
        t = qpxs / rxs
        u = qpxr / rxs
    hit = proper & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    col = ~proper & (np.abs(qpxr) <= eps)  # parallel and on one line: do they overlap?
    if col.any():
        rr = np.einsum("ij,ij->i", r[col], r[col])
        rr = np.where(rr > 0, rr, 1.0)
        t0 = np.einsum("ij,ij->i", qp[col], r[col]) / rr
        t1 = t0 + np.einsum("ij,ij->i", s[col], r[col]) / rr
        hit[np.flatnonzero(col)] = (np.maximum(t0, t1) >= 0) & (np.minimum(t0, t1) <= 1)
    return hit


def first_spike(pts: np.ndarray) -> int | None:
    """The first interior vertex ``k`` of an open chain where the segments ``k-1 -> k`` and
    ``k -> k+1`` are antiparallel (the chain turns back by 180 degrees), or ``None``."""
    p = np.asarray(pts, float)
    if len(p) < 3:
        return None
    e1 = p[1:-1] - p[:-2]
    e2 = p[2:] - p[1:-1]
    l1 = np.hypot(e1[:, 0], e1[:, 1])
    l2 = np.hypot(e2[:, 0], e2[:, 1])
    cross = (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) / np.maximum(l1 * l2, 1e-300)
    dot = np.einsum("ij,ij->i", e1, e2)
    bad = np.flatnonzero((np.abs(cross) <= 1e-9) & (dot < 0))
    return int(bad[0]) + 1 if bad.size else None


def simplify(pts: np.ndarray, tol: float, keep=()) -> np.ndarray:
    """Indices (ascending) of the vertices of the open polyline ``pts`` that Ramer-Douglas-Peucker
    keeps at tolerance ``tol`` [m]: every dropped vertex lies within ``tol`` of the kept chain. The
    end points and the vertices ``keep`` are always kept."""
    p = np.asarray(pts, float)
    n = len(p)
    if n <= 2 or tol <= 0:
        return np.arange(n)
    mark = np.zeros(n, bool)
    mark[[0, n - 1]] = True
    mark[list(keep)] = True
    fixed = np.flatnonzero(mark)
    stack = list(zip(fixed[:-1], fixed[1:]))
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        seg = p[b] - p[a]
        L2 = float(seg @ seg)
        r = p[a + 1 : b] - p[a]
        if L2 > 0:
            t = np.clip((r @ seg) / L2, 0.0, 1.0)
            d = np.hypot(r[:, 0] - t * seg[0], r[:, 1] - t * seg[1])
        else:
            d = np.hypot(r[:, 0], r[:, 1])
        k = int(np.argmax(d))
        if d[k] > tol:
            m = a + 1 + k
            mark[m] = True
            stack.append((a, m))
            stack.append((m, b))
    return np.flatnonzero(mark)


def max_deviation(pts: np.ndarray, kept: np.ndarray) -> float:
    """The largest distance [m] of a vertex of ``pts`` from the chain through ``pts[kept]``
    (an open chain; each dropped vertex measured against the kept segment that spans it)."""
    p = np.asarray(pts, float)
    worst = 0.0
    for a, b in zip(kept[:-1], kept[1:]):
        if b - a < 2:
            continue
        seg = p[b] - p[a]
        L2 = float(seg @ seg)
        r = p[a + 1 : b] - p[a]
        t = np.clip((r @ seg) / L2, 0.0, 1.0) if L2 > 0 else np.zeros(len(r))
        worst = max(worst, float(np.hypot(r[:, 0] - t * seg[0], r[:, 1] - t * seg[1]).max()))
    return worst
