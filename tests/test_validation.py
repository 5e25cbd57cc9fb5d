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


# ------------------------------------------------------------------ the suite itself
@pytest.fixture(scope="module")
def quick_validation(tmp_path_factory):
    """`reservoir-slosh validate --quick` once for the tests below: (folder, results, report text)."""
    out = tmp_path_factory.mktemp("val") / "val"
    r = CliRunner().invoke(app, ["validate", "--quick", "--out", str(out)])
    assert r.exit_code == 0, r.output
    return out, json.loads((out / "validation.json").read_text()), (out / "validation.md").read_text()


@pytest.mark.slow
def test_validate_quick_reproduces_the_four_paper_validations(quick_validation):
    out, v, md = quick_validation
    # 1. hydrostatic Cases 1-2 with the paper's particle counts (531 / 2,127 in the paper; the area fill gives one more)
    assert [h["fluid_particles"] for h in v["hydrostatic"]] == [532, 2128]
    assert all(h["max_error_pct_of_rho_g_h"] < 15 for h in v["hydrostatic"])  # measured: see the report
    # 2. dam break vs Table 2 (front within 20 %, height within 10 %: measured +8..+13 %, -4..+1 % at 25 per height)
    t2 = v["table2"]["table"]
    assert len(t2["SF"]) == 3 and max(abs(e) for e in t2["SF_error_pct"]) < 20
    assert max(abs(e) for e in t2["HT_error_pct"]) < 10
    # 3. Table 4 tanks, free decay and sine sweep (default scheme within 2 % of theory)
    t4 = [x for x in v["table4"] if x["scheme"] == "default"]
    assert len(t4) == 2
    assert all(abs(x["free_decay"]["error_pct"]) < 2 and abs(x["sine_sweep"]["error_pct"]) < 2 for x in t4)
    # 4. all 21 Table 5 tanks at 10 per depth: ours within 2.5 % of exact, mean |error| under 1 %
    # (measured max 1.47 %, mean 0.68 %; the paper's SPH is off by up to 6.2 %, mean 2.2 %). At 8 per
    # depth, the quick resolution before the watertight bed, one tank (30 deg, h = 30 m) fits at
    # -7.4 % (the 2 % wave is 0.16 dx there; mean 1.60 %, docs/sph.md)
    assert len(v["table5"]) == 21 and not any(x["failed"] for x in v["table5"])
    errs = [abs(x["sph_error_pct"]) for x in v["table5"]]
    assert max(errs) < 2.5 and np.mean(errs) < 1.0
    assert np.mean(errs) < np.mean([abs(x["paper_sph_error_pct"]) for x in v["table5"]])
    # speed-accuracy, maps, figures
    assert len(v["speed_accuracy_frequency"]["rows"]) >= 7
    for f in ("hydrostatic", "dam_break", "table5", "speed_accuracy_frequency", "speed_accuracy_wave_height", "equivalent_error_map", "nonlinearity"):
        assert (out / "figures" / f"validation_{f}.png").is_file()
    assert "Table 2" in md and "Table 4" in md and "Table 5" in md
    stab = v["stability_map"]
    assert any(not x["stable"] for x in stab["cfl"]) and all(x["stable"] for x in stab["cfl"] if x["value"] <= 1.0)
    assert math.isfinite(v["wall_time_s"])


@pytest.mark.slow
def test_dam_break_impact_on_the_far_wall_matches_lobovsky(quick_validation):
    """Lobovsky et al. (2014) dam break (H = 300 mm, column 600 mm, tank 1610 mm), 20 particles per
    height: the front reaches the downstream wall's bottom sensor (3 mm) when the experiment's does,
    within 0.1 in T = t sqrt(g / H) (4 %; measured +0.02 at 20 and -0.03 at 40 per height): the
    front that leads Martin & Moyce (1952) and Koshizuka & Oka (1996) by 6-20 % arrives on time in
    this modern experiment (docs/sph.md, "Violent flow"). Data: Lobovsky et al. Figs., digitised in
    pypr/pysph (BSD-3), reservoir_slosh/validation/data."""
    _, v, md = quick_validation
    s1 = v["lobovsky"]["sensors"]["sensor1"]
    assert s1["exp"]["impact_T"] == pytest.approx(2.42, abs=0.01)  # the data file is the one described
    assert abs(s1["impact_T_error"]) < 0.1
    # every sensor is wet after the impact: a pressure rise, not a dry probe
    assert all(r["sph"]["quasi_static_P"] > 0.2 for r in v["lobovsky"]["sensors"].values())
    assert "Lobovsky" in md and (quick_validation[0] / "figures" / "validation_experiments.png").is_file()


@pytest.mark.slow
def test_surge_forced_tank_follows_faltinsen_over_seven_periods(quick_validation):
    """Faltinsen et al. (2000) Fig. 7 (tank 1.73 m, h = 0.6 m, surge A = 32 mm, T = 1.3 s from rest;
    the forced and free responses beat), elevation 0.05 m from the wall at 20 particles per depth:
    at least 10 zero crossings over the 7.6 periods compared, their mean phase error within 15 deg
    and its mean |.| within 25 deg (measured -8 and 15 deg; linear theory under the same motion: -9
    and 15 deg), the crests and troughs within 25 % of the largest measured elevation on average
    (measured 15 %; linear theory 19 %), rms under 20 % (measured 17 %)."""
    _, v, _ = quick_validation
    f = v["faltinsen"]
    s = f["summary"]
    assert s["crossings"] >= 10 and s["extrema"] >= 10
    assert abs(s["mean_phase_deg"]) < 15 and s["mean_abs_phase_deg"] < 25
    assert s["mean_abs_error_pct_of_max"] < 25 and f["rms_error_pct_of_max"] < 20
    assert f["wall"]["min_bed_distance_m"] > 0


@pytest.mark.slow
def test_shallow_water_bores_arrive_with_bouscasse(quick_validation):
    """Bouscasse et al. (2013) Series 5 (h / L = 0.03, sway A = 70 mm at 1.231 w_1: a bore runs to and
    fro), 6 particles per depth: over the measured window t/T = 8.5-11 the three bores reach the
    probe 0.05 m from the wall within 20 deg of the experiment (measured +0, +3, +11 deg) and their
    crests are within 30 % of the largest measured elevation (measured 18-20 % low at 6 per depth;
    1-13 % at 10, docs/sph.md)."""
    _, v, _ = quick_validation
    b = v["bouscasse"]
    arrivals = [x for x in b["extrema"] if x["kind"] == "up-crossing"]
    crests = [x for x in b["extrema"] if x["kind"] == "crest"]
    assert len(arrivals) == 3 and all(abs(x["phase_error_deg"]) < 20 for x in arrivals)
    assert len(crests) >= 2 and all(abs(x["error_m"]) < 0.3 * b["max_exp_m"] for x in crests)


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
