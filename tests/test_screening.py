"""Batch screening: row validation, agreement with single assessments, Dask, kill-and-resume."""

import csv
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from reservoir_slosh import api, config
from reservoir_slosh.batch.inventory import read_inventory
from reservoir_slosh.batch.runner import run, tier2_cost_hours
from reservoir_slosh.cli.main import app
from reservoir_slosh.motion.readers import read_record

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "configs" / "inventory_example.csv"
runner = CliRunner()


def synthetic(path: Path, rows: int, seed: int = 1) -> Path:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from screen_inventory import synthetic_inventory

    synthetic_inventory(path, rows, seed)
    return path


def read_csv(p):
    with open(p, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def test_bad_rows_reported_good_rows_screened(tmp_path):
    res = runner.invoke(app, ["screen", str(EXAMPLE), "--out", str(tmp_path / "o"), "--json", "--no-plots"])
    assert res.exit_code == 2, res.output  # some rows invalid
    d = json.loads(res.stdout)
    assert d["screened"] == 7 and d["failed_rows"] == 2
    errs = read_csv(tmp_path / "o" / "errors.csv")
    assert [(e["row"], e["column"]) for e in errs] == [("9", "depth"), ("10", "slope")]
    assert errs[0]["value"] == "-2" and "> 0" in errs[0]["why"]
    rows = read_csv(tmp_path / "o" / "results.csv")
    assert [r["id"] for r in rows] == [f"P000{k}" for k in range(1, 8)]
    for col in ("id", "period_s", "psa_m_s2", "wave_height_m", "freeboard_m", "utilisation", "verdict", "tier", "warnings"):
        assert col in rows[0]


def test_japanese_columns_with_bom(tmp_path):
    src = (ROOT / "configs" / "inventory_japanese.csv").read_text(encoding="utf-8")
    f = tmp_path / "jp.csv"
    f.write_text(src, encoding="utf-8-sig")  # Excel-style BOM
    inv, errors, warnings = read_inventory(f)
    assert errors == [] and warnings == [] and inv.id == ["J001", "J002"] and inv.name[0] == "上池"
    assert inv.bottom_width[0] == pytest.approx(60.0)


def test_rerun_identical_and_resume_skips(tmp_path):
    inv = synthetic(tmp_path / "inv.csv", 500)
    a = run(inv, tmp_path / "a", chunk_size=100)
    run(inv, tmp_path / "b", chunk_size=37)
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()
    c = run(inv, tmp_path / "a", resume=True)
    assert c.skipped_resume == 500 and a.screened == c.screened == 500
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()


def test_killed_run_resumes_without_loss_or_duplication(tmp_path):
    inv = synthetic(tmp_path / "inv.csv", 400)
    out = tmp_path / "killed"
    env = dict(os.environ, RESERVOIR_SLOSH_TEST_CHUNK_DELAY="0.5")
    cmd = [sys.executable, "-m", "reservoir_slosh.cli.main", "screen", str(inv), "--out", str(out), "--chunk-size", "50", "--no-plots"]
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    db = out / "results.sqlite"
    deadline = time.time() + 60
    done = 0
    while time.time() < deadline:
        if db.exists():
            try:
                done = sqlite3.connect(db).execute("SELECT COUNT(*) FROM results").fetchone()[0]
            except sqlite3.OperationalError:
                done = 0
            if done >= 100:
                break
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    partial = sqlite3.connect(db).execute("SELECT COUNT(*) FROM results").fetchone()[0]
    assert 100 <= partial < 400, partial  # killed midway, finished chunks kept
    s = run(inv, out, resume=True, chunk_size=50)
    assert s.skipped_resume == partial and s.screened == 400
    n, distinct = sqlite3.connect(db).execute("SELECT COUNT(*), COUNT(DISTINCT id) FROM results").fetchone()
    assert n == distinct == 400
    ref = run(inv, tmp_path / "clean")
    assert ref.screened == 400
    assert (out / "results.csv").read_bytes() == (tmp_path / "clean" / "results.csv").read_bytes()


@pytest.mark.slow
def test_dask_local_cluster_equals_local(tmp_path):
    distributed = pytest.importorskip("distributed")
    inv = synthetic(tmp_path / "inv.csv", 600)
    local = run(inv, tmp_path / "local", chunk_size=100)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        # the address string takes the same path as `--scheduler tcp://host:8786`
        dist = run(inv, tmp_path / "dask", chunk_size=100, scheduler=cluster.scheduler_address)
    assert local.screened == dist.screened == 600
    a = read_csv(tmp_path / "local" / "results.csv")
    b = read_csv(tmp_path / "dask" / "results.csv")
    assert a == b  # row by row


def test_the_worst_ponds_are_labelled_where_their_labels_do_not_overlap():
    """render.screening.labels_apart (period_vs_utilisation.png): the ranked ponds are labelled in
    rank order, each unless its label's box would overlap one already placed; the worst is always
    labelled, ponds apart all are, and no two kept labels share a box (on a 3,000-pond inventory
    the ten worst ids, all written, were one illegible clump)."""
    from reservoir_slosh.render.screening import labels_apart

    rng = np.random.default_rng(5)
    clump = np.column_stack([0.5 + 0.05 * rng.random(10), 0.9 + 0.02 * rng.random(10)])
    kept = labels_apart(clump, 0.09, 0.035)
    assert kept[0] == 0 and 1 <= len(kept) < 10
    assert all(abs(clump[i, 0] - clump[j, 0]) >= 0.09 or abs(clump[i, 1] - clump[j, 1]) >= 0.035 for i in kept for j in kept if i < j)
    apart = np.column_stack([np.linspace(0.05, 0.95, 6), np.linspace(0.1, 0.9, 6)])
    assert labels_apart(apart, 0.09, 0.035) == list(range(6)) and labels_apart([]) == []


def test_escalation_budget_and_plots(tmp_path):
    s = run(EXAMPLE, tmp_path / "o", tier2_max=2)
    from reservoir_slosh.render.screening import plot_screening

    plot_screening(s, tmp_path / "o")
    q = read_csv(tmp_path / "o" / "tier2_queue.csv")
    assert s.tier2_candidates >= 4 and len(q) == 2
    assert [r["id"] for r in q] == ["P0004", "P0005"]  # highest utilisation first
    assert float(q[0]["utilisation"]) >= float(q[1]["utilisation"])
    s2 = run(EXAMPLE, tmp_path / "o2", tier2_budget_hours=0.3)
    assert s2.tier2_queue_estimate_hours <= 0.3
    s3 = run(EXAMPLE, tmp_path / "o3", tier2="never")
    assert s3.tier2_queued == 0
    for f in ("utilisation_hist.png", "period_vs_utilisation.png", "map.png"):
        assert (tmp_path / "o" / f).stat().st_size > 1000
    # beyond the start-up, the cost estimate is proportional to the section width (particles) at a fixed spacing, but for
    # the watertight wall's term (the bed's length W + 2 (h + f) at a few segments: 0.1 % here, tier2.plan.wall_constraint_particles)
    from reservoir_slosh.tier2.plan import STARTUP_S

    c = tier2_cost_hours(np.array([4.0, 4.0]), np.array([1.0, 1.0]), np.array([50.0, 200.0]), np.array([10.0, 10.0]), tier2={"model": "sph"}) - STARTUP_S / 3600
    assert c[1] == pytest.approx(4 * c[0], rel=2e-3) and c[1] != 4 * c[0] and c[0] > 0


def test_record_and_table_spectrum_references(tmp_path):
    """`record:FILE` (0.5 % spectrum on a log grid, interpolated) and `table:FILE` references agree with
    the single-pond assessment using the same ground motion."""
    import shutil

    shutil.copy(ROOT / "tests" / "data" / "RSN1106_KOBE_KJM000.AT2", tmp_path / "kobe.AT2")
    (tmp_path / "spec.csv").write_text("T,Sa\n0.1,0.5\n1.0,1.0\n4.0,0.25\n")
    inv = tmp_path / "inv.csv"
    inv.write_text(
        "id,bottom_width,depth,slope,freeboard,spectrum\n"
        "R1,30,5,1:0.5,0.6,record:kobe.AT2\n"
        "T1,30,5,1:0.5,0.6,table:spec.csv:0.05:g\n"
    )
    run(inv, tmp_path / "o")
    rows = {r["id"]: r for r in read_csv(tmp_path / "o" / "results.csv")}
    cfg, base = config.load(ROOT / "configs" / "treatment_basin_kobe.yaml")
    single = api.assess(cfg, base).to_json()
    # the batch interpolates the record's spectrum on a 240-period grid: within 1 %
    assert float(rows["R1"]["wave_height_m"]) == pytest.approx(single["wave_height_m"]["max"], rel=0.01)
    # table: Sa at T1 follows the constant-Sd rule beyond 4 s, converted from 5 % to 0.5 % with eta
    T1 = float(rows["T1"]["period_s"])
    eta = (10 / 5.5) ** 0.5
    assert float(rows["T1"]["psa_m_s2"]) == pytest.approx(0.25 * 9.81 * (4.0 / T1) ** 2 * eta, rel=1e-6)
    assert "long-period rule" in rows["T1"]["warnings"]
    assert rows["R1"]["warnings"] == "; ".join(w for w in single["warnings"] if w.startswith(("Ursell", "wave height /", "the record", "the first")))


def test_a_record_references_own_warnings_reach_its_rows(tmp_path):
    """A `record:` reference gets the record's warnings of assess (shorter than the pond's first
    period, cut mid-motion, docs/tier1.md): the screen printed none of them."""
    full = read_record(ROOT / "tests" / "data" / "RSN1106_KOBE_KJM000.AT2")
    cut = full.windowed(2.0, 12.0)
    (tmp_path / "cut.txt").write_text("".join(f"{t:.4f} {a / 9.80665:.6e}\n" for t, a in zip(cut.time, cut.acc)))
    inv = tmp_path / "inv.csv"
    inv.write_text("id,surface_width,depth,slope,freeboard,spectrum\nC1,45,3.0,1:2,0.8,record:cut.txt:g\n")
    run(inv, tmp_path / "o", tier2="never")
    (row,) = read_csv(tmp_path / "o" / "results.csv")
    (tmp_path / "c1.yaml").write_text("reservoir: {surface_width: 45, depth: 3.0, slope: '1:2', freeboard: 0.8}\n"
                                      "ground_motion: {record: {file: cut.txt, format: columns, units: g, time_column: 0, baseline: 0}}\n")  # fmt: skip
    a = api.assess(*config.load(tmp_path / "c1.yaml"))
    mine = [w for w in a.warnings if w.startswith(("the record", "the first sloshing period"))]
    assert len(mine) == 2 and "shorter than the first sloshing period" in mine[0] and "cut mid-motion" in mine[1], mine
    for w in mine:  # the same sentences: the screen reads the record as assess does (its mean removed, baseline 0)
        assert w in row["warnings"], (w, row["warnings"])


@pytest.mark.parametrize(
    "args, needle",
    [(["--tier2", "sometimes"], "--tier2: must be auto, never or all"), (["--chunk-size", "0"], "--chunk-size: must be >= 1"),
     (["--spectrum", "jra-l2-1"], "--spectrum: must be one of jra:LEVEL:GROUND:ZONE"),
     (["--spectrum", "table:no_such_table.csv"], "spectrum table: must be an existing file"),
     (["--damping", "2"], "--damping: must be in [0.0001, 0.2]"), (["--tier2-budget-hours", "-1"], "--tier2-budget-hours: must be hours >= 0"),
     (["--tier2-budget-hours", "nan"], "--tier2-budget-hours: must be hours >= 0"), (["--tier2-threshold", "inf"], "--tier2-threshold: must be a utilisation >= 0"),
     (["--tier2-max", "-2"], "--tier2-max: must be a count >= 0")],  # fmt: skip
)
def test_screen_bad_options_exit_2(tmp_path, args, needle):
    """A bad option is one line and exit 2 with nothing written; a bad default spectrum reference
    too (before, it was recorded against every row lacking its own and the screen wrote an empty result),
    and every number out of its range (before, a damping of 2 was refused after the store was created,
    and a negative or NaN budget, an infinite threshold or a negative maximum screened as if valid)."""
    r = runner.invoke(app, ["screen", str(EXAMPLE), "--out", str(tmp_path / "o"), *args])
    assert r.exit_code == 2 and needle in r.output and "Traceback" not in r.output
    assert not (tmp_path / "o").exists()


# ------------------------------------------------------------------ no stale answer on --resume (issue 21)
def stand_in_tier2(job):
    """A Tier 2 task that runs no SPH: every pond PASSes at utilisation 0.5 (the merge logic is tested, not the engine)."""
    from reservoir_slosh.batch.tier2 import Outcome

    return Outcome(job.id, "complete", "PASS", 0.5, 0.1, 0.0, 0.0, 0.01, 1.0, "stand-in", "neither")


def _inventory_with_a_table(d: Path) -> tuple[Path, Path]:
    """The shipped 6-pond Tier 2 inventory, S04 screened against a spectrum table, and a copy of
    the Kobe record block (file copied next to it) for Tier 2."""
    import shutil

    d.mkdir()
    (d / "spec.csv").write_text("period_s,sa_g\n0.1,0.5\n1.0,0.8\n3.0,0.4\n10.0,0.1\n")
    lines = (ROOT / "configs" / "inventory_tier2.csv").read_text().splitlines()
    lines = [ln.replace("jra:1:II:A", "table:spec.csv:0.05:g") if ln.startswith("S04") else ln for ln in lines]
    (d / "inv.csv").write_text("\n".join(lines) + "\n")
    shutil.copy(ROOT / "configs" / "records" / "RSN1106_KOBE_KJM000.AT2", d / "kobe.AT2")
    (d / "rec.yaml").write_text("file: kobe.AT2\nwindow_s: [2.0, 12.0]\nscale_to_pga_g: 0.5\n")
    return d / "inv.csv", d / "rec.yaml"


def test_an_edited_pond_is_recomputed_and_never_answered_from_its_old_tier2_row(tmp_path):
    """Reproduces the review's defect: a pond's freeboard cut after its Tier 2 PASS, then
    `screen --resume --tier2 never`: its final verdict is Tier 1's EXCEEDS, not the stored Tier 2
    PASS; the old rows are in the store's history. Then the record file's content changes: every
    stored Tier 2 row is retired; and the spectrum table's content changes: the pond screened
    against it is recomputed (the others are skipped)."""
    inv, rec = _inventory_with_a_table(tmp_path / "in")
    out = tmp_path / "o"
    s = run(inv, out, record_config=str(rec), tier2_task=stand_in_tier2, workers=1)
    first = {r["id"]: r for r in read_csv(out / "results.csv")}
    ran = sorted(k for k, r in first.items() if r["tier2_verdict"])
    assert "S03" in ran and first["S03"]["final_verdict"] == "PASS" and s.tier2_complete == len(ran) >= 3
    # 1. the freeboard of S03 cut from 0.12 to 0.02 m
    inv.write_text(inv.read_text().replace("S03,Small C,5,0.8,1:1.5,0.12", "S03,Small C,5,0.8,1:1.5,0.02"))
    s = run(inv, out, record_config=str(rec), tier2="never", resume=True)
    now = {r["id"]: r for r in read_csv(out / "results.csv")}
    assert s.skipped_resume == 5  # only S03's Tier 1 was recomputed
    assert now["S03"]["verdict"] == "EXCEEDS" and now["S03"]["tier2_verdict"] == "" and now["S03"]["final_verdict"] == "EXCEEDS"
    assert float(now["S03"]["utilisation"]) == pytest.approx(6 * float(first["S03"]["utilisation"]), rel=1e-6)
    assert all(now[k]["final_verdict"] == "PASS" for k in ran if k != "S03")  # the unchanged ponds keep their Tier 2 answer
    db = sqlite3.connect(out / "results.sqlite")
    hist = db.execute("SELECT id, tier, tier2_verdict FROM history ORDER BY tier").fetchall()
    assert hist == [("S03", 1, None), ("S03", 2, "PASS")]
    # 2. the record file's content: same name, one sample changed -- no stored Tier 2 row is its answer any more
    data = (tmp_path / "in" / "kobe.AT2").read_text().splitlines()
    data[10] = data[10].replace("-", " ", 1) if "-" in data[10] else "0" + data[10]
    (tmp_path / "in" / "kobe.AT2").write_text("\n".join(data) + "\n")
    s = run(inv, out, record_config=str(rec), tier2="never", resume=True)
    now = {r["id"]: r for r in read_csv(out / "results.csv")}
    assert s.skipped_resume == 6 and all(r["tier2_verdict"] == "" and r["final_verdict"] == r["verdict"] for r in now.values())
    assert db.execute("SELECT COUNT(*) FROM results WHERE tier = 2").fetchone()[0] == 0
    assert db.execute("SELECT COUNT(*) FROM history WHERE tier = 2").fetchone()[0] == len(ran)
    # 3. the spectrum table's content: S04 is recomputed with the new spectrum, the other five are skipped
    (tmp_path / "in" / "spec.csv").write_text("period_s,sa_g\n0.1,1.0\n1.0,1.6\n3.0,0.8\n10.0,0.2\n")
    s = run(inv, out, tier2="never", resume=True)
    again = {r["id"]: r for r in read_csv(out / "results.csv")}
    assert s.skipped_resume == 5
    assert float(again["S04"]["wave_height_m"]) == pytest.approx(2 * float(now["S04"]["wave_height_m"]), rel=1e-6)


def test_a_changed_spectrum_default_is_a_changed_pond(tmp_path):
    """The raw row text is the same, but --spectrum (used by rows without one) changed: recomputed."""
    p = tmp_path / "inv.csv"
    p.write_text("id,surface_width,depth,slope,freeboard\nA,80,4,1:2.5,1.0\n")
    run(p, tmp_path / "o", spectrum="jra:1:II:A", tier2="never")
    a = read_csv(tmp_path / "o" / "results.csv")[0]
    s = run(p, tmp_path / "o", spectrum="jra:2-I:II:A", tier2="never", resume=True)
    b = read_csv(tmp_path / "o" / "results.csv")[0]
    assert s.skipped_resume == 0 and b["spectrum"] == "jra:2-I:II:A" and b["wave_height_m"] != a["wave_height_m"]


# ------------------------------------------------------------------ Tier 1 is written once (issue 21)
def _spectrum_block(ref: str) -> dict:
    """A config's spectrum block for an inventory's reference (as a user would write it)."""
    p = ref.split(":")
    if p[0] == "jra":
        return {"type": "jra", "level": p[1], "ground": p[2], "zone": p[3]}
    if p[0] == "ec8":
        return {"type": "eurocode8", "agR_g": float(p[1]), "ground": p[2], "ec8_type": int(p[3]), "importance": p[4]}
    return {"type": "asce7", "SDS_g": float(p[1]), "SD1_g": float(p[2]), "TL_s": float(p[3])}


@pytest.mark.parametrize("name", ["inventory_example.csv", "inventory_japanese.csv"])
def test_every_row_of_a_shipped_inventory_equals_assess_of_that_pond(name, tmp_path):
    """Each screened row against `assess` of the pond as its own config (surface width, slope 1:n,
    the spectrum block): the screen reads its modes from the table (exact FE within 0.1 %) and
    otherwise runs the functions of assess on arrays. Measured over the 9 rows: periods within
    1.2e-6, wave heights and utilisations within 2.3e-5 (relative); tolerances 2e-6 and 5e-5. The
    verdict is the same, and so is every warning of assess (the screen reports them all)."""
    import yaml

    inv = ROOT / "configs" / name
    run(inv, tmp_path / "o", tier2="never")
    raw = {r.get("id") or r["ため池番号"]: r for r in csv.DictReader(open(inv, encoding="utf-8-sig"))}
    rows = read_csv(tmp_path / "o" / "results.csv")
    assert len(rows) >= 2
    for r in rows:
        src = raw[r["id"]]
        get = lambda *keys: next(src[k] for k in keys if k in src)  # noqa: E731 -- English or Japanese column names
        res = {"surface_width": float(get("surface_width", "水面幅", "満水面幅")), "depth": float(get("depth", "水深")),
               "slope": get("slope", "法勾配"), "freeboard": float(get("freeboard", "余裕高"))}  # fmt: skip
        cfg_path = tmp_path / f"{r['id']}.yaml"
        cfg_path.write_text(yaml.safe_dump({"name": r["name"], "reservoir": res, "ground_motion": {"spectrum": _spectrum_block(r["spectrum"])},
                                            "analysis": {"modes": 3}}, allow_unicode=True))  # fmt: skip (the screen's table holds 3 modes)
        cfg, base = config.load(cfg_path)
        a = api.assess(cfg, base)
        assert float(r["period_s"]) == pytest.approx(a.modal.period_s[0], rel=2e-6), r["id"]
        assert float(r["wave_height_m"]) == pytest.approx(a.heights.max_m, rel=5e-5), r["id"]
        assert float(r["utilisation"]) == pytest.approx(a.check.utilisation, rel=5e-5), r["id"]
        assert r["verdict"] == a.verdict, r["id"]
        for w in a.warnings:
            # the equivalent tank's error is the table's against exact FE's (the same to 0.1 %); the modal truncation check solves
            # the exact modes again with 10, which the screen's table of 3 modes does not (docs/tier1.md "Modal truncation")
            if not w.startswith(("equivalent-tank formula", "modal truncation")):
                assert w in r["warnings"], (r["id"], w)


def test_the_queue_estimate_applies_the_screens_tier2_config():
    """--tier2-config in the escalation's cost (issue 25): twice the particles per depth costs
    about 2^3 (particles x steps) times the default's, resolution fixed drops the expected
    refinement (so does a fixed spacing under auto: one run), and the overflow zone's freeboard rule
    applies to a fixed run where Tier 1 reaches half the freeboard."""
    import numpy as np

    from reservoir_slosh.tier2.plan import cost_estimate_s

    h, f, W, T = np.array([2.0]), np.array([1.0]), np.array([40.0]), np.array([10.0])
    base = cost_estimate_s(h, f, W, T, 60.0, tier2={"particles_per_depth": 8, "resolution": "fixed"})
    fine = cost_estimate_s(h, f, W, T, 60.0, tier2={"particles_per_depth": 16, "resolution": "fixed"})
    assert 6.0 < float(fine[0] / base[0]) < 9.0
    near = np.array([0.9])  # Tier 1's height near the freeboard: auto expects one refinement
    auto = cost_estimate_s(h, f, W, T, 60.0, wave_height=near)
    fixed = cost_estimate_s(h, f, W, T, 60.0, wave_height=near, tier2={"resolution": "fixed", "min_particles_over_freeboard_overflow": 2})
    assert float(auto[0]) > 2.0 * float(fixed[0])
    zone = cost_estimate_s(h, f, W, T, 60.0, wave_height=near, tier2={"resolution": "fixed"})  # 6 particles over the freeboard
    assert float(zone[0]) > float(fixed[0])
    # a fixed spacing under resolution auto is one run (tier2.plan.refines, as the run decides): no refinement expected
    # (the estimate counted them: 4.4x the run's, measured 83.6 s against 19.1 s on a 30 x 2 m pond)
    given = cost_estimate_s(h, f, W, T, 60.0, wave_height=near, tier2={"particles_per_depth": 8})
    assert float(given[0]) == float(cost_estimate_s(h, f, W, T, 60.0, wave_height=near, tier2={"particles_per_depth": 8, "resolution": "fixed"})[0])
    # the settling and the tail the config sets, as the plan takes them (before, always 0.6 and 2 periods: 80 s of the 140 s here)
    longer = cost_estimate_s(h, f, W, T, 60.0, tier2={"particles_per_depth": 8, "resolution": "fixed", "settle_s": 36.0, "tail_s": 44.0})
    # the steps grow by 140 / 86 = 1.63; the cost model's fixed start-up keeps the time's ratio a little under it (measured 1.59)
    assert 1.55 < float(longer[0] / base[0]) < (60.0 + 36.0 + 44.0) / (60.0 + 6.0 + 20.0)


def test_the_queue_estimate_expects_the_refinements_of_an_overflow():
    """A pond whose Tier 1 height reaches the crest refines for its overflow volume whatever its
    verdict (S03 / S06 of the shipped Tier 2 inventory under the eight-record suite: two
    refinements in 3 of 8 records run, one in the others; the matrix's M10-M12 two): the estimate
    counted none above 1.5 x the freeboard and was 7x under (docs/screening.md). The expected
    refinements by Tier 1's height over the freeboard: none below 0.5, one to 1.0, 1.5 above; each
    at refine_factor^3 of the run before, none past max_particles_per_depth or max_refinements."""
    import numpy as np

    from reservoir_slosh.tier2.plan import refinement_factor, with_defaults

    t2 = with_defaults(None)
    r = t2["refine_factor"]
    got = refinement_factor(np.array([0.3, 0.7, 1.0, 2.3, 6.0]), np.full(5, 8.0), t2)
    assert np.allclose(got, [1.0, 1 + r**3, 1 + r**3 + 0.5 * r**6, 1 + r**3 + 0.5 * r**6, 1 + r**3 + 0.5 * r**6])
    cap = t2["max_particles_per_depth"]
    near_cap = refinement_factor(np.array([0.7, 2.3, 2.3]), np.array([cap / 1.2, cap / 1.2, cap]), t2)
    assert np.allclose(near_cap, [1 + 1.2**3, 1 + 1.2**3, 1.0])  # the first refinement stops at the cap, the second is not run
    assert np.allclose(refinement_factor(np.array([2.3]), np.array([8.0]), dict(t2, max_refinements=1)), [1 + r**3])


def _dies_for_some(job):
    """A Tier 2 task whose worker process dies (SIGKILL, as the out-of-memory killer sends) for
    pond B every time and for pond D the first time only (its folder holds the mark of a first try)."""
    from reservoir_slosh.batch import tier2 as T2

    mark = Path(job.out) / "tried"
    if job.id == "B" or (job.id == "D" and not mark.exists()):
        mark.parent.mkdir(parents=True, exist_ok=True)
        mark.write_text("")
        os.kill(os.getpid(), signal.SIGKILL)
    time.sleep(0.2)
    return T2.Outcome(job.id, "complete", "PASS", 0.1)


def test_a_worker_that_dies_fails_only_its_own_pond(tmp_path):
    """A local pool breaks whole when one worker dies (every job in it raised BrokenProcessPool:
    measured, all six ponds failed for one killed worker). Now the ponds in flight run again one at
    a time: B, whose worker dies again, fails alone with the cause; D, whose worker died once (a
    stray kill), completes; the others complete; each pond is reported once."""
    from reservoir_slosh.batch import tier2 as T2

    jobs = [T2.Job(i, k + 2, k + 1, {}, str(tmp_path), str(tmp_path / i), "key", 1.0) for k, i in enumerate("ABCDEF")]
    seen: list = []
    T2.execute(jobs, _dies_for_some, lambda j, o: seen.append((j.id, o.status, o.error)), workers=2)
    assert sorted(x[0] for x in seen) == list("ABCDEF")
    status = {i: (st, err) for i, st, err in seen}
    assert status["B"][0] == "failed" and status["B"][1].startswith("WorkerDied: its worker process died")
    assert all(status[i] == ("complete", None) for i in "ACDEF"), status


def test_a_screen_runs_no_more_tier_2_than_its_budget_unasked(tmp_path, monkeypatch):
    """Without --tier2-budget-hours a screen queued every candidate whatever their total estimate:
    a prefecture's thousands of escalated ponds are days of SPH started unasked. Now the queue is
    cut at ``escalation.DEFAULT_BUDGET_H`` (made 0 h here, so that the example's candidates are all
    over it) and the terminal and summary.json say how many were left out and their estimate;
    --tier2-budget-hours sets the budget (all of them under 1,000 h)."""
    import reservoir_slosh.batch.escalation as E

    monkeypatch.setattr(E, "DEFAULT_BUDGET_H", 0.0)
    inv = Path(__file__).resolve().parent.parent / "configs" / "inventory_example.csv"
    r = CliRunner().invoke(app, ["screen", str(inv), "--out", str(tmp_path / "a"), "--no-plots", "--tier2", "all", "--json"])
    s = json.loads(r.stdout)
    assert s["tier2_candidates"] == 7 and s["tier2_queued"] == 0 and s["tier2_over_budget"] == 7 and not s["tier2_budget_given"], r.stdout
    assert s["tier2_over_budget_hours"] > 0 and s["tier2_budget_hours"] == 0.0
    r = CliRunner().invoke(app, ["screen", str(inv), "--out", str(tmp_path / "b"), "--no-plots", "--tier2", "all"], env={"COLUMNS": "250"})
    assert "7 candidate(s) not queued: about" in r.output and "over the 0 h of the default budget (--tier2-budget-hours to change it)" in r.output, r.output
    r = CliRunner().invoke(app, ["screen", str(inv), "--out", str(tmp_path / "c"), "--no-plots", "--tier2", "all", "--json", "--tier2-budget-hours", "1000"])
    s = json.loads(r.stdout)
    assert s["tier2_queued"] == 7 and s["tier2_over_budget"] == 0 and s["tier2_budget_given"] and s["tier2_budget_hours"] == 1000


def test_a_ctrl_c_before_the_store_is_made_says_nothing_was_kept(tmp_path, monkeypatch):
    """A screen of a large inventory interrupted while it reads the file said "finished work is
    kept in OUT/results.sqlite; rerun with --resume" where no such file, nor OUT, existed."""
    import reservoir_slosh.batch.runner as batch_runner

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(batch_runner, "run", interrupted)  # the CLI imports it at the call
    out = tmp_path / "o"
    r = runner.invoke(app, ["screen", str(EXAMPLE), "--out", str(out), "--no-plots"])
    assert r.exit_code == 130 and f"interrupted before any result was stored: nothing was kept in {out}" in r.output, r.output
    out.mkdir()
    (out / "results.sqlite").write_bytes(b"")  # a store there (a previous run's): its work is kept
    r = runner.invoke(app, ["screen", str(EXAMPLE), "--out", str(out), "--no-plots"])
    assert r.exit_code == 130 and f"finished work is kept in {out}/results.sqlite; rerun with --resume" in r.output, r.output
