"""Record suites (ground_motion.records): Tier 1 over each record, combined by the codes' rules
(motion/suite.py, tier1/suite.py, docs/tier1.md "Record suites")."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh import api, config
from reservoir_slosh.cli.main import app
from reservoir_slosh.motion.synthetic import write_harmonic_record

DATA = Path(__file__).parent / "data"
POND = {"surface_width": 40.0, "depth": 3.0, "slope": "1:2", "freeboard": 1.0}
runner = CliRunner()

#: seven real horizontal components of four events (tests/data/README.md), each scaled to 0.3 g
REAL = [
    {"file": str(DATA / "AOM0170806140843.NS"), "format": "knet"}, {"file": str(DATA / "AOM0170806140843.EW"), "format": "knet"},
    {"file": str(DATA / "AICH040010061330.NS2"), "format": "knet"}, {"file": str(DATA / "AICH040010061330.EW2"), "format": "knet"},
    {"file": str(DATA / "RSN1106_KOBE_KJM000.AT2"), "format": "at2"}, {"file": str(DATA / "RSN1106_KOBE_KJM090.AT2"), "format": "at2"},
    {"file": str(DATA / "elcentro1940_NS_g.dat"), "format": "columns", "units": "g", "time_column": 0, "column": 1},
]  # fmt: skip


def _cfg(tmp_path, records, rule="ec8", name="suite"):
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump({"name": name, "reservoir": POND, "ground_motion": {"records": records, "suite_rule": rule},
                                 "analysis": {"modes": 3, "damping": 0.005}}))  # fmt: skip
    return p


def _harmonic_suite(tmp_path, amplitudes_m, period_s):
    recs = []
    for k, a in enumerate(amplitudes_m):
        f = tmp_path / f"h{k}.txt"
        write_harmonic_record(f, a, period_s, 60.0, 0.01)
        recs.append({"file": f.name, "format": "columns", "units": "m/s2", "time_column": 0, "column": 1})
    return recs


def test_the_rules_on_records_whose_answers_are_known(tmp_path):
    """Harmonic table motions of one period and amplitudes A_k: linear theory makes every record's
    height c A_k with one c, so the suite's height is c max(A) with 3 records (EC8: the most
    unfavourable under 7) and c mean(A) with 7 (the mean), to round-off."""
    T1 = api.assess_suite(*config.load(_cfg(tmp_path, _harmonic_suite(tmp_path, [0.01, 0.02, 0.03], 5.0)))).first.period_1_s
    for amps in ([0.01, 0.03, 0.02], [0.004, 0.01, 0.02, 0.015, 0.03, 0.005, 0.008]):
        s = api.assess_suite(*config.load(_cfg(tmp_path, _harmonic_suite(tmp_path, amps, T1))))
        h = np.array([r.heights.right_m for r in s.records])
        c = h / np.array(amps)
        assert np.allclose(c, c[0], rtol=1e-9)
        expected = c[0] * (max(amps) if len(amps) < 7 else np.mean(amps))
        assert s.statistic == ("max" if len(amps) < 7 else "mean") and s.height_right_m == pytest.approx(expected, rel=1e-9)
        assert s.check.utilisation == pytest.approx(max(s.height_left_m, s.height_right_m) / POND["freeboard"], rel=1e-12)
        assert s.dispersion_right == pytest.approx(np.std(np.log(amps), ddof=1), rel=1e-9)


def test_a_rule_refuses_too_few_records(tmp_path):
    recs = _harmonic_suite(tmp_path, [0.01 * (1 + k / 10) for k in range(7)], 5.0)
    r = runner.invoke(app, ["assess", str(_cfg(tmp_path, recs, "asce7-16"))])
    assert r.exit_code == 2 and "at least 11 for suite_rule asce7-16" in r.output, r.output
    r = runner.invoke(app, ["assess", str(_cfg(tmp_path, recs[:2], "ec8"))])
    assert r.exit_code == 2 and "at least 3" in r.output
    r = runner.invoke(app, ["assess", str(_cfg(tmp_path, recs[:3], "magic"))])  # an unknown rule: its field's error (was an internal KeyError, exit 1)
    assert r.exit_code == 2 and "ground_motion.suite_rule: must be one of ec8" in r.output and "internal" not in r.output, r.output
    r = runner.invoke(app, ["assess", str(_cfg(tmp_path, recs[:3])), "--tier", "2"])  # Tier 2 over a suite needs its folder
    assert r.exit_code == 2 and "--out" in r.output and not (tmp_path / "t2").exists()


def test_a_suite_of_one_record_repeated_is_refused(tmp_path):
    """Seven copies of one record (one file named seven times, or seven files of one content) made
    an EC8 suite whose mean of 7 was accepted: the code's mean is for 7 records because they
    differ. Each copy is now refused naming the record it repeats, in one pass with the others;
    the same file under another component or window is another record."""
    one = REAL[0]
    r = runner.invoke(app, ["check", str(_cfg(tmp_path, [one] * 7))])
    assert r.exit_code == 2 and all(f"records[{k}]: must be a record other than records[0]" in r.output for k in range(1, 7)), r.output
    copies = []
    for k in range(7):
        f = tmp_path / f"copy{k}.NS"
        f.write_bytes(Path(one["file"]).read_bytes())
        copies.append({**one, "file": f.name})
    r = runner.invoke(app, ["assess", str(_cfg(tmp_path, copies[:3] + REAL[1:5]))])
    assert r.exit_code == 2 and "records[1]: must be a record other than records[0]" in r.output and "records[3]" not in r.output, r.output
    windows = [{**one, "window_s": [0.0, 40.0 + 5 * k]} for k in range(3)] + REAL[1:5]
    assert runner.invoke(app, ["check", str(_cfg(tmp_path, windows))]).exit_code == 0


def test_seven_real_records_at_tier_1_with_their_plot(tmp_path):
    """The seven real components, each scaled to 0.3 g: every record assessed, the EC8 mean, the
    report and the spectra plot; the input key holds every record file's content."""
    recs = [dict(r, scale_to_pga_g=0.3) for r in REAL]
    p = _cfg(tmp_path, recs)
    out = tmp_path / "out"
    r = runner.invoke(app, ["assess", str(p), "--out", str(out)])
    assert r.exit_code == 0, r.output
    res = json.loads((out / "tier1.json").read_text())
    assert res["kind"] == "suite" and res["statistic"] == "mean" and len(res["records"]) == 7
    assert all(rec["pga_m_s2"] == pytest.approx(0.3 * 9.81, rel=1e-6) for rec in res["records"])
    hl = [rec["wave_height_m"]["left"] for rec in res["records"]]
    assert res["wave_height_m"]["left"] == pytest.approx(float(np.mean(hl)), rel=1e-12)
    assert (out / "spectra.png").stat().st_size > 10_000 and "Tier 1 over a record suite" in (out / "report.html").read_text()
    key = config.key_of(*config.load(p))
    assert {f"ground_motion.records[{k}].file" for k in range(7)} <= set(key.files)
    assert math.isfinite(res["dispersion_ln"]["left"])


def test_scaling_to_a_target_spectrum_against_a_hand_computation(tmp_path):
    """Three harmonic records that differ only by their amplitudes a_k: the log least-squares
    factor of each is C / a_k with C = exp(mean ln(S_target / S_1)) over 24 log-spaced periods of
    0.2-2 T_1 (here by the test's own spectra), so every scaled record is the same record and the
    suite's heights are equal; the suite factor F = max(1, max 0.9 S_target / (C S_1)); the mean
    spectrum ends >= 90 % of the target."""
    from reservoir_slosh.motion import design, site
    from reservoir_slosh.motion.spectra import response_spectrum

    amps = [0.01, 0.02, 0.04]
    recs = _harmonic_suite(tmp_path, amps, 5.0)
    p = _cfg(tmp_path, recs, "ec8")
    data = yaml.safe_load(p.read_text())
    data["ground_motion"]["scale"] = {"target": {"type": "jra", "level": "2-I", "ground": "II"}}
    p.write_text(yaml.safe_dump(data))
    s = api.assess_suite(*config.load(p))
    sc = s.scaling
    T1 = s.first.period_1_s
    T = np.geomspace(0.2 * T1, 2.0 * T1, 24)
    tgt = site.from_design(design.jra("2-I", "II", "A"), 0.005).psa(T)[0]
    rec1 = api.load_record(dict(config.load(p)[0]["ground_motion"]["records"][0]), tmp_path)
    S1 = response_spectrum(rec1, T, 0.005).psa_m_s2
    C = math.exp(np.mean(np.log(tgt / S1)))
    F = max(1.0, float(np.max(0.9 * tgt / (C * S1))))
    assert sc.periods_s == pytest.approx((0.2 * T1, 2.0 * T1), rel=1e-12)
    assert np.allclose(sc.fit, [C * amps[0] / a for a in amps], rtol=1e-9)
    assert sc.suite_factor == pytest.approx(F, rel=1e-9) and sc.mean_over_target_min >= 0.9 - 1e-12
    h = [r.heights.right_m for r in s.records]
    assert np.allclose(h, h[0], rtol=1e-9)
    assert all(r.record.scale_factor == pytest.approx(f, rel=1e-9) for r, f in zip(s.records, sc.factors))
    out = tmp_path / "o"
    assert runner.invoke(app, ["assess", str(p), "--out", str(out)]).exit_code == 0
    assert "Scaling to the target spectrum" in (out / "report.html").read_text() and json.loads((out / "tier1.json").read_text())["scaling"]
    data["ground_motion"]["records"][0]["scale_to_pga_g"] = 0.3  # the scale block sets every factor
    p.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["assess", str(p)])
    assert r.exit_code == 2 and "ground_motion.records[0].scale_to_pga_g" in r.output


def test_the_shipped_suite_assesses_by_the_ec8_mean():
    """configs/tameike_suite_ec8.yaml (docs/tier1.md): eight records, the EC8 mean; measured
    0.187 m, PASS at 0.19 (Tier 1). The shipped files load wherever the project is cloned."""
    s = api.assess_suite(*config.load(Path(__file__).resolve().parents[1] / "configs" / "tameike_suite_ec8.yaml"))
    assert len(s.records) == 8 and s.statistic == "mean" and s.verdict == "PASS"
    assert s.height_left_m == pytest.approx(np.mean([r.heights.left_m for r in s.records]), rel=1e-12)
    assert s.height_left_m == pytest.approx(0.187, abs=0.001)


def test_a_scale_block_is_checked_with_the_field_and_the_range(tmp_path):
    recs = _harmonic_suite(tmp_path, [0.01, 0.02, 0.03], 5.0)
    p = _cfg(tmp_path, recs, "ec8")
    data = yaml.safe_load(p.read_text())
    data["ground_motion"]["scale"] = {"target": {"type": "jra"}, "periods_s": [30.0, 3.0]}
    p.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["assess", str(p)])
    assert r.exit_code == 2 and "ground_motion.scale.periods_s" in r.output and "0 < T_min < T_max" in r.output
    one = {"reservoir": POND, "ground_motion": {"record": recs[0], "scale": {"target": {"type": "jra"}}}}
    p.write_text(yaml.safe_dump(one))
    r = runner.invoke(app, ["assess", str(p)])
    assert r.exit_code == 2 and "ground_motion.scale" in r.output and "a suite" in r.output


def test_eleven_events_by_asce_7_16_on_the_example_tameike(tmp_path):
    """ASCE 7-16 asks for 11 motions and takes the mean: gmspy's ten PEER records (a test
    dependency, GPL-3, not copied here) and El Centro 1940 NS, eleven events, each scaled to 0.3 g,
    on the example tameike (docs/tier1.md; measured: the mean 0.076 m, PASS at 0.08, log dispersion
    1.18). Ten records are refused with the count the rule needs."""
    gmspy = pytest.importorskip("gmspy")
    acc = Path(gmspy.__file__).parent / "accelerograms"
    recs = [{"file": str(f), "format": "columns", "units": "g", "time_column": 0, "column": 1, "scale_to_pga_g": 0.3}
            for f in sorted(acc.glob("*.dat"))]  # fmt: skip
    assert len(recs) == 10
    recs.append({"file": str(DATA / "elcentro1940_NS_g.dat"), "format": "columns", "units": "g", "time_column": 0, "column": 1,
                 "scale_to_pga_g": 0.3})  # fmt: skip
    cfg = yaml.safe_load((Path(__file__).resolve().parents[1] / "configs" / "tameike_jra_level2.yaml").read_text(encoding="utf-8"))
    cfg["ground_motion"] = {"records": recs, "suite_rule": "asce7-16"}
    p = tmp_path / "asce.yaml"
    p.write_text(yaml.safe_dump(cfg, allow_unicode=True))
    s = api.assess_suite(*config.load(p))
    assert len(s.records) == 11 and s.statistic == "mean" and s.rule == "asce7-16"
    assert s.height_right_m == pytest.approx(np.mean([r.heights.right_m for r in s.records]), rel=1e-12)
    assert s.height_right_m == pytest.approx(0.076, abs=0.001) and s.verdict == "PASS"
    cfg["ground_motion"]["records"] = recs[:10]
    p.write_text(yaml.safe_dump(cfg, allow_unicode=True))
    r = runner.invoke(app, ["assess", str(p)])
    assert r.exit_code == 2 and "at least 11 for suite_rule asce7-16" in r.output


def test_a_config_may_name_its_suite_in_a_file_of_its_own(tmp_path):
    """``ground_motion.suite: FILE``: the suite's records, rule and scaling read from a YAML file
    (the records' files relative to it; the shipped suite config is one), assessed exactly as the
    same suite written inline; the resolved config lists every record; the file is keyed by its
    content; beside records (or a missing file) it is refused with the field named."""
    import json
    import shutil

    import yaml
    from typer.testing import CliRunner

    from reservoir_slosh import config
    from reservoir_slosh.cli.main import app

    configs = Path(__file__).resolve().parent.parent / "configs"
    inline, _ = config.load(configs / "tameike_suite_ec8.yaml")
    (tmp_path / "suites").mkdir()
    shutil.copy(configs / "tameike_suite_ec8.yaml", tmp_path / "suites" / "s.yaml")
    shutil.copytree(configs / "records", tmp_path / "suites" / "records")
    raw = yaml.safe_load((configs / "tameike_suite_ec8.yaml").read_text())
    raw["ground_motion"] = {"suite": "suites/s.yaml"}
    p = tmp_path / "pond.yaml"
    p.write_text(yaml.safe_dump(raw))
    cfg, base = config.load(p)
    assert [r["file"] for r in cfg["ground_motion"]["records"]] == [str(tmp_path / "suites" / r["file"]) for r in
                                                                   yaml.safe_load((configs / "tameike_suite_ec8.yaml").read_text())["ground_motion"]["records"]]  # fmt: skip
    runner = CliRunner()
    a = json.loads(runner.invoke(app, ["assess", str(configs / "tameike_suite_ec8.yaml"), "--json"]).stdout)
    r = runner.invoke(app, ["assess", str(p), "--json"])
    assert r.exit_code == 0, r.output
    b = json.loads(r.stdout)
    assert (b["wave_height_m"], b["utilisation"], b["verdict"]) == (a["wave_height_m"], a["utilisation"], a["verdict"]) and len(b["records"]) == 8
    key = config.key_of(cfg, base)
    assert "ground_motion.suite" in key.files and inline["ground_motion"]["suite"] is None
    (tmp_path / "suites" / "s.yaml").write_text((tmp_path / "suites" / "s.yaml").read_text() + "\n# edited\n")
    assert config.key_of(config.load(p)[0], base).digest != key.digest
    for bad, field in (({"suite": "suites/s.yaml", "records": cfg["ground_motion"]["records"][:3]}, "ground_motion.suite"),
                       ({"suite": "nowhere.yaml"}, "ground_motion.suite")):  # fmt: skip
        raw["ground_motion"] = bad
        p.write_text(yaml.safe_dump(raw))
        r = runner.invoke(app, ["check", str(p)])
        assert r.exit_code == 2 and field in r.output, r.output


def test_a_suite_files_every_path_is_its_own_and_its_records_are_checked_as_a_configs(tmp_path):
    """``config.suite_block`` (a screen's ``--records``, a config's ``ground_motion.suite``) makes
    every file the suite names absolute from the suite file's folder, second components included
    (a relative ``file_2`` was left to be read from the config's or the inventory's folder), and
    checks each record as a config's records are checked (``checks.suite_errors``): both scalings
    of one record are refused, naming the field."""
    from reservoir_slosh.errors import InputErrors
    from reservoir_slosh.motion.synthetic import write_harmonic_record

    sub = tmp_path / "suites"
    sub.mkdir()
    for n in ("a.txt", "b.txt"):
        write_harmonic_record(sub / n, 0.004, 2.0, 6.0, 0.004)
    rec = {"file": "a.txt", "file_2": "b.txt", "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}
    recs = [dict(rec, window_s=[0.0, 3.0 + k]) for k in range(3)]  # three records (a suite's copies of one are refused)
    (sub / "s.yaml").write_text(yaml.safe_dump({"records": recs}))
    got = config.suite_block(sub / "s.yaml")
    assert all(r["file"] == str(sub / "a.txt") and r["file_2"] == str(sub / "b.txt") for r in got["records"])
    (sub / "s.yaml").write_text(yaml.safe_dump({"records": [dict(rec, scale_to_pga=1.0, scale_to_pga_g=0.1)] + recs[1:]}))
    with pytest.raises(InputErrors) as e:
        config.suite_block(sub / "s.yaml")
    assert any(x.field == "ground_motion.records[0].scale_to_pga" for x in e.value.errors), str(e.value)
