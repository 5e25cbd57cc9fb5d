"""Tier 2 over a record suite (issue 24): one SPH run per record in parallel, each equal to
``assess --tier 2`` of that record alone, combined by the suite's rule; a suite killed midway
resumes with no record lost or run twice; a resumed suite runs only the records that are not
complete."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh.cli.main import app
from reservoir_slosh.motion.synthetic import write_harmonic_record
from reservoir_slosh.runfolder import read_marker

runner = CliRunner()
RESERVOIR = {"bottom_width": 2.0, "depth": 0.5, "slope": "1:1", "freeboard": 0.25}


def _record(path, amplitude_m):
    write_harmonic_record(path, amplitude_m, 1.9, 4.0, 0.002)
    return {"file": path.name, "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}


def _close(a: dict, b: dict) -> bool:
    """Run-ups equal to round-off (measured 1e-14 relative in a clean clone: a freshly compiled
    engine and a cached one may differ in the last bits, as tests/test_batch_tier2.py notes)."""
    return all(a[s] == pytest.approx(b[s], rel=1e-12) for s in ("left", "right"))


@pytest.mark.xdist_group("suite_tier2")
def test_a_suite_killed_midway_resumes_to_each_record_alone_combined_by_its_rule(tmp_path):
    """Three records, two at a time: the suite's process group is killed (SIGKILL, a crash) once
    its first record is complete; ``--resume`` reads that record (not run again) and runs the
    others; each record equals ``assess --tier 2`` of it alone, the suite's run-up is the rule's
    statistic of the records'; a second resume runs nothing; a record whose folder was lost runs
    again alone."""
    recs = [_record(tmp_path / f"r{k}.txt", a) for k, a in enumerate((0.006, 0.008, 0.010))]
    cfg = {"name": "suite pond", "reservoir": RESERVOIR, "ground_motion": {"records": recs, "suite_rule": "ec8"},
           "tier2": {"resolution": "fixed", "particles_per_depth": 6}}  # 6 per depth: the resume machinery is under test, not the run-up  # fmt: skip
    p = tmp_path / "suite.yaml"
    p.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "suite"
    cmd = [sys.executable, "-m", "reservoir_slosh.cli.main", "assess", str(p), "--tier", "2", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    t0 = time.time()
    done = []
    while time.time() - t0 < 240 and proc.poll() is None:
        # complete = published (the marker written last); tier2.json appears midway through publishing
        done = [d for d in (out / "records").glob("*") if (read_marker(d) or {}).get("status") == "complete"] if (out / "records").is_dir() else []
        if done:
            break
        time.sleep(0.05)
    assert done and proc.poll() is None, "the suite finished before it could be killed"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    first = {d.name: (d / "tier2.json").stat().st_mtime_ns for d in done}
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(out), "--resume"])
    assert r.exit_code == 0, r.output
    s = json.loads((out / "tier2.json").read_text())
    assert s["kind"] == "suite" and s["statistic"] == "max" and len(s["records"]) == 3  # EC8 with 3 records: the most unfavourable
    ran = {x["folder"].split("/")[-1]: x["ran_now"] for x in s["records"]}
    assert all(not ran[name] for name in first) and sum(ran.values()) == 3 - len(first)
    assert all((out / "records" / name / "tier2.json").stat().st_mtime_ns == t for name, t in first.items())  # not written again
    for side in ("left", "right"):  # the rule, per bank
        assert s["runup_max_m"][side] == max(x["runup_max_m"][side] for x in s["records"])
    # a record read after the kill and one run after it, each against assess --tier 2 of it alone (one thread, as the suite's runs)
    for k in (int(next(iter(first))[:2]) - 1, next(i for i, x in enumerate(s["records"]) if x["ran_now"])):
        q = tmp_path / f"one{k}.yaml"
        q.write_text(yaml.safe_dump(dict(cfg, ground_motion={"record": recs[k]})))
        a = runner.invoke(app, ["assess", str(q), "--tier", "2", "--out", str(tmp_path / f"one{k}"), "--threads", "1"])
        assert a.exit_code == 0, a.output
        alone = json.loads((tmp_path / f"one{k}" / "tier2.json").read_text())
        assert _close(s["records"][k]["runup_max_m"], alone["runup_max_m"]) and s["records"][k]["verdict"] == alone["verdict"]
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "Tier 2 over the suite" in html and "records/01-r0" in html
    # a resume runs nothing that is complete; a record whose run was lost runs again, alone
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(out), "--resume"])
    assert r.exit_code == 0, r.output
    again = json.loads((out / "tier2.json").read_text())
    assert not any(x["ran_now"] for x in again["records"]) and again["runup_max_m"] == s["runup_max_m"]
    shutil.rmtree(out / again["records"][1]["folder"])
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(out), "--resume"])
    assert r.exit_code == 0, r.output
    third = json.loads((out / "tier2.json").read_text())
    assert [x["ran_now"] for x in third["records"]] == [False, True, False] and _close(third["runup_max_m"], s["runup_max_m"])


def test_a_suites_guard_counts_the_refinements_auto_is_expected_to_add(tmp_path):
    """The suite's estimate and its guard (limits.max_tier2_time_h) counted each record's first run
    only; under resolution auto a record whose Tier 1 height reaches half the freeboard is expected
    to refine (once, or 1.5 times from the crest up, at refine_factor^3 each: tier2.plan.
    refinement_factor, as a screen's queue). Three records strong enough to refine: the guard's
    sum with refinements allowed is 4.4-10.1 times the one with max_refinements 0 (measured 8.3);
    both refused before any run."""
    import re

    recs = [_record(tmp_path / f"r{k}.txt", a) for k, a in enumerate((0.08, 0.10, 0.12))]
    need = {}
    for name, extra in (("auto", {}), ("first runs", {"max_refinements": 0})):
        cfg = {"reservoir": RESERVOIR, "ground_motion": {"records": recs, "suite_rule": "ec8"}, "tier2": dict({"model": "sph"}, **extra),
               "limits": {"max_tier2_time_h": 1e-3}}  # fmt: skip
        p = tmp_path / "s.yaml"
        p.write_text(yaml.safe_dump(cfg))
        r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(tmp_path / "o")])
        assert r.exit_code == 2 and "Tier 2 over the suite would need" in r.output and not (tmp_path / "o").exists(), r.output
        need[name] = float(re.search(r"would need ([0-9.]+) s", r.output).group(1))
    assert 4.4 < need["auto"] / need["first runs"] < 10.1, need


def test_a_suite_below_its_rules_count_is_refused_before_any_run(tmp_path):
    recs = [_record(tmp_path / "r0.txt", 0.006), _record(tmp_path / "r1.txt", 0.01)]
    cfg = {"reservoir": RESERVOIR, "ground_motion": {"records": recs, "suite_rule": "ec8"}}
    p = tmp_path / "suite.yaml"
    p.write_text(yaml.safe_dump(cfg))
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "at least 3" in r.output and not (tmp_path / "o").exists()


def test_one_record_file_twice_in_a_suite_gives_two_runs(tmp_path):
    """The same file under two scalings is two records: each gets its own job and folder (a job id
    of the file alone made the second overwrite the first's result)."""
    from pathlib import Path

    from reservoir_slosh import config
    from reservoir_slosh.batch import suite_tier2 as ST

    rec = _record(tmp_path / "r.txt", 0.006)
    recs = [dict(rec, scale_to_pga=0.5), dict(rec, scale_to_pga=1.0)]
    cfg = config.validate({"reservoir": RESERVOIR, "ground_motion": {"records": recs, "suite_rule": "mean"}})
    js = ST.jobs(cfg, tmp_path, Path(tmp_path / "o"), lambda k, rc: 1.0)
    assert len({j.id for j in js}) == 2 and len({j.out for j in js}) == 2 and js[0].config_hash != js[1].config_hash


@pytest.fixture(scope="module")
def swe_suite(tmp_path_factory):
    """Three records under ``tier2.model: swe``, assessed at Tier 2 in the local pool: (the config, its run folder, the terminal text)."""
    d = tmp_path_factory.mktemp("swe_suite")
    recs = [_record(d / f"r{k}.txt", a) for k, a in enumerate((0.006, 0.008, 0.010))]
    cfg = {"name": "suite pond", "reservoir": RESERVOIR, "ground_motion": {"records": recs, "suite_rule": "ec8"}, "tier2": {"model": "swe"}}
    p = d / "suite.yaml"
    p.write_text(yaml.safe_dump(cfg))
    out = d / "suite"
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(out)])
    assert r.exit_code == 0, r.output
    return p, out, r.output


@pytest.mark.xdist_group("swe_suite")
def test_a_suite_under_the_shallow_water_model_runs_it_for_every_record_and_says_so(swe_suite):
    """``tier2.model: swe`` over three records: each record's run folder holds the shallow-water
    Tier 2 (``tier2.json`` model swe, no SPH), the suite combines their run-ups by the rule (EC8
    with 3: the largest, per bank), and the summary, the terminal and the report name the model."""
    _, out, output = swe_suite
    assert "of the shallow-water model in all" in output and "max of 3, the shallow-water model" in output
    s = json.loads((out / "tier2.json").read_text())
    assert s["models"] == {"swe": 3} and [x["model"] for x in s["records"]] == ["swe"] * 3
    for x in s["records"]:
        one = json.loads((out / x["folder"] / "tier2.json").read_text())
        assert one["model"] == "swe" and one["runup_max_m"] == x["runup_max_m"]
        assert not (out / x["folder"] / "probes.csv").exists()  # no SPH run
    for side in ("left", "right"):
        assert s["runup_max_m"][side] == max(x["runup_max_m"][side] for x in s["records"])
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "one run per record: the shallow-water model" in html
    # the tier discrepancy, each record's (its own run against its linear history) and the suite's (each tier combined by the rule)
    assert all(x["tier_discrepancy"] and "SW/linear" in x["tier_discrepancy"] for x in s["records"])
    td = s["tier_discrepancy"]
    for side in ("left", "right"):
        assert td["runup_over_tier1_height"][side] == pytest.approx(s["runup_max_m"][side] / s["tier1"]["wave_height_m"][side], rel=1e-12)
    assert td["governs"] == ("tier2" if s["utilisation"] > s["tier1"]["utilisation"] else "tier1")
    assert "Tier discrepancy of the suite" in html and f"tier discrepancy of the suite: {td['short']}" in " ".join(output.split())
    r = runner.invoke(app, ["probe", str(out)])  # a suite's folder has no run of its own to probe: the refusal points to its records'
    assert r.exit_code == 2 and "records/" in r.output and "Traceback" not in r.output, r.output


@pytest.mark.xdist_group("swe_suite")
def test_a_suite_on_dask_gives_the_local_pools_records(swe_suite, tmp_path):
    """``assess --tier 2 --scheduler local --workers 2``: the suite's records run as Dask tasks
    (which carry their input files, batch.tier2) and the client writes each record's run folder;
    every record's answer and the suite's equal the local pool's. ``--scheduler`` without a suite
    is refused (exit 2), and an unreachable scheduler is refused before anything is written."""
    pytest.importorskip("distributed")
    p, local, _ = swe_suite
    out = tmp_path / "dask"
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(out), "--scheduler", "local", "--workers", "2"])
    assert r.exit_code == 0, r.output
    assert "on the Dask scheduler local" in r.output
    a, b = (json.loads((d / "tier2.json").read_text()) for d in (local, out))
    assert [x["folder"] for x in a["records"]] == [x["folder"] for x in b["records"]]
    for x, y in zip(a["records"], b["records"]):
        assert x["runup_max_m"] == y["runup_max_m"] and x["verdict"] == y["verdict"], (x, y)
        assert (out / y["folder"] / "tier2.json").is_file() and (out / y["folder"] / "report.html").is_file()
    assert a["runup_max_m"] == b["runup_max_m"] and a["verdict"] == b["verdict"]
    one = {"reservoir": RESERVOIR, "ground_motion": {"record": yaml.safe_load(p.read_text())["ground_motion"]["records"][0]}}
    one["ground_motion"]["record"]["file"] = str(p.parent / one["ground_motion"]["record"]["file"])
    q = tmp_path / "one.yaml"
    q.write_text(yaml.safe_dump(one))
    r = runner.invoke(app, ["assess", str(q), "--tier", "2", "--out", str(tmp_path / "one"), "--scheduler", "local"])
    assert r.exit_code == 2 and "--scheduler" in r.output and not (tmp_path / "one").exists(), r.output
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(tmp_path / "none"), "--scheduler", "tcp://127.0.0.1:1"])
    assert r.exit_code == 2 and "--scheduler" in r.output and not (tmp_path / "none").exists(), r.output


def test_a_suite_under_auto_guards_only_the_sph_runs_it_will_make(tmp_path):
    """Under ``tier2.model: auto`` each record's model is chosen before the suite's cost guard: the
    example tameike (inside the shallow-water model's rule) under three of the shipped suite's
    records, with a time limit below their SPH runs' sum (about 55 s) but above the shallow-water
    answers': the suite runs, every record by the shallow-water model (before, the guard summed an
    SPH run per record and refused it)."""
    from pathlib import Path

    configs = Path(__file__).resolve().parent.parent / "configs"
    cfg = yaml.safe_load((configs / "tameike_suite_ec8.yaml").read_text())
    for r in cfg["ground_motion"]["records"]:
        r["file"] = str(configs / r["file"])
    cfg["ground_motion"]["records"] = cfg["ground_motion"]["records"][:3]
    cfg["tier2"] = {"model": "auto"}
    cfg["limits"] = {"max_tier2_time_h": 0.01}  # 36 s
    p = tmp_path / "suite.yaml"
    p.write_text(yaml.safe_dump(cfg))
    sph = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(tmp_path / "sph"), "--model", "sph"])
    assert sph.exit_code == 2 and "Tier 2 over the suite" in sph.output and not (tmp_path / "sph").exists(), sph.output
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(tmp_path / "auto")])
    assert r.exit_code == 0, r.output
    assert "(SPH for 0, the shallow-water model for 3)" in r.output
    assert json.loads((tmp_path / "auto" / "tier2.json").read_text())["models"] == {"swe": 3}
