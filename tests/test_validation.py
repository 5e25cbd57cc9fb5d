"""Issue 7: the failure regions become warnings (each put in its region here), the failure maps,
and the validation suite itself (`reservoir-slosh validate --quick`, slow)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from reservoir_slosh import api
from reservoir_slosh.cli.main import app
from reservoir_slosh.errors import SolverError
from reservoir_slosh.geometry import Section
from reservoir_slosh.rom.modes import natural_modes
from reservoir_slosh.sph import solver
from reservoir_slosh.sph.settings import settings_warnings
from reservoir_slosh.validation import maps


# ------------------------------------------------------------------ equivalent-tank formula
def test_formula_warnings_follow_the_error_map():
    """Map (docs/validation.md): the formula's omega_1 error grows past 5 % for deep, steep sections.
    A 2 x 10 m section at 30 deg (formula +11.7 %) gets the severe warning; the 60 x 30 m at 20 deg
    (formula +3.2 %) the 2 % one; the wide tameike (+0.7 %) none."""
    severe = natural_modes(Section.trapezoid(2.0, 10.0, 30.0), "exact", 1)
    assert severe.formula_error_pct[0] > 5 and "outside the region where the formula can be trusted" in severe.warnings[0]
    mild = natural_modes(Section.trapezoid(60.0, 30.0, 20.0), "exact", 1)
    assert 2 < mild.formula_error_pct[0] < 5 and "> 2 %" in mild.warnings[0]
    assert natural_modes(Section.trapezoid(60.0, 4.0, 68.2), "exact", 1).warnings == ()


def test_equivalent_error_map_matches_the_exact_solver():
    """The map comes from the shipped exact table; spot-check it against the FE solver (0.05 %)."""
    m = maps.equivalent_error_map(thetas=[0.0, 30.0, 60.0], l_over_h=[0.2, 2.0, 20.0])
    E = np.array(m["error_pct"])
    for i, th in enumerate((0.0, 30.0, 60.0)):
        for j, lh in enumerate((0.2, 2.0, 20.0)):
            ex = natural_modes(Section.trapezoid(lh, 1.0, th), "exact", 1).formula_error_pct[0]
            assert E[i, j] == pytest.approx(ex, abs=0.05)
    assert abs(E[0]).max() < 0.01  # rectangle: the formula is exact


# ------------------------------------------------------------------ SPH settings
def test_sph_settings_in_failure_regions_warn():
    assert any("stability limit" in w for w in settings_warnings(solver.Settings(cfl=1.5), 0.5))
    assert any("compresses the water" in w for w in settings_warnings(solver.Settings(c0=5.0), 0.5))
    assert any("damps the sloshing" in w for w in settings_warnings(solver.Settings(alpha=0.2), 0.5))
    assert any("delta_surface is off" in w for w in settings_warnings(solver.Settings(delta_surface=False), 0.5))
    assert settings_warnings(solver.Settings(), 0.5) == []


def test_a_blow_up_in_the_warned_region_names_the_warning(tmp_path):
    scene = {"section": {"bottom_width": 1.0, "depth": 0.5, "slope": 0.0, "freeboard": 0.3}, "resolution": {"particles_per_depth": 6},
             "excitation": {"type": "free_decay", "amplitude_m": 0.01, "duration_s": 1.0}, "settings": {"cfl": 2.5}}  # fmt: skip
    from reservoir_slosh import config

    sc = config.validate(scene, config.SCENE)
    with pytest.raises(SolverError) as e:
        api.simulate(sc)
    assert "blow-up" in str(e.value) and "stability limit" in str(e.value)


def test_tier2_plan_carries_the_settings_warnings(tmp_path):
    import yaml

    from reservoir_slosh import config

    t = np.arange(0, 2.0, 0.01)
    np.savetxt(tmp_path / "r.txt", np.column_stack([t, 0.1 * np.sin(5 * t)]))
    cfg = {"reservoir": {"bottom_width": 1.0, "depth": 0.5, "slope": 0.0, "freeboard": 0.3},
           "ground_motion": {"record": {"file": "r.txt", "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}},
           "tier2": {"cfl": 1.5, "alpha": 0.3}}  # fmt: skip
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    c, base = config.load(tmp_path / "c.yaml")
    plan = api.plan_tier2(c, api.assess(c, base))
    assert any("stability limit" in w for w in plan.warnings) and any("damps the sloshing" in w for w in plan.warnings)


# ------------------------------------------------------------------ nonlinearity
def test_tier1_warns_where_linear_theory_stops_being_safe():
    """Where linear Tier 1 stops being safe: at resonance the SPH crest runs 10-20 % above linear once
    H/h passes about 0.1 (docs/tier2.md, 5 mm resonance run); off resonance (0.9 T_1, the map in
    docs/validation.md) SPH stays 5-13 % below linear up to H/h = 0.48. Tier 1 flags H/h > 0.1."""
    from reservoir_slosh.rom.response import nonlinearity

    assert nonlinearity(0.2, 1.0, 20.0).steep and not nonlinearity(0.05, 1.0, 2.0).steep


# ------------------------------------------------------------------ the paper's numbers against their source
def test_the_papers_constants_agree_with_the_physics_they_state():
    """The values transcribed from Ono, Ogata & Scawthorn (2008), checked against what the paper
    says they are, independently of the transcription: Table 4's theory column is the rectangle's
    omega_1 = sqrt(g k tanh(k h)), k = pi / L (to the paper's 3 digits); Cases 1-2's particle counts
    (531 and 2,127) are the wet area of the 0.06 x 0.03 m, 20-degree tank over dx^2 (2 mm, 1 mm),
    rounded down; Table 2's times T = t sqrt(g / H0) increase with its surge front and fall with
    its wall height, as a dam break must."""
    from reservoir_slosh.validation import cases as C

    for row in C.TABLE4:
        k = math.pi / row["L"]
        w = math.sqrt(9.81 * k * math.tanh(k * row["h"]))
        assert row["theory"] == pytest.approx(w, abs=0.6 * 10 ** (math.floor(math.log10(w)) - 2))  # 3 significant digits
    area = Section.trapezoid(0.06, 0.03, 20.0).area
    assert [math.floor(area / 0.002**2), math.floor(area / 0.001**2)] == [531, 2127]
    T, sf, ht = C.TABLE2["T"], C.TABLE2["SF_exp"], C.TABLE2["HT_exp"]
    assert np.all(np.diff(T) > 0) and np.all(np.diff(sf) > 0) and np.all(np.diff(ht) < 0) and sf[0] > 1.0 and ht[0] < 1.0


# ------------------------------------------------------------------ the validations, each called directly at the quick report's resolutions
# (validation.suite.QUICK); tolerances: the measured value (stated) and a margin, so that a result 1.5x worse fails
from reservoir_slosh.validation import cases as C  # noqa: E402
from reservoir_slosh.validation import experiments as E  # noqa: E402
from reservoir_slosh.validation.suite import QUICK  # noqa: E402


@pytest.mark.slow
def test_hydrostatic_cases_1_and_2_of_the_paper():
    """Ono et al. (2008) Cases 1-2 (sloping tank at rest) with the paper's particle counts (531 /
    2,127 in the paper; the area fill gives one more): the wall pressure within 2.5 % of rho g h
    (measured 1.10 % and 1.77 %)."""
    h = [C.hydrostatic(1), C.hydrostatic(2)]
    assert [x["fluid_particles"] for x in h] == [532, 2128]
    assert all(x["max_error_pct_of_rho_g_h"] < 2.5 for x in h), [x["max_error_pct_of_rho_g_h"] for x in h]


@pytest.mark.slow
def test_dam_break_against_the_papers_table_2():
    """Table 2 of the paper (the dam break's surge front SF and column height HT at T = 0.71, 1.39,
    2.10) at 25 per height: the front within 17 % (measured +10.7 / +8.5 / +13.3 %), the height
    within 6 % (measured -0.2 / -3.9 / -4.1 %)."""
    t2 = C.table2(QUICK["table2_ppd"])["table"]
    assert len(t2["SF"]) == 3 and max(abs(e) for e in t2["SF_error_pct"]) < 17, t2["SF_error_pct"]
    assert max(abs(e) for e in t2["HT_error_pct"]) < 6, t2["HT_error_pct"]


@pytest.mark.slow
def test_table_4_tanks_free_decay_and_sine_sweep():
    """Table 4's two rectangular tanks at 10 per depth, default scheme: omega_1 by free decay within
    1 % of theory (measured -0.69 %) and by the sine sweep's resonance within 0.15 % (measured
    +0.038 % on both tanks on 2026-12-25, which scale into each other exactly, and +0.09 % at Tier
    2's CFL 0.5, benchmarks/cfl_accuracy.py; -0.43 % with the engine of 2026-12-17, which this
    bound fails: the tolerance is today's value plus about 0.1 point)."""
    t4 = C.table4(QUICK["table4_ppd"], sweep=True)
    assert len(t4) == 2
    for x in t4:
        assert abs(x["free_decay"]["error_pct"]) < 1.0 and abs(x["sine_sweep"]["error_pct"]) < 0.15, x


@pytest.mark.slow
def test_table_5_sloping_tanks_against_the_exact_modes():
    """All 21 sloping tanks of Table 5 (L = 60 m, 0-60 deg, h = 10-30 m) at 10 per depth: omega_1
    within 2.2 % of the exact modes (measured max 1.47 %), mean |error| under 1 % (measured 0.68
    %) and below the paper's own SPH (mean 2.2 %, up to 6.2 %). Three members whose particles
    differ by 1e-9 spacings (benchmarks/cfl_accuracy.py, docs/cfl_accuracy.json): max 1.47 % in
    each, mean 0.68-0.73 %. (At Tier 2's CFL 0.5 the mean is 0.91-0.94 % and the max 1.96-2.72 %:
    this test keeps the engine's 0.25, whose tolerances it was set with; docs/sph.md, "The time step".)"""
    t5 = C.table5(QUICK["table5_ppd"])
    assert len(t5) == 21 and not any(x["failed"] for x in t5)
    errs = [abs(x["sph_error_pct"]) for x in t5]
    assert max(errs) < 2.2 and np.mean(errs) < 1.0, (max(errs), np.mean(errs))
    assert np.mean(errs) < np.mean([abs(x["paper_sph_error_pct"]) for x in t5])


def test_the_stability_map_is_stable_to_cfl_1_and_fails_beyond():
    """The CFL axis of the stability map (rectangle, 10 per depth, 1 s): stable up to 1.0, the limit
    the settings warn above, and a blow-up at 2.0 (measured)."""
    stab = maps.stability_map(c0_factors=(), alphas=())
    assert all(x["stable"] for x in stab["cfl"] if x["value"] <= 1.0)
    assert not next(x for x in stab["cfl"] if x["value"] == 2.0)["stable"]


@pytest.mark.slow
def test_dam_break_impact_on_the_far_wall_matches_lobovsky():
    """Lobovsky et al. (2014) dam break (H = 300 mm, column 600 mm, tank 1610 mm), 20 particles per
    height: the front reaches the downstream wall's bottom sensor (3 mm) when the experiment's does,
    within 0.04 in T = t sqrt(g / H) (measured +0.019; the digitisation is good to about 0.01): the
    front that leads Martin & Moyce (1952) and Koshizuka & Oka (1996) by 6-20 % arrives on time in
    this modern experiment (docs/sph.md, "Violent flow"). Data: Lobovsky et al. Figs., digitised in
    pypr/pysph (BSD-3), reservoir_slosh/validation/data."""
    lo = E.lobovsky(QUICK["lobovsky_ppd"])
    s1 = lo["sensors"]["sensor1"]
    assert s1["exp"]["impact_T"] == pytest.approx(2.42, abs=0.01)  # the data file is the one described
    assert abs(s1["impact_T_error"]) < 0.04
    # every sensor is wet after the impact: a pressure rise, not a dry probe (measured 0.88, 0.77, 0.40)
    assert all(r["sph"]["quasi_static_P"] > 0.2 for r in lo["sensors"].values())


@pytest.mark.slow
def test_surge_forced_tank_follows_faltinsen_better_than_linear_theory():
    """Faltinsen et al. (2000) Fig. 7 (tank 1.73 m, h = 0.6 m, surge A = 32 mm, T = 1.3 s from rest;
    the forced and free responses beat), elevation 0.05 m from the wall at 24 particles per depth,
    against the measurement and against linear potential theory under the same motion (Tier 1's
    modes): at least 10 zero crossings and 10 extrema compared; the mean phase error within 12 deg
    and its mean |.| within 23 deg (measured -6.3 and 13.0 deg; linear -9.3 and 15.4); and the SPH
    nearer the experiment than linear theory, in the extrema (mean 16.3 % of the largest measured
    elevation, linear 18.8 %) and in the rms (16.2 %, linear 18.5 %): the nonlinear model is
    required to beat the linear one on this nonlinear experiment. No particle in the wall.

    And against an independent fully nonlinear potential-flow solution under the same motion
    (benchmarks/reference/nonlinear_potential_tank.py at 240 x 48 cells, converged to 1 mm;
    docs/faltinsen_peer.json, docs/sph.md): its crests near 1.08, 2.57, 4.04, 7.72 and 9.15 s and the
    trough near 3.27 s, 88.7 / 204.2 / 140.2 / 157.3 / 163.0 / -116.6 mm, where the experiment has 75 /
    142 / 109 / 125 / 141 / -92 and linear theory 81 / 158 / 125 / 127 / 140 / -142. Measured at 24
    per depth, 8 runs whose initial particles differ by 1e-9 spacings (benchmarks/faltinsen_peer.py):
    crests 1 and 2 and the trough -2.5 / +0.4 / +1.8 % in every run, crest 3 -5.2 to -4.6 %; crests
    4 and 5, after the chaotic particle flow has amplified round-off for 7-9 s, -6.3 to -2.6 % and
    -2.8 to +2.5 % (means -4.1, -0.1 %; a run compiled afresh and one read from numba's cache differ
    there). Tolerances: 6 % on crests 1 and 3 and the trough (crest 3's worst plus 0.8 points), 8 %
    on crests 4 and 5 (the ensemble's worst plus 1.7 points), 2 % on the first beat's crest (linear theory is 23 % low there, PySPH's own
    example 26 %): the engine reproduces the nonlinear physics that makes the first beat exceed the
    experiment's. (At 20 per depth crests 1 and 3 read 25 % and 23 % low: 24 is the coarsest
    resolution asserted.)"""
    f = E.faltinsen(QUICK["faltinsen_ppd"])
    t, eta = np.asarray(f["t_s"]), np.asarray(f["eta_m"])
    ref = {1.08: 0.0887, 2.57: 0.2042, 4.04: 0.1402, 7.72: 0.1573, 9.15: 0.1630, 3.27: -0.1166}
    got = {tc: (eta[np.abs(t - tc) <= 0.25].min() if r < 0 else eta[np.abs(t - tc) <= 0.25].max()) for tc, r in ref.items()}
    err = {tc: got[tc] / r - 1 for tc, r in ref.items()}
    late = (7.72, 9.15)  # crests 4 and 5: one draw of the ensemble's spread
    assert all(abs(e) < (0.08 if tc in late else 0.06) for tc, e in err.items()) and abs(err[2.57]) < 0.02, err
    s, lin = f["summary"], f["linear_summary"]
    assert s["crossings"] >= 10 and s["extrema"] >= 10
    assert abs(s["mean_phase_deg"]) < 12 and s["mean_abs_phase_deg"] < 23
    assert s["mean_abs_error_pct_of_max"] < lin["mean_abs_error_pct_of_max"], (s, lin)
    assert f["rms_error_pct_of_max"] < f["linear_rms_error_pct_of_max"], (f["rms_error_pct_of_max"], f["linear_rms_error_pct_of_max"])
    assert f["wall"]["min_bed_distance_m"] > 0


def test_a_started_cosine_motion_has_the_acceleration_of_its_displacement():
    """``motion.synthetic.started_cosine_acceleration`` (the start-ups of Faltinsen's motion in
    benchmarks/faltinsen_peer.py): without a start-up it is the harmonic ``A cos(w t)`` within
    1e-11 of A w^2 (its phase summed rather than multiplied); with an amplitude ramp and a settling period, at 200 random times away from the
    ramp's and the settling's ends, it is the second central difference (step 1e-4 s) of the
    displacement ``A r(t) cos(theta(t))`` written independently (theta by quadrature of
    ``w / (1 + dT f)``) within 1e-6 of A w^2 (measured 6e-8); the ramped motion starts at rest at x = 0."""
    from scipy.integrate import quad

    from reservoir_slosh.motion.synthetic import harmonic_acceleration, started_cosine_acceleration

    A, T, dt = 0.032, 1.3, 1.3 / 400
    w = 2 * math.pi / T
    _, plain = started_cosine_acceleration(A, T, 9.9, dt)
    assert np.abs(plain - harmonic_acceleration(A, T, 9.9, dt, 0.5 * math.pi)[1]).max() < 1e-11 * A * w * w
    ramp, dT, settle = 0.65, 0.1, 2.6
    t, a = started_cosine_acceleration(A, T, 9.9, 1e-5, ramp_s=ramp, period_change=dT, settle_s=settle)

    def x(tt):
        f = lambda u: 0.5 * (1 + math.cos(math.pi * u / settle)) if u < settle else 0.0  # noqa: E731
        theta = quad(lambda u: w / (1 + dT * f(u)), 0.0, tt, points=[settle] if tt > settle else None, limit=200)[0]
        r = 0.5 * (1 - math.cos(math.pi * tt / ramp)) if tt < ramp else 1.0
        return A * r * math.cos(theta)

    h = 1e-4
    times = np.random.default_rng(3).uniform(2 * h, 9.0, 200)
    times = times[(np.abs(times - ramp) > 3 * h) & (np.abs(times - settle) > 3 * h)]
    fd = np.array([(x(tt + h) - 2 * x(tt) + x(tt - h)) / h**2 for tt in times])
    assert np.abs(np.interp(times, t, a) - fd).max() < 1e-6 * A * w * w
    assert x(0.0) == 0.0 and abs(a[0]) < 0.5 * A * (math.pi / ramp) ** 2 + 1e-12  # starts from x = 0 at rest: r'' (0) = pi^2 / (2 ramp^2)


@pytest.mark.slow
def test_shallow_water_bores_arrive_with_bouscasse():
    """Bouscasse et al. (2013) Series 5 (h / L = 0.03, sway A = 70 mm at 1.231 w_1: a bore runs to and
    fro), 6 particles per depth: over the measured window t/T = 8.5-11 the three bores reach the
    probe 0.05 m from the wall on time and their crests are close to the measured ones, with the
    tolerances set from an ensemble, since this flow is chaotic: five members (the lattice as built,
    and four with the fluid displaced by 1e-9 dx, experiments.forced_tank(seed=1-4); 2026-12-24)
    gave arrival phases of -0.6..+1.5, +2.8..+7.2 and +9.5..+15.0 deg (each member's mean |phase|
    4.8-6.5 deg) and crests 11.3-17.8, 18.6-26.0 and 17.4-22.8 % of the largest measured elevation
    low (each member's mean 15.8-21.4 %). One draw of the second crest (26.0 %) lay outside the 25 %
    this test asked of every crest before, which any change of the engine's round-off (another
    CPU's compile) can draw. Tolerances, the worst member plus a margin: each phase within 18 deg
    and their mean within 8; each crest within 30 % and their mean within 25 %. (1-13 % low at 10
    per depth, docs/sph.md.)"""
    b = E.bouscasse(QUICK["bouscasse_ppd"])
    arrivals = [abs(x["phase_error_deg"]) for x in b["extrema"] if x["kind"] == "up-crossing"]
    crests = [abs(x["error_m"]) / b["max_exp_m"] for x in b["extrema"] if x["kind"] == "crest"]
    assert len(arrivals) == 3 and max(arrivals) < 18 and np.mean(arrivals) < 8, arrivals
    assert len(crests) == 3 and max(crests) < 0.30 and np.mean(crests) < 0.25, crests


def test_validate_writes_the_report_of_a_suite_run(tmp_path, monkeypatch):
    """`reservoir-slosh validate --quick`: the report (validation.md, validation.json, the figures)
    and the terminal summary, drawn from a suite's results (the stored quick report's, as the
    suite returns them: the computations are the tests above)."""
    import reservoir_slosh.validation.suite as suite
    from pathlib import Path

    stored = json.loads((Path(__file__).resolve().parent.parent / "docs" / "validation.json").read_text(encoding="utf-8"))
    for h in stored["hydrostatic"]:  # the per-particle scatter is drawn, not stored: a hydrostatic column stands in
        h["scatter_depth_m"] = np.linspace(0.0, 0.03, 50).tolist()
        h["scatter_pressure_pa"] = (1000 * 9.81 * np.linspace(0.0, 0.03, 50)).tolist()
    monkeypatch.setattr(suite, "run", lambda quick=True, progress=None: stored)
    out = tmp_path / "val"
    r = CliRunner().invoke(app, ["validate", "--quick", "--out", str(out)])
    assert r.exit_code == 0, r.output
    md = (out / "validation.md").read_text()
    assert "Table 2" in md and "Table 4" in md and "Table 5" in md and "Lobovsky" in md
    for f in ("hydrostatic", "dam_break", "table5", "speed_accuracy_frequency", "speed_accuracy_wave_height", "speed_accuracy_long_wave",
              "equivalent_error_map", "nonlinearity", "experiments"):  # fmt: skip
        assert (out / "figures" / f"validation_{f}.png").is_file(), f
    assert "Table 5 (21 of 21 tanks ran)" in r.output and json.loads((out / "validation.json").read_text())["mode"] == stored["mode"]


def test_the_speed_accuracy_chart_draws_one_case_one_line_per_method_and_the_pareto_front(tmp_path, monkeypatch):
    """render.speed_accuracy: the Pareto front is the points no other beats on both time and
    error, in order of time; a chart draws only its case (the sine sweep and a failed run are left
    out) as one line per family over its resolutions."""
    import matplotlib.axes
    from reservoir_slosh.render.speed_accuracy import chart, pareto

    assert pareto([(1.0, 10.0), (2.0, 5.0), (3.0, 7.0), (4.0, 1.0), (0.5, 20.0)]) == [4, 0, 1, 3]
    rows = [{"family": "exact FE", "resolution": f"resolution {r}", "case": "modes", "wall_time_s": 0.001 * r, "omega_error_pct": 0.01 / r} for r in (2, 3)]
    rows += [{"family": "SPH default", "resolution": f"{p}/depth", "case": "free decay", "wall_time_s": p / 5, "omega_error_pct": 10 / p} for p in (6, 10)]
    rows += [{"family": "SPH default", "resolution": "10/depth", "case": "sine sweep", "wall_time_s": 40.0, "omega_error_pct": 2.0},
             {"family": "SPH default", "resolution": "24/depth", "case": "free decay", "wall_time_s": None, "omega_error_pct": None, "failed": "blow-up"}]  # fmt: skip
    drawn = []
    real = matplotlib.axes.Axes.loglog
    monkeypatch.setattr(matplotlib.axes.Axes, "loglog", lambda self, x, y, *a, **k: drawn.append((k["label"], list(x))) or real(self, x, y, *a, **k))  # fmt: skip
    assert chart(rows, "omega_error_pct", "error [%]", "t", tmp_path / "c.png", ("modes", "free decay")).is_file()
    assert drawn == [("exact FE", [0.002, 0.003]), ("SPH default", [1.2, 2.0])]


def test_a_blow_up_in_the_speed_accuracy_runs_is_reported_not_hidden(monkeypatch):
    """Before the watertight bed, the full report's 24-per-depth free decay of the 40-degree tank
    leaked a particle through the bank (measured: t = 2.03 s); a run that fails is reported as
    failed in the table and the gaps, and the report still completes. (The SPH runs are replaced by stand-ins here: the wiring is tested.)"""
    from reservoir_slosh.validation import cases as C
    from reservoir_slosh.render import validation as report

    def fake_decay(sec, ppd, periods=4, settings=None, **kw):
        if ppd == 24:
            raise SolverError("SPH blow-up at t = 2.029 s: particles left the domain (through a wall)")
        return {"wall_time_s": 1.0, "omega_rad_s": 4.0, "damping_ratio": 0.001}

    monkeypatch.setattr(C, "free_decay", fake_decay)
    monkeypatch.setattr(C, "sine_sweep", lambda sec, ppd: {"wall_time_s": 2.0, "omega_rad_s": 4.0})
    sa = maps.speed_accuracy((10, 24))
    failed = [r for r in sa["rows"] if r.get("failed")]
    assert len(failed) == 1 and "24/depth" in failed[0]["method"] and "t = 2.029 s" in failed[0]["failed"]
    r = {"hydrostatic": [{"max_error_pct_of_rho_g_h": 1.0}], "table2": {"table": {"SF_error_pct": [1.0]}}, "martin_moyce": {"series": {}},
         "table4": [], "table5": [{"sph_error_pct": 1.0, "paper_sph_error_pct": 2.0}], "speed_accuracy_frequency": sa}  # fmt: skip
    gaps = "\n".join(report._gaps(r))
    assert "Speed-accuracy tank (40 deg): SPH default, free decay, 24/depth blew up (SPH blow-up at t = 2.029 s" in gaps
