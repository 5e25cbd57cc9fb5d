"""A screen whose escalated ponds run a record suite (issue 24, ``screen --records SUITE.yaml``):
each pond's Tier 2 is the suite's (one run per record, combined by the suite's rule) and equals
``assess --tier 2`` of that pond's written config alone; results.csv names the rule and the
statistic; a resume runs nothing, and a record's new content reruns the ponds with the new answer.
The shallow-water model answers (the suite machinery is under test, not SPH: tests/test_suite_tier2.py
runs SPH over a suite)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh.cli.main import app
from reservoir_slosh.motion.synthetic import write_harmonic_record

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()


def _rows(path: Path) -> dict:
    with open(path, newline="", encoding="utf-8-sig") as f:
        return {r["id"]: r for r in csv.DictReader(f)}


@pytest.fixture(scope="module")
def screened(tmp_path_factory):
    """Two ponds of the shipped Tier 2 inventory, both escalated (``--tier2 all``), under a suite of
    three harmonic records (EC8 with 3: the largest)."""
    d = tmp_path_factory.mktemp("screen_suite")
    inv = d / "inv.csv"
    inv.write_text("\n".join((ROOT / "configs" / "inventory_tier2.csv").read_text().splitlines()[:3]) + "\n")
    recs = []
    for k, a in enumerate((0.004, 0.006, 0.008)):
        write_harmonic_record(d / f"r{k}.txt", a, 2.0, 6.0, 0.004)
        recs.append({"file": f"r{k}.txt", "format": "columns", "units": "m/s2", "time_column": 0, "column": 1})
    suite = d / "suite.yaml"
    suite.write_text(yaml.safe_dump({"suite_rule": "ec8", "records": recs}))
    common = ["screen", str(inv), "--records", str(suite), "--tier2", "all", "--tier2-model", "swe", "--no-plots", "--json", "--workers", "2"]
    r = runner.invoke(app, [*common, "--out", str(d / "out"), "--write-configs"])
    assert r.exit_code == 0, r.output
    return d, common, json.loads(r.stdout)


@pytest.mark.xdist_group("screen_suite")
def test_every_escalated_pond_runs_the_suite_equal_to_its_config_alone(screened):
    d, _, s = screened
    assert s["tier2_complete"] == 2 and s["tier2_failed"] == 0
    rows = _rows(d / "out" / "results.csv")
    assert set(rows) == {"S01", "S02"}
    for pid, row in rows.items():
        assert row["tier2_suite"] == "ec8: max of 3" and row["tier2_model"] == "swe", row
        assert row["final_verdict"] == row["tier2_verdict"]
        summ = json.loads((d / "out" / "tier2" / pid / "tier2.json").read_text())
        assert summ["kind"] == "suite" and len(summ["records"]) == 3 and all(x["model"] == "swe" for x in summ["records"])
        assert float(row["runup_max_m"]) == pytest.approx(max(summ["runup_max_m"].values()), rel=1e-6)
    # the pond's Tier 2 config as the screen resolved it (its folder's config.resolved.json), assessed alone: the same answer
    pid = "S02"
    r = runner.invoke(app, ["assess", str(d / "out" / "tier2" / pid / "config.resolved.json"), "--tier", "2", "--out", str(d / "alone"), "--json"])
    assert r.exit_code == 0, r.output
    alone = json.loads(r.stdout)["tier2"]
    summ = json.loads((d / "out" / "tier2" / pid / "tier2.json").read_text())
    assert alone["runup_max_m"] == pytest.approx(summ["runup_max_m"], rel=1e-12) and alone["verdict"] == rows[pid]["tier2_verdict"]
    # --write-configs: the suite the screen's Tier 2 ran, as the block to put in place of the spectrum
    text = (d / "out" / "configs" / f"{pid}.yaml").read_text()
    assert "ran under this record suite" in text
    gm = yaml.safe_load("\n".join(ln[2:] for ln in text.splitlines() if ln.startswith("#   ") or ln.startswith("# ground_motion")))
    assert len(gm["ground_motion"]["records"]) == 3 and gm["ground_motion"]["suite_rule"] == "ec8"


@pytest.mark.xdist_group("screen_suite")
def test_a_resumed_suite_screen_runs_nothing_and_a_changed_record_reruns_its_ponds(screened, tmp_path):
    import shutil

    d, common, _ = screened
    out = tmp_path / "out"
    shutil.copytree(d / "out", out)
    r = runner.invoke(app, [*common, "--out", str(out), "--resume"])
    assert r.exit_code == 0, r.output
    s = json.loads(r.stdout)
    assert s["tier2_runs"] == 0 and s["tier2_skipped_resume"] == 2
    before = _rows(out / "results.csv")
    write_harmonic_record(d / "r2.txt", 0.016, 2.0, 6.0, 0.004)  # the largest record twice as strong: every pond's key changes
    try:
        r = runner.invoke(app, [*common, "--out", str(out), "--resume"])
    finally:
        write_harmonic_record(d / "r2.txt", 0.008, 2.0, 6.0, 0.004)
    assert r.exit_code == 0, r.output
    s = json.loads(r.stdout)
    assert s["tier2_runs"] == 2 and s["tier2_skipped_resume"] == 0
    after = _rows(out / "results.csv")
    for pid in before:  # the max of the three is the new, stronger record's: larger run-up
        assert float(after[pid]["runup_max_m"]) > float(before[pid]["runup_max_m"]), pid


def test_a_bad_suite_is_refused_before_anything_is_written(tmp_path):
    inv = ROOT / "configs" / "inventory_tier2.csv"
    write_harmonic_record(tmp_path / "r.txt", 0.004, 2.0, 6.0, 0.004)
    rec = {"file": "r.txt", "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}
    cases = {
        "too few for its rule": {"suite_rule": "asce7-16", "records": [dict(rec, window_s=[0.0, 3.0 + k]) for k in range(3)]},
        "a missing file": {"records": [rec, dict(rec, window_s=[0.0, 3.0]), dict(rec, file="nowhere.txt")]},
        "one record repeated": {"records": [rec] * 3},
        "not a suite": {"file": "r.txt"},
    }
    for why, block in cases.items():
        suite = tmp_path / "suite.yaml"
        suite.write_text(yaml.safe_dump(block))
        out = tmp_path / "out"
        r = runner.invoke(app, ["screen", str(inv), "--records", str(suite), "--out", str(out), "--no-plots"])
        assert r.exit_code == 2 and not out.exists(), (why, r.output)
        assert len(r.output.strip().splitlines()) <= 2, (why, r.output)
    r = runner.invoke(app, ["screen", str(inv), "--records", str(suite), "--record", str(tmp_path / "r.txt"), "--out", str(out)])
    assert r.exit_code == 2 and "--records" in r.output and not out.exists(), r.output


@pytest.mark.xdist_group("screen_suite")
def test_a_record_column_naming_a_suite_file_runs_that_suite(screened, tmp_path):
    """A row whose ``record`` column names a YAML file runs that suite (no ``--records``)."""
    d, _, _ = screened
    inv = d / "inv_col.csv"
    lines = (ROOT / "configs" / "inventory_tier2.csv").read_text().splitlines()
    inv.write_text(lines[0] + ",record\n" + lines[1] + ",suite.yaml\n")
    common = ["screen", str(inv), "--tier2", "all", "--tier2-model", "swe", "--no-plots", "--json"]
    r = runner.invoke(app, [*common, "--out", str(tmp_path / "col")])
    assert r.exit_code == 0, r.output
    row = _rows(tmp_path / "col" / "results.csv")["S01"]
    assert row["tier2_suite"] == "ec8: max of 3" and row["final_verdict"] == row["tier2_verdict"]


def test_a_suite_ponds_estimate_is_its_records_runs_summed():
    """The queue's cost estimate (batch.escalation.escalate) of a pond under a suite is its records'
    runs summed: three records of one duration, three times the pond's estimate under one."""
    from reservoir_slosh.batch.escalation import escalate
    from reservoir_slosh.batch.inventory import read_inventory

    inv, errors, _ = read_inventory(ROOT / "configs" / "inventory_tier2.csv", None)
    assert not errors
    res = {"id": list(inv.id), "utilisation": [1.0] * len(inv), "ursell": [0.0] * len(inv), "height_over_depth": [0.0] * len(inv),
           "freeboard_m": list(inv.freeboard), "period_s": [4.0] * len(inv), "wave_height_m": [0.2] * len(inv), "verdict": ["EXCEEDS"] * len(inv),
           "tier2": [""] * len(inv)}  # fmt: skip

    def cost(durations):
        q = escalate(dict(res, tier2=[""] * len(inv)), "all", 0.8, None, None, inv, durations, {"model": "swe"})
        return {r["id"]: r["est_cost_h"] for r in q["rows"]}

    one, three = cost({pid: 6.0 for pid in inv.id}), cost({pid: (6.0, 6.0, 6.0) for pid in inv.id})
    assert all(three[pid] == pytest.approx(3 * one[pid], rel=1e-12) for pid in inv.id)


@pytest.mark.xdist_group("screen_suite")
def test_a_suite_pond_on_dask_gives_the_local_pools_row_and_folders(screened, tmp_path):
    """The worst pond's suite as a Dask task (``--scheduler local``): the task carries every record
    file of the suite, the worker returns the pond's folder with its records' run folders, and the
    row and the record folders' names equal the local pool's."""
    pytest.importorskip("distributed")
    d, common, _ = screened
    r = runner.invoke(app, [*common, "--out", str(tmp_path / "dask"), "--scheduler", "local", "--tier2-max", "1"])
    assert r.exit_code == 0, r.output
    a, b = _rows(d / "out" / "results.csv"), _rows(tmp_path / "dask" / "results.csv")
    pid = next(k for k, x in b.items() if x["tier2_verdict"])
    for c in ("tier2_verdict", "tier2_suite", "tier2_model", "runup_max_m", "overflow_m3_per_m"):
        assert a[pid][c] == b[pid][c], (c, a[pid][c], b[pid][c])
    names = sorted(p.name for p in (tmp_path / "dask" / "tier2" / pid / "records").iterdir())
    assert names == sorted(p.name for p in (d / "out" / "tier2" / pid / "records").iterdir()) and len(names) == 3
