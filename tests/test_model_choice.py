"""Which model gives the Tier 2 verdict (tier2.model: auto | sph | swe | both; docs/swe.md "Model
selection"): the validity rule (swe.validity), the choice (tier2.model_choice), the shallow-water
answer alone as a Tier 2 result, and a screen's cheapest valid model first."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh.cli.main import app
from reservoir_slosh.geometry import Section
from reservoir_slosh.rom.modes import natural_modes
from reservoir_slosh.swe import validity as V
from reservoir_slosh.tier2 import model_choice as MC

ROOT = Path(__file__).resolve().parents[1]


def _rule(section: Section, lid: bool = False) -> V.Validity:
    return V.check(section, float(natural_modes(section, "exact", 1).omega_rad_s[0]), lid)


def test_the_validity_rule_holds_for_a_long_gentle_pond_only():
    """The rule's three conditions (docs/swe.md): the example tameike (80 x 4 m, 1:2.5; kh_1 0.156)
    is inside; a deep pond (h/W 0.2: kh_1 0.6 on the map), a bank steeper than 1:1 and a lid are
    each outside, with the condition named."""
    tameike = _rule(Section.trapezoid(60.0, 4.0, "1:2.5", freeboard=1.0))
    assert tameike.holds and tameike.outside == () and tameike.first_mode_kh == pytest.approx(0.156, abs=0.002)
    deep = _rule(Section.trapezoid(10.0, 4.0, "1:1", freeboard=1.0))
    assert not deep.holds and "not a long wave" in deep.outside[0]
    steep = _rule(Section.trapezoid(76.0, 4.0, "1:2.5", "1:0.5", freeboard=1.0))
    assert not steep.holds and len(steep.outside) == 1 and "steeper than 1:1" in steep.outside[0] and "right" in steep.outside[0]
    one_to_one = _rule(Section.trapezoid(72.0, 4.0, "1:1", freeboard=1.0))  # 1:1 itself is inside (the map's r05_s1, r10_s1)
    assert one_to_one.holds
    covered = _rule(Section.trapezoid(60.0, 4.0, "1:2.5", freeboard=1.0), lid=True)
    assert not covered.holds and "lid" in covered.outside[0]
    # a vertical record that throws the water off the bed (the ground falling faster than g) was
    # inside the rule: the model ran with a negative gravity and its answer stood alone
    sec = Section.trapezoid(60.0, 4.0, "1:2.5", freeboard=1.0)
    w1 = float(natural_modes(sec, "exact", 1).omega_rad_s[0])
    assert V.check(sec, w1, vertical_min_m_s2=-0.9 * 9.81).holds
    lifted = V.check(sec, w1, vertical_min_m_s2=-1.6 * 9.81)
    assert not lifted.holds and lifted.outside == ("the vertical ground acceleration exceeds g downwards (-1.60 g): the model's pressure is "
                                                   "hydrostatic in g + a_v, which has no meaning while the water is thrown off the bed",)  # fmt: skip


def test_the_sph_band_a_shallow_water_answer_implies():
    """Inside the rule SPH's run-up on a bank is taken to be R / 1.65 to R / 0.80 (the map's bank-by-bank
    0.85-1.59 with the stated margins), widened by the answer's own uncertainty; the band's
    utilisation is the larger side's."""
    lo, hi = V.sph_band(1.0, 0.1)
    assert lo == pytest.approx(0.9 / 1.65) and hi == pytest.approx(1.1 / 0.80)
    assert V.sph_band(0.05, 0.1)[0] == 0.0
    u = V.utilisation_band({"left": 0.5, "right": 0.3}, 0.0, {"left": 1.0, "right": 0.5})
    assert u == pytest.approx((0.6 / 1.65, 0.6 / 0.80))


#: the map of docs/swe.md ("Against SPH", benchmarks/swe_vs_sph.py, and "Model selection"; SPH at 16 per depth): run-up left, right [m] of SPH and of the
#: shallow-water answer with its uncertainty [m] (resonant cells: the higher bank only; the overflow cell's uncertainty was not kept)
MAP_INSIDE = {
    "r03_s2.5 SCT": ((0.427, 0.460), (0.463, 0.392), 0.021),
    "r05_s2.5 SCT": ((0.467, 0.418), (0.468, 0.401), 0.016),
    "r10_s2.5 SCT": ((0.290, 0.242), (0.424, 0.384), 0.004),
    "r05_s1 SCT": ((0.799, 0.874), (0.772, 0.844), 0.015),
    "r10_s1 SCT": ((0.807, 0.807), (0.851, 0.781), 0.041),
    "80 x 4 1:2.5 resonant 0.1 m": ((0.548,), (0.492,), 0.056),
    "80 x 4 1:2.5 resonant 0.2 m": ((1.413,), (1.374,), 0.187),
    "80 x 4 1:2.5 resonant 0.2 m, freeboard 1 m": ((1.152, 1.147), (1.173, 1.179), 0.0),
    "r10_s1 resonant 0.1 m": ((1.186, 1.194), (1.586, 1.540), 0.365),
    "R03 of the realistic inventory (60 x 5 m, 1:3), SPH at 16": ((0.368, 0.393), (0.381, 0.438), 0.044),
}


def test_the_rules_band_holds_on_every_mapped_cell_inside_it_and_not_at_the_failure():
    """Every cell of the map inside the rule has SPH's run-up, bank by bank, inside the band the
    shallow-water answer implies (the band is the evidence's, with its margins: narrowing it below
    the measured 0.85-1.59 fails here); the failure the rule excludes (the 80 x 4 m rectangle under
    resonance, vertical walls: SPH 0.591 m against 0.321 m) lies outside the band."""
    for name, (sph, swe, u) in MAP_INSIDE.items():
        for a, b in zip(sph, swe):
            lo, hi = V.sph_band(b, u)
            assert lo <= a <= hi, (name, a, lo, hi)
    assert not V.sph_band(0.321, 0.0)[0] <= 0.591 <= V.sph_band(0.321, 0.0)[1]
    assert not _rule(Section.trapezoid(80.0, 4.0, 0.0, freeboard=2.0)).holds


def _swe(runup: float, unc: float = 0.01):
    return SimpleNamespace(runup_max_m={"left": runup, "right": runup}, uncertainty_m=unc)


def test_auto_keeps_the_shallow_water_verdict_only_where_it_is_clear_and_valid():
    """auto: a valid section whose SPH band gives one verdict keeps the shallow-water answer; a band
    across a threshold, or a section outside the rule, runs SPH; swe keeps the answer whatever the
    rule says (the reasons name what is outside); both always runs SPH; sph and a lid need no answer."""
    fb = {"left": 1.0, "right": 1.0}
    inside = _rule(Section.trapezoid(60.0, 4.0, "1:2.5", freeboard=1.0))
    outside = _rule(Section.trapezoid(10.0, 4.0, "1:1", freeboard=1.0))
    clear = MC.after("auto", inside, _swe(0.48), fb, 0.8)  # band 0.28-0.61: PASS
    assert (clear.model, clear.runs_sph, clear.runs_swe) == ("swe", False, True) and "PASS" in clear.reasons[0]
    near = MC.after("auto", inside, _swe(0.70), fb, 0.8)  # band 0.42-0.89: PASS to MARGINAL
    assert (near.model, near.runs_sph) == ("sph", True) and "spans PASS to MARGINAL" in near.reasons[0]
    far_over = MC.after("auto", inside, _swe(1.80), fb, 0.8)  # band 1.08-2.26: EXCEEDS on both ends
    assert far_over.model == "swe" and "EXCEEDS" in far_over.reasons[0]
    invalid = MC.after("auto", outside, _swe(0.10), fb, 0.8)
    assert invalid.model == "sph" and "not a long wave" in invalid.reasons[0]
    forced = MC.after("swe", outside, _swe(0.10), fb, 0.8)
    assert forced.model == "swe" and not forced.runs_sph and any("outside the validity rule" in r for r in forced.reasons)
    both = MC.after("both", inside, _swe(0.48), fb, 0.8)
    assert (both.model, both.runs_sph, both.runs_swe) == ("sph", True, True)
    assert MC.before("sph", False).runs_swe is False and MC.before("auto", True).model == "sph" and MC.before("auto", False) is None


def test_a_screens_cost_estimate_knows_both_models():
    """The queue's estimate (batch.escalation.tier2_cost_hours): auto costs the shallow-water answer
    alone for a long gentle pond whose Tier 1 utilisation is clear of the thresholds, that plus SPH
    where it is not or the pond is outside the rule, and the answer is a small fraction of SPH's."""
    from reservoir_slosh.batch.escalation import tier2_cost_hours

    h, f, W, T = np.array([4.0, 4.0, 4.0]), np.array([1.0, 1.0, 1.0]), np.array([80.0, 80.0, 20.0]), np.array([25.8, 25.8, 6.0])
    wave = np.array([0.4, 0.75, 0.4])  # clear; near MARGINAL; clear but deep (kh_1 > pi/10)
    th = np.array([68.2, 68.2, 68.2])
    sph = tier2_cost_hours(h, f, W, T, 60.0, wave, {"model": "sph"}, th, th)
    swe = tier2_cost_hours(h, f, W, T, 60.0, wave, {"model": "swe"}, th, th)
    auto = tier2_cost_hours(h, f, W, T, 60.0, wave, {"model": "auto"}, th, th)
    assert auto[0] == pytest.approx(swe[0]) and auto[1] == pytest.approx(swe[1] + sph[1]) and auto[2] == pytest.approx(swe[2] + sph[2])
    assert swe[0] < 0.1 * sph[0] and 3600 * swe[0] < 5.0


def test_assess_with_model_auto_answers_the_tameike_by_the_shallow_water_model(tmp_path):
    """The example tameike (inside the rule, run-up 0.48 m against 1 m of freeboard) under
    --model auto: the shallow-water answer gives the Tier 2 verdict alone, no SPH run is made (no
    particles, probes or checkpoint), and the run folder has its summary, history, figure and report,
    which say which model and why. ``--animate`` (SPH snapshots drawn) is answered with a note, not
    silence."""
    out = tmp_path / "run"
    r = CliRunner().invoke(app, ["assess", str(ROOT / "configs" / "tameike_sct1985.yaml"), "--tier", "2", "--model", "auto", "--out", str(out), "--animate"])
    assert r.exit_code == 0, r.output
    s = json.loads((out / "tier2.json").read_text())
    assert s["model"] == "swe" and s["verdict"] == "PASS" and s["model_choice"]["model"] == "swe" and s["model_choice"]["validity"]["holds"]
    assert s["runup_max_m"]["left"] == pytest.approx(0.48, abs=0.03) and 0 < s["runup_uncertainty_m"] < 0.02
    assert s["tier_discrepancy"]["tier2_model"] == "shallow water" and "shallow water run-up" in s["tier_discrepancy"]["statement"]
    for f in ("shallow_water.csv", "runup.png", "report.html", "tier1.json", "inputs.json", "section.json", "config.resolved.yaml"):
        assert (out / f).is_file(), f
    assert not (out / "probes.csv").exists() and not (out / "checkpoint.npz").exists() and not (out / "snapshots").exists()
    html = (out / "report.html").read_text()
    assert "Tier 2 (the shallow-water model under the record)" in html and "No SPH run was made" in html
    assert "Tier 2 by the shallow-water model" in r.output and "Tier 2 verdict: PASS" in r.output
    assert "note: no animation.gif: they draw the SPH run's snapshots, and the shallow-water model answered without one" in r.output, r.output
    assert not (out / "animation.gif").exists()
    # `probe` re-measures an SPH run's particles: this folder has none, and the refusal says where its histories are
    r = CliRunner().invoke(app, ["probe", str(out)])
    assert r.exit_code == 2 and "shallow_water.csv" in r.output and "missing plan.json" not in r.output, r.output


def test_a_bad_model_is_refused(tmp_path):
    """--model (or --tier2-model of a screen, or tier2.model in a config) outside auto | sph | swe | both,
    or --model given with an SPH scene: exit 2, one line naming the quantity, nothing written."""
    r = CliRunner().invoke(app, ["assess", str(ROOT / "configs" / "tameike_sct1985.yaml"), "--tier", "2", "--model", "fast", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "--model" in r.output and not (tmp_path / "o").exists()
    scene = next((ROOT / "configs" / "scenes").glob("*.yaml"))
    r = CliRunner().invoke(app, ["simulate", str(scene), "--model", "swe", "--out", str(tmp_path / "s")])
    assert r.exit_code == 2 and "--model" in r.output and not (tmp_path / "s").exists()
    r = CliRunner().invoke(app, ["screen", str(ROOT / "configs" / "inventory_tier2.csv"), "--tier2-model", "fast", "--out", str(tmp_path / "scr")])
    assert r.exit_code == 2 and "--tier2-model" in r.output and "auto | sph | swe | both" in r.output and not (tmp_path / "scr").exists()
    raw = yaml.safe_load((ROOT / "configs" / "tameike_sct1985.yaml").read_text())
    raw["ground_motion"]["record"]["file"] = str(ROOT / "configs" / raw["ground_motion"]["record"]["file"])
    raw["tier2"]["model"] = "fast"
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(raw))
    r = CliRunner().invoke(app, ["check", str(tmp_path / "c.yaml")])
    assert r.exit_code == 2 and "tier2.model" in r.output and "Traceback" not in r.output


def _gentle_inventory(tmp_path: Path) -> tuple[Path, Path]:
    rec = yaml.safe_load((ROOT / "configs" / "tameike_sct1985.yaml").read_text())["ground_motion"]["record"]
    rec["file"] = str(ROOT / "configs" / rec["file"])
    (tmp_path / "rec.yaml").write_text(yaml.safe_dump(rec))
    (tmp_path / "inv.csv").write_text("id,surface_width,depth,slope,freeboard,length,spectrum\nG1,80,4.0,1:2.5,1.0,150,jra:2-I:II:A\n")
    return tmp_path / "inv.csv", tmp_path / "rec.yaml"


def test_a_screen_takes_the_shallow_water_model_where_it_is_valid_and_keys_the_model(tmp_path, monkeypatch):
    """A screen's default model is auto: a long gentle pond's Tier 2 is the shallow-water answer
    (results.csv says which model, its two grids as its resolutions; the Tier 1 against Tier 2
    figure names that model, not SPH). The model is an input: the same screen resumed under another
    --tier2-model runs the pond again rather than answer from the stored row."""
    import matplotlib.axes

    inv, rec = _gentle_inventory(tmp_path)
    out = tmp_path / "screen"
    args = ["screen", str(inv), "--out", str(out), "--record-config", str(rec), "--tier2", "all", "--workers", "1"]
    labels = []
    real = matplotlib.axes.Axes.set_ylabel
    monkeypatch.setattr(matplotlib.axes.Axes, "set_ylabel", lambda self, text, *a, **k: labels.append(text) or real(self, text, *a, **k))
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output
    assert (out / "tier1_vs_tier2.png").is_file() and "Tier 2 utilisation (run-up / freeboard, record, by the shallow-water model)" in labels, labels
    monkeypatch.undo()
    args.append("--no-plots")
    row = next(csv.DictReader((out / "results.csv").open(encoding="utf-8")))
    assert row["tier2_model"] == "swe" and row["tier2_verdict"] == "PASS" and row["tier2_resolutions"] == "100c 200c"
    assert float(row["swe_runup_m"]) == pytest.approx(float(row["runup_max_m"])) and row["final_verdict"] == "PASS"
    first = json.loads((out / "tier2" / "G1" / "tier2.json").read_text())["provenance"]["config_sha256"]
    r = CliRunner().invoke(app, args + ["--resume", "--tier2-model", "swe"])
    assert r.exit_code == 0, r.output
    again = json.loads((out / "tier2" / "G1" / "tier2.json").read_text())
    assert again["model_choice"]["requested"] == "swe" and again["provenance"]["config_sha256"] != first
    assert "0 already done" in r.output


def test_a_failing_shallow_water_answer_alone_fails_the_run_in_one_line(tmp_path, monkeypatch):
    """tier2.model swe with the shallow-water model failing (made to raise): the run fails with one
    line naming the model and the cause (exit 4, a failed run; no traceback) and leaves no result behind;
    under auto the same failure leaves SPH to decide (tests/test_tier2.py has both's)."""
    from reservoir_slosh.swe import hybrid

    def broken(*a, **k):
        raise FloatingPointError("made to fail")

    monkeypatch.setattr(hybrid, "assess", broken)
    out = tmp_path / "run"
    r = CliRunner().invoke(app, ["assess", str(ROOT / "configs" / "tameike_sct1985.yaml"), "--tier", "2", "--model", "swe", "--out", str(out)])
    assert r.exit_code == 4 and "tier2.model swe: the shallow-water model failed (FloatingPointError: made to fail)" in r.output
    assert "Traceback" not in r.output and not (out / "tier2.json").exists()
    assert not out.exists() or not any(p.name for p in out.iterdir() if not p.name.startswith("."))


def test_check_estimates_the_shallow_water_answer_under_model_swe(tmp_path):
    """`check` of a config under tier2.model swe estimates the shallow-water answer (about a second
    on the tameike), not the SPH run: a time limit of 10 s that refuses the tameike's SPH plan (about
    15 s) passes the same config under swe."""
    raw = yaml.safe_load((ROOT / "configs" / "tameike_sct1985.yaml").read_text())
    raw["ground_motion"]["record"]["file"] = str(ROOT / "configs" / raw["ground_motion"]["record"]["file"])
    raw["limits"] = {"max_tier2_time_h": 10.0 / 3600}
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump(raw))
    r = CliRunner().invoke(app, ["check", str(cfg)])
    assert r.exit_code == 2 and "SPH" in r.output
    raw["tier2"]["model"] = "swe"
    cfg.write_text(yaml.safe_dump(raw))
    r = CliRunner().invoke(app, ["check", str(cfg)])
    assert r.exit_code == 0 and "ok:" in r.output and "the shallow-water answer" in r.output, r.output
