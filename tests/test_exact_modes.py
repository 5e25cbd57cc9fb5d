"""Exact linear modes (FE) against closed-form solutions, limits and refinement.

Tolerances: the FE solution at the default resolution is converged to better
than 0.05 % in omega (issue 2); closed forms are checked to 0.05 % (first
modes) unless stated.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from reservoir_slosh.geometry import Section
from reservoir_slosh.rom.fem import DEFAULT_RESOLUTION, solve_surface_modes
from reservoir_slosh.rom.modes import natural_modes

G = 9.81


def rectangle_omega(L, h, n):
    """Rectangular tank, linear theory (Lamb 1932, sec. 257): omega^2 = g k tanh(k h), k = n pi / L."""
    k = n * np.pi / L
    return np.sqrt(G * k * np.tanh(k * h))


@pytest.mark.parametrize("L, h", [(0.06, 0.03), (60.0, 30.0), (60.0, 10.0), (1.0, 0.5), (100.0, 2.0), (1.0, 5.0)])
def test_rectangle_all_first_modes(L, h):
    n = 6
    res = natural_modes(Section.trapezoid(L, h, 0.0), "exact", n)
    w = np.array(res.omega_rad_s)
    expect = rectangle_omega(L, h, np.arange(1, n + 1))
    np.testing.assert_allclose(w, expect, rtol=5e-4)
    sym = [m.symmetry for m in res.modes]
    assert sym == ["antisymmetric", "symmetric"] * 3


def test_rectangle_done_when_number():
    # issue 2, done-when: L = 60 m, h = 30 m -> 0.6864 rad/s (Table 4 of Ono et al. 2008: 0.686)
    res = natural_modes(Section.trapezoid(60.0, 30.0, 0.0), "exact", 1)
    assert round(res.omega_rad_s[0], 4) == 0.6864


@pytest.mark.parametrize("L, h", [(60.0, 30.0), (60.0, 10.0), (4.0, 1.0)])
def test_rectangle_wave_height_factor(L, h):
    """Mode 1 shoreline factor of a rectangle is 4 L / pi^2 (docs/theory.md); mode 3 is 4 L / (9 pi^2)."""
    res = natural_modes(Section.trapezoid(L, h, 0.0), "exact", 3)
    m1, m2, m3 = res.modes
    assert m1.wave_height_factor_right_m == pytest.approx(4 * L / math.pi**2, rel=5e-4)
    assert m1.wave_height_factor_left_m == pytest.approx(-4 * L / math.pi**2, rel=5e-4)
    assert m1.participation_m == pytest.approx(4 * L / math.pi**2, rel=5e-4)
    assert m2.participation_m == 0.0
    assert abs(m3.wave_height_factor_right_m) == pytest.approx(4 * L / (9 * math.pi**2), rel=2e-3)


def _v45_roots():
    """Exact modes of a V-shaped channel with walls at 45 deg to the vertical.

    Kirchhoff (1879); Lamb (1932), Hydrodynamics, sec. 258; all modes are known in
    closed form for this semi-angle (McIver & McIver 2009 review it). With depth h:
      antisymmetric, phi = x (z + h):                       omega^2 h / g = 1
      symmetric, phi = cosh kx cos kz' + cos kx cosh kz':  tanh kh = -tan kh, omega^2 h/g = kh tanh kh
      antisymmetric, phi = sinh kx sin kz' + sin kx sinh kz': tanh kh = tan kh, omega^2 h/g = kh coth kh
    """
    sym = [brentq(lambda a: math.tanh(a) + math.tan(a), (j + 0.5) * math.pi + 1e-9, (j + 1) * math.pi - 1e-9) for j in range(2)]
    anti = [brentq(lambda a: math.tanh(a) - math.tan(a), j * math.pi + 1e-3, (j + 0.5) * math.pi - 1e-9) for j in range(1, 3)]
    lam = sorted([1.0] + [a * math.tanh(a) for a in sym] + [a / math.tanh(a) for a in anti])
    return lam


@pytest.mark.parametrize("h", [1.0, 7.0])
def test_v45_exact_solutions(h):
    lam = np.array(_v45_roots())  # omega^2 h / g for the first 5 modes
    assert lam[:3] == pytest.approx([1.0, 2.3236, 3.9297], abs=2e-4)
    res = natural_modes(Section.trapezoid(0.0, h, 45.0), "exact", 5)
    w = np.array(res.omega_rad_s)
    np.testing.assert_allclose(w**2 * h / G, lam, rtol=1e-3)  # 0.05 % in omega
    assert [m.symmetry for m in res.modes] == ["antisymmetric", "symmetric"] * 2 + ["antisymmetric"]


def test_slope_to_zero_limit_gives_rectangle():
    rect = rectangle_omega(20.0, 5.0, 1)
    w = [natural_modes(Section.trapezoid(20.0, 5.0, th), "exact", 1, resolution=16).omega_rad_s[0] for th in (1.0, 0.1, 0.01)]
    errs = [abs(x / rect - 1) for x in w]
    # omega departs linearly in theta (about -0.76 % per degree here): error falls tenfold per decade
    assert errs[0] / errs[1] == pytest.approx(10.0, rel=0.05)
    assert errs[1] / errs[2] == pytest.approx(10.0, rel=0.05)
    assert errs[2] < 1e-4


def test_polygon_equals_trapezoid_and_mirror_invariance():
    t = Section.trapezoid(12.0, 3.0, 30.0, 55.0, freeboard=1.0)
    p = Section.from_profile(t.bed[:, 0], t.bed[:, 1] + 5.0, water_level=5.0)
    m = Section.trapezoid(12.0, 3.0, 55.0, 30.0)
    wt = natural_modes(t, "exact", 3).omega_rad_s
    wp = natural_modes(p, "exact", 3).omega_rad_s
    wm = natural_modes(m, "exact", 3).omega_rad_s
    np.testing.assert_allclose(wp, wt, rtol=2e-4)
    np.testing.assert_allclose(wm, wt, rtol=2e-4)
    # mirrored section: shoreline factors swap sides
    ft = natural_modes(t, "exact", 1).modes[0]
    fm = natural_modes(m, "exact", 1).modes[0]
    assert abs(ft.wave_height_factor_right_m) == pytest.approx(abs(fm.wave_height_factor_left_m), rel=2e-3)


def test_scale_invariance():
    """omega^2 scales as 1/length for geometrically similar sections."""
    a = natural_modes(Section.trapezoid(6.0, 2.0, 35.0), "exact", 3).omega_rad_s
    b = natural_modes(Section.trapezoid(600.0, 200.0, 35.0), "exact", 3).omega_rad_s
    np.testing.assert_allclose(np.array(a) ** 2 / 100.0, np.array(b) ** 2, rtol=1e-5)  # Triangle meshes differ in round-off


@pytest.mark.parametrize(
    "L, h, theta",
    [
        (60.0, 10.0, 40.0),
        (0.0, 1.0, 80.0),
        (0.0, 1.0, 5.0),
        (60.0, 30.0, 60.0),
        (200.0, 1.0, 80.0),
        (10.0, 1.0, 70.0),
        (1998.0, 2.0, 0.7),
    ],
)
def test_convergence_under_refinement(L, h, theta):
    """Convergence study: the error vs a fine mesh (resolution 24) does not grow with refinement,
    and the default resolution is within 0.05 % for modes 1-3 (issue 2 target).
    (Where the along-surface rule sets the mesh, coarse resolutions give the same mesh.)"""
    s = Section.trapezoid(L, h, theta)
    ref = np.sqrt(G * solve_surface_modes(s, 3, 24).lam)
    errs = []
    for r in (2, DEFAULT_RESOLUTION, 12):
        w = np.sqrt(G * solve_surface_modes(s, 3, r).lam)
        errs.append(np.abs(w / ref - 1))
    assert errs[1][0] <= errs[0][0] * (1 + 1e-6) + 1e-12
    assert errs[2][0] <= errs[1][0] * (1 + 1e-6) + 1e-12
    assert np.all(errs[1] < 5e-4), errs[1]  # default resolution


def test_modal_elevation_matches_the_closed_form_surge_response_of_a_rectangle():
    """rom.response.modal_elevation (the probe comparisons of validation.experiments) against the
    closed form for a rectangular tank under surge x = A cos(w t) from rest (Faltinsen et al. 2000's
    set-up, L = 1.73 m, h = 0.6 m, A = 32 mm, T = 1.3 s), 0.05 m from the wall: each antisymmetric
    mode n is an undamped oscillator b_n'' + w_n^2 b_n = -a(t) k_n tanh(k_n h) c_n with
    c_n = -4 L / (n pi)^2 the cosine coefficients of x - L/2 (the quasi-static limit is the tilted
    surface -a (x - L/2) / g), elevation sum b_n cos(k_n x). The 7 FE modes (4 antisymmetric) against
    the same 4 odd terms: within 0.1 mm of a 158 mm peak (measured 0.03 mm; the terms beyond n = 7
    add 1.5 mm at this probe, validation.experiments takes 14 modes); at the shoreline the modal
    elevation is modal_time_history's."""
    from reservoir_slosh.rom.response import modal_elevation, modal_time_history

    L, h, A, T, xw = 1.73, 0.6, 0.032, 1.3, 0.05
    s = 2 * math.pi / T
    dt = T / 400
    t = np.arange(0.0, 10.0, dt)
    acc = -A * s * s * np.cos(s * t)
    exact = np.zeros_like(t)
    for n in (1, 3, 5, 7):
        k = n * math.pi / L
        wn2 = G * k * math.tanh(k * h)
        F0 = A * s * s * k * math.tanh(k * h) * (-4 * L / (n * math.pi) ** 2)
        exact += F0 / (wn2 - s * s) * (np.cos(s * t) - np.cos(math.sqrt(wn2) * t)) * math.cos(k * xw)
    sec = Section.trapezoid(L, h, 0.0)
    modes = natural_modes(sec, "exact", 7)
    eta = modal_elevation(modes, acc, dt, [sec.x_left + xw, sec.x_left, sec.x_right], damping=0.0)
    assert np.abs(exact).max() == pytest.approx(0.158, abs=0.002)
    assert np.abs(eta[:, 0] - exact).max() < 1e-4
    th = modal_time_history(modes, acc, dt, damping=0.0)
    assert np.allclose(eta[:, 1], th.eta_left_m, rtol=0, atol=1e-12) and np.allclose(eta[:, 2], th.eta_right_m, rtol=0, atol=1e-12)


def test_a_dense_survey_meshed_through_a_few_points_gives_the_modes_of_the_full_mesh(monkeypatch):
    """A bowl surveyed every 2.5 cm with 2 cm of survey noise (4,000 points): the mesh goes through
    the vertices Ramer-Douglas-Peucker keeps at 0.005 element sizes instead of all of them.
    Reference: the same solve through every point (BED_TOLERANCE_ELEMENTS = 0; 20-40x the nodes).
    Measured: omega_1-3 within 0.0001 / 0.0012 / 0.0051 % (the FE's own convergence is 0.05 %);
    tolerance 0.01 %, twice the largest."""
    from reservoir_slosh.rom import fem

    x = np.linspace(-50, 50, 4000)
    z = 4 * (x / 45) ** 2 - 4 + 0.02 * np.sin(3.1 * x)
    s = Section.from_profile(x, z, water_level=0.0)
    fast = solve_surface_modes(s, 3)
    assert fast.bed_points_meshed < fast.bed_points / 10
    assert 0 < fast.bed_deviation_m < 0.01  # the dropped points lie within 1 cm of the meshed bed (depth 4 m)
    monkeypatch.setattr(fem, "BED_TOLERANCE_ELEMENTS", 0.0)
    full = solve_surface_modes(s, 3)
    assert full.bed_points_meshed == full.bed_points and full.n_nodes > 10 * fast.n_nodes
    np.testing.assert_allclose(np.sqrt(fast.lam), np.sqrt(full.lam), rtol=1e-4)


# ---------------------------------------------------------------------- the long-wave limit (rom.longwave)
def test_long_wave_limit_on_a_flat_bed_is_potential_theory_to_its_own_error():
    """A rectangle 3000 depths wide: omega_n within (k h)^2 / 6 (x 1.2, the quadrature's margin) of
    omega^2 = g k tanh(k h) (measured at 2000 depths: 4.1e-7, 1.6e-6, 3.7e-6 for n = 1-3, the bound 4.1e-7 n^2),
    and the participation of mode 1 the rectangle's 8 W / (2 pi^2) to 1e-9 (measured 5e-12)."""
    from reservoir_slosh.rom import longwave

    W, h = 3000.0, 1.0
    s = Section.trapezoid(W, h, 0.0, 0.0)
    assert longwave.applies(s)
    r = natural_modes(s, "exact", 3, G)
    assert "long-wave" in r.info["model"]
    for m in r.modes:
        k = m.number * math.pi / W
        exact = math.sqrt(G * k * math.tanh(k * h))
        assert abs(m.omega_rad_s / exact - 1) <= 1.2 * (k * h) ** 2 / 6 + 1e-9
    assert r.modes[0].participation_m == pytest.approx(8 * W / (2 * math.pi**2), rel=1e-9)


@pytest.mark.parametrize("theta", [63.43, 80.0])
def test_long_wave_limit_agrees_with_the_2d_elements_where_both_run(theta):
    """A trapezoid 2000 m x 1 m with 1:2 (and 80 deg) banks, just past the switch: the long-wave
    modes against the 2D finite elements forced on the same section. Measured: omega 2.7e-7 /
    2.5e-7 (mode 1), 7.1e-6 / 7.7e-6 (mode 3, the FE's own discretisation); F 2.6e-6 / 2.1e-5
    (mode 1), 2.6e-6 / 1.7e-4 (mode 3). Tolerances: 2.5x the larger."""
    from reservoir_slosh.rom import longwave

    s = Section.trapezoid(2000.0, 1.0, theta, theta)
    lw = natural_modes(s, "exact", 3, G)
    assert "long-wave" in lw.info["model"]
    old = longwave.ASPECT
    try:
        longwave.ASPECT = 1e12
        fe = natural_modes(s, "exact", 3, G)
    finally:
        longwave.ASPECT = old
    assert "model" not in fe.info
    for a, b, tw, tf in zip(lw.modes[::2], fe.modes[::2], (7e-7, 2e-5), (5.3e-5, 4.2e-4)):
        assert abs(a.omega_rad_s / b.omega_rad_s - 1) < tw
        assert abs(a.wave_height_factor_right_m / b.wave_height_factor_right_m - 1) < tf


def test_a_pond_thousands_of_depths_wide_is_solved_not_refused():
    """100 km x 0.5 m was refused by the 2D cost guard (20.6 GB) and 40 m x 1 mm cost 72 s; the
    long-wave model answers both, with the cost estimate of the 1D problem."""
    from reservoir_slosh.rom.fem import estimate_cost

    for L, h in ((1e5, 0.5), (40.0, 1e-3)):
        s = Section.trapezoid(L, h, 0.0, 0.0)
        est = estimate_cost(s, 3)
        assert est.memory_gb < 0.01 and est.time_s < 1.0
        r = natural_modes(s, "exact", 3, G)
        k = math.pi / L
        assert r.modes[0].omega_rad_s == pytest.approx(math.sqrt(G * k * math.tanh(k * h)), rel=1e-6)
