"""Tier 1 assessment: hand-checkable numbers, time history vs spectrum, config validation, CLI."""

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh import api, config
from reservoir_slosh.cli.main import app
from reservoir_slosh.errors import InputError, InputErrors
from reservoir_slosh.geometry import Section
from reservoir_slosh.motion.readers import read_record
from reservoir_slosh.motion.spectra import response_spectrum
from reservoir_slosh.jsonio import to_jsonable
from reservoir_slosh.rom import response
from reservoir_slosh.rom.modes import natural_modes

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).parent / "data"
runner = CliRunner()


def write_cfg(tmp_path, cfg, name="c.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(cfg))
    return p


def rect_cfg(**over):
    c = {
        "name": "rectangle",
        "reservoir": {"bottom_width": 20.0, "depth": 5.0, "slope": 0, "freeboard": 1.0},
        "ground_motion": {"spectrum": {"type": "eurocode8", "agR_g": 0.3, "ground": "C"}},
        "analysis": {"modes": 1, "damping": 0.005},
    }
    for k, v in over.items():
        c[k] = v
    return c


def test_rectangle_by_hand(tmp_path):
    """Rectangle, mode 1: eta = (4 L / pi^2) Sa(T1) / g, with EC8 Sa at 0.5 % read by hand (docs/tier1.md)."""
    p = write_cfg(tmp_path, rect_cfg())
    cfg, base = config.load(p)
    r = api.assess(cfg, base).to_json()
    L, h, g = 20.0, 5.0, 9.81
    k = math.pi / L
    T1 = 2 * math.pi / math.sqrt(g * k * math.tanh(k * h))
    assert r["modes"][0]["period_s"] == pytest.approx(T1, rel=1e-4)
    # EC8 type 1 ground C: S 1.15, TC 0.6, TD 2.0; T1 > 4 s -> constant-Sd rule from 4 s
    ag = 0.3 * g
    sa = ag * 1.15 * math.sqrt(10 / 5.5) * 2.5 * 0.6 * 2.0 / 16.0 * (4.0 / T1) ** 2
    assert r["modes"][0]["psa_m_s2"] == pytest.approx(sa, rel=1e-4)  # PSa ~ T^-2; FE T1 to 1e-5
    assert r["wave_height_m"]["right"] == pytest.approx(4 * L / math.pi**2 * sa / g, rel=5e-4)
    assert r["modes"][0]["long_period_rule"]
    assert any("long-period rule" in w for w in r["warnings"])


def test_single_mode_time_history_matches_spectrum():
    """The peak of the linear modal time history equals F Sa / g for a single mode (same recursion)."""
    rec = read_record(DATA / "RSN1106_KOBE_KJM000.AT2")
    modal = natural_modes(Section.trapezoid(30.0, 5.0, "1:0.5"), "exact", 1)
    T1 = modal.period_s[0]
    th = response.modal_time_history(modal, rec.padded(3 * T1).acc, rec.dt, 0.005)
    rs = response_spectrum(rec, [T1], 0.005)
    hs = response.spectral_wave_heights(modal, rs.psa_m_s2)
    # the padded tail is sampled at dt; the spectrum's post-record peak is analytic
    assert np.abs(th.eta_right_m).max() == pytest.approx(hs.right_m, rel=1e-4)
    assert np.abs(th.eta_left_m).max() == pytest.approx(hs.left_m, rel=1e-4)


def test_verdicts_and_utilisation():
    assert response.verdict(0.5) == "PASS"
    assert response.verdict(0.85) == "MARGINAL"
    assert response.verdict(1.01) == "EXCEEDS"
    assert response.verdict(0.85, marginal=0.9) == "PASS"
    assert response.combine([3.0, 4.0]) == 5.0
    assert response.combine([3.0, -4.0], "abs") == 7.0


def test_example_configs_run():
    for name in ("tameike_jra_level2.yaml", "treatment_basin_kobe.yaml"):
        cfg, base = config.load(ROOT / "configs" / name)
        r = api.assess(cfg, base).to_json()
        assert r["verdict"] in ("PASS", "MARGINAL", "EXCEEDS")
        assert len(r["modes"]) == 3
        json.dumps(to_jsonable(r))


def test_config_errors_reported_at_once(tmp_path):
    bad = rect_cfg()
    bad["reservoir"]["depth"] = -3
    bad["reservoir"]["slope"] = 95
    bad["reservoir"]["colour"] = "blue"
    bad["analysis"]["damping"] = 2
    p = write_cfg(tmp_path, bad)
    with pytest.raises(InputErrors) as e:
        config.load(p)
    msg = str(e.value)
    assert "reservoir.depth: must be > 0 m, got -3" in msg
    assert "reservoir.slope" in msg
    assert "reservoir.colour" in msg and "unknown key" in msg
    assert "analysis.damping" in msg
    assert len(e.value.errors) == 4


def test_cross_field_errors(tmp_path):
    c = rect_cfg()
    c["reservoir"]["surface_width"] = 30.0
    c["ground_motion"]["record"] = {"file": "missing.AT2"}
    with pytest.raises(InputErrors) as e:
        config.load(write_cfg(tmp_path, c))
    msg = str(e.value)
    assert "bottom_width" in msg and "ground_motion" in msg and "missing.AT2" in msg


def test_surface_width_form_and_too_narrow(tmp_path):
    c = rect_cfg()
    del c["reservoir"]["bottom_width"]
    c["reservoir"].update(surface_width=80.0, depth=4.0, slope="1:2.5")
    cfg, base = config.load(write_cfg(tmp_path, c))
    assert api.build_section(cfg["reservoir"], base).bottom_width == pytest.approx(60.0)
    c["reservoir"]["surface_width"] = 10.0
    cfg, base = config.load(write_cfg(tmp_path, c))
    with pytest.raises(Exception, match="surface_width"):
        api.build_section(cfg["reservoir"], base)


def _record_cfg(tmp_path, freeboard=0.6, scale=None):
    shutil.copy(DATA / "RSN1106_KOBE_KJM000.AT2", tmp_path / "kobe.AT2")
    c = rect_cfg()
    c["reservoir"] = {"bottom_width": 30.0, "depth": 5.0, "slope": "1:0.5", "freeboard": freeboard}
    c["ground_motion"] = {"record": {"file": "kobe.AT2"}}
    if scale:
        c["ground_motion"]["record"]["scale_to_pga_g"] = scale
    c["analysis"] = {"modes": 3}
    return write_cfg(tmp_path, c)


def test_cli_assess_json_equals_api(tmp_path):
    p = _record_cfg(tmp_path)
    res = runner.invoke(app, ["assess", str(p), "--json"])
    assert res.exit_code == 0, res.output
    d = json.loads(res.stdout)
    cfg, base = config.load(p)
    expect = json.loads(json.dumps(to_jsonable(api.assess(cfg, base, p).to_json())))
    for x in (d, expect):  # the time it took and when it ran differ between the two runs
        x.pop("wall_time_s")
        x["provenance"].pop("date_utc")
    assert d == expect
    assert d["verdict"] and d["modes"][0]["period_s"] > 0 and "wave_height_m" in d
    assert "time_history" in d


def test_cli_exit_codes_and_outputs(tmp_path):
    p = _record_cfg(tmp_path, freeboard=0.1)
    out = tmp_path / "run"
    res = runner.invoke(app, ["assess", str(p), "--out", str(out), "--fail-on-exceed"])
    assert res.exit_code == 3, res.output
    for f in ("tier1.json", "report.html", "spectrum.png", "section.png", "time_history.png"):
        assert (out / f).stat().st_size > 500, f
    html = (out / "report.html").read_text()
    assert "EXCEEDS" in html and "data:image/png;base64" in html
    assert json.loads((out / "tier1.json").read_text())["verdict"] == "EXCEEDS"
    # bad config: exit 2, one message per problem, nothing written
    bad = rect_cfg()
    bad["reservoir"]["depth"] = -3
    pb = write_cfg(tmp_path, bad, "bad.yaml")
    out2 = tmp_path / "run2"
    res = runner.invoke(app, ["assess", str(pb), "--out", str(out2)])
    assert res.exit_code == 2
    assert "reservoir.depth: must be > 0 m, got -3" in res.output and "Traceback" not in res.output
    assert not out2.exists()
    res = runner.invoke(app, ["check", str(pb)])
    assert res.exit_code == 2
    assert runner.invoke(app, ["check", str(p)]).exit_code == 0


def test_cli_spectrum_json_keys():
    res = runner.invoke(app, ["spectrum", str(DATA / "elcentro1940_NS_g.dat"), "--units", "g", "--json", "--periods", "0.5,1,50"])
    assert res.exit_code == 0, res.output
    d = json.loads(res.stdout)
    assert d["pga_m_s2"] == pytest.approx(0.3487 * 9.81, rel=2e-3)
    assert len(d["period_s"]) == len(d["psa_m_s2"]) == len(d["sa_m_s2"]) == len(d["sd_m"]) == 3
    w = 2 * np.pi / np.array(d["period_s"])
    np.testing.assert_allclose(d["psa_m_s2"], w**2 * np.array(d["sd_m"]), rtol=1e-12)  # psa is the pseudo one; sa the true peak
    res = runner.invoke(app, ["spectrum", str(DATA / "elcentro1940_NS_g.dat"), "--json"])
    assert res.exit_code == 2 and "units" in res.output


def test_nonlinearity_flags_fire():
    nl = response.nonlinearity(height_m=1.0, depth_m=4.0, surface_width_m=80.0)
    assert nl.steep and nl.shallow_nonlinear
    nl = response.nonlinearity(height_m=0.05, depth_m=10.0, surface_width_m=20.0)
    assert not nl.steep and not nl.shallow_nonlinear


def test_tier1_path_does_not_import_numba_or_scipy_signal():
    """The CLI's Tier 1 path stays free of numba (no compilation on `assess` / `frequency`) and of
    scipy.signal (its import cost more than a whole assessment: issue 15), with a design spectrum
    and with a record."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from typer.testing import CliRunner\n"
        "from reservoir_slosh.cli.main import app\n"
        f"for c in ({str(ROOT / 'configs' / 'tameike_jra_level2.yaml')!r}, {str(ROOT / 'configs' / 'treatment_basin_kobe.yaml')!r}):\n"
        "    r = CliRunner().invoke(app, ['assess', c, '--json'])\n"
        "    assert r.exit_code == 0, r.output\n"
        "r = CliRunner().invoke(app, ['frequency', '-L', '10', '-h', '2', '-s', '30', '--json'])\n"
        "assert r.exit_code == 0, r.output\n"
        "print('numba' in sys.modules, 'scipy.signal' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "False False"


def test_assess_surveyed_profile_and_table_spectrum(tmp_path):
    """A surveyed bed profile (asymmetric) under a user spectrum table: both shorelines are checked
    and the larger utilisation governs."""
    (tmp_path / "bed.csv").write_text("x,z\n0,101.5\n6,99\n20,97\n28,97\n31,101.5\n")
    (tmp_path / "spec.csv").write_text("T,Sa\n0.1,0.4\n1.0,0.8\n5.0,0.2\n")
    c = {
        "reservoir": {"profile": "bed.csv", "water_level": 100.8, "freeboard": 0.7},
        "ground_motion": {"spectrum": {"type": "table", "file": "spec.csv", "units": "g", "damping": 0.05}},
    }
    cfg, base = config.load(write_cfg(tmp_path, c))
    r = api.assess(cfg, base).to_json()
    assert r["section"]["kind"] == "polygon"
    assert r["modes"][0]["symmetry"] == "none"
    hl, hr = r["wave_height_m"]["left"], r["wave_height_m"]["right"]
    assert hl != pytest.approx(hr, rel=1e-3)  # asymmetric banks: different run-up factors
    assert r["utilisation"]["max"] == pytest.approx(max(hl, hr) / 0.7)
    assert not [w for w in r["warnings"] if "surveyed top" in w]  # the freeboard is the survey's ends' height


def test_a_freeboard_above_the_surveyed_banks_is_warned():
    """A profile whose banks end 0.7 m above the water, given a freeboard of 1.2 m: the verdict
    was against a crest the survey does not show (Tier 2 extends the banks to it), with no word."""
    from reservoir_slosh.tier1.checks import section_warnings

    x = [0, 6, 20, 28, 31]
    both = Section.from_profile(x, [101.5, 99, 97, 97, 101.5], 100.8, freeboard=1.2)
    assert [w for w in section_warnings(both) if "surveyed top" in w] == [
        "the freeboard 1.2 m is above the left and right banks' surveyed tops (0.7 m above the water level): the answer takes a crest "
        "the survey does not show (Tier 2 extends the bank along its last surveyed segment up to it); give a survey that reaches "
        "the crest, or leave freeboard out to take the survey's ends"]  # fmt: skip
    one = Section.from_profile(x, [101.5, 99, 97, 97, 102.5], 100.8, freeboard=1.2)
    assert [w.split(":")[0] for w in section_warnings(one)] == ["the freeboard 1.2 m is above the left bank's surveyed top (0.7 m above the water level)"]
    assert not section_warnings(Section.from_profile(x, [101.5, 99, 97, 97, 102.5], 100.8, freeboard=0.705))  # within the 1 cm of a survey's rounding
    assert not section_warnings(Section.from_profile(x, [101.5, 99, 97, 97, 102.5], 100.8))  # the ends' own heights


def test_assess_tier_2_needs_a_record_and_a_run_folder(tmp_path):
    cfg = str(ROOT / "configs" / "tameike_jra_level2.yaml")
    r = CliRunner().invoke(app, ["assess", cfg, "--tier", "3"])
    assert r.exit_code == 2 and "--tier: must be 1, 2 or auto" in r.output
    r = CliRunner().invoke(app, ["assess", cfg, "--tier", "2"])
    assert r.exit_code == 2 and "--out" in r.output
    r = CliRunner().invoke(app, ["assess", cfg, "--tier", "2", "--out", str(tmp_path / "run")])
    assert r.exit_code == 2 and "ground_motion.record" in r.output and "spectrum has no time history" in r.output
    assert not (tmp_path / "run").exists()  # nothing half-written
    # auto: Tier 1 does not call for Tier 2 here (PASS), so no record is needed
    r = CliRunner().invoke(app, ["assess", cfg, "--tier", "auto"])
    assert r.exit_code == 0 and "Tier 2 not needed" in r.output


def test_record_usability_warnings(tmp_path):
    """Issue 14: Tier 1 says when the record cannot carry the answer. The Kobe JMA record (150 s,
    PGA 0.83 g) under the 30 x 5 m basin (T1 = 8.6 s): scaled to 0.02 g (x0.024) it is outside the
    0.25-4 scaling range; high-passed at 0.5 Hz its content at T1 is gone; cut to 20 s it holds
    fewer than 4 first-mode cycles. The record as read raises none of these."""
    import yaml

    base = yaml.safe_load(_record_cfg(tmp_path).read_text())

    def warnings_of(**rec):
        c = dict(base)
        c["ground_motion"] = {"record": dict(base["ground_motion"]["record"], **rec)}
        cfg, b = config.load(write_cfg(tmp_path, c, "w.yaml"))
        return api.assess(cfg, b).warnings

    plain = warnings_of()
    assert not any("scaled by" in w or "high-pass" in w or "cycles of shaking" in w for w in plain)
    assert any("scaled by x0.024" in w for w in warnings_of(scale_to_pga_g=0.02))
    assert any("past the record's high-pass corner (0.5 Hz" in w for w in warnings_of(bandpass_hz=[0.5, None]))
    assert any("fewer than 4 cycles of shaking" in w for w in warnings_of(window_s=[0.0, 20.0]))
    # a window cut mid-motion (2-12 s, baseline-corrected, ends at 18 % of the PGA) is a step the answer feels: warned,
    # and more so under a high-pass filter (docs/tier1.md, "Record processing"); 0-20 s ends quietly
    assert not any("cut mid-motion" in w for w in plain + warnings_of(window_s=[0.0, 20.0]))
    cut = [w for w in warnings_of(window_s=[2.0, 12.0]) if "cut mid-motion" in w]
    assert len(cut) == 1 and cut[0].startswith("the record ends at 1.43 m/s2 (18 % of its PGA): cut mid-motion") and "high-pass" not in cut[0], cut
    assert any("cut mid-motion" in w and "a high-pass filter on the cut record multiplies it" in w
               for w in warnings_of(window_s=[2.0, 12.0], bandpass_hz=[0.1, None]))  # fmt: skip
    assert not any("cut mid-motion" in w for w in warnings_of(window_s=[2.0, 12.0], taper_s=0.5))  # the remedy the warning names
    with pytest.raises(InputError, match=r"taper_s: must be in \[0, 5\] s \(half the record.s 10 s"):
        warnings_of(window_s=[2.0, 12.0], taper_s=6.0)
    with pytest.raises(InputError, match=r"bandpass.f_low: must be in \[5e-05, 25\) Hz"):
        warnings_of(bandpass_hz=[1e-9, None])  # was an internal error (scipy: singular matrix)


def test_json_names_the_pseudo_spectral_acceleration(tmp_path):
    """`psa_*` keys (PSa = omega^2 Sd), never a bare `sa_*` for the pseudo value (issue 14)."""
    r = api.assess(*config.load(_record_cfg(tmp_path))).to_json()
    m = r["modes"][0]
    w = m["omega_rad_s"]
    assert "psa_m_s2" in m and "sa_m_s2" not in m and "psa_1_m_s2" in r["method_comparison"]
    assert "PSa" in r["ground_motion"]["spectral_quantity"]
    rec = read_record(tmp_path / "kobe.AT2")
    rs = response_spectrum(rec.baseline_corrected(0), [m["period_s"]], 0.005)
    assert m["psa_m_s2"] == pytest.approx(w * w * rs.sd_m[0], rel=1e-9)


def test_api_650_worked_chain():
    """API 650 Annex E on a published freeboard sheet (D = 4.5 m, H = 3.14 m; K = 1.5, I = 1.5,
    S_1 = 0.2875 g, F_v = 1.8, Q = 1, site class D): K_s 0.5814, T_c 2.220 s, A_f = K S_D1 I / T_c
    0.5245 g, delta_s 0.991 m (the sheet's 0.581411, 2.220045, 0.524483, 0.991272)."""
    from reservoir_slosh.tier1 import codes

    ks = codes.api650_ks(4.5, 3.14)
    tc = codes.api650_period(4.5, 3.14)
    af = 1.5 * (1.0 * 1.8 * 0.2875) * 1.5 / tc
    assert ks == pytest.approx(0.581411, abs=5e-6) and tc == pytest.approx(2.220045, abs=5e-6)
    assert af == pytest.approx(0.524483, abs=5e-6) and codes.api650_height(4.5, af) == pytest.approx(0.991272, abs=5e-6)


@pytest.mark.parametrize("width, depth", [(10.0, 2.5), (40.0, 2.0)])
def test_the_exact_modes_of_a_rectangle_give_8_over_pi_squared(width, depth):
    """A rectangular section: the exact first mode's shoreline factor is (8 / pi^2) L (L the
    half-width), the coefficient the codes approximate (EC8 0.84, ACI 1.0), to 0.1 %; and its
    period is the rectangular tank's."""
    from reservoir_slosh.rom.modes import natural_modes
    from reservoir_slosh.tier1 import codes

    sec = Section.trapezoid(width, depth, 0.0, freeboard=1.0)
    m = natural_modes(sec, "exact", 1).modes[0]
    assert abs(m.wave_height_factor_right_m) / (0.5 * width) == pytest.approx(8 / math.pi**2, rel=1e-3)
    assert m.period_s == pytest.approx(codes.rectangular_period(0.5 * width, depth, 9.81), rel=1e-3)


def test_tier1_lists_the_code_formulas_beside_the_exact_height():
    """The example tameike (JRA Level 2): every formula's row with its inputs and its difference
    from the exact height; the unverified coefficients say so."""
    cfg, base = config.load(ROOT / "configs" / "tameike_jra_level2.yaml")
    r = api.assess(cfg, base)
    rows = {c.code: c for c in r.code_formulas}
    assert len(rows) == 5 and all(c.exact_height_m == r.heights.max_m for c in rows.values())
    rect = rows["rectangular tank, linear theory"]
    assert rect.length_m == pytest.approx(40.0) and rect.height_m == pytest.approx(8 / math.pi**2 * 40.0 * rect.psa_m_s2 / 9.81)
    assert rows["Eurocode 8-4 Annex A (rectangular)"].height_m / rect.height_m == pytest.approx(0.84 * math.pi**2 / 8)
    assert {c.code for c in rows.values() if not c.verified} == {"Eurocode 8-4 Annex A (rectangular)", "ACI 350.3 (rectangular)",
                                                                  "velocity spectrum (Japanese tank practice)"}  # fmt: skip
    j = r.to_json()["code_formulas"]
    assert [x["code"] for x in j] == list(rows) and all("difference_from_exact" in x for x in j)


def test_the_modal_truncation_check_finds_the_short_period_modes_of_steep_banks(tmp_path):
    """docs/tier1.md "Modal truncation": a 40 x 4 m pond with 1:1 banks under the SCT 1985 record
    at 0.4 g (60 s window). With 3 modes the spectral height is 0.410 m and the linear history's
    peak 0.481 m; solved again with 10 modes, 0.566 and 0.877 m (+82 %; SPH at 16 per depth gives
    0.807 m: the record's 2 s waves on steep banks, not nonlinearity), and with 20, 0.566 and 0.872
    m (10 were enough), so Tier 1 (analysis.modes: auto) takes those modes and says so; a count the
    config gives is kept, with the warning. On the example tameike (1:2.5) the
    same check moves the height +5 % and the history -6 %: no warning, no second step, 3 modes."""
    import yaml

    from reservoir_slosh import api, config

    rec = {"file": str(ROOT / "configs" / "records" / "mexico1985_SCT_t_NS_EW_V_g.txt"), "format": "columns", "units": "g", "time_column": 0,
           "column": 2, "window_s": [25.0, 85.0], "baseline": 1, "scale_to_pga_g": 0.4}  # fmt: skip
    p = tmp_path / "steep.yaml"
    p.write_text(yaml.safe_dump({"reservoir": {"surface_width": 40.0, "depth": 4.0, "slope": "1:1", "freeboard": 2.0},
                                 "ground_motion": {"record": rec}}))  # fmt: skip (analysis.modes: auto, the default)
    a = api.assess(*config.load(p))
    t = a.truncation
    assert t.modes == 3 and t.check_modes == 20 and t.significant and t.converged and t.enough_modes == 10
    assert t.height_m == pytest.approx(0.410, rel=0.01) and t.check_height_m == pytest.approx(0.566, rel=0.01)
    assert t.check_history_peak_m == pytest.approx(0.872, rel=0.02) and t.increase > 0.7
    assert any(w.startswith("modal truncation") and "10 were enough; the answer uses 20 modes" in w for w in a.warnings)
    assert a.to_json()["modal_truncation"]["significant"] is True
    # the answer takes the check's modes: its height and history are the 20 modes'
    assert len(a.modal.modes) == 20 and a.heights.max_m == pytest.approx(t.check_height_m, rel=1e-9)
    assert max(a.time_history.eta_left_m.max(), a.time_history.eta_right_m.max()) == pytest.approx(t.check_history_peak_m, rel=1e-9)
    # a count the config gives is kept, and the check says what it leaves out
    cfg, base = config.load(p)
    kept = api.assess(dict(cfg, analysis=dict(cfg["analysis"], modes=3)), base)
    assert len(kept.modal.modes) == 3 and kept.heights.max_m == pytest.approx(0.410, rel=0.01)
    assert any(w.startswith("modal truncation") and "keeps the 3 of analysis.modes: set auto" in w for w in kept.warnings)
    assert kept.truncation.check_modes == 10  # one step only for a count the config gives
    b = api.assess(*config.load(ROOT / "configs" / "tameike_sct1985.yaml"))
    assert not b.truncation.significant and b.truncation.check_modes == 10 and not any(w.startswith("modal truncation") for w in b.warnings)
    assert len(b.modal.modes) == 3
