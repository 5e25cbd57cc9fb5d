r"""Elastic response spectra of a damped SDOF oscillator: exact for piecewise-linear excitation.

The oscillator ``u'' + 2 zeta omega u' + omega^2 u = -a_g(t)`` with ``a_g``
linear between samples has an exact one-step solution (Nigam & Jennings 1969,
"Calculation of response spectra from strong-motion earthquake records",
BSSA 59(2)): ``[u, v]_{i+1} = A [u, v]_i + B0 a_i + B1 a_{i+1}`` (:func:`step_matrices`).
It is computed in the oscillator's complex modal coordinate ``z = (zeta omega + i omega_d) u + v``,
which obeys the first-order ``z' = mu z - a_g`` with ``mu = -zeta omega + i omega_d``, so one step
is ``z_{i+1} = lambda z_i + q0 a_i + q1 a_{i+1}`` with ``lambda = exp(mu dt)`` and ``q0, q1``
the convolution integrals of the linear input, taken by Gauss-Legendre quadrature up to
``omega dt = 2 pi`` (no digits lost to cancellation when ``omega dt`` is tiny: periods of
100-1000 s sampled at 100 Hz) and in closed form beyond (periods shorter than the time step);
``u = Im(z) / omega_d``, ``v = Re(z) - zeta omega u``. The first-order recursion is solved in
blocks with numpy (:func:`linear_recurrence`: cumulative sums within a block, the carry between
blocks as a short convolution), all samples at once and without scipy.signal, whose import
costs more than a whole Tier 1 assessment.

The free vibration after the record ends is included analytically: the
response from the last state is a decaying sinusoid whose first extremum is the
largest, so the post-record peak of ``u``, ``v`` and the absolute acceleration is
exact without padding (a lightly damped long-period oscillator often peaks after
the shaking stops).

Returned: ``Sd`` (peak relative displacement) [m], ``Sv`` (peak relative
velocity) [m/s], ``Sa`` (peak absolute acceleration) [m/s^2], and the
pseudo-spectral values ``PSv = omega Sd``, ``PSa = omega^2 Sd``. Tier 1 uses
``PSa`` (the wave height is ``F Sd omega^2 / g``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .record import Record

#: default period grid [s]: 0.02 s to 200 s, log-spaced
DEFAULT_PERIODS = np.geomspace(0.02, 200.0, 300)


@dataclass(frozen=True)
class ResponseSpectrum:
    """Response spectrum of one record at one damping ratio.

    Arrays have the shape of ``period_s``.
    """

    period_s: np.ndarray
    damping: float
    sd_m: np.ndarray
    sv_m_s: np.ndarray
    sa_m_s2: np.ndarray
    psv_m_s: np.ndarray
    psa_m_s2: np.ndarray
    pga_m_s2: float
    peak_after_record: np.ndarray  # bool: Sd reached in the free vibration after the record

    def peak_band(self) -> tuple[float, float]:
        """Periods [s] bounding the contiguous band around the PSa peak where PSa >= peak / sqrt(2)."""
        psa = self.psa_m_s2
        i = int(np.argmax(psa))
        hi = psa >= psa[i] / math.sqrt(2.0)
        lo_i = hi_i = i
        while lo_i > 0 and hi[lo_i - 1]:
            lo_i -= 1
        while hi_i < hi.size - 1 and hi[hi_i + 1]:
            hi_i += 1
        return float(self.period_s[lo_i]), float(self.period_s[hi_i])

    def to_dict(self) -> dict:
        return {
            "damping": self.damping,
            "pga_m_s2": self.pga_m_s2,
            "period_s": self.period_s.tolist(),
            "psa_m_s2": self.psa_m_s2.tolist(),
            "sa_m_s2": self.sa_m_s2.tolist(),
            "sd_m": self.sd_m.tolist(),
            "sv_m_s": self.sv_m_s.tolist(),
            "psv_m_s": self.psv_m_s.tolist(),
            "peak_after_record": self.peak_after_record.tolist(),
        }


_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)


def step_matrices(omega: float, zeta: float, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact one-step matrices ``A`` (2x2), ``B0``, ``B1`` (2,) for piecewise-linear ``a_g``.

    ``A`` is the free-vibration transition matrix (closed form). The input
    matrices are the convolution integrals
    ``B0 = int_0^dt Phi(dt - s) b (1 - s/dt) ds`` and ``B1 = int_0^dt Phi(dt - s) b s/dt ds``
    with ``b = (0, -1)``; the integrands are analytic, so 20-point Gauss-Legendre
    quadrature evaluates them to round-off for ``omega dt <= 2 pi`` and, unlike the
    Nigam-Jennings closed form, loses no digits when ``omega dt`` is tiny.
    """
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    zw = zeta * omega
    e, c, s = math.exp(-zw * dt), math.cos(wd * dt), math.sin(wd * dt)
    A = np.array([[e * (c + zw / wd * s), e * s / wd], [-e * omega * omega / wd * s, e * (c - zw / wd * s)]])
    tau = 0.5 * dt * (_GL_X + 1.0)  # quadrature nodes in (0, dt); integrand at elapsed time dt - tau
    w = 0.5 * dt * _GL_W
    r = dt - tau
    er = np.exp(-zw * r)
    phi_u = -er * np.sin(wd * r) / wd  # response to a unit impulse of -1 in acceleration
    phi_v = -er * (np.cos(wd * r) - zw / wd * np.sin(wd * r))
    l1 = tau / dt
    l0 = 1.0 - l1
    B0 = np.array([np.dot(w, phi_u * l0), np.dot(w, phi_v * l0)])
    B1 = np.array([np.dot(w, phi_u * l1), np.dot(w, phi_v * l1)])
    return A, B0, B1


def linear_recurrence(lam, f) -> np.ndarray:
    """``c_0 = 0, c_{n+1} = lam c_n + f_n`` for each row: ``lam`` ``(P,)`` with ``|lam| <= 1``,
    ``f`` ``(P, N)``; returns ``c`` ``(P, N + 1)`` (1-D in, 1-D out).

    In blocks of ``B`` samples, chosen so that ``|lam|^-B <= e`` for every row: within a block
    ``c_{mB+k+1} = lam^(k+1) (C_m + sum_{j<=k} lam^-(j+1) f_{mB+j})`` (a cumulative sum, whose
    terms grow by at most ``e``), and the block starts ``C_m`` follow ``C_{m+1} = lam^B (C_m + S_m)``,
    a recursion with factor ``|lam^B| <= e^-1`` summed as a convolution truncated where
    ``|lam^B|^K < 1e-18``. Round-off stays at a few ulps of the response."""
    one = np.ndim(f) == 1
    f = np.atleast_2d(np.asarray(f, complex))
    loglam = np.log(np.atleast_1d(np.asarray(lam, complex)))[:, None]  # (P, 1)
    P, N = f.shape
    out = np.zeros((P, N + 1), complex)
    if N:
        r = float(np.max(-loglam.real))  # the fastest decay per step
        B = N if r * N <= 1.0 else max(1, int(1.0 / r))
        nb = -(-N // B)
        F = np.zeros((P, nb * B), complex)
        F[:, :N] = f
        F = F.reshape(P, nb, B)
        S = np.cumsum(F * _powers(-loglam, B)[:, None, :], axis=2)  # (P, nb, B)
        up = _powers(loglam, B)  # lam^(k+1), (P, B)
        C = np.zeros((P, nb), complex)
        if nb > 1:
            Lam = up[:, -1]  # lam^B
            g = Lam[:, None] * S[:, :, -1]
            decay = float(np.min(-np.log(np.maximum(np.abs(Lam), 1e-300))))
            K = min(nb - 1, int(math.ceil(18 * math.log(10) / max(decay, 1e-300))) + 1)
            for i in range(1, K + 1):  # C_m = sum_{i=1..K} Lam^(i-1) g_{m-i}
                C[:, i:] += Lam[:, None] ** (i - 1) * g[:, : nb - i]
        out[:, 1:] = ((C[:, :, None] + S) * up[:, None, :]).reshape(P, nb * B)[:, :N]
    return out[0] if one else out


def _powers(loglam: np.ndarray, B: int, split: int = 64) -> np.ndarray:
    """``exp(k loglam)`` for ``k = 1..B``, each row of ``loglam`` ``(P, 1)``: the products of two
    short tables of exponentials (``split`` and ``B / split`` long), a complex multiply per entry
    instead of a complex exponential, to an ulp of the direct exponential."""
    m = B // split + 1  # m split >= B + 1: the table covers k = 0..B
    lo = np.exp(np.arange(split) * loglam)  # (P, split): k mod split
    hi = np.exp(np.arange(m) * split * loglam)  # (P, m): the multiples of split
    return (hi[:, :, None] * lo[:, None, :]).reshape(loglam.shape[0], m * split)[:, 1 : B + 1]


#: ``omega dt`` up to which the input integrals are taken by quadrature (to round-off there);
#: above it, by their closed form (which loses digits only where ``omega dt`` is small): the
#: 20-point rule cannot follow an integrand of many oscillations (periods below the time step;
#: tests/test_spectra.py, test_periods_shorter_than_the_time_step_are_exact)
QUADRATURE_MAX_OMEGA_DT = 2.0 * math.pi


def _modal_inputs(omega, zeta: float, dt: float):
    """``lambda, q0, q1, omega_d`` of the modal recursion (module docstring) for an array of
    ``omega``: ``q1 = -int_0^dt e^{mu (dt - s)} s/dt ds``, ``q0 = -int_0^dt e^{mu (dt - s)} ds - q1``,
    by Gauss-Legendre quadrature up to :data:`QUADRATURE_MAX_OMEGA_DT` and in closed form,
    ``(e^{mu dt} - 1) / mu`` and ``(e^{mu dt} - 1 - mu dt) / (mu^2 dt)``, beyond."""
    omega = np.atleast_1d(np.asarray(omega, float))
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    mu = -zeta * omega + 1j * wd  # (P,)
    s_ = 0.5 * dt * (_GL_X + 1.0)  # quadrature nodes in (0, dt)
    wq = 0.5 * dt * _GL_W
    e = np.exp(mu[:, None] * (dt - s_)[None, :])  # e^{mu (dt - s)}
    q1 = -(e * (wq * s_ / dt)).sum(axis=1)  # -int e^{mu (dt - s)} s/dt ds
    q0 = -(e * wq).sum(axis=1) - q1  # -int e^{mu (dt - s)} (1 - s/dt) ds
    lam = np.exp(mu * dt)
    far = omega * dt > QUADRATURE_MAX_OMEGA_DT
    if far.any():
        m, E = mu[far], lam[far]
        i0, i1 = (E - 1.0) / m, (E - 1.0 - m * dt) / (m * m * dt)
        q1[far], q0[far] = -i1, -i0 + i1
    return lam, q0, q1, wd


def sdof_responses(acc: np.ndarray, dt: float, omegas, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Relative displacement ``u`` [m] and velocity ``v`` [m/s], ``(P, n)``, of oscillators at
    ``omegas`` ``(P,)`` [rad/s] from rest, under the ground acceleration ``acc`` ``(n,)`` [m/s^2]
    (piecewise linear between samples); ``zeta < 1``. Exact for that excitation (module docstring)."""
    acc = np.asarray(acc, float)
    lam, q0, q1, wd = _modal_inputs(omegas, zeta, dt)
    if acc.size < 2:
        z = np.zeros((lam.size, acc.size), complex)
    else:
        z = linear_recurrence(lam, q0[:, None] * acc[None, :-1] + q1[:, None] * acc[None, 1:])
    u = z.imag / wd[:, None]
    return u, z.real - zeta * np.atleast_1d(omegas)[:, None] * u


def sdof_response(acc: np.ndarray, dt: float, omega: float, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """``u`` [m] and ``v`` [m/s] at the samples of one oscillator (:func:`sdof_responses`)."""
    u, v = sdof_responses(acc, dt, [omega], zeta)
    return u[0], v[0]


#: periods per batch of :func:`response_spectrum` (bounds the memory: 16 x n complex arrays)
BATCH = 16
#: the longest period [s] and the most periods a spectrum is computed for
MAX_PERIOD_S = 1e5
MAX_PERIODS = 10_000
#: the shortest period, as a fraction of the record's time step: the recursion is exact for a
#: piecewise-linear record at any period, but its decay factor exp(-zeta omega dt) underflows
#: far below dt (and PSa there is the peak ground acceleration anyway)
MIN_PERIOD_PER_DT = 1.0 / 50.0


def free_vibration_peak(y0: float, dy0: float, omega: float, zeta: float) -> float:
    """Largest ``|y(t)|`` for ``t > 0`` of a free damped response with ``y(0) = y0``, ``y'(0) = dy0``.

    Any linear combination of displacement and velocity of the free oscillator is
    ``R exp(-zeta omega t) cos(omega_d t - phi)``; its envelope decays, so the
    first extremum after ``t = 0`` is the largest (compare with ``|y0|``).
    """
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    Bc = (dy0 + zeta * omega * y0) / wd
    R = math.hypot(y0, Bc)
    if R == 0.0:
        return 0.0
    phi = math.atan2(Bc, y0)
    psi = math.atan2(zeta * omega, wd)
    tau = (phi - psi) / wd
    while tau <= 0.0:
        tau += math.pi / wd
    return max(abs(y0), R * math.exp(-zeta * omega * tau) * math.cos(psi))


def response_spectrum(record: Record, periods=None, damping: float = 0.005, free_vibration: bool = True) -> ResponseSpectrum:
    """Response spectrum of ``record`` at ``periods`` [s] and ``damping`` (ratio of critical).

    ``free_vibration=True`` includes the peak of the free vibration after the
    record ends (see module docstring).
    """
    T = np.atleast_1d(np.asarray(DEFAULT_PERIODS if periods is None else periods, dtype=float))
    if T.size == 0 or np.any(~np.isfinite(T)) or np.any(T <= 0):
        raise InputError("periods", T.tolist()[:5], "positive periods [s]")
    if T.size > MAX_PERIODS:
        raise InputError("periods", f"{T.size} periods", f"at most {MAX_PERIODS}")
    dt = record.dt
    t_min = dt * MIN_PERIOD_PER_DT
    if np.any(T < t_min) or np.any(T > MAX_PERIOD_S):
        bad = T[(T < t_min) | (T > MAX_PERIOD_S)][0]
        raise InputError("periods", float(bad), f"in [{t_min:g}, {MAX_PERIOD_S:g}] s (the shortest is the record's time step / 50)")
    if not (0.0 <= damping < 1.0):
        raise InputError("damping", damping, "in [0, 1) (ratio of critical)")
    acc = record.acc
    sd = np.empty(T.size)
    sv = np.empty(T.size)
    sa = np.empty(T.size)
    after = np.zeros(T.size, bool)
    for i0 in range(0, T.size, BATCH):
        Tb = T[i0 : i0 + BATCH]
        wb = 2.0 * math.pi / Tb
        U, V = sdof_responses(acc, dt, wb, damping)
        AA = -(wb[:, None] ** 2 * U + 2.0 * damping * wb[:, None] * V)  # absolute acceleration
        for j, w in enumerate(wb):
            k = i0 + j
            u, v, aa = U[j], V[j], AA[j]
            sd[k] = np.abs(u).max()
            sv[k] = np.abs(v).max()
            sa[k] = np.abs(aa).max()
            if free_vibration:
                u1, v1 = u[-1], v[-1]
                # derivative of u is v; of v is -w^2 u - 2 zeta w v (no ground motion after the end)
                dv1 = -(w * w * u1 + 2.0 * damping * w * v1)
                fu = free_vibration_peak(u1, v1, w, damping)
                fv = free_vibration_peak(v1, dv1, w, damping)
                fa = free_vibration_peak(aa[-1], -(w * w * v1 + 2.0 * damping * w * dv1), w, damping)
                if fu > sd[k]:
                    sd[k] = fu
                    after[k] = True
                sv[k] = max(sv[k], fv)
                sa[k] = max(sa[k], fa)
    w = 2.0 * math.pi / T
    return ResponseSpectrum(T, float(damping), sd, sv, sa, w * sd, w * w * sd, record.pga, after)
