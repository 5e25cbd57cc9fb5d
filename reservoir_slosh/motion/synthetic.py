"""Synthetic table motions for validation: harmonic displacement ``A sin(2 pi t / T)``.

One formula for the SPH excitation (``sph.solver.Excitation.harmonic``), the Tier 2
validation records (tests, ``docs/scripts/tier2_validation.py``) and anything else that
shakes a tank harmonically.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def harmonic_acceleration(amplitude_m: float, period_s: float, duration_s: float, dt: float, phase_rad: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] from 0 to ``duration_s`` at step ``dt`` and the acceleration [m/s^2] of the
    displacement ``A sin(w t + phase)``, ``a = -A w^2 sin(w t + phase)``, ``w = 2 pi / T``
    (``phase = pi / 2``: ``A cos(w t)``, a motion that starts at rest)."""
    t = np.arange(0.0, duration_s + 0.5 * dt, dt)
    w = 2 * math.pi / period_s
    return t, -amplitude_m * w * w * np.sin(w * t + phase_rad)


def write_harmonic_record(path, amplitude_m: float, period_s: float, duration_s: float, dt: float = 0.002) -> Path:
    """A columns record file (t [s], a [m/s^2]) of :func:`harmonic_acceleration`; returns ``path``."""
    t, a = harmonic_acceleration(amplitude_m, period_s, duration_s, dt)
    np.savetxt(path, np.column_stack([t, a]), fmt="%.8g")
    return Path(path)
