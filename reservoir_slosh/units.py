"""Physical constants and unit conversions (SI inside the package).

``G`` is 9.81 m/s^2, the value used by Ono, Ogata & Scawthorn (2008) and by most
engineering codes; every function that uses gravity takes a ``g`` argument so a
user can pass standard gravity (9.80665 m/s^2) instead.
"""

from __future__ import annotations

import math
import re

from .errors import InputError

G = 9.81  #: gravitational acceleration [m/s^2]
GAL = 0.01  #: 1 gal = 1 cm/s^2 [m/s^2]

ACCELERATION_UNITS = {"g": G, "gal": GAL, "cm/s2": GAL, "m/s2": 1.0, "m/s^2": 1.0}

_SLOPE_RE = re.compile(r"^\s*1\s*:\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*$")


def parse_slope(value: object, field: str = "slope") -> float:
    """Wall angle theta [deg from the vertical] from a number or a ``"1:n"`` slope.

    A number is taken as theta in degrees from the vertical (0 = vertical wall).
    A string ``"1:n"`` is a bank slope of 1 vertical to n horizontal (Japanese
    practice), i.e. ``theta = atan(n)``. Valid theta: 0 <= theta < 90.
    """
    if isinstance(value, str):
        m = _SLOPE_RE.match(value)
        if m:
            theta = math.degrees(math.atan(float(m.group(1))))
        else:
            try:
                theta = float(value)
            except ValueError:
                raise InputError(field, value, "an angle in degrees from the vertical or a slope '1:n'") from None
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        theta = float(value)
    else:
        raise InputError(field, value, "an angle in degrees from the vertical or a slope '1:n'")
    if not math.isfinite(theta) or not (0.0 <= theta < 90.0):
        raise InputError(field, theta, "in [0, 90) degrees from the vertical")
    return theta


def acceleration_factor(units: str, field: str = "units") -> float:
    """Factor converting an acceleration in ``units`` to m/s^2 (``g``, ``gal``, ``m/s2``)."""
    key = str(units).strip().lower().replace(" ", "")
    if key not in ACCELERATION_UNITS:
        raise InputError(field, units, "one of " + ", ".join(sorted(ACCELERATION_UNITS)))
    return ACCELERATION_UNITS[key]
