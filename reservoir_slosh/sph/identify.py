"""Frequency and damping of a free-surface signal: least-squares fit of a damped cosine."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


ZETA_MIN = 1e-8  # the smallest damping ratio a fit reports (a signal without measurable decay)


class DampedFit(NamedTuple):
    omega_rad_s: float  # undamped natural frequency
    damping_ratio: float
    amplitude: float
    explained: float  # the fraction of the signal's variance the fit explains (1 - var(residual) / var(y))


def fit_damped(t, y, omega_guess: float):
    """:func:`fit_damped_cosine` as (omega_n [rad/s], zeta, A)."""
    f = fit_damped_cosine(t, y, omega_guess)
    return f.omega_rad_s, f.damping_ratio, f.amplitude


def fit_damped_cosine(t, y, omega_guess: float) -> DampedFit:
    """Fit ``y = A exp(-zeta w t) cos(w_d t + phi) + c``.

    ``omega_guess`` starts the fit (e.g. the exact linear frequency); a coarse scan
    of +/- 20 % around it picks the start so the fit cannot lock onto a harmonic.
    """
    from scipy.optimize import least_squares

    t = np.asarray(t, float) - t[0]
    y = np.asarray(y, float)
    best = None
    for f in np.linspace(0.8, 1.2, 41):
        w = omega_guess * f
        M = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
        coef, res, *_ = np.linalg.lstsq(M, y, rcond=None)
        r = float(np.sum((M @ coef - y) ** 2))
        if best is None or r < best[0]:
            best = (r, w, coef)
    _, w, coef = best
    A = math.hypot(coef[0], coef[1])
    phi = math.atan2(-coef[1], coef[0])

    def resid(p):
        A_, lz, wd, ph, c = p
        return A_ * np.exp(-math.exp(lz) * wd * t) * np.cos(wd * t + ph) + c - y

    # the damping ratio is kept in [1e-8, 0.99]: unbounded, log(zeta) wandered to +-700 on a
    # signal without decay and exp() overflowed (a Tier 2 pond of a batch failed on it)
    inf = np.inf
    lo, hi = [-inf, math.log(ZETA_MIN), -inf, -inf, -inf], [inf, math.log(0.99), inf, inf, inf]
    sol = least_squares(resid, [A, math.log(1e-3), w, phi, coef[2]], x_scale="jac", bounds=(lo, hi))
    A_, lz, wd, ph, c = sol.x
    zeta = math.exp(lz)
    wn = wd / math.sqrt(max(1.0 - zeta * zeta, 1e-12))
    explained = 1.0 - float(np.var(sol.fun)) / float(np.var(y)) if np.var(y) > 0 else 0.0
    return DampedFit(float(wn), float(zeta), float(abs(A_)), explained)


@dataclass(frozen=True)
class FirstMode:
    """omega_1 [rad/s] and damping ratio identified from a free-surface signal, or ``None`` with the reason."""

    omega_rad_s: float | None
    damping_ratio: float | None
    reason: str = ""

    @property
    def identified(self) -> bool:
        return self.omega_rad_s is not None


MIN_SAMPLES = 20  # fewer samples than this after t_start: no fit
MIN_EXPLAINED = 0.5  # a fit that explains less of the signal's variance is not an identification


def first_mode(t, eta_left, eta_right, omega_guess: float, t_start: float = 0.0) -> FirstMode:
    """First sloshing mode from the elevations at a left and a right station [m] over
    ``t >= t_start`` [s]: the fit of :func:`fit_damped` to the antisymmetric part
    ``(eta_right - eta_left) / 2`` (mode 1 of a symmetric section, with the right shore positive
    as in ``rom`` mode shapes). A fit that fails or lands outside a physical range
    (``omega`` within a factor 2 of the guess, damping below 0.5) is reported with its reason,
    never as a number."""
    t = np.asarray(t, float)
    sel = t >= t_start
    if sel.sum() <= MIN_SAMPLES:
        return FirstMode(None, None, f"only {int(sel.sum())} probe samples after t = {t_start:.3g} s (need {MIN_SAMPLES + 1})")
    sig = 0.5 * (np.asarray(eta_right, float)[sel] - np.asarray(eta_left, float)[sel])
    if not np.all(np.isfinite(sig)) or np.ptp(sig) == 0.0:
        return FirstMode(None, None, "the free-surface signal is constant or not finite")
    try:
        w, z, _, explained = fit_damped_cosine(t[sel], sig, omega_guess)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError, RuntimeError) as e:
        return FirstMode(None, None, f"the damped-cosine fit failed ({e})")
    if not (math.isfinite(w) and math.isfinite(z) and 0.5 < w / omega_guess < 2.0 and 0.0 <= z < 0.5):
        return FirstMode(None, None, f"the fit is not a first-mode oscillation (omega {w:.4g} rad/s against {omega_guess:.4g} expected, damping {z:.3g})")
    if explained < MIN_EXPLAINED:
        return FirstMode(None, None, f"the damped cosine explains only {100 * max(explained, 0.0):.0f} % of the signal (under {100 * MIN_EXPLAINED:.0f} %): "
                                     f"a drift of the still water or other motion dominates it (omega {w:.4g} rad/s would be {100 * (w / omega_guess - 1):+.1f} %)")
    return FirstMode(w, z)
