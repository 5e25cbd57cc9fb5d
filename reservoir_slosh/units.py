"""Physical constants and unit conversions (SI inside the package).

``G`` is 9.81 m/s^2, the value used by Ono, Ogata & Scawthorn (2008) and by most
engineering codes; every function that uses gravity takes a ``g`` argument so a
user can pass standard gravity (9.80665 m/s^2) instead.
"""

from __future__ import annotations

import math
import re
import unicodedata

from .errors import InputError

G = 9.81  #: gravitational acceleration [m/s^2]
GAL = 0.01  #: 1 gal = 1 cm/s^2 [m/s^2]

ACCELERATION_UNITS = {"g": G, "gal": GAL, "cm/s2": GAL, "m/s2": 1.0, "m/s^2": 1.0}

_SLOPE_RE = re.compile(r"^\s*1\s*:\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*$")
#: a Japanese bank slope in wari (1 wari = 1:1): 2割 = 1:2, 2割5分 = 1:2.5, 1割2分5厘 = 1:1.25, 2.5割 = 1:2.5
_WARI_RE = re.compile(r"^\s*([0-9]+(?:\.[0-9]+)?)\s*割(?:\s*([0-9])\s*分(?:\s*([0-9])\s*厘)?)?\s*$")
#: a number up to this is read as degrees from the vertical like any other, but it is also the n
#: of a bank slope 1:n written without its "1:" (every earth bank lies within 1:0.5-1:5): warned
NEAR_VERTICAL_DEG = 5.0


def _bank_n(text: str) -> float | None:
    """The n of a bank slope ``1:n`` or ``n割m分`` in ``text`` (full-width characters read as
    their ASCII forms: NFKC), or None when the text is neither."""
    t = unicodedata.normalize("NFKC", text)
    m = _SLOPE_RE.match(t)
    if m:
        return float(m.group(1))
    m = _WARI_RE.match(t)
    if m and not ("." in m.group(1) and m.group(2)):
        return float(m.group(1)) + int(m.group(2) or 0) / 10 + int(m.group(3) or 0) / 100
    return None


def parse_slope(value: object, field: str = "slope") -> float:
    """Wall angle theta [deg from the vertical] from a number or a bank slope.

    A number is taken as theta in degrees from the vertical (0 = vertical wall).
    A string ``"1:n"`` is a bank slope of 1 vertical to n horizontal (Japanese
    practice), i.e. ``theta = atan(n)``; so is ``"n割m分"`` (法勾配 2割5分 = 1:2.5), and
    full-width forms (``"1：2.5"``). Valid theta: 0 <= theta < 90.
    """
    if isinstance(value, str):
        n = _bank_n(value)
        if n is not None:
            theta = math.degrees(math.atan(n))
        else:
            try:
                theta = float(unicodedata.normalize("NFKC", value))
            except ValueError:
                raise InputError(field, value, "an angle in degrees from the vertical or a slope '1:n'") from None
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        theta = float(value)
    else:
        raise InputError(field, value, "an angle in degrees from the vertical or a slope '1:n'")
    if not math.isfinite(theta) or not (0.0 <= theta < 90.0):
        raise InputError(field, theta, "in [0, 90) degrees from the vertical")
    return theta


def near_vertical_warning(theta_deg: float, side: str) -> str | None:
    """The warning for a wall ``side`` (left, right) within ``NEAR_VERTICAL_DEG`` of the vertical but not
    vertical: a number is read as degrees, and a bank slope written as its bare n (2.5 for 1:2.5)
    is read so, a near-vertical wall in place of a bank; None otherwise."""
    if not 0.0 < theta_deg <= NEAR_VERTICAL_DEG:
        return None
    walls = "walls stand" if " and " in side else "wall stands"
    return (f"the {side} {walls} {theta_deg:g} degrees from the vertical (a number is an angle from the vertical): "
            f"if a bank slope 1:{theta_deg:g} was meant, write it '1:{theta_deg:g}'")


def acceleration_factor(units: str, field: str = "units") -> float:
    """Factor converting an acceleration in ``units`` to m/s^2 (``g``, ``gal``, ``m/s2``)."""
    key = str(units).strip().lower().replace(" ", "")
    if key not in ACCELERATION_UNITS:
        raise InputError(field, units, "one of " + ", ".join(sorted(ACCELERATION_UNITS)))
    return ACCELERATION_UNITS[key]
