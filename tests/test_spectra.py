"""Response spectra (Nigam & Jennings 1969 recursion) against closed forms at 0.5 % damping.

Tolerances: the recursion is exact for piecewise-linear excitation, so closed
forms of a continuous excitation are met to the linear-interpolation error
(O(dt^2)); we use dt = 0.01 s and ask for 1e-4 relative unless stated.
"""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from reservoir_slosh.motion.readers import read_record
from reservoir_slosh.motion.record import Record
from reservoir_slosh.motion.spectra import free_vibration_peak, response_spectrum, sdof_response

DATA = Path(__file__).parent / "data"
Z = 0.005


def harmonic_exact(t, w, z, A, W):
    """Closed form response from rest of u'' + 2 z w u' + w^2 u = -A sin(W t) (steady state + transient)."""
    # steady state u_p = C sin(Wt) + D cos(Wt)
    den = (w * w - W * W) ** 2 + (2 * z * w * W) ** 2
    C = -A * (w * w - W * W) / den
    D = A * (2 * z * w * W) / den
    wd = w * math.sqrt(1 - z * z)
    u0, v0 = -D, -C * W  # homogeneous part cancels the particular part at t = 0
    e = np.exp(-z * w * t)
    uh = e * (u0 * np.cos(wd * t) + (v0 + z * w * u0) / wd * np.sin(wd * t))
    return C * np.sin(W * t) + D * np.cos(W * t) + uh, math.sqrt(C * C + D * D)


@pytest.mark.parametrize("T, ratio", [(50.0, 0.7), (50.0, 1.0), (50.0, 1.4), (2.0, 0.9), (0.2, 1.1)])
def test_harmonic_transient_and_steady_state(T, ratio):
    w = 2 * math.pi / T
    W = w * ratio
    dt = min(0.01, T / 200)
    t = np.arange(0.0, 12 * T if T > 10 else 400 * T, dt)
    A = 0.5
    u, _ = sdof_response(A * np.sin(W * t), dt, w, Z)
    exact, amp_ss = harmonic_exact(t, w, Z, A, W)
    scale = np.abs(exact).max()
    assert np.abs(u - exact).max() / scale < 2e-4


def test_harmonic_at_resonance_steady_state_amplitude():
    """At resonance the steady-state amplitude is A / (2 zeta w^2): reached after many cycles (T = 50 s)."""
    T = 50.0
    w = 2 * math.pi / T
    dt = 0.02
    t = np.arange(0.0, 400 * T, dt)  # zeta w t = 0.005 * 0.1257 * 20000 = 12.6 time constants
    A = 0.1
    u, _ = sdof_response(A * np.sin(w * t), dt, w, Z)
    tail = u[t > 390 * T]
    assert np.abs(tail).max() == pytest.approx(A / (2 * Z * w * w), rel=1e-3)


def test_impulse_response():
    """A short triangular pulse of area I approximates an impulse: u = -(I / wd) e^{-z w t} sin(wd t)."""
    T, dt = 10.0, 0.001
    w = 2 * math.pi / T
    wd = w * math.sqrt(1 - Z * Z)
    acc = np.zeros(60000)
    acc[1] = 1.0  # triangle of base 2 dt, area dt, centred at t = dt
    u, v = sdof_response(acc, dt, w, Z)
    t = np.arange(acc.size) * dt - dt
    exact = -(dt / wd) * np.exp(-Z * w * t) * np.sin(wd * t)
    sel = t > 0.01
    assert np.abs(u[sel] - exact[sel]).max() / np.abs(exact).max() < 1e-5


def test_independent_time_stepping_on_real_record():
    """Against an adaptive Runge-Kutta (DOP853) on the piecewise-linear Kobe record, T = 1 s and 20 s."""
    full = read_record(DATA / "RSN1106_KOBE_KJM000.AT2")
    rec = Record(full.dt, full.acc[:1000])  # the strong part, first 20 s (keeps the RK run short)
    t = rec.time
    for T in (1.0, 20.0):
        w = 2 * math.pi / T
        u, _ = sdof_response(rec.acc, rec.dt, w, Z)
        sol = solve_ivp(
            lambda tt, y: [y[1], -w * w * y[0] - 2 * Z * w * y[1] - np.interp(tt, t, rec.acc)],
            (0, t[-1]),
            [0.0, 0.0],
            t_eval=t,
            method="DOP853",
            rtol=1e-10,
            atol=1e-12,
            max_step=rec.dt,
        )
        assert np.abs(u - sol.y[0]).max() / np.abs(sol.y[0]).max() < 1e-5


def test_short_period_limit_is_pga():
    """T -> 0: a rigid oscillator follows the ground, Sa -> PGA (record with no energy near 50 Hz)."""
    rec = read_record(DATA / "RSN1106_KOBE_KJM000.AT2").resampled(0.005)
    rs = response_spectrum(rec, [0.01, 0.02], Z)
    assert rs.sa_m_s2[0] == pytest.approx(rec.pga, rel=0.01)
    assert rs.psa_m_s2[0] == pytest.approx(rec.pga, rel=0.02)


def test_periods_shorter_than_the_time_step_are_exact():
    """The recursion is exact for the piecewise-linear record at any period, so a record sampled
    at 0.05 s and the same polyline sampled at 0.05 / 25 s must give one response at the coarse
    samples, down to the shortest period allowed (dt / 50). The 20-point quadrature of the step's
    input integrals could not follow their oscillation below dt / 6: the response was 3 % off at
    omega dt = 60 and 14 times at 108 (a coarse record's `spectrum` showed PSa 28.7 m/s2 at 0.029 s
    for a PGA of 1.7). Measured after the fix: 2.4e-12 of the peak at worst; tolerance 1e-9."""
    full = read_record(DATA / "RSN1106_KOBE_KJM000.AT2")
    dt, k = 0.05, 25
    coarse_t = np.arange(0.0, 30.0, dt)
    coarse = np.interp(coarse_t, full.time, full.acc)
    fine = np.interp(np.arange(0.0, coarse_t[-1] + 1e-9, dt / k), coarse_t, coarse)
    for T in np.geomspace(dt / 50, 2.0, 12):
        w = 2 * math.pi / T
        u, v = sdof_response(coarse, dt, w, Z)
        uf, vf = sdof_response(fine, dt / k, w, Z)
        assert np.abs(u - uf[::k]).max() < 1e-9 * np.abs(uf).max(), (T, w * dt)
        assert np.abs(v - vf[::k]).max() < 1e-9 * np.abs(vf).max(), (T, w * dt)
    rs = response_spectrum(Record(dt, coarse), [dt / 50], Z)
    assert rs.psa_m_s2[0] == pytest.approx(np.abs(coarse).max(), rel=1e-3)  # a rigid oscillator follows the ground


def test_free_vibration_after_record_is_included():
    """A 2 s pulse and a 50 s oscillator: the peak comes after the shaking; compare with long zero padding."""
    dt = 0.01
    t = np.arange(201) * dt  # 0 .. 2 s, ends at zero acceleration
    rec = Record(dt, np.sin(np.pi * t / 2.0))
    rs = response_spectrum(rec, [50.0], Z)
    padded = response_spectrum(rec.padded(60.0), [50.0], Z, free_vibration=False)
    assert rs.peak_after_record[0]
    assert rs.sd_m[0] == pytest.approx(padded.sd_m[0], rel=1e-6)
    no_free = response_spectrum(rec, [50.0], Z, free_vibration=False)
    assert no_free.sd_m[0] < 0.2 * rs.sd_m[0]


def test_free_vibration_peak_closed_form():
    w, z = 2.0, 0.05
    tt = np.linspace(0, 20, 200001)
    wd = w * math.sqrt(1 - z * z)
    for y0, dy0 in [(1.0, 0.0), (0.0, 1.0), (0.3, -2.0)]:
        y = np.exp(-z * w * tt) * (y0 * np.cos(wd * tt) + (dy0 + z * w * y0) / wd * np.sin(wd * tt))
        assert free_vibration_peak(y0, dy0, w, z) == pytest.approx(np.abs(y).max(), rel=1e-6)


def test_spectrum_shapes_and_pseudo_values():
    rec = read_record(DATA / "elcentro1940_NS_g.dat", units="g")
    T = np.geomspace(0.02, 200, 50)
    rs = response_spectrum(rec, T, Z)
    w = 2 * np.pi / T
    np.testing.assert_allclose(rs.psa_m_s2, w * w * rs.sd_m)
    np.testing.assert_allclose(rs.psv_m_s, w * rs.sd_m)
    # at very long periods Sd tends to the peak ground displacement scale, PSa -> 0
    assert rs.psa_m_s2[-1] < 0.01 * rs.psa_m_s2.max()
