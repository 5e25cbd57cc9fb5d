"""Reservoir cross-sections: the one geometry object both tiers read.

Conventions (see ``docs/theory.md``): the section lies in the x-z plane, z up,
still water level at z = 0, bed below. Wall angles ``theta`` are measured from
the vertical (Ono, Ogata & Scawthorn 2008); a bank slope ``1:n`` (1 vertical to
n horizontal) is ``theta = atan(n)``. Freeboard is the crest elevation above
still water [m].

A :class:`Section` is immutable. It is described by its bed polyline from the
left crest to the right crest (points ``(x, z)`` [m], z relative to still water)
and the freeboard on each side. Constructors:

* :meth:`Section.trapezoid` -- symmetric or asymmetric trapezoid;
* :meth:`Section.from_profile` -- a surveyed bed profile with a water level.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .errors import InputError
from .polyline import first_crossing, first_spike
from .units import parse_slope


#: plausibility bounds of every length of a section [m]: from a laboratory tank to the widest reservoir
LENGTH_RANGE_M = (1e-3, 1e5)


@dataclass(frozen=True, eq=False)
class Section:
    """A reservoir cross-section with still water at z = 0.

    Attributes
    ----------
    kind:
        ``"trapezoid"`` or ``"polygon"``.
    bed:
        ``(N, 2)`` bed polyline ``x, z`` [m] from the left bank to the right bank;
        the part below z = 0 is wet.
    freeboard_left, freeboard_right:
        Crest elevation above still water on each bank [m] (``nan`` if unknown).
    bottom_width, theta_left_deg, theta_right_deg:
        Trapezoid parameters (``nan`` for a polygon) [m], [deg from vertical].
    """

    kind: str
    bed: np.ndarray
    freeboard_left: float = math.nan
    freeboard_right: float = math.nan
    bottom_width: float = math.nan
    theta_left_deg: float = math.nan
    theta_right_deg: float = math.nan
    _wet: np.ndarray = field(default=None, repr=False)  # type: ignore[assignment]

    # ------------------------------------------------------------------ constructors
    @classmethod
    def trapezoid(
        cls,
        bottom_width: float,
        depth: float,
        slope: object = 0.0,
        slope_right: object | None = None,
        freeboard: float | None = None,
        freeboard_right: float | None = None,
    ) -> "Section":
        """Trapezoidal section.

        Parameters
        ----------
        bottom_width: bed width ``L`` [m], ``>= 0`` (0 gives a V-shaped section).
        depth: still-water depth ``h`` [m], ``> 0``.
        slope: left wall (and right, unless ``slope_right`` is given): theta in
            degrees from the vertical, or ``"1:n"``.
        slope_right: right wall, same forms; default equal to ``slope``.
        freeboard: crest height above still water [m], ``>= 0``; optional.
        freeboard_right: right crest, default equal to ``freeboard``.
        """
        L = _finite("bottom_width", bottom_width)
        h = _finite("depth", depth)
        lo, hi = LENGTH_RANGE_M
        if L < 0:
            raise InputError("bottom_width", L, ">= 0 m")
        if h <= 0:
            raise InputError("depth", h, "> 0 m")
        if not lo <= h <= hi:
            raise InputError("depth", h, f"in [{lo:g}, {hi:g}] m (a physical reservoir section)")
        if not (L == 0 or lo <= L <= hi):
            raise InputError("bottom_width", L, f"0 or in [{lo:g}, {hi:g}] m (a physical reservoir section)")
        tl = parse_slope(slope, "slope")
        tr = parse_slope(slope if slope_right is None else slope_right, "slope_right")
        if L == 0 and (tl == 0 or tr == 0):
            raise InputError("bottom_width", L, "> 0 m when a wall is vertical (theta = 0)")
        fl = math.nan if freeboard is None else _finite("freeboard", freeboard)
        fr = fl if freeboard_right is None else _finite("freeboard_right", freeboard_right)
        for name, f in (("freeboard", fl), ("freeboard_right", fr)):
            if not math.isnan(f) and not 0 <= f <= hi:
                raise InputError(name, f, f"in [0, {hi:g}] m")
        ttl, ttr = math.tan(math.radians(tl)), math.tan(math.radians(tr))
        if L + h * (ttl + ttr) > hi:
            raise InputError("surface_width", L + h * (ttl + ttr), f"<= {hi:g} m (a physical reservoir section)")
        # bed: left crest, left toe, right toe, right crest (crest at max(freeboard, 0))
        ztl = 0.0 if math.isnan(fl) else fl
        ztr = 0.0 if math.isnan(fr) else fr
        xl0, xr0 = -L / 2 - h * ttl, L / 2 + h * ttr  # shorelines
        pts = [(xl0 - ztl * ttl, ztl), (-L / 2, -h)]
        if L > 0:
            pts.append((L / 2, -h))
        pts.append((xr0 + ztr * ttr, ztr))
        bed = np.array(pts, dtype=float)
        return cls("trapezoid", bed, fl, fr, L, tl, tr)

    @classmethod
    def from_profile(
        cls,
        x,
        z,
        water_level: float,
        freeboard: float | None = None,
    ) -> "Section":
        """Section from a surveyed bed profile.

        Parameters
        ----------
        x, z: bed points [m] from one bank to the other (either direction);
            elevations in any datum.
        water_level: still-water elevation in the same datum [m].
        freeboard: crest height above still water [m]; default: each end point's
            elevation above the water level.

        The bed must cross the water level exactly twice, enclosing one basin,
        and must not intersect itself.
        """
        x = np.asarray(x, dtype=float).ravel()
        z = np.asarray(z, dtype=float).ravel()
        if x.shape != z.shape:
            raise InputError("profile", f"{x.size} x values and {z.size} z values", "equal numbers of x and z")
        if x.size < 3:
            raise InputError("profile", f"{x.size} points", "at least 3 points")
        bad = np.flatnonzero(~(np.isfinite(x) & np.isfinite(z)))
        if bad.size:
            raise InputError(f"profile[{bad[0]}]", (float(x[bad[0]]), float(z[bad[0]])), "finite numbers")
        zw = _finite("water_level", water_level)
        if x[0] > x[-1]:
            x, z = x[::-1].copy(), z[::-1].copy()
        pts = np.column_stack([x, z - zw])
        _check_simple_polyline(pts)
        s = pts[:, 1]
        if s[0] < 0 or s[-1] < 0:
            end = 0 if s[0] < 0 else len(s) - 1
            raise InputError(
                f"profile[{end}].z", float(pts[end, 1] + zw), f">= water level {zw:g} m (both ends must be banks above the water)"
            )
        wet = np.flatnonzero(s < 0)
        if wet.size == 0:
            raise InputError("water_level", zw, f"> lowest bed point {float(z.min()):g} m (no water in the section)")
        if np.any(np.diff(wet) != 1):
            gap = wet[np.flatnonzero(np.diff(wet) != 1)[0]] + 1
            raise InputError(
                "profile",
                f"bed above the water level at point {gap} between wet points",
                "one basin below the water level (the bed crosses the water level exactly twice)",
            )
        fb = None if freeboard is None else _finite("freeboard", freeboard)
        if fb is not None and fb < 0:
            raise InputError("freeboard", fb, ">= 0 m")
        fl = float(s[0]) if fb is None else fb
        fr = float(s[-1]) if fb is None else fb
        sec = cls("polygon", pts, fl, fr)
        _check_simple_polygon(sec.wet_polygon())
        lo, hi = LENGTH_RANGE_M
        if not lo <= sec.depth <= hi:
            raise InputError("profile", f"a depth of {sec.depth:g} m below the water level", f"a depth in [{lo:g}, {hi:g}] m (a physical reservoir section)")
        span = max(float(np.ptp(x)), float(np.ptp(z)))
        if not span <= hi:
            raise InputError("profile", f"points {span:g} m apart", f"within {hi:g} m of each other in x and in z (a physical reservoir section)")
        return sec

    # ------------------------------------------------------------------ derived
    def wet_polygon(self) -> np.ndarray:
        """``(M, 2)`` wet region, counter-clockwise: left shoreline, bed, right shoreline [m].

        The free surface is the closing edge from the right shoreline back to the left.
        """
        if self._wet is not None:
            return self._wet
        p = self.bed
        s = p[:, 1]
        wet = np.flatnonzero(s < 0)
        i0, i1 = wet[0], wet[-1]
        left = _cross_zero(p[i0 - 1], p[i0])
        right = _cross_zero(p[i1], p[i1 + 1])
        poly = np.vstack([left, p[i0 : i1 + 1], right])
        object.__setattr__(self, "_wet", poly)
        return poly

    @property
    def x_left(self) -> float:
        """Left shoreline x [m]."""
        return float(self.wet_polygon()[0, 0])

    @property
    def x_right(self) -> float:
        """Right shoreline x [m]."""
        return float(self.wet_polygon()[-1, 0])

    def shore_theta_deg(self, side: str) -> float:
        """The bed's angle from the vertical [deg] where the still water meets it on ``side``
        (``left`` / ``right``): the wet bed's first segment from that shoreline (0: a vertical wall)."""
        w = self.wet_polygon()
        a, b = (w[0], w[1]) if side == "left" else (w[-1], w[-2])
        dx, dz = abs(float(b[0] - a[0])), abs(float(b[1] - a[1]))
        return math.degrees(math.atan2(dx, dz)) if dx + dz > 0 else 0.0

    @property
    def surface_width(self) -> float:
        """Free-surface width ``W`` [m] (``L + 2 h tan(theta)`` for a symmetric trapezoid)."""
        return self.x_right - self.x_left

    @property
    def depth(self) -> float:
        """Maximum still-water depth ``h`` [m]."""
        return float(-self.wet_polygon()[:, 1].min())

    @property
    def area(self) -> float:
        """Wet cross-section area [m^2]."""
        p = self.wet_polygon()
        x, z = p[:, 0], p[:, 1]
        return float(0.5 * abs(np.dot(x, np.roll(z, -1)) - np.dot(z, np.roll(x, -1))))

    @property
    def is_symmetric(self) -> bool:
        """True if the wet region is mirror-symmetric about its centre line."""
        if self.kind == "trapezoid":
            return bool(np.isclose(self.theta_left_deg, self.theta_right_deg, rtol=0, atol=1e-12))
        p = self.wet_polygon()
        xc = 0.5 * (self.x_left + self.x_right)
        mirrored = np.column_stack([2 * xc - p[::-1, 0], p[::-1, 1]])
        if mirrored.shape != p.shape:
            return False
        return bool(np.allclose(mirrored, p, atol=1e-9 * max(1.0, self.surface_width)))

    @property
    def freeboard(self) -> float:
        """The smaller crest height above still water [m] (``nan`` if not given)."""
        return float(min(self.freeboard_left, self.freeboard_right))

    @property
    def freeboard_m(self) -> dict:
        """The crest height above still water per side [m]: ``{"left", "right"}``."""
        return {"left": self.freeboard_left, "right": self.freeboard_right}

    def equivalent_tank(self) -> tuple[float, float]:
        """Ono et al. (2008) equivalent rectangular tank ``(L', h)`` [m].

        ``L' = L + h (tan theta_l + tan theta_r)``, the free-surface width; for a
        polygon the surface width and the maximum depth are used (a
        generalisation the paper does not make).
        """
        return self.surface_width, self.depth

    def to_dict(self) -> dict:
        """Everything that defines the section (:meth:`from_dict` rebuilds it exactly)."""
        return {"kind": self.kind, "bed": self.bed.tolist(), "freeboard_left": self.freeboard_left, "freeboard_right": self.freeboard_right,
                "bottom_width": self.bottom_width, "theta_left_deg": self.theta_left_deg, "theta_right_deg": self.theta_right_deg}  # fmt: skip

    @classmethod
    def from_dict(cls, d: dict) -> "Section":
        """The section written by :meth:`to_dict` (a run folder's ``section.json``)."""
        nan = math.nan
        num = lambda k: nan if d.get(k) is None else float(d[k])  # noqa: E731 - JSON writes NaN as null
        bed = np.asarray(d["bed"], float)
        if bed.ndim != 2 or bed.shape[1] != 2 or len(bed) < 3 or d.get("kind") not in ("trapezoid", "polygon"):
            raise InputError("section", "malformed section.json", "a section written by this tool")
        return cls(d["kind"], bed, num("freeboard_left"), num("freeboard_right"), num("bottom_width"), num("theta_left_deg"), num("theta_right_deg"))

    def describe(self) -> dict:
        """Plain-dict summary of the section (SI units, unit-suffixed keys)."""
        d = {
            "kind": self.kind,
            "depth_m": self.depth,
            "surface_width_m": self.surface_width,
            "area_m2": self.area,
            "shoreline_left_x_m": self.x_left,
            "shoreline_right_x_m": self.x_right,
            "freeboard_left_m": _none_if_nan(self.freeboard_left),
            "freeboard_right_m": _none_if_nan(self.freeboard_right),
        }
        if self.kind == "trapezoid":
            d.update(
                bottom_width_m=self.bottom_width,
                theta_left_deg=self.theta_left_deg,
                theta_right_deg=self.theta_right_deg,
            )
        return d


# ---------------------------------------------------------------------- trapezoid widths (vectorised)
def trapezoid_surface_width(bottom_width, depth, theta_left_deg, theta_right_deg=None):
    """Free-surface width ``W = L + h (tan theta_l + tan theta_r)`` [m] of a trapezoid (arrays
    broadcast; ``theta_right_deg`` defaults to ``theta_left_deg``): the equivalent-tank width
    ``L'`` of Ono et al. (2008)."""
    return np.asarray(bottom_width, float) + _banks_width(depth, theta_left_deg, theta_right_deg)


def trapezoid_bottom_width(surface_width, depth, theta_left_deg, theta_right_deg=None):
    """Bed width ``L = W - h (tan theta_l + tan theta_r)`` [m] from the free-surface width
    (negative when the banks alone are wider than ``W``)."""
    return np.asarray(surface_width, float) - _banks_width(depth, theta_left_deg, theta_right_deg)


def _banks_width(depth, theta_left_deg, theta_right_deg=None):
    """Horizontal width of both banks at still water, ``h (tan theta_l + tan theta_r)`` [m]."""
    tr = theta_left_deg if theta_right_deg is None else theta_right_deg
    return np.asarray(depth, float) * (np.tan(np.radians(theta_left_deg)) + np.tan(np.radians(tr)))


def distance_to_polyline(px, pz, poly):
    """Distance [m] from points ``(px, pz)`` (arrays) to the polyline ``poly`` ``(M, 2)``."""
    d = np.full(px.shape, np.inf)
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        L2 = float(ab @ ab)
        t = np.clip(((px - a[0]) * ab[0] + (pz - a[1]) * ab[1]) / L2, 0.0, 1.0)
        qx = a[0] + t * ab[0] - px
        qz = a[1] + t * ab[1] - pz
        d = np.minimum(d, np.hypot(qx, qz))
    return d


def inside_polygon(px, pz, poly) -> np.ndarray:
    """Point-in-polygon (even-odd) of points ``(px, pz)`` (arrays) for the closed polygon ``poly`` ``(M, 2)``."""
    inside = np.zeros(np.shape(px), bool)
    n = len(poly)
    for k in range(n):
        x1, z1 = poly[k]
        x2, z2 = poly[(k + 1) % n]
        cond = (z1 > pz) != (z2 > pz)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = x1 + (pz - z1) * (x2 - x1) / (z2 - z1)
        inside ^= cond & (px < xi)
    return inside


# ---------------------------------------------------------------------- helpers
def _none_if_nan(v: float):
    return None if math.isnan(v) else v


def _finite(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(name, value, "a number") from None
    if not math.isfinite(v):
        raise InputError(name, v, "a finite number")
    return v


def _cross_zero(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Point where segment a-b crosses z = 0 (``a`` or ``b`` may lie on it)."""
    za, zb = a[1], b[1]
    if za == zb:
        return a.copy()
    t = za / (za - zb)
    return np.array([a[0] + t * (b[0] - a[0]), 0.0])


def _check_simple_polyline(pts: np.ndarray) -> None:
    seg_len = np.hypot(*np.diff(pts, axis=0).T)
    zero = np.flatnonzero(seg_len == 0)
    if zero.size:
        raise InputError(f"profile[{zero[0] + 1}]", tuple(map(float, pts[zero[0] + 1])), "a point distinct from the previous one")
    k = first_spike(pts)
    if k is not None:
        raise InputError(f"profile[{k}]", tuple(map(float, pts[k])), "a bed that does not turn back on itself (the segments before and after "
                         "this point are 180 degrees apart: a spike of zero width)")  # fmt: skip
    hit = first_crossing(pts, closed=False)
    if hit:
        raise InputError(
            "profile", f"segments {hit[0]}-{hit[0] + 1} and {hit[1]}-{hit[1] + 1} intersect", "a non-self-intersecting bed profile"
        )


def _check_simple_polygon(poly: np.ndarray) -> None:
    if first_crossing(poly, closed=True):
        raise InputError(
            "profile", "the bed crosses the free surface between the shorelines", "one basin below the water level"
        )
