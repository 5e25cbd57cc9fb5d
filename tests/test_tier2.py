"""Tier 2: plan rules, probes, run folder, resume, overflow mass balance, and the validations
against linear theory (issue 5). Tolerances and sources beside each test."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh import api, config
from reservoir_slosh.errors import InputError
from reservoir_slosh.cli.main import app
from reservoir_slosh.geometry import Section
from reservoir_slosh.motion.synthetic import write_harmonic_record
from reservoir_slosh.tier2 import plan as PL
from reservoir_slosh.tier2 import probes as PR
from reservoir_slosh.tier2 import run as R
from reservoir_slosh.validation.experiments import cycle_peak_ratios

G = 9.81


def _harmonic_record(path, amplitude_m, period_s, duration_s, dt=0.002):
    """Columns file (t, a [m/s2]) of the table motion A sin(2 pi t / T)."""
    return write_harmonic_record(path, amplitude_m, period_s, duration_s, dt)


def _config(tmp_path, record, reservoir, tier2=None, name="test"):
    cfg = {
        "name": name,
        "reservoir": reservoir,
        "ground_motion": {"record": {"file": str(record), "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}},
        "analysis": {"modes": 3, "damping": 0.005},
        "tier2": tier2 or {},
    }
    p = tmp_path / "cfg.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


RECT = {"bottom_width": 1.0, "depth": 0.5, "slope": 0.0, "freeboard": 0.3}


def _omega1(L=1.0, h=0.5):
    k = math.pi / L
    return math.sqrt(G * k * math.tanh(k * h))


# ------------------------------------------------------------------ plan rules (docs/tier2.md)
def test_spacing_rule_depth_freeboard_and_cap():
    t2 = config.validate({"reservoir": {"depth": 1, "bottom_width": 1, "freeboard": 1}, "ground_motion": {}})["tier2"]
    assert PL.spacing(4.0, 1.0, t2)[0] == pytest.approx(0.5)  # h / 8 and freeboard / 2 coincide
    dx, rule, w = PL.spacing(4.0, 0.3, t2)
    assert dx == pytest.approx(0.15) and rule.startswith("freeboard")
    dx, rule, w = PL.spacing(4.0, 0.05, t2)  # freeboard / 2 = 0.025 < h / 30: capped, with a warning
    assert dx == pytest.approx(4.0 / 30) and "cap" in rule and "resolved by only" in w[0]
    assert PL.spacing(4.0, 1.0, dict(t2, spacing_m=0.2))[0] == 0.2


def test_the_printed_plan_names_the_refinements_auto_may_add_and_their_cost(tmp_path):
    """Issue 22: "the plan printed before the run says which resolutions it may take and the cost
    of each". Under resolution auto the plan's table lists the ladder (refine_factor each, capped at
    max_particles_per_depth, at most max_refinements) with each run's estimate; a fixed plan none."""
    import io

    from rich.console import Console

    from reservoir_slosh.cli.tier2 import show_plan

    rec = _harmonic_record(tmp_path / "h.txt", 0.001, 2.0, 3.0)
    cfg, base = config.load(_config(tmp_path, rec, dict(RECT, freeboard=0.3)))
    plan = api.plan_tier2(cfg, api.assess(cfg, base))
    t2 = cfg["tier2"]
    ladder = PL.refinement_ladder(plan.particles_per_depth, t2)
    assert [round(p, 6) for p, _ in ladder] == [round(min(plan.particles_per_depth * 1.5**k, 30.0), 6) for k in (1, 2)]
    assert PL.refinement_ladder(25.0, t2) == [(30.0, pytest.approx(1.728))] and PL.refinement_ladder(30.0, t2) == []
    text = {}
    for name, fields in (("auto", t2), ("fixed", dict(t2, resolution="fixed"))):
        con = Console(file=io.StringIO(), width=400)
        show_plan(plan, con, fields)
        text[name] = con.file.getvalue()
    costs = ", ".join(f"{plan.wall_time_estimate_s * c:.0f} s" for _, c in ladder)
    assert "refinements it may add" in text["auto"] and costs in text["auto"], text["auto"]
    assert "refinements it may add" not in text["fixed"]


def test_plan_duration_zone_and_stations(tmp_path):
    rec = _harmonic_record(tmp_path / "h.txt", 0.001, 2.0, 3.0)
    cfg, base = config.load(_config(tmp_path, rec, dict(RECT, freeboard=0.3)))
    plan = api.plan_tier2(cfg, api.assess(cfg, base))
    T1 = 2 * math.pi / _omega1()
    assert plan.record_duration_s == pytest.approx(3.0, abs=0.003)
    assert plan.duration_s == pytest.approx(3.0 + 2 * T1, rel=1e-3)
    assert plan.settle_s == pytest.approx(0.6 * T1, rel=1e-3)
    assert plan.overflow_zone == (False, False)  # a 1 mm table motion does not reach half the freeboard
    assert plan.stations_x_m == pytest.approx([-0.4, 0.0, 0.4])
    assert plan.spacing_m == pytest.approx(0.5 / 8)


def test_plan_settings_reach_the_solver_and_the_cost_estimate_follows_the_plan(tmp_path):
    """tier2.wall_gap (0.25 by default) reaches the solver settings; the batch cost estimate
    (tier2.plan.cost_estimate_s) uses the plan's spacing, c0 and time step, so for this pond it
    equals the plan's own estimate up to the particle count (W h against the wet area)."""
    rec = _harmonic_record(tmp_path / "h.txt", 0.001, 2.0, 3.0)
    cfg, base = config.load(_config(tmp_path, rec, RECT))
    plan = api.plan_tier2(cfg, api.assess(cfg, base))
    assert PL.solver_settings(plan).wall_gap == 0.25
    cfg2, base2 = config.load(_config(tmp_path, rec, RECT, {"wall_gap": 0.1}))
    assert PL.solver_settings(api.plan_tier2(cfg2, api.assess(cfg2, base2))).wall_gap == 0.1
    est = PL.cost_estimate_s(0.5, 0.3, 1.0, plan.period_1_s, plan.record_duration_s)
    # the rectangle's wet area is W h, so the two estimates count the same particles
    assert float(est) == pytest.approx(plan.wall_time_estimate_s, rel=0.01)


def test_bad_tier2_inputs_exit_2_and_write_nothing(tmp_path):
    rec = _harmonic_record(tmp_path / "h.txt", 0.001, 2.0, 3.0)
    cfgp = _config(tmp_path, rec, RECT, {"stations_x_m": [5.0]})
    out = tmp_path / "run"
    r = CliRunner().invoke(app, ["assess", str(cfgp), "--tier", "2", "--out", str(out)])
    assert r.exit_code == 2 and "tier2.stations_x_m: must be inside the free surface" in r.output
    assert not (out / "tier2.json").exists()
    bad = yaml.safe_load(cfgp.read_text())
    bad["ground_motion"]["record"]["window_s"] = [5, 1]
    bad["tier2"] = {"min_particles_per_depth": 50, "max_particles_per_depth": 20}
    cfgp.write_text(yaml.safe_dump(bad))
    r = CliRunner().invoke(app, ["assess", str(cfgp), "--tier", "2", "--out", str(out)])
    assert r.exit_code == 2
    assert "ground_motion.record.window_s" in r.output and "tier2.min_particles_per_depth" in r.output
    bad["tier2"] = {"wall_gap": 1.5}
    cfgp.write_text(yaml.safe_dump(bad))
    r = CliRunner().invoke(app, ["assess", str(cfgp), "--tier", "2", "--out", str(out)])
    assert r.exit_code == 2 and "tier2.wall_gap: must be in [0, 0.5], got 1.5" in r.output
    bad["tier2"] = {"contact_factor": 0.55}  # a setting of earlier versions: refused with what to do
    cfgp.write_text(yaml.safe_dump(bad))
    r = CliRunner().invoke(app, ["assess", str(cfgp), "--tier", "2", "--out", str(out)])
    assert r.exit_code == 2 and "tier2.contact_factor: must be deleted (no longer a setting" in r.output and "wall_gap" in r.output
    assert not (out / "tier2.json").exists()


# ------------------------------------------------------------------ probes
def test_events_from_an_exceedance_series():
    t = np.arange(10.0)
    e = np.array([-1, -0.5, 0.1, 0.3, -0.2, -0.1, 0.05, 0.2, 0.1, -1.0])
    ev = PR.events(t, e, "left")
    assert [(x["start_s"], x["end_s"], x["peak_exceedance_m"], x["peak_time_s"]) for x in ev] == [(2, 3, 0.3, 3), (6, 8, 0.2, 7)]


def test_probes_read_zero_on_the_still_state_and_rise_with_the_water():
    sec = Section.trapezoid(1.0, 0.5, 30.0, freeboard=0.2)
    from types import SimpleNamespace

    from reservoir_slosh.sph.scene import build_particles

    dx = 0.025
    plan = SimpleNamespace(crest_m=(0.2, 0.2), spacing_m=dx, stations_x_m=[0.0], lid_height_m=None)
    P = build_particles(sec, dx, crest=(0.2, 0.2))
    geom = PR.ProbeGeometry.from_plan(sec, plan, P)
    rho = np.full(P.n, 1000.0)
    m0 = PR.measure(P.x, P.z, rho, rho * P.vol, np.zeros(P.n), P.is_wall, geom)
    assert m0.runup_left_m == 0 and m0.eta_m[0] == pytest.approx(0.0, abs=1e-12)
    assert m0.exceedance_left_m < 0
    # the same tank filled 3 dx higher (the deeper section's lattice, lifted so the beds coincide):
    # the run-up and the centre column read +3 dx, to the lattice's half-spacing quantisation
    Q = build_particles(Section.trapezoid(1.0, 0.5 + 3 * dx, 30.0, freeboard=0.2), dx, crest=(0.2, 0.2))
    rq = np.full(Q.n, 1000.0)
    m1 = PR.measure(Q.x, Q.z + 3 * dx, rq, rq * Q.vol, np.zeros(Q.n), Q.is_wall, geom)
    assert m1.runup_left_m == pytest.approx(3 * dx, abs=0.5 * dx)
    assert m1.runup_right_m == pytest.approx(3 * dx, abs=0.5 * dx)
    assert m1.eta_m[0] == pytest.approx(3 * dx, rel=0.02)
    # a lone droplet above the bank does not count as run-up
    x2, z2 = np.append(P.x, sec.x_left - 0.05), np.append(P.z, 0.15)
    m2 = PR.measure(x2, z2, np.append(rho, 1000.0), np.append(rho * P.vol, 1000.0 * dx * dx), np.zeros(P.n + 1), np.append(P.is_wall, False), geom)
    assert m2.runup_left_m == pytest.approx(0.0, abs=1e-12)


# ------------------------------------------------------------------ the run folder, resume, probe recomputation
@pytest.fixture(scope="module")
def quick_cfg(tmp_path_factory):
    d = tmp_path_factory.mktemp("quick")
    w1 = _omega1()
    rec = _harmonic_record(d / "h.txt", 0.004, 2 * math.pi / w1 * 1.4, 1.2)
    return _config(d, rec, RECT, {"particles_per_depth": 10, "tail_s": 0.3, "settle_s": 0.2, "checkpoint_interval_s": 1000})


def test_assess_tier2_writes_the_run_folder(quick_cfg, tmp_path, check_print):
    out = tmp_path / "run"
    r = CliRunner().invoke(app, ["assess", str(quick_cfg), "--tier", "2", "--out", str(out), "--json", "--pdf"])
    assert r.exit_code == 0, r.output
    assert "A4 pages" in r.output and "clipped" not in r.output, r.output  # the report's print (--pdf), checked below
    s = json.loads((out / "tier2.json").read_text())
    for k in ("verdict", "runup_max_m", "exceedance_events", "overflow_volume_m3_per_m", "overflow_volume_m3", "omega_identified_rad_s",
              "particles", "steps", "wall_time_s", "max_density_variation", "tier_discrepancy"):  # fmt: skip
        assert k in s
    assert set(s["runup_max_m"]) == {"left", "right"}
    acc = s["mass_balance"]["particles"]  # an independent count: every particle of the start in the basin or removed, once
    assert acc["lost"] == acc["duplicated"] == acc["unknown"] == 0 and acc["in_basin"] + acc["removed"] == acc["initial"] > 0
    assert abs(acc["basin_mass_error_kg_per_m"]) < 1e-9 * s["mass_balance"]["initial_kg_per_m"]
    td = s["tier_discrepancy"]
    assert td["omega_1_rad_s"]["exact_linear"] == pytest.approx(_omega1(), rel=1e-3)
    assert td["statement"]
    # the undamped linear history beside Tier 1's (run.summarise hands it over): never below the damped one
    wh = td["wave_height_m"]
    assert wh["tier1_linear_time_history_undamped"] >= wh["tier1_linear_time_history"] > 0
    # tier2.model both (the default): the shallow-water answer beside SPH, its history and its statement
    sw = s["shallow_water"]
    assert sw["verdict"] in ("PASS", "MARGINAL", "EXCEEDS") and sw["runup_max_m"]["left"] > 0 and len(sw["levels"]) == 2
    assert td["wave_height_m"]["shallow_water_runup"] == pytest.approx(max(sw["runup_max_m"].values()))
    assert td["shallow_water_statement"].startswith("shallow water")
    assert (out / "shallow_water.csv").is_file()
    for f in ("probes.csv", "plan.json", "config.resolved.yaml", "runup.png", "snapshots.png", "checkpoint.npz", "reference.json",
              "section.json", "tier1.json", "report.html", "spectrum.png"):  # fmt: skip
        assert (out / f).is_file(), f
    html = (out / "report.html").read_text()  # one report for both tiers, with its provenance
    assert "Tier 2 (SPH under the record)" in html and "Tier 1 (linear)" in html and "config SHA-256" in html
    assert "shallow water + linear short waves" in html
    assert json.loads((out / "tier1.json").read_text())["tier"] == 1
    check_print(out)
    assert s["timing"]["total_s"] > 0 and s["timing"]["estimate_s"] > 0
    assert len(list((out / "snapshots").glob("*.npz"))) >= 2
    # the probes recomputed from the snapshots with the same code agree with the run's probes at those times
    r = CliRunner().invoke(app, ["probe", str(out)])
    assert r.exit_code == 0, r.output
    a = np.genfromtxt(out / "probes.csv", delimiter=",", names=True)
    b = np.genfromtxt(out / "probes_from_snapshots.csv", delimiter=",", names=True)
    for row in b[1:]:
        k = int(np.argmin(np.abs(a["time_s"] - row["time_s"])))
        assert a["time_s"][k] == pytest.approx(row["time_s"], abs=1e-3)
        assert a["runup_right_m"][k] == pytest.approx(row["runup_right_m"], abs=1e-4)  # float32 snapshots
        assert a["fluid_mass_kg_per_m"][k] == pytest.approx(row["fluid_mass_kg_per_m"], rel=1e-9)
    # a snapshot with a NaN, and a plan.json edited to another spacing or crest, are one line and
    # exit 2 (they were an internal error, and the edited plan built particles until the memory ran out)
    snap = sorted((out / "snapshots").glob("*.npz"))[1]
    whole, plan_text = snap.read_bytes(), (out / "plan.json").read_text()
    with np.load(snap) as d:
        arrays = dict(d)
    arrays["z"][0] = np.nan
    np.savez(snap, **arrays)
    r = CliRunner().invoke(app, ["probe", str(out)])
    assert r.exit_code == 2 and f"{snap.name}: ValueError: z not all finite numbers" in r.output, r.output
    snap.write_bytes(whole)
    for field, value, says in (("spacing_m", 1e-4, "fills the wet area with about"), ("spacing_m", 0.0, "is no positive length"),
                               ("crest_m", [1e5, 1e5], "the first snapshot's walls")):  # fmt: skip
        (out / "plan.json").write_text(json.dumps({**json.loads(plan_text), field: value}))
        r = CliRunner().invoke(app, ["probe", str(out)])
        assert r.exit_code == 2 and says in r.output and "Traceback" not in r.output, r.output
    (out / "plan.json").write_text(plan_text)
    # a damaged snapshot is one line and exit 2 naming it (it was an internal error, exit 1)
    snap.write_bytes(snap.read_bytes()[:200])
    r = CliRunner().invoke(app, ["probe", str(out)])
    assert r.exit_code == 2 and f"{snap.name}: BadZipFile" in r.output and "Traceback" not in r.output, r.output


def test_interrupted_run_resumes_to_the_same_answer(quick_cfg, tmp_path):
    cfg, base = config.load(quick_cfg)
    full = api.run_tier2(cfg, base, tmp_path / "full")

    def stop(t, duration, step, wall):
        if t > 0.5 * duration:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        api.run_tier2(cfg, base, tmp_path / "cut", progress=stop)
    assert (tmp_path / "cut" / "checkpoint.npz").is_file() and (tmp_path / "cut" / "probes.csv").is_file()
    # issue 21: the cost guards apply on a resume, and an input that changes the answer refuses it
    from reservoir_slosh.limits import CostError

    with pytest.raises(CostError, match="max_tier2_time_h"):
        api.run_tier2(dict(cfg, limits=dict(cfg["limits"], max_tier2_time_h=1e-9)), base, tmp_path / "cut", resume=True)
    with pytest.raises(InputError, match=r"analysis\.damping 0\.005 -> 0\.01"):
        api.run_tier2(dict(cfg, analysis=dict(cfg["analysis"], damping=0.01)), base, tmp_path / "cut", resume=True)
    # what only says how the run executes may change (threads, checkpoint interval): same answer, bit for bit
    cfg2 = dict(cfg, tier2=dict(cfg["tier2"], threads=1, checkpoint_interval_s=500))
    resumed = api.run_tier2(cfg2, base, tmp_path / "cut", resume=True)
    assert resumed.steps == full.steps
    np.testing.assert_array_equal(resumed.rows, full.rows)


def test_resume_without_checkpoint_is_bad_input(quick_cfg, tmp_path):
    r = CliRunner().invoke(app, ["assess", str(quick_cfg), "--tier", "2", "--out", str(tmp_path / "none"), "--resume"])
    assert r.exit_code == 2 and "--resume" in r.output


def test_simulate_accepts_an_assessment_config(quick_cfg, tmp_path):
    r = CliRunner().invoke(app, ["simulate", str(quick_cfg), "--out", str(tmp_path / "sim")])
    assert r.exit_code == 0, r.output
    assert "Tier 2 verdict" in r.output and (tmp_path / "sim" / "tier2.json").is_file()


# ------------------------------------------------------------------ validations (issue 5)
@pytest.mark.slow
def test_harmonic_below_resonance_matches_linear_modal_history(tmp_path):
    """Rectangle 1 x 0.5 m, 20 particles per depth, table motion 2 cm at 1.6 T_1 for 4 periods.
    Source: linear potential theory (the modal time history of the exact modes, inviscid as the
    engine; Lamb 1932 sec. 257). Measured 2026-12-25: amplitude (half peak-to-peak) -0.03 %,
    frequency -0.07 % (against Tier 1's history at its 0.5 % damping +2.9 % and -0.08 %).
    Tolerances: amplitude 1.5 %, frequency 0.5 % (issue 5 asked 5 % and 1 %); the mean offset of
    the contact line (measured +5 mm on the right wall, 0.2 dx) within a quarter spacing."""
    w1 = _omega1()
    Tf = 1.6 * 2 * math.pi / w1
    rec = _harmonic_record(tmp_path / "h.txt", 0.02, Tf, 4 * Tf)
    cfg, base = config.load(_config(tmp_path, rec, RECT, {"particles_per_depth": 20, "tail_s": 0.0}))
    s = api.run_tier2(cfg, base, tmp_path / "run")
    rows, lin = s.rows, R.linear_history(s.tier1, s.plan, damping=0.0)  # inviscid, as the engine
    t = rows[:, 0]
    sph = rows[:, 2]  # run-up on the right wall (vertical: the contact-line elevation)
    lin_r = np.interp(t, lin.time_s, lin.eta_right_m)
    # amplitude = half the peak-to-peak range; the mean offset is reported and bounded separately
    amp_err = np.ptp(sph) / np.ptp(lin_r) - 1
    offset = float(np.mean(sph - lin_r))
    dx = 0.5 / 20
    # frequency: the time scale that best maps the linear history onto the SPH one
    from scipy.optimize import minimize_scalar

    def misfit(sc):
        y = np.interp(t * sc, lin.time_s, lin.eta_right_m)
        a = (y @ sph) / (y @ y)
        return float(np.sum((sph - a * y) ** 2))

    sc = minimize_scalar(misfit, bounds=(0.9, 1.1), method="bounded").x
    print(f"amplitude error {100 * amp_err:+.2f} %, frequency error {100 * (sc - 1):+.2f} %, mean offset {offset * 1000:+.2f} mm")
    assert abs(amp_err) < 0.015
    assert abs(sc - 1) < 0.005
    assert abs(offset) < 0.25 * dx  # contact-line quantisation: a quarter of the particle spacing


@pytest.mark.slow
def test_resonant_forcing_grows_at_the_linear_rate_for_the_first_cycles(tmp_path):
    """Rectangle 1 x 0.5 m at 16 particles per depth, forced at omega_1 (table motion 2 mm).
    Linear theory, inviscid as the engine is (Tier 1's history at the config's 0.5 % damping damps
    the build-up, which the engine does not model): the wall elevation grows linearly, so each
    cycle's peak over the inviscid history's is the same in cycles 2-4 (cycle 1 is below 1 particle
    spacing). Measured 2026-12-25: 0.920, 0.918, 0.931 (the particle run-up reads the contact line
    about 7 % low at this amplitude, 0.2-0.3 dx); against the damped history 0.943, 0.955, 0.982,
    rising with the damping's deficit. Tolerances: each in 0.88-0.97 and their spread under 0.03
    (measured 0.013). Later cycles depart: docs/tier2.md. The engine's growth is read by the
    particle run-up: on a vertical wall the sub-particle gauge reads the contact line's creep as
    well (+0.08 dx over these 5 periods in still water, docs/tier2.md)."""
    w1 = _omega1()
    T1 = 2 * math.pi / w1
    rec = _harmonic_record(tmp_path / "h.txt", 0.002, T1, 5 * T1)
    cfg, base = config.load(_config(tmp_path, rec, RECT, {"particles_per_depth": 16, "tail_s": 0.0}))
    s = api.run_tier2(cfg, base, tmp_path / "run")
    rows, lin = s.rows, R.linear_history(s.tier1, s.plan, damping=0.0)
    t = rows[:, 0]
    ratios = cycle_peak_ratios(t, rows[:, PR.col("runup_particle_right_m")], lin.time_s, lin.eta_right_m, T1, range(1, 5))
    print("cycle peak ratios SPH / inviscid linear:", np.round(ratios, 3))
    r = np.array(ratios[:3])
    assert np.all((r > 0.88) & (r < 0.97)) and np.ptp(r) < 0.03, r
    assert lin.eta_right_m.max() > 2.5 * lin.eta_right_m[lin.time_s < 2 * T1].max()  # it does grow


def test_the_tier_discrepancy_names_tier1s_damping_where_it_is_the_difference(tmp_path):
    """A resonant build-up (the rectangle forced at omega_1, 5 mm for 10 periods; H/h about 0.3, so
    Tier 1's nonlinearity flags are up) with Tier 1's damping at 0.5 %: its linear history peaks
    14 % below the undamped one (docs/tier2.md, "Resonance: how far SPH departs"). A Tier 2 run-up
    at the undamped peak is 16 % above the damped history: the statement names Tier 1's damping and
    the undamped height, not nonlinearity. One 30 % above the undamped peak is nonlinearity, its
    excess counted against the undamped history. At the config's smallest damping nothing is said
    of it."""
    from reservoir_slosh.rom.response import modal_time_history
    from reservoir_slosh.tier2.discrepancy import tier_discrepancy

    T1 = 2 * math.pi / _omega1()
    rec = _harmonic_record(tmp_path / "h.txt", 0.005, T1, 10 * T1)
    for zeta in (0.005, 0.0001):
        cfg, base = config.load(_config(tmp_path, rec, RECT))
        cfg["analysis"]["damping"] = zeta
        t1 = api.assess(cfg, base)
        lin = modal_time_history(t1.modal, t1.record.acc, t1.record.dt, zeta)
        h_lin = max(lin.eta_left_m.max(), lin.eta_right_m.max())
        lin0 = modal_time_history(t1.modal, t1.record.acc, t1.record.dt, 0.0)
        free = max(lin0.eta_left_m.max(), lin0.eta_right_m.max())
        if zeta == 0.0001:
            assert free == pytest.approx(h_lin, rel=0.01)
            d = tier_discrepancy(t1, lin, 1.3 * free, 0.0, 0, None, None, linear_undamped_m=free)
            assert d.height_tier1_linear_undamped == pytest.approx(free) and not any("damping" in r for r in d.reasons), d.reasons
            continue
        assert 1.12 < free / h_lin < 1.2 and bool(t1.nonlinearity.any)
        d = tier_discrepancy(t1, lin, free, 0.0, 0, None, None, linear_undamped_m=free)
        assert d.governs == "tier2" and d.reasons[0].startswith("Tier 1's damping: its linear history damps the build-up at 0.5 % of critical")
        assert f"undamped, linear theory gives {free:.3f} m (SPH/that 1.00)" in d.statement and "nonlinearity" not in d.statement, d.statement
        assert d.to_json()["wave_height_m"]["tier1_linear_time_history_undamped"] == pytest.approx(free)
        d = tier_discrepancy(t1, lin, 1.3 * free, 0.0, 0, None, None, linear_undamped_m=free)
        assert "steep crests run 30 % higher up the slope than undamped linear theory" in d.statement, d.statement


@pytest.mark.slow
def test_overflow_volume_converges_under_refinement_and_conserves_mass(tmp_path):
    """Rectangle 1 x 0.5 m with 10 cm freeboard forced at resonance (table motion 15 mm, 4 periods)
    at 14, 20 and 28 particles per depth (2.8, 4 and 5.6 particles over the freeboard). Mass: basin +
    overflowed = initial, to round-off. Refinement: with the watertight bed the volume grows
    monotonically and its increments shrink (measured 0.0153, 0.0181, 0.0188 m3/m: increments
    0.0028 then 0.0007; 40 and 56 per depth give 0.0197 and 0.0195, docs/tier2.md). Mass is
    checked by counting particles (Simulation.particle_account): the run's own sums would balance
    whatever it lost."""
    w1 = _omega1()
    T1 = 2 * math.pi / w1
    rec = _harmonic_record(tmp_path / "h.txt", 0.015, T1, 4 * T1)
    vols = []
    for ppd in (14, 20, 28):
        cfg, base = config.load(_config(tmp_path, rec, dict(RECT, freeboard=0.1, crest_width=0.1),
                                        {"particles_per_depth": ppd, "tail_s": 0.5, "overflow_zone": "both", "max_particles_per_depth": 40}))  # fmt: skip
        s = api.run_tier2(cfg, base, tmp_path / f"run{ppd}")
        acc = s.mass_balance["particles"]  # an independent count: each particle in the basin or removed by a sink, exactly once
        assert acc["lost"] == acc["duplicated"] == acc["unknown"] == 0 and acc["removed"] > 0
        # the overflow the run counted is the mass of the particles it removed, each with its own mass
        assert abs(acc["overflow_mass_error_kg_per_m"]) < 1e-9 * s.mass_balance["initial_kg_per_m"]
        assert abs(acc["basin_mass_error_kg_per_m"]) < 1e-9 * s.mass_balance["initial_kg_per_m"]
        assert s.wall["min_bed_distance_m"] > 0  # no particle in the wall
        vols.append(s.overflow_m3_per_m)
    print("overflow volume per metre at 14/20/28 per depth:", vols)
    assert 0 < vols[0] < vols[1] < vols[2]
    assert vols[2] - vols[1] < 0.5 * (vols[1] - vols[0])


def test_lid_is_walled_and_its_impact_pressure_is_probed(tmp_path):
    """A lid 5 cm above still water in the 1 x 0.5 m tank, resonant forcing (15 mm, 3 periods) at
    10 per depth: the water strikes the lid, so its probed pressure rises above the hydrostatic
    value of a 5 cm column (rho g 0.05 = 490 Pa would need the lid submerged by 5 cm)."""
    w1 = _omega1()
    rec = _harmonic_record(tmp_path / "h.txt", 0.015, 2 * math.pi / w1, 3 * 2 * math.pi / w1)
    cfg, base = config.load(_config(tmp_path, rec, dict(RECT, lid_height=0.05), {"particles_per_depth": 10, "tail_s": 0.2, "settle_s": 0.2}))
    s = api.run_tier2(cfg, base, tmp_path / "run")
    header = (tmp_path / "run" / "probes.csv").read_text().splitlines()[0].split(",")
    assert header[-1] == "lid_pressure_pa"
    lid_p = s.rows[:, -1]
    assert lid_p[0] == 0.0 and lid_p.max() > 100.0
    assert max(s.runup_max_m.values()) <= 0.05 + 0.06  # the lid stops the run-up (within a spacing)


def test_vertical_component_enters_the_body_force(tmp_path):
    """ground_motion.vertical: resampled to the horizontal record's step, padded with zeros, and used
    as a_v in the tank-frame body force (-a_g, -g - a_v)."""
    from reservoir_slosh.motion.record import Record

    h = Record(0.01, np.sin(np.arange(400) * 0.01), source="h")
    tv = np.arange(100) * 0.02
    v = Record(0.02, np.sin(2 * np.pi * 0.5 * tv) ** 2, source="v")  # coarser and shorter (2 s of 4 s)
    ex = R.excitation(h, v)
    assert ex.dt == 0.01 and ex.ag.size == ex.av.size == 400
    t = np.arange(400) * 0.01
    np.testing.assert_allclose(ex.av[20:180], np.sin(np.pi * t[20:180]) ** 2, atol=0.02)
    assert np.all(ex.av[200:] == 0.0)
    assert np.all(R.excitation(h, None).av == 0.0)
    rec = _harmonic_record(tmp_path / "h.txt", 0.001, 1.0, 2.0)
    cfgp = _config(tmp_path, rec, RECT)
    raw = yaml.safe_load(cfgp.read_text())
    raw["ground_motion"]["vertical"] = dict(raw["ground_motion"]["record"])
    cfgp.write_text(yaml.safe_dump(raw))
    cfg, base = config.load(cfgp)
    r = api.assess(cfg, base).record
    vert = api.load_record(cfg["ground_motion"]["vertical"], base)
    assert np.allclose(R.excitation(r, vert).av, r.acc)


def test_a_failing_shallow_water_model_leaves_the_sph_answer(quick_cfg, tmp_path, monkeypatch):
    """tier2.model both: the shallow-water cross-check failing (here made to raise) costs the run
    its third height and says so in the warnings; the SPH answer and its verdict stand."""
    from reservoir_slosh.swe import hybrid

    def broken(*a, **k):
        raise FloatingPointError("made to fail")

    monkeypatch.setattr(hybrid, "assess", broken)
    cfg, base = config.load(quick_cfg)
    r = api.run_tier2(cfg, base, tmp_path / "run")
    assert r.shallow_water is None and r.verdict in ("PASS", "MARGINAL", "EXCEEDS")
    assert any("the shallow-water model failed (FloatingPointError: made to fail)" in w for w in r.warnings)
    assert json.loads((tmp_path / "run" / "tier2.json").read_text())["shallow_water"] is None
