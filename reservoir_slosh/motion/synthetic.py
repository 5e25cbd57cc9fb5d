"""Synthetic table motions for validation: harmonic displacement ``A sin(2 pi t / T)``, and the
same motion with a start-up (an amplitude ramp, a period that settles).

One formula for the SPH excitation (``sph.solver.Excitation.harmonic``), the Tier 2
validation records (tests, ``docs/scripts/tier2_validation.py``) and anything else that
shakes a tank harmonically.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

#: the time step [s] of a harmonic table motion's acceleration table (``sph.solver.Excitation.harmonic``)
HARMONIC_TABLE_DT_S = 1e-3
#: the fewest samples of that table per period of the motion: a shorter period is aliased
MIN_SAMPLES_PER_PERIOD = 20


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


def started_cosine_acceleration(amplitude_m: float, period_s: float, duration_s: float, dt: float, ramp_s: float = 0.0,
                                period_change: float = 0.0, settle_s: float = 0.0) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Times [s] and the acceleration [m/s^2] of ``x = A r(t) cos(theta(t))``: the displacement
    ``A cos(w t)`` (``w = 2 pi / T``) as a rig would start it.

    * ``r`` ramps the amplitude from 0 to 1 over ``ramp_s`` as ``(1 - cos(pi t / ramp_s)) / 2``
      (``ramp_s = 0``: no ramp, the motion starts at ``x = A`` at rest, as
      :func:`harmonic_acceleration` with ``phase = pi / 2``);
    * the instantaneous period starts at ``T (1 + period_change)`` and settles to ``T`` over
      ``settle_s`` along the same half cosine: ``theta' = w / (1 + period_change f(t))``,
      ``f = (1 + cos(pi t / settle_s)) / 2`` for ``t < settle_s``, else 0.

    The acceleration is ``x''`` written out (``A (r'' c - 2 r' theta' s - r theta'' s - r theta'^2
    c)``, ``c, s = cos, sin theta``), the phase ``theta`` the trapezoidal integral of ``theta'``
    on the samples.
    """
    t = np.arange(0.0, duration_s + 0.5 * dt, dt)
    w = 2 * math.pi / period_s
    if ramp_s > 0:
        q = np.minimum(t / ramp_s, 1.0)
        r, r1, r2 = 0.5 * (1 - np.cos(math.pi * q)), np.where(t < ramp_s, 0.5 * math.pi / ramp_s * np.sin(math.pi * q), 0.0), \
            np.where(t < ramp_s, 0.5 * (math.pi / ramp_s) ** 2 * np.cos(math.pi * q), 0.0)  # fmt: skip
    else:
        r, r1, r2 = np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    if settle_s > 0 and period_change:
        q = np.minimum(t / settle_s, 1.0)
        f = np.where(t < settle_s, 0.5 * (1 + np.cos(math.pi * q)), 0.0)
        f1 = np.where(t < settle_s, -0.5 * math.pi / settle_s * np.sin(math.pi * q), 0.0)
        th1 = w / (1 + period_change * f)
        th2 = -w * period_change * f1 / (1 + period_change * f) ** 2
    else:
        th1, th2 = np.full_like(t, w), np.zeros_like(t)
    th = np.concatenate([[0.0], np.cumsum(0.5 * (th1[1:] + th1[:-1]) * dt)])
    c, s = np.cos(th), np.sin(th)
    return t, amplitude_m * (r2 * c - 2 * r1 * th1 * s - r * th2 * s - r * th1**2 * c)
