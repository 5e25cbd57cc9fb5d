r"""Equivalent rectangular tank of Ono, Ogata & Scawthorn (2008).

Ono, K., Ogata, M. and Scawthorn, C. (2008). "Sloshing of water in reservoirs
with sloping walls", eqs. (18)-(20): a trapezoid of bottom width ``L``, depth
``h`` and wall angle ``theta`` (from the vertical) is replaced by a rectangle of
the same depth and width ``L' = L + 2 h tan(theta)`` (the free-surface width),
whose first natural frequency is

.. math:: \omega' = \sqrt{g k' \tanh(k' h)}, \qquad k' = \pi / L' .

Mode ``n`` of the rectangle uses ``k'_n = n pi / L'``. The formula is exact for
``theta = 0``; for sloping walls it is an empirical fit whose error grows for
narrow, steep-banked sections (``docs/theory.md``, ``docs/table5.md``).
The shoreline wave-height factor of the rectangle (``eta_max = F Sa / g``) is
``F_n = 4 L' / (n pi)^2`` for odd ``n`` and 0 for even ``n``.
"""

from __future__ import annotations

import numpy as np

from ..units import G


def omega(surface_width, depth, n=1, g: float = G):
    """Natural circular frequency [rad/s] of mode ``n`` of the equivalent tank.

    Parameters: ``surface_width`` ``L'`` [m], ``depth`` ``h`` [m] (arrays broadcast).
    """
    k = np.asarray(n) * np.pi / np.asarray(surface_width, dtype=float)
    return np.sqrt(g * k * np.tanh(k * np.asarray(depth, dtype=float)))


def wave_height_factor(surface_width, n=1):
    """Shoreline wave-height factor ``F_n`` [m] of the rectangle: ``eta_max = F_n Sa / g``."""
    n = np.asarray(n)
    return np.where(n % 2 == 1, 4.0 * np.asarray(surface_width, dtype=float) / (n * np.pi) ** 2, 0.0)

