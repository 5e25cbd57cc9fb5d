"""Frequency and damping of a free-surface signal: least-squares fit of a damped cosine."""

from __future__ import annotations

import math

import numpy as np


def fit_damped(t, y, omega_guess: float):
    """Fit ``y = A exp(-zeta w t) cos(w_d t + phi) + c``; returns (omega_n [rad/s], zeta, A).

    ``omega_guess`` starts the fit (e.g. the exact linear frequency); a coarse scan
    of +/- 20 % around it picks the start so the fit cannot lock onto a harmonic.
    """
    from scipy.optimize import least_squares

    t = np.asarray(t, float) - t[0]
    y = np.asarray(y, float)
    c0 = float(np.mean(y))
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

    sol = least_squares(resid, [A, math.log(1e-3), w, phi, coef[2]], x_scale="jac")
    A_, lz, wd, ph, c = sol.x
    zeta = math.exp(lz)
    wn = wd / math.sqrt(max(1.0 - zeta * zeta, 1e-12))
    return float(wn), float(zeta), float(abs(A_))
