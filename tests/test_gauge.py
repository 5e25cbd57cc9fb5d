"""The sub-particle run-up gauge (reservoir_slosh/tier2/gauge.py) and the uncertainty of a Tier 2
answer (tier2/uncertainty.py, tier2/resolution.py)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from reservoir_slosh.tier2 import gauge as GA
from reservoir_slosh.tier2 import uncertainty as UN
from reservoir_slosh.validation.curved_bed import SLOPING_BANKS, gauge_against_linear

BED = np.array([[-3.0, 1.0], [-1.0, -1.0], [1.0, -1.0], [3.0, 1.0]])  # 45-degree banks


def _half_plane(d: float, h: float) -> float:
    """The 2D Wendland kernel integrated over a half-plane at distance ``d`` from its centre:
    the integral over y >= -d of the kernel's marginal (independent of the gauge's quadrature)."""

    def marginal(y):
        lim = math.sqrt(max(4 * h * h - y * y, 0.0))
        return 2 * quad(lambda x: GA.wendland(np.array([math.hypot(x, y)]), h)[0], 0.0, lim)[0]

    return quad(marginal, -min(d, 2 * h), 2 * h)[0]


def test_the_fluid_side_capacity_is_the_kernel_over_the_half_plane():
    """Far from the bed the capacity is 1 (measured error 2e-5); at 0.5 dx from a straight bank it
    is the half-plane integral (scipy's quad: measured error 8.3e-4 on the 45-degree bank, 1.3e-2
    counting the lattice's cell centres without the cut cells' fractions; tolerance 1.5e-3)."""
    dx = 0.1
    g = GA.BankGauge.along(BED[1:][:, :], "right", BED, dx, 1.0)
    bank = g.s > 0.5  # on the 45-degree bank, away from the toe
    far = GA._capacity(np.array([0.0]), np.array([-0.2]), BED, GA.GAUGE_H * dx, dx)
    assert far[0] == pytest.approx(1.0, abs=2e-4)
    expected = _half_plane(GA.GAUGE_OFFSET * dx, GA.GAUGE_H * dx)
    assert np.max(np.abs(g.capacity[bank & (g.z_bed < 0.8)] - expected)) < 1.5e-3


def test_the_edge_is_interpolated_between_samples_and_ends_at_a_dry_gap():
    dx = 0.1
    g = GA.BankGauge.along(BED[1:], "right", BED, dx, 1.0)
    n = g.s.size
    phi = np.where(np.arange(n) < 20, 1.0, 0.0)
    phi[20] = 0.2  # the crossing of 0.5 lies 5/8 of the way from sample 19 to 20
    assert g.edge(phi) == pytest.approx(g.z_bed[19] + 0.625 * (g.z_bed[20] - g.z_bed[19]), abs=1e-12)
    holed = phi.copy()
    holed[10:12] = 0.3  # a gap in the water shorter than DRY_GAP (0.5 dx < 1.5 dx) is bridged
    assert g.edge(holed) == g.edge(phi)
    drop = phi.copy()
    drop[40:44] = 1.0  # water beyond a dry stretch of 5 dx has left the bank: not the edge
    assert g.edge(drop) == g.edge(phi)
    assert g.edge(np.ones(n)) == g.z_bed[-1] and g.edge(np.zeros(n)) == g.z_bed[0]


def test_the_median_filter_takes_a_spike_out_of_the_peak_and_counts_it_as_noise():
    t = np.linspace(0.0, 20.0, 2001)
    y = 0.3 * np.sin(2 * math.pi * t / 5.0)
    y[700] += 0.5  # one sample
    p = UN.bank_peaks(t, {"left": y, "right": y}, {"left": 0 * y, "right": 0 * y}, {"left": y, "right": y}, 5.0)["left"]
    assert p.raw_peak_m == pytest.approx(y[700])
    # the crest, shaved by the median over the window (PEAK_FILTER of the period): the value a quarter-window off the crest
    assert p.peak_m == pytest.approx(0.3 * math.cos(2 * math.pi * UN.PEAK_FILTER / 4), abs=1e-4)
    assert p.noise_m == pytest.approx(0.5 / math.sqrt(t.size), rel=0.05)


def _level(ppd, runup, overflow=0.0, events=0, own=0.0):
    return UN.Level(ppd, 1.0 / ppd, {"left": runup, "right": 0.5 * runup}, {"left": own, "right": own}, runup, overflow, events, "-", 1.0, ".")


FB = {"left": 1.0, "right": 1.0}


def test_the_uncertainty_over_resolutions():
    # one run: the prior fraction, combined with the run's own uncertainty
    u = UN.combine([_level(8, 0.5, own=0.03)], FB, 0.8, 0.1)
    assert u.uncertainty_m == pytest.approx(math.hypot(UN.RESOLUTION_PRIOR * 0.5, 0.03))
    assert u.verdict_stable and u.side == "left"
    # two: the change over (r^p - 1) with the assumed order
    u = UN.combine([_level(8, 0.5), _level(12, 0.56)], FB, 0.8, 0.1)
    assert u.uncertainty_m == pytest.approx(0.06 / (1.5**UN.ASSUMED_ORDER - 1))
    # three converging at second order: the observed order and Richardson's value are exact
    exact, c = 0.9, 2.0
    vals = [exact - c / p**2 for p in (8.0, 12.0, 18.0)]
    u = UN.combine([_level(p, v) for p, v in zip((8, 12, 18), vals)], FB, 0.8, 0.1)
    assert u.observed_order == pytest.approx(2.0, rel=1e-9) and u.richardson_m == pytest.approx(exact, rel=1e-9)
    assert u.uncertainty_m == pytest.approx(UN.SAFETY * abs(vals[2] - exact), rel=1e-9)
    # a band over a threshold is not stable; an overflow at one resolution is not confirmed
    assert not UN.combine([_level(8, 0.95)], FB, 0.8, 0.1).verdict_stable
    assert not UN.combine([_level(8, 1.2, overflow=0.01, events=1)], FB, 0.8, 0.1).verdict_stable
    two = UN.combine([_level(8, 1.2, 0.010, 1), _level(12, 1.25, 0.013, 1)], FB, 0.8, 0.1)
    assert two.verdict_stable and two.volume_converged is False and not two.settled
    # the volume's band as the run-up's with two runs (the change over r^p - 1, p assumed); its convergence on the change
    assert two.overflow_band_m3_per_m == pytest.approx((0.013 - 0.003 / 0.5, 0.013 + 0.003 / 0.5))
    assert UN.combine([_level(8, 1.2, 0.0120, 1), _level(12, 1.25, 0.0125, 1)], FB, 0.8, 0.1).volume_converged


SLOPED = SLOPING_BANKS


def _forced(tmp_path, name, reservoir, amplitude_m, periods, tier2):
    import yaml

    from reservoir_slosh import api, config
    from reservoir_slosh.motion.synthetic import write_harmonic_record
    from reservoir_slosh.rom.modes import natural_modes

    T1 = 2 * math.pi / natural_modes(api.build_section(reservoir), "exact", 1).modes[0].omega_rad_s
    d = tmp_path / name
    d.mkdir()
    write_harmonic_record(d / "r.txt", amplitude_m, T1, periods * T1, 0.002)
    (d / "cfg.yaml").write_text(yaml.safe_dump({"name": name, "reservoir": reservoir, "analysis": {"modes": 3, "damping": 0.005}, "tier2": tier2,
                                                "ground_motion": {"record": {"file": "r.txt", "format": "columns", "units": "m/s2",
                                                                             "time_column": 0, "column": 1}}}))  # fmt: skip
    cfg, base = config.load(d / "cfg.yaml")
    return api.run_tier2(cfg, base, d / "run")


@pytest.fixture(scope="module")
def gauge_8():
    """The gauge case at 8 per depth (validation.curved_bed.gauge_against_linear), shared by the two tests below."""
    return gauge_against_linear(8)


@pytest.mark.slow
@pytest.mark.xdist_group("gauge_8")
def test_the_gauge_follows_linear_theory_on_sloping_banks(gauge_8):
    """Banks 1:2 and 1:2.5 (1 m bottom, 0.25 m deep) at 8 per depth, forced at omega_1 (table
    motion 2 mm, 5 periods: the linear shoreline peak is 14 mm, 0.46 dx, H/h 0.06), against the
    inviscid linear modal history (the fluid the engine models: Tier 1's history at the config's
    0.5 % damping is 7.5 / 6.7 % lower after the 5 resonant periods, and against it this check read
    +1.2 / -4.1 %, an error hidden by a reference the run does not model). The still water's own
    drift (the same run without forcing) is taken out: it is the engine's, measured +0.066 / +0.047
    dx over the 5 periods (tolerance 0.1 dx). Measured 2026-12-25, left / right: the gauge -6.3 /
    -10.5 %, the particle run-up -10.9 / -15.0 %. Of the gauge's, its reading point (where its
    fluid fraction falls to the threshold on the settled still water, 0.63 dx below the shoreline:
    1.49 / 1.76 dx in from it, where the exact first mode stands at 0.958 / 0.938 of its shoreline
    value; ``reading_point``) is -4.2 / -6.2 % and the engine's numerical damping (0.196 % of
    critical in the same tank's free oscillation, docs/tier2.md) about -3 %: left +0.9 and right
    -1.6 points are unexplained. Tolerances: the measured plus 2 points, the gauge at least 3
    points closer than the particle run-up (measured 4.6 / 4.5 points), the reading point within
    0.5 points of the measured (at the nominal point, 0.5 dx / sin(beta) in, where the gauge's line
    meets a level surface, it would be -3.2 / -4.8 %: not where the gauge reads)."""
    bound = {"left": 0.085, "right": 0.125}
    for side in ("left", "right"):
        g = gauge_8[side]
        print(side, f"gauge {100 * g['gauge']:+.1f} %, particle {100 * g['particle']:+.1f} %, reading point {100 * g['reading_point']:+.1f} %, "
              f"against the damped history {100 * g['gauge_damped']:+.1f} %, still-water drift {g['drift_dx']:+.3f} dx")  # fmt: skip
        assert abs(g["gauge"]) < bound[side] and abs(g["gauge"]) < abs(g["particle"]) - 0.03, (side, g)
        assert abs(g["drift_dx"]) < 0.1
    assert -0.047 < gauge_8["left"]["reading_point"] < -0.037 and -0.067 < gauge_8["right"]["reading_point"] < -0.057  # 1 - 0.958, 1 - 0.938


@pytest.mark.slow
@pytest.mark.xdist_group("gauge_8")
@pytest.mark.xfail(
    strict=True,
    reason="issue 22 target not met: the sub-particle run-up within 3 % of the linear shoreline peak at 8 per depth on banks 1:2 and "
    "1:2.5; measured -6.3 / -10.5 % against inviscid linear theory (the gauge's reading point -4.2 / -6.2 %, the engine's numerical "
    "damping about -3 %, +0.9 / -1.6 points unexplained; docs/tier2.md, 'The gauge against linear theory')",
)
def test_the_gauge_within_3_percent_of_linear_theory_at_8_per_depth(gauge_8):
    """Issue 22's target for the gauge, against the inviscid linear shoreline history (the test above)."""
    assert all(abs(gauge_8[side]["gauge"]) < 0.03 for side in ("left", "right"))


AUTO = {"min_particles_over_freeboard": 0, "tail_s": 0.0, "max_refinements": 1}


@pytest.fixture(scope="module")
def near(tmp_path_factory):
    """The tank below with a 15 mm freeboard under 4 periods of resonance, auto (one refinement)."""
    d = tmp_path_factory.mktemp("near")
    return _forced(d, "near", dict(SLOPED, freeboard=0.015), 0.002, 4, AUTO), d / "near"


@pytest.mark.slow
@pytest.mark.xdist_group("auto_near")
def test_auto_resolution_refines_only_near_a_threshold(tmp_path, near):
    """The same tank under 4 periods of resonance (shoreline peak 12 mm) at 8 per depth first
    (the freeboard rule off, so that the first run is coarse). Freeboard 30 mm: utilisation about
    0.4, one run. Freeboard 15 mm: the band holds 0.8, one refinement (the cap of this test) to 12
    per depth in refinements/ppd_12/, still unsettled: the verdict is the band's upper end's."""
    far = _forced(tmp_path, "far", dict(SLOPED, freeboard=0.03), 0.002, 4, AUTO)
    assert len(far.uncertainty.levels) == 1 and far.uncertainty.verdict_stable and far.folder == "."
    assert far.verdict == "PASS" and not (tmp_path / "far" / "run" / "refinements").exists()
    near, folder = near
    u = near.uncertainty
    assert [lv.particles_per_depth for lv in u.levels] == [8.0, 12.0] and near.folder == "refinements/ppd_12"
    assert near.plan.particles_per_depth == 12.0
    summary = json.loads((folder / "run" / "tier2.json").read_text())
    assert summary["run_folder"] == "refinements/ppd_12" and summary["verdict_stable"] is False
    assert (folder / "run" / "refinements" / "ppd_12" / "tier2.json").is_file()
    assert not u.verdict_stable and u.utilisation_band[0] < 0.8 < u.utilisation_band[1]
    assert near.verdict == "MARGINAL" and "upper end" in u.reason


@pytest.mark.slow
def test_still_water_in_a_surveyed_bowl_stays_nearly_still():
    """A smooth bowl given as a 41-point survey (0.4 m deep, 5 m half-width: depth / half-width
    0.08), Tier 2 at 8 per depth (settled) under no motion for 3 first-mode periods (34 s;
    validation.curved_bed.still_water). Measured: density variation 0.55 % (4.96 % before its
    wall's gentle vertices were left unfilled), the gauge's run-up within 4.7 mm = 0.094 dx, the
    stations within 4.4 mm. Tolerances: 1 %, 0.15 dx, 0.12 dx. (Issue 22 asks for less than 0.5
    mm: not reached; the density diffusion drives most of it, benchmarks/still_water_diffusion.py.)"""
    from reservoir_slosh.validation.curved_bed import still_water

    s = still_water(8, 3)
    dx = s["spacing_m"]
    assert s["max_density_variation"] < 0.01
    for side in ("left", "right"):
        assert s["banks"][side]["max_m"] < 0.15 * dx
    assert s["stations_max_m"] < 0.12 * dx


def test_still_water_stays_stiller_with_the_diffusion_kept_from_the_free_surface():
    """``tier2.delta_surface: false`` (the density diffusion only between particles whose kernel
    support is complete, sph.kernels._support_pass): the sloping-bank tank's still water (1:2 and
    1:2.5 banks, 8 per depth, settled, 5 first-mode periods; validation.curved_bed.still_water)
    keeps each bank's gauge within 0.03 dx of its settled zero at the end. Measured 2026-12-24:
    +0.018 / -0.018 dx, against +0.066 / +0.046 dx with the default (which this bound fails), the
    same as without any diffusion (+0.018 / -0.019 dx; benchmarks/still_water_diffusion.py)."""
    from reservoir_slosh.validation.curved_bed import SLOPING_BANKS, still_water

    s = still_water(8, 5, reservoir=SLOPING_BANKS, tier2={"delta_surface": False})
    for side in ("left", "right"):
        assert abs(s["banks"][side]["end_m"]) < 0.03 * s["spacing_m"], (side, s["banks"][side]["end_m"] / s["spacing_m"])
    assert s["max_density_variation"] < 0.01


@pytest.mark.slow
def test_a_free_oscillation_in_a_surveyed_bowl_keeps_its_frequency_and_amplitude():
    """A free oscillation with moving shorelines over a curved, surveyed bed (issue 22;
    validation/curved_bed.py): the 41-point bowl shaken at T_1 for 2 periods, then free for 3, at 8
    per depth, each shoreline moving about 3 particle spacings (a/h 0.06). Measured (load 1.1): the
    surface's first mode -0.48 % off the exact (FE) frequency with no measurable damping (amplitude
    kept 1.000 over 3 periods), shorelines 3.5 / 3.3 dx, their last free crest 0.94 / 1.12 of the
    first (the gauge's crest-to-crest scatter at a thin film), density variation 0.55 %; at 16 per
    depth -0.13 %, 0.993, 0.95 / 1.00 (docs/tier2.md, "Curved beds"). Tolerances: the issue's 1 %
    and 10 % for the oscillation; the shorelines beyond 2.5 dx (the regime under test) and their
    crests within 15 % (measured 12 %); the density variation under 1 %."""
    from reservoir_slosh.validation.curved_bed import oscillation

    r = oscillation(8, 0.024)
    assert abs(r["surface"]["omega_error_pct"]) < 1.0, r["surface"]
    assert r["surface"]["amplitude_kept"] > 0.9, r["surface"]
    for side in ("left", "right"):
        b = r["banks"][side]
        assert b["excursion_dx"] > 2.5 and abs(b["kept"] - 1) < 0.15, (side, b)
    assert r["max_density_variation"] < 0.01


@pytest.mark.slow
def test_an_asymmetric_section_oscillates_with_little_damping():
    """Issue 22: a vertical wall facing a 1:2 bank (validation/curved_bed.py WALL_AND_BANK), forced at
    T_1 for 2 periods then free for 3, 16 per depth, Tier 1's linear shoreline peak 15 mm (the bank's
    shoreline moving 2 spacings). Measured (load 0.9): damping 0.194 % of critical (the issue asks
    under 0.5 %; the symmetric 1:2 trapezoid of the same size 0.115 %; 0.27 / 0.24 % at a 5 mm
    peak), the first-mode frequency +0.09 % off the exact one. Tolerances: damping 0.35 %
    (1.8 x the measured), frequency 1 %."""
    from reservoir_slosh.validation.curved_bed import WALL_AND_BANK, oscillation

    r = oscillation(16, 0.015, reservoir=WALL_AND_BANK)
    assert r["surface"]["damping_ratio"] < 0.0035 and abs(r["surface"]["omega_error_pct"]) < 1.0, r["surface"]
    assert r["banks"]["right"]["excursion_dx"] > 1.5, r["banks"]


@pytest.mark.slow
@pytest.mark.xdist_group("auto_near")
def test_an_interrupted_refinement_resumes_to_the_same_answer(near, monkeypatch):
    """The near-threshold tank of the test above, Ctrl-C during its refinement (the progress
    callback raises once the 12-per-depth run is a third through): the refinement keeps its
    checkpoint, and the resumed answer equals an uninterrupted run's bit for bit."""
    from reservoir_slosh import api, config

    whole, d = near
    cfg, base = config.load(d / "cfg.yaml")

    runs = {"n": 0, "last": -1.0}

    def stop(t, duration, step, wall):
        if t < runs["last"]:
            runs["n"] += 1  # time went back: the next run (the refinement) started
        runs["last"] = t
        if runs["n"] == 1 and t > duration / 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        api.run_tier2(cfg, base, d / "cut", progress=stop)
    assert (d / "cut" / "refinements" / "ppd_12" / "checkpoint.npz").is_file() and not (d / "cut" / "refinements" / "ppd_12" / "tier2.json").exists()
    from reservoir_slosh.tier2 import run as R

    calls = []
    execute = R.execute

    def spy(cfg, tier1, plan, out, *a, **k):
        calls.append((plan.particles_per_depth, a[2] if len(a) > 2 else k.get("resume")))
        return execute(cfg, tier1, plan, out, *a, **k)

    monkeypatch.setattr(R, "execute", spy)
    again = api.run_tier2(cfg, base, d / "cut", resume=True)
    assert calls == [(8.0, True), (12.0, True)]  # both continued from their checkpoints, neither started again
    assert again.runup_max_m == whole.runup_max_m and again.verdict == whole.verdict
    assert again.uncertainty.utilisation_band == whole.uncertainty.utilisation_band


def test_refining_stops_where_a_finer_run_could_not_settle_the_verdict():
    """From two runs on, a refinement whose band (shrunk by refine_factor^p about the same value)
    would still hold a threshold is not run; one whose band could clear it is; one run alone is
    always refined when unsettled (nothing to extrapolate from)."""
    from types import SimpleNamespace

    from reservoir_slosh.tier2 import resolution as RS

    cfg = {"tier2": {"max_refinements": 2, "refine_factor": 1.5, "max_particles_per_depth": 30}, "analysis": {"marginal_utilisation": 0.8}}
    res = [SimpleNamespace(plan=SimpleNamespace(particles_per_depth=p)) for p in (8.0, 12.0)]
    at = UN.combine([_level(8, 0.80), _level(12, 0.82)], FB, 0.8, 0.1)  # band 0.78-0.86: a finer one (+-0.027) still holds 0.8
    ppd, why = RS.next_resolution(cfg, res, at)
    assert ppd is None and "would still hold the threshold 0.8" in why
    off = UN.combine([_level(8, 0.64), _level(12, 0.70)], FB, 0.8, 0.1)  # band 0.58-0.82 about 0.70: a finer one (+-0.08) clears 0.8
    assert RS.next_resolution(cfg, res, off)[0] == 18.0
    one = UN.combine([_level(8, 0.81)], FB, 0.8, 0.1)
    assert RS.next_resolution(cfg, res[:1], one)[0] == 12.0


SEVERITY = {"PASS": 0, "MARGINAL": 1, "EXCEEDS": 2}


@pytest.mark.slow
def test_a_pond_of_the_verdict_matrix_against_a_run_twice_as_fine(tmp_path):
    """Issue 22's verdict matrix (configs/inventory_verdict_matrix.csv; the whole matrix is
    benchmarks/verdict_matrix.py, docs/tier2.md): pond M06 (6 x 1.0 m, 1:2 banks, freeboard 0.31 m)
    under the matrix's record (Kobe JMA 000 as recorded, its 10 s of strong motion) with the free
    tail cut to 0.5 s (the reduced duration that CI can afford), under `resolution: auto` and again
    at twice its finest particles per depth. Measured: auto one run at 8 per depth, PASS at 0.544
    (band 0.38-0.71), the 16-per-depth reference PASS at 0.560. The auto verdict is the
    reference's (or on its safe side) and its band holds the reference's utilisation."""
    import csv
    from pathlib import Path

    import yaml

    from reservoir_slosh import api, config

    root = Path(__file__).resolve().parent.parent
    with (root / "configs" / "inventory_verdict_matrix.csv").open(encoding="utf-8") as f:
        row = next(r for r in csv.DictReader(f) if r["id"] == "M06")
    reservoir = {k: (row[k] if k == "slope" else float(row[k])) for k in ("surface_width", "depth", "slope", "freeboard", "length")}
    rec_cfg = root / "configs" / "records" / "kobe_matrix.yaml"
    rec = yaml.safe_load(rec_cfg.read_text(encoding="utf-8"))
    rec["file"] = str(rec_cfg.parent / rec["file"])

    def run(name, tier2):
        p = tmp_path / f"{name}.yaml"
        p.write_text(yaml.safe_dump({"name": name, "reservoir": reservoir, "ground_motion": {"record": rec}, "analysis": {"modes": 3, "damping": 0.005},
                                     "tier2": dict(tier2, model="sph", tail_s=0.5, checkpoint_interval_s=1e6)}))  # fmt: skip
        cfg, base = config.load(p)
        return api.run_tier2(cfg, base, tmp_path / name)

    auto = run("auto", {"resolution": "auto"})
    finest = max(lv.particles_per_depth for lv in auto.uncertainty.levels)
    ref = run("reference", {"particles_per_depth": 2 * finest})
    print(auto.verdict, auto.utilisation, auto.uncertainty.utilisation_band, ref.verdict, ref.utilisation)
    assert SEVERITY[auto.verdict] >= SEVERITY[ref.verdict]
    lo, hi = auto.uncertainty.utilisation_band
    assert lo <= ref.utilisation <= hi
