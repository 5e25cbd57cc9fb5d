"""Every input, however broken, gets one clear line and exit code 2 (issue 13).

One test per defect the hostile tester of issue 13 reproduced on main: bad spectrum references and
implausible rows stay row errors in a screen, unbounded work is refused with its estimate,
binary and non-UTF-8 files are read or refused in one line, rich markup never eats units or
names, the pre-2010 AT2 header is read, and ``check`` reports every problem in one pass. The
property-based fuzz test of the whole CLI is ``tests/test_cli_fuzz.py``.
"""

from __future__ import annotations

import csv
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh import api, config
from reservoir_slosh.cli.main import app
from reservoir_slosh.errors import InputError, InputErrors
from reservoir_slosh.geometry import Section
from reservoir_slosh.limits import CostError, Limits
from reservoir_slosh.motion.readers import read_record
from reservoir_slosh.rom import fem

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
CFG = ROOT / "configs" / "tameike_jra_level2.yaml"
SCT = ROOT / "configs" / "tameike_sct1985.yaml"
INVENTORY = ROOT / "configs" / "inventory_example.csv"
JAPANESE = ROOT / "configs" / "inventory_japanese.csv"
runner = CliRunner()


def _one_line_exit_2(r, needle: str | None = None):
    out = r.output
    assert r.exit_code == 2, out
    assert "Traceback" not in out, out
    if needle is not None:
        assert needle in out, out


def _cfg(tmp_path: Path, name: str = "c.yaml", **changes) -> Path:
    """The example tameike config with ``changes`` (``block__key=value``) applied."""
    data = yaml.safe_load(CFG.read_text())
    for k, v in changes.items():
        blk, key = k.split("__")
        data.setdefault(blk, {})[key] = v
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data, allow_unicode=True))
    return p


def _rows(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8-sig") as f:  # results.csv of a CP932 inventory starts with Excel's BOM
        return list(csv.DictReader(f))


def _screen_tier1(tmp_path: Path, text: str) -> tuple:
    """Screen an inventory of ``text`` (UTF-8) at Tier 1 only into ``tmp_path/o``: the CLI's result,
    results.csv's rows by pond id and errors.csv's rows."""
    inv = tmp_path / "inv.csv"
    inv.write_text(text, encoding="utf-8")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--no-plots", "--tier2", "never"])
    return r, {x["id"]: x for x in _rows(tmp_path / "o" / "results.csv")}, _rows(tmp_path / "o" / "errors.csv")


# ---------------------------------------------------------------------- batch isolation
BAD_REFERENCES = ["jra:9:II:A", "record:missing.txt", "record:nan.txt:g", "ec8:0.3:Z:1:II", "asce7:-1:0.6:8", "foo:1", "record:zeros.txt:g"]


def test_each_bad_spectrum_reference_is_a_row_error_and_the_good_rows_are_screened(tmp_path):
    """Issue 13: one row with any of these references stopped the whole screen (exit 2, 0 rows)."""
    (tmp_path / "nan.txt").write_text("0 0.1\n0.01 nan\n0.02 0.0\n")
    (tmp_path / "zeros.txt").write_text("".join(f"{0.01 * k:.2f} 0.0\n" for k in range(200)))
    lines = INVENTORY.read_text().splitlines()
    header, good = lines[0], lines[1].split(",")
    rows = [header, ",".join(good)]
    for k, ref in enumerate(BAD_REFERENCES):
        rows.append(",".join([f"B{k}", f"bad {k}", *good[2:-1], ref]))
    inv = tmp_path / "inv.csv"
    inv.write_text("\n".join(rows) + "\n")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--json", "--no-plots"])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output  # some rows invalid
    d = json.loads(r.stdout)
    assert d["screened"] == 1 and d["failed_rows"] == len(BAD_REFERENCES)
    errs = _rows(tmp_path / "o" / "errors.csv")
    assert [e["value"] for e in errs] == BAD_REFERENCES
    why = [e["why"] for e in errs]
    assert "spectrum.level" in why[0] and "existing file" in why[1] and "finite" in why[2]
    assert "spectrum.ground" in why[3] and "SDS_g" in why[4] and "jra:LEVEL" in why[5] and "record with motion" in why[6]
    assert [row["id"] for row in _rows(tmp_path / "o" / "results.csv")] == [good[0]]


def test_implausible_rows_are_row_errors_not_a_dead_run(tmp_path):
    """Issue 13: surface_width = 1e7 allocated 728 GiB in rom/fem.py. A 99 km wide, 1 cm deep
    pond is within the length bounds: its 2D FE solve was refused by the cost guard; the long-wave
    model (rom.longwave) now answers it."""
    lines = INVENTORY.read_text().splitlines()
    hdr = lines[0].split(",")
    good = lines[1].split(",")
    big = list(good)
    big[0], big[hdr.index("surface_width")] = "BIG", "1e7"
    wide = list(good)
    wide[0], wide[hdr.index("surface_width")], wide[hdr.index("depth")], wide[hdr.index("slope")] = "WIDE", "99000", "0.01", "0"
    inv = tmp_path / "inv.csv"
    inv.write_text("\n".join([lines[0], ",".join(good), ",".join(big), ",".join(wide)]) + "\n")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--json", "--no-plots"])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output
    errs = {e["row"]: e for e in _rows(tmp_path / "o" / "errors.csv")}
    assert errs["3"]["column"] == "surface_width" and "100000 m" in errs["3"]["why"] and errs["3"]["id"] == "BIG"
    assert "4" not in errs
    assert json.loads(r.stdout)["screened"] == 2


# ---------------------------------------------------------------------- unbounded work
def test_the_fe_cost_estimate_is_not_below_the_mesh_it_predicts():
    """The guard compares an estimate made before meshing: the node and surface-node counts it
    rests on match the mesh built (within 10 %, slightly above), benchmarks/fe_cost.py compares
    memory and time."""
    for W, h, th in ((80.0, 4.0, 68.2), (1.0, 10.0, 10.0), (1900.0, 2.0, 68.2)):
        sec = Section.trapezoid(max(W - 2 * h * np.tan(np.radians(th)), 0.0), h, th, th, 1.0)
        est = fem.estimate_cost(sec, 3)
        sm = fem.solve_surface_modes(sec, 3)
        nodes = float(est.size.split()[1].replace(",", ""))
        surf = float(est.size.split(",")[-1].split()[0].replace(",", ""))
        assert 0.95 <= nodes / sm.n_nodes <= 1.15 and 0.95 <= surf / len(sm.x) <= 1.1


@pytest.mark.parametrize(
    "args, needle",
    [
        (["-L", "1e6", "--depth", "4"], "bottom_width: must be 0 or in [0.001, 100000] m"),
        (["-L", "1e-9", "--depth", "4"], "bottom_width: must be 0 or in [0.001, 100000] m"),
        (["-L", "10", "--depth", "1e-9"], "depth"),
        (["-L", "80", "--depth", "4", "--resolution", "100"], "raise --max-memory-gb"),
        (["-L", "1900", "--depth", "2", "--resolution", "20", "--max-tier1-time-s", "1"], "raise --max-tier1-time-s"),
    ],
)
def test_frequency_refuses_absurd_sections_and_work(args, needle):
    """Issue 13: -L 1e6 --depth 4 used 16 GB then failed, 1e9 segfaulted, 1e-9 m was accepted."""
    _one_line_exit_2(runner.invoke(app, ["frequency", *args]), needle)


def test_the_fe_guard_is_raised_by_its_option():
    sec = Section.trapezoid(1900.0, 2.0, 0.0, 0.0, 1.0)
    with pytest.raises(CostError, match="max_tier1_time_s"):
        fem.solve_surface_modes(sec, 3, 20, limits=Limits(max_tier1_time_s=1.0))
    assert fem.estimate_cost(sec, 3, 20).time_s > 1.0


def test_tier2_with_an_absurd_spacing_is_refused_by_check_and_assess(tmp_path):
    """Issue 13: spacing_m 0.0001 printed an estimate of 4e11 s and started; check said valid."""
    data = yaml.safe_load(SCT.read_text())
    data["ground_motion"]["record"]["file"] = str(ROOT / "configs" / data["ground_motion"]["record"]["file"])
    data["tier2"]["spacing_m"] = 0.0001
    p = tmp_path / "fine.yaml"
    p.write_text(yaml.safe_dump(data))
    _one_line_exit_2(runner.invoke(app, ["check", str(p)]), "limits.max_memory_gb")
    r = runner.invoke(app, ["assess", str(p), "--tier", "2", "--out", str(tmp_path / "run")])
    _one_line_exit_2(r, "the Tier 2 SPH run would need")
    assert not (tmp_path / "run").exists()
    # the same config with the guard raised past the estimate is valid (nothing is run by check)
    data["tier2"]["spacing_m"] = 0.05
    data["limits"] = {"max_tier2_time_h": 1e-4}
    p.write_text(yaml.safe_dump(data))
    _one_line_exit_2(runner.invoke(app, ["check", str(p)]), "limits.max_tier2_time_h")
    data["limits"] = {"max_tier2_time_h": 1e3}
    p.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["check", str(p)])
    assert r.exit_code == 0 and "the Tier 2 SPH run: about" in r.output, r.output


def test_a_scene_with_an_absurd_spacing_is_refused(tmp_path):
    scene = yaml.safe_load((ROOT / "configs" / "scenes" / "rectangle_free_decay.yaml").read_text())
    scene["resolution"] = {"spacing_m": 1e-5}
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(scene))
    _one_line_exit_2(runner.invoke(app, ["check", str(p)]), "the SPH scene would need")
    _one_line_exit_2(runner.invoke(app, ["simulate", str(p), "--out", str(tmp_path / "o")]), "the SPH scene would need")
    assert not (tmp_path / "o").exists()


# ---------------------------------------------------------------------- files that are not what they claim
@pytest.mark.parametrize("command", ["check", "assess", "simulate"])
def test_binary_config_or_scene_is_one_line(tmp_path, command):
    p = tmp_path / "c.yaml"
    p.write_bytes(bytes(range(256)) * 8)
    args = [command, str(p)] + (["--out", str(tmp_path / "o")] if command != "check" else [])
    _one_line_exit_2(runner.invoke(app, args), "must be a text file")
    assert not (tmp_path / "o").exists()


def test_config_in_shift_jis_or_utf16_is_read(tmp_path):
    text = CFG.read_text(encoding="utf-8").replace("name: Example tameike (JRA Level 2 Type I)", "name: 溜池 (JRA Level 2)")
    for enc in ("cp932", "utf-16"):
        p = tmp_path / f"c_{enc}.yaml"
        p.write_bytes(text.encode(enc))
        cfg, _ = config.load(p)
        assert cfg["name"] == "溜池 (JRA Level 2)"


@pytest.mark.parametrize("encoding", ["cp932", "utf-16", "utf-8-sig"])
def test_japanese_inventory_in_excel_encodings_screens_as_utf8(tmp_path, encoding):
    """Issue 13: the shipped Japanese inventory saved as Shift-JIS/CP932 or UTF-16 gave a traceback."""
    ref = tmp_path / "ref"
    assert runner.invoke(app, ["screen", str(JAPANESE), "--out", str(ref), "--no-plots"]).exit_code in (0, 2)
    p = tmp_path / f"inv_{encoding}.csv"
    p.write_bytes(JAPANESE.read_text(encoding="utf-8-sig").encode(encoding))
    r = runner.invoke(app, ["screen", str(p), "--out", str(tmp_path / "o"), "--no-plots"])
    assert "Traceback" not in r.output and r.exit_code in (0, 2), r.output
    assert _rows(tmp_path / "o" / "results.csv") == _rows(ref / "results.csv")


def test_inventory_encoding_named_wrongly_header_only_and_binary(tmp_path):
    sj = tmp_path / "sj.csv"
    sj.write_bytes(JAPANESE.read_text(encoding="utf-8-sig").encode("cp932"))
    _one_line_exit_2(runner.invoke(app, ["screen", str(sj), "--out", str(tmp_path / "a"), "--encoding", "utf-8"]), "--encoding")
    hdr = tmp_path / "hdr.csv"
    hdr.write_text(INVENTORY.read_text().splitlines()[0] + "\n")
    _one_line_exit_2(runner.invoke(app, ["screen", str(hdr), "--out", str(tmp_path / "b")]), "a header row only")
    binary = tmp_path / "bin.csv"
    binary.write_bytes(bytes(range(256)))
    _one_line_exit_2(runner.invoke(app, ["screen", str(binary), "--out", str(tmp_path / "c")]), "must be a text file")
    assert not any((tmp_path / d).exists() for d in "abc")


def test_unreachable_scheduler_is_refused_before_anything_is_written(tmp_path):
    """A refused port and a missing scheduler file are refused at once with the reason (the Dask
    client alone retried the port until its 10 s timeout), a malformed address by the client."""
    for addr, why in (("tcp://127.0.0.1:1", "(connection refused)"), (str(tmp_path / "no-such-scheduler.json"), "(no such file)"),
                      ("garbage::x", "(ValueError: invalid address")):  # fmt: skip
        r = runner.invoke(app, ["screen", str(INVENTORY), "--out", str(tmp_path / "o"), "--scheduler", addr,
                                "--record", str(DATA / "RSN1106_KOBE_KJM000.AT2")])  # fmt: skip
        _one_line_exit_2(r, "--scheduler: must be a reachable Dask scheduler")
        assert why in r.output, r.output
        assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    "plot, needle",
    [("x.foo", "must be a figure file ending in .png"), ("nowhere/x.png", "does not exist"), ("figs.png", "a file name (this is a folder)")],
)
def test_plot_to_an_unsupported_format_or_missing_folder(tmp_path, plot, needle, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "figs.png").mkdir()
    _one_line_exit_2(runner.invoke(app, ["frequency", "-L", "1", "--depth", "0.5", "--plot", plot]), needle)
    _one_line_exit_2(runner.invoke(app, ["spectrum", str(DATA / "RSN1106_KOBE_KJM000.AT2"), "--plot", plot]), needle)


@pytest.mark.parametrize("periods, needle", [("1e-9", "must be in [0.0004, 100000] s"), ("0.1,1e9", "100000"), ("nan", "positive")])
def test_spectrum_periods_out_of_range(periods, needle):
    _one_line_exit_2(runner.invoke(app, ["spectrum", str(DATA / "RSN1106_KOBE_KJM000.AT2"), "--periods", periods]), needle)


def test_knet_scale_factor_with_denominator_zero_and_zero_sampling(tmp_path):
    text = (DATA / "AOM0170806140843.NS").read_text()
    for old, new, needle in (("3920(gal)/6182761", "3920(gal)/0", "B != 0"), ("100Hz", "0Hz", "sampling frequency > 0")):
        p = tmp_path / "k.NS"
        p.write_text(text.replace(old, new))
        with pytest.raises(InputError, match=needle.replace("(", r"\(")):
            read_record(p)
        _one_line_exit_2(runner.invoke(app, ["spectrum", str(p)]), needle)


def test_all_zero_record_is_refused_in_one_line(tmp_path):
    rec = tmp_path / "zeros.txt"
    rec.write_text("".join(f"{0.01 * k:.2f} 0.0\n" for k in range(500)))
    p = _cfg(tmp_path, ground_motion__record={"file": "zeros.txt", "format": "columns", "units": "g"})
    data = yaml.safe_load(p.read_text())
    del data["ground_motion"]["spectrum"]
    p.write_text(yaml.safe_dump(data))
    for args in (["check", str(p)], ["assess", str(p), "--out", str(tmp_path / "o")], ["spectrum", str(rec), "--units", "g"]):
        _one_line_exit_2(runner.invoke(app, args), "must be a record with motion")
    assert not (tmp_path / "o").exists()


def test_pre_2010_peer_at2_header_is_read_exactly():
    """Issue 13: the pre-2010 PEER NGA header (``  1999   0.0100    NPTS, DT``) was not read. The
    Kobe record rewritten with that header reads to the identical record."""
    new = read_record(DATA / "RSN1106_KOBE_KJM000.AT2")
    lines = (DATA / "RSN1106_KOBE_KJM000.AT2").read_text().splitlines()
    lines[3] = "  7500   0.0200    NPTS, DT"
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "old.AT2"
        p.write_text("\n".join(lines) + "\n")
        old = read_record(p)
    assert old.dt == new.dt and np.array_equal(old.acc, new.acc)


# ---------------------------------------------------------------------- rich markup
def test_help_keeps_its_units():
    """Issue 13: every [unit] in --help was eaten as rich markup."""
    r = runner.invoke(app, ["frequency", "--help"], terminal_width=200)
    assert "[m]" in r.output and "Bottom width L [m]" in r.output
    r = runner.invoke(app, ["assess", "--help"], terminal_width=200)
    assert r.exit_code == 0


def test_tables_keep_units_and_names_with_markup_characters(tmp_path):
    name = "Pond [/] [bold] :thumbs_up: [red]x[/red]"
    p = _cfg(tmp_path, name="c [v2].yaml")
    data = yaml.safe_load(p.read_text())
    data["name"] = name
    p.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["assess", str(p)], env={"COLUMNS": "250"})
    assert r.exit_code == 0, r.output
    assert name in r.output and "👍" not in r.output
    assert "T [s]" in r.output and "PSa [m/s2]" in r.output
    r = runner.invoke(app, ["frequency", "-L", "1", "--depth", "0.5"], env={"COLUMNS": "250"})
    assert "period [s]" in r.output and "omega [rad/s]" in r.output


def test_screen_table_keeps_markup_in_pond_names(tmp_path):
    lines = INVENTORY.read_text().splitlines()
    f = lines[1].split(",")
    f[1] = "Pond [/] [bold :thumbs_up:"
    inv = tmp_path / "inv [1].csv"
    inv.write_text(lines[0] + "\n" + ",".join(f) + "\n")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o [a]"), "--no-plots"], env={"COLUMNS": "250"})
    assert r.exit_code == 0, r.output
    assert "Pond [/] [bold :thumbs_up:" in r.output and "👍" not in r.output and "o [a]" in r.output


# ---------------------------------------------------------------------- validation honesty
def test_check_reports_every_problem_in_one_pass_with_full_paths(tmp_path):
    """Issue 13: spectrum.level was reported only once the zone was fixed, without its full path."""
    p = _cfg(tmp_path)
    data = yaml.safe_load(p.read_text())
    data["ground_motion"]["spectrum"].update(level="9", zone="Q")
    data["reservoir"]["depth"] = -1
    data["analysis"]["modes"] = 0
    p.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["check", str(p)])
    _one_line_exit_2(r)
    for needle in ("ground_motion.spectrum.level: must be 1, 2-I or 2-II, got '9'", "ground_motion.spectrum.zone: must be one of A, B, C",
                   "reservoir.depth: must be > 0 m", "analysis.modes"):  # fmt: skip
        assert needle in r.output, r.output
    with pytest.raises(InputErrors) as e:
        api.check(p)
    assert len(e.value.errors) == 4


def test_builder_errors_carry_their_full_path(tmp_path):
    p = _cfg(tmp_path, reservoir__surface_width=5.0)  # narrower than its own banks at 4 m and 1:2.5
    with pytest.raises(InputErrors) as e:
        api.check(p)
    assert [x.field for x in e.value.errors] == ["reservoir.surface_width"]
    data = yaml.safe_load(CFG.read_text())
    data["ground_motion"] = {"spectrum": {"type": "eurocode8", "agR_g": 0.3, "ground": "Z"}}
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(InputErrors) as e:
        api.check(p)
    assert [x.field for x in e.value.errors] == ["ground_motion.spectrum.ground"]


def test_duplicate_yaml_keys_are_refused(tmp_path):
    p = tmp_path / "dup.yaml"
    p.write_text(CFG.read_text().replace("  depth: 4.0 ", "  depth: 4.0\n  depth: 5.0 ", 1))
    assert p.read_text().count("depth:") == 2
    _one_line_exit_2(runner.invoke(app, ["check", str(p)]), "the key 'depth' is given twice")


def test_numbers_written_the_yaml_1_1_way_are_numbers(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text(CFG.read_text().replace("surface_width: 80.0", "surface_width: 8e1"))
    assert config.load(p)[0]["reservoir"]["surface_width"] == 80.0


def test_shipped_configs_and_scenes_pass_check():
    for p in [*sorted((ROOT / "configs").glob("*.yaml")), *sorted((ROOT / "configs" / "scenes").glob("*.yaml"))]:
        r = runner.invoke(app, ["check", str(p)])
        assert r.exit_code == 0 and "ok:" in r.output, (p, r.output)


def test_docs_config_md_holds_the_schema_as_it_is():
    """docs/config.md's table is the schema's (regenerate it with `reservoir-slosh schema`)."""
    doc = (ROOT / "docs" / "config.md").read_text(encoding="utf-8")
    for line in config.schema_markdown().splitlines():
        assert line in doc, f"docs/config.md is stale: {line}"


def test_unknown_inventory_columns_are_ignored_with_a_warning(tmp_path):
    """Issue 13: an unknown column rejected the whole file; real inventories carry many."""
    lines = INVENTORY.read_text().splitlines()
    inv = tmp_path / "inv.csv"
    inv.write_text("\n".join([lines[0] + ",owner,[bold]notes"] + [ln + ",JA Hyogo,[/] dredged 2019" for ln in lines[1:3]]) + "\n")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--no-plots"], env={"COLUMNS": "250"})
    assert r.exit_code == 0, r.output
    assert "column(s) not used by the screen, ignored: 'owner', '[bold]notes'" in r.output
    assert len(_rows(tmp_path / "o" / "results.csv")) == 2


@pytest.mark.parametrize("value, ok", [("auto", True), (10, True), ("20", True), (0, False), (21, False), (2.5, False), ("x", False),
                                       (True, False), (None, True), ("1e400", False)])  # fmt: skip (None: left empty, the default)
def test_analysis_modes_is_auto_or_a_count(tmp_path, value, ok):
    """analysis.modes (docs/tier1.md "Modal truncation"): auto or a whole number in [1, 20]; anything
    else is one line naming the field, the value and the range, exit 2, nothing written."""
    p = tmp_path / "m.yaml"
    p.write_text(yaml.safe_dump({"reservoir": {"surface_width": 80.0, "depth": 4.0, "slope": "1:2.5", "freeboard": 1.0},
                                 "ground_motion": {"spectrum": {"type": "jra", "level": "2-I", "ground": "II"}}, "analysis": {"modes": value}}))
    r = runner.invoke(app, ["check", str(p)])
    if ok:
        assert r.exit_code == 0, r.output
    else:
        assert r.exit_code == 2 and "analysis.modes" in r.output and "auto or a whole number of modes in [1, 20]" in r.output, r.output
        assert "Traceback" not in r.output


@pytest.mark.parametrize(
    "path, value, needle",
    [(("tier2", "threads"), "1e400", "tier2.threads: must be auto or a whole number"),
     (("tier2", "settle_s"), 1e308, "tier2: must be a run of fewer than 1e+15 steps"),
     (("tier2", "c0"), 1e308, "tier2: must be a run of fewer than 1e+15 steps"),
     (("ground_motion", "record", "tail_s"), 1e308, "tail_s: must be in [0, "),
     (("ground_motion", "records"), [1, "a"], "ground_motion.records[0]: must be a mapping")],  # fmt: skip
)
def test_every_field_at_its_extremes_is_an_input_error(tmp_path, path, value, needle):
    """Found by setting every schema field of the shipped configs to 15 hostile values (7,920
    `check` runs, 2026-12-24): these five ended in an internal error (exit 1: an infinity turned into an
    integer, list entries that are not mappings read as blocks); each is now one line, exit 2."""
    cfg = yaml.safe_load((ROOT / "configs" / "tameike_sct1985.yaml").read_text())
    cfg["ground_motion"]["record"]["file"] = str(ROOT / "configs" / cfg["ground_motion"]["record"]["file"])
    if path == ("ground_motion", "records"):
        cfg["ground_motion"] = {"records": value}
    else:
        block = cfg
        for k in path[:-1]:
            block = block.setdefault(k, {})
        block[path[-1]] = value
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(cfg))
    r = runner.invoke(app, ["check", str(p)])
    assert r.exit_code == 2 and needle in r.output and "internal error" not in r.output, r.output


def _schema_paths(schema: dict, path: tuple = ()):
    for k, f in schema.items():
        yield (*path, k)
        if f.sub and f.kind == "map":
            yield from _schema_paths(f.sub, (*path, k))


def _hostile_sweep(tmp_path, schema: dict, bases_of) -> list:
    """Every field of ``schema`` set to a hostile value of its kind (a huge number, an unknown word,
    a list of junk) on each of ``bases_of(path)`` (configs or scenes as mappings), run through
    `check`: the (field, value, exit code, output, warnings) of every run that ended otherwise than
    0 or 2, or with an internal error, a traceback or a warning (numpy's overflow warnings printed
    two more lines beside the one error line: a depth of 1e308)."""
    p = tmp_path / "c.yaml"
    bad = []
    for path in _schema_paths(schema):
        field = schema[path[0]]
        for k in path[1:]:
            field = field.sub[k]
        value = {"number": 1e308, "int": 1e308, "list": [1, "a"], "map": [1, "a"]}.get(field.kind, "magic")
        for base in bases_of(path):
            cfg = yaml.safe_load(yaml.safe_dump(base))
            block = cfg
            for k in path[:-1]:
                if not isinstance(block.get(k), dict):
                    block[k] = {}
                block = block[k]
            block[path[-1]] = value
            p.write_text(yaml.safe_dump(cfg))
            with warnings.catch_warnings(record=True) as seen:  # a warning is a second line on the user's terminal
                warnings.simplefilter("always")
                r = runner.invoke(app, ["check", str(p)])
            shown = [f"{w.category.__name__}: {w.message}" for w in seen if not issubclass(w.category, DeprecationWarning)]
            if r.exit_code not in (0, 2) or "internal error" in r.output or "Traceback" in r.output or shown:
                bad.append((".".join(path), value, r.exit_code, r.output.strip()[-200:], shown))
    return bad


def test_every_schema_field_set_to_hostile_values_gives_exit_0_or_2(tmp_path):
    """Every field of the config schema (new ones included, as they are added) through
    :func:`_hostile_sweep`: never an internal error (exit 1) or a traceback. On the design-spectrum
    config for every field, and on the record config for the record's and Tier 2's (whose plan a
    record makes). The full sweep (four configs, fifteen values each) found the five cases of the
    test above."""
    from reservoir_slosh.config.schema import SCHEMA

    spectrum = yaml.safe_load((ROOT / "configs" / "tameike_jra_level2.yaml").read_text())
    record = yaml.safe_load((ROOT / "configs" / "tameike_sct1985.yaml").read_text())
    record["ground_motion"]["record"]["file"] = str(ROOT / "configs" / record["ground_motion"]["record"]["file"])
    both = lambda path: (spectrum, record) if path[0] == "tier2" or path[:2] == ("ground_motion", "record") else (spectrum,)  # noqa: E731
    assert not (bad := _hostile_sweep(tmp_path, SCHEMA, both)), bad


def test_every_scene_field_set_to_a_hostile_value_gives_exit_0_or_2(tmp_path):
    """The same for the SPH scene schema (`simulate SCENE`), on the shipped free-decay scene and
    on a record scene. (The full sweep, 2,784 runs, found a spacing, a duration, a tail and a speed
    of sound of 1e308 ending in an overflow, exit 1.)"""
    from reservoir_slosh.config.schema import SCENE

    free = yaml.safe_load((ROOT / "configs" / "scenes" / "rectangle_free_decay.yaml").read_text())
    rec = dict(free, excitation={"type": "record", "record": {"file": str(ROOT / "configs" / "records" / "RSN1106_KOBE_KJM000.AT2")}, "duration_s": 5})
    assert not (bad := _hostile_sweep(tmp_path, SCENE, lambda path: (free, rec))), bad


# ---------------------------------------------------------------------- HTML, CSS and math-text markup
#: a user's text that is markup in each place the reports and figures put it: HTML (a tag with a
#: handler), the CSS string of the print's running title (its quote, ``</style>``), and
#: matplotlib's math text (an unparsable TeX expression between two ``$``)
HOSTILE_NAME = 'x</style><img src=x onerror=alert(1)>" } body{display:none} $\\frac{x$ _^'


class _Tags(__import__("html.parser").parser.HTMLParser):
    """The start tags of a page, and the text inside its style elements."""

    def __init__(self):
        super().__init__()
        self.tags, self.styles, self._in_style = [], [], False

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        self._in_style = tag == "style"

    def handle_endtag(self, tag):
        self._in_style = False

    def handle_data(self, data):
        if self._in_style:
            self.styles.append(data)


def _assert_text_not_markup(page: Path) -> None:
    p = _Tags()
    p.feed(page.read_text(encoding="utf-8"))
    assert not any("onerror" in a for _, a in p.tags), [t for t in p.tags if "onerror" in t[1]]
    assert len(p.styles) == 1 and "<" not in p.styles[0], p.styles
    title = p.styles[0].split('@top-center{content:"', 1)[1]
    end = next(k for k, c in enumerate(title) if c == '"' and title[k - 1] != "\\")  # the string's end: its first quote not escaped
    assert title[end:].startswith('";font-size:8pt;color:#555}'), title  # the name did not end the running title's string


def test_markup_in_names_and_file_names_stays_text_in_reports_and_figures(tmp_path):
    """A reservoir's name, a record's file name and a pond's id are the user's text wherever they
    are shown. Before: a name holding ``</style>`` closed report.html's style element in the
    print's running title (``content:"..."``, only its quotes replaced) and put its markup into the
    page, and a record file named ``m$\\frac{x$.txt`` ended ``assess`` with an internal error
    (exit 1) when matplotlib parsed the figure title as TeX. Here a Tier 1 assessment, a Tier 2 one
    (the shallow-water model: a second) and a screen with the ids in its figures."""
    rec = tmp_path / "m$\\frac{x$_^.txt"
    rec.write_bytes((ROOT / "configs" / "records" / "mexico1985_SCT_t_NS_EW_V_g.txt").read_bytes())
    data = yaml.safe_load(SCT.read_text())
    data["name"] = HOSTILE_NAME
    data["ground_motion"]["record"]["file"] = rec.name
    data["tier2"] = {"model": "swe"}
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(data, allow_unicode=True))
    for tier, out in (("1", tmp_path / "t1"), ("2", tmp_path / "t2")):
        r = runner.invoke(app, ["assess", str(p), "--tier", tier, "--out", str(out)])
        assert r.exit_code == 0, r.output
        _assert_text_not_markup(out / "report.html")
        assert (out / "spectrum.png").is_file() and (tier == "1" or (out / "runup.png").is_file())
    lines = INVENTORY.read_text().splitlines()
    rows = [line.split(",") for line in lines[1:4]]
    for k, f in enumerate(rows):
        f[0], f[1] = f"P$\\frac{{{k}$", HOSTILE_NAME.replace(",", " ")
    inv = tmp_path / "inv.csv"
    inv.write_text("\n".join([lines[0], *(",".join(f) for f in rows)]) + "\n")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "s")])
    assert r.exit_code == 0, r.output
    _assert_text_not_markup(tmp_path / "s" / "report.html")
    assert (tmp_path / "s" / "period_vs_utilisation.png").is_file()


# ---------------------------------------------------------------------- records' windows, a suite's records in check
def test_a_window_past_the_records_end_is_refused_not_cut(tmp_path):
    """``window_s: [25, 850]`` on the 163.4 s SCT record ran on 25-163.4 s without a word, and the
    report said "window 25-850 s". Now refused by ``check`` and ``assess`` alike: the file, the
    record's span, the window asked for; exit 2, nothing written."""
    data = yaml.safe_load(SCT.read_text())
    data["ground_motion"]["record"]["file"] = str(ROOT / "configs" / data["ground_motion"]["record"]["file"])
    for window in ([25.0, 850.0], [150.0, 170.0]):
        data["ground_motion"]["record"]["window_s"] = window
        p = tmp_path / "c.yaml"
        p.write_text(yaml.safe_dump(data))
        for args in (["check", str(p)], ["assess", str(p), "--out", str(tmp_path / "o")]):
            r = runner.invoke(app, args)
            _one_line_exit_2(r, f"mexico1985_SCT_t_NS_EW_V_g.txt: window_s: must be a window inside the record (0-163.4 s) with at least 2 samples, got [{window[0]:g}, {window[1]:g}]")
            assert not (tmp_path / "o").exists()


def test_check_reads_every_record_of_a_suite(tmp_path):
    """``check`` read a single record, a vertical one and a scene's, but not a suite's
    ``ground_motion.records``: a suite whose El Centro record named column 9 of a two-column file
    passed ``check`` ("ok") and then failed ``assess``. Now each of a suite's records is read as
    ``assess`` reads it, every bad one reported in the one pass."""
    data = yaml.safe_load((ROOT / "configs" / "tameike_suite_ec8.yaml").read_text())
    for rec in data["ground_motion"]["records"]:
        rec["file"] = str(ROOT / "configs" / rec["file"])
    p = tmp_path / "suite.yaml"
    p.write_text(yaml.safe_dump(data))
    assert runner.invoke(app, ["check", str(p)]).exit_code == 0
    data["ground_motion"]["records"][6]["column"] = 9
    data["ground_motion"]["records"][7]["window_s"] = [25.0, 850.0]
    p.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["check", str(p)])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output
    assert "elcentro1940_NS_g.dat: column: must be in [0, 1], got 9" in r.output, r.output
    assert "mexico1985_SCT_t_NS_EW_V_g.txt: window_s: must be a window inside the record" in r.output, r.output


# ---------------------------------------------------------------------- motions out of any plausible range
@pytest.mark.parametrize(("excitation", "needle"), [
    ({"amplitude_m": 1e9}, "excitation.amplitude_m: must be at most 3.181 m at a period of 1.6 s (a table acceleration A (2 pi / T)^2 of at most 5 g)"),
    ({"period_s": 1e-6}, "excitation.period_s: must be >= 0.02 s (20 samples per period of the motion's 1 ms table)"),
    ({"duration_s": 1e7}, "the SPH scene would need"),
])  # fmt: skip
def test_a_harmonic_scene_out_of_range_is_refused_before_any_work(tmp_path, excitation, needle):
    """A harmonic table motion of 1e9 m ran to exit 0 with all the water thrown over the walls; a
    period of 1 microsecond (aliased by the motion's 1 ms table) blew up at 5.8 s (exit 4); 1e7 s
    of shaking ran out of memory building the motion's table before the cost guard (exit 4).
    Each is now refused by ``check`` and ``simulate`` alike, nothing written."""
    scene = {"name": "s", "section": {"bottom_width": 1.0, "depth": 0.5, "slope": 0, "freeboard": 0.3}, "resolution": {"particles_per_depth": 10},
             "excitation": dict({"type": "harmonic", "amplitude_m": 0.002, "period_s": 1.6, "duration_s": 6.0, "tail_s": 6.0}, **excitation)}  # fmt: skip
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(scene))
    _one_line_exit_2(runner.invoke(app, ["check", str(p)]), needle)
    _one_line_exit_2(runner.invoke(app, ["simulate", str(p), "--out", str(tmp_path / "o")]), needle)
    assert not (tmp_path / "o").exists()


def test_a_record_stronger_than_any_recorded_is_refused_naming_its_units(tmp_path):
    """A record written in gal and declared in g (981 times too strong) ran; it is refused as read
    (the strongest ground motions recorded reach about 4 g; the bound is 5 g). A record the user
    scales past it (``scale_to_pga_g: 50``; a suite scaled to a long-period target spectrum reaches
    6-7 g) is the user's choice: it runs, with the scale factor's warning."""
    sct = ROOT / "configs" / "records" / "mexico1985_SCT_t_NS_EW_V_g.txt"
    data = yaml.safe_load(SCT.read_text())
    data["ground_motion"]["record"]["file"] = str(sct)
    data["ground_motion"]["record"]["scale_to_pga_g"] = 50
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(data))
    r = runner.invoke(app, ["assess", str(p)])
    assert r.exit_code == 0 and "the record is scaled by x292, outside the 0.25-4 range" in r.output, r.output
    cols = np.loadtxt(sct)
    cols[:, 1:] *= 981.0  # the same motion in gal
    np.savetxt(tmp_path / "sct_gal.txt", cols)
    data["ground_motion"]["record"].update(file="sct_gal.txt", scale_to_pga_g=None)
    p.write_text(yaml.safe_dump(data))
    for cmd in ("check", "assess"):
        _one_line_exit_2(runner.invoke(app, [cmd, str(p)]), "sct_gal.txt: PGA: must be at most 5 g as read (the strongest ground motions recorded "
                                                            "reach about 4 g): check the record's units")  # fmt: skip
    data["ground_motion"]["record"]["scale_to_pga_g"] = 0.4
    p.write_text(yaml.safe_dump(data))
    _one_line_exit_2(runner.invoke(app, ["assess", str(p)]), "sct_gal.txt: PGA: must be at most 5 g as read")  # scaling does not hide the units
    data["ground_motion"]["record"]["units"] = "gal"
    p.write_text(yaml.safe_dump(data))
    assert runner.invoke(app, ["assess", str(p)]).exit_code == 0


def test_more_workers_than_the_machine_can_hold_are_refused_before_anything_is_written(tmp_path, monkeypatch):
    """``--workers 100000`` was taken as asked: a screen with many escalated ponds starts one
    process per pond up to it (each about ``SPH_BASE_GB`` before its run: 0.3 GB), a few hundred
    of them more than the machine's memory. Refused with the estimate (made a 3 GB machine here,
    so at most 10), nothing written; 10 is taken; a machine that does not say its memory is not
    guarded. The results line names the plots only where they were drawn."""
    import reservoir_slosh.batch.options as O
    import reservoir_slosh.limits as L

    monkeypatch.setattr(L, "machine_memory_gb", lambda: 3.0)
    out = tmp_path / "s"
    r = runner.invoke(app, ["screen", str(INVENTORY), "--out", str(out), "--tier2", "never", "--workers", "11"])
    _one_line_exit_2(r, "--workers: must be at most 10 on this machine: each worker process holds about 0.3 GB before its run "
                        "(11 would need 3.3 GB; the machine has 3 GB), got 11")  # fmt: skip
    assert not out.exists()
    r = runner.invoke(app, ["screen", str(INVENTORY), "--out", str(out), "--tier2", "never", "--workers", "10", "--no-plots"])
    assert r.exit_code == 2 and "rows rejected" in r.output, r.output  # the example's two bad rows
    assert r.output.strip().splitlines()[-1].endswith("results.csv, results.sqlite"), r.output  # no plots were drawn
    monkeypatch.setattr(L, "machine_memory_gb", lambda: None)
    O.ScreenOptions(workers=100_000).check()


def test_a_screen_whose_record_is_refused_says_so_not_that_none_was_given(tmp_path):
    """Every queued pond failing on its own record (a ``record`` column naming files that are not
    records) printed "not run: give an accelerogram (--record, or a record column)": one was
    given. Now the line says how many ponds' records could not be used, errors.csv names why, exit
    2. An inventory-wide record that cannot be read (``--record-config`` windowing it past its end) is an
    input of the command: refused before anything is written (before, the screen ran and failed
    every pond on it)."""
    (tmp_path / "kobe.AT2").write_bytes((ROOT / "configs" / "records" / "RSN1106_KOBE_KJM000.AT2").read_bytes())
    (tmp_path / "broken.AT2").write_text("PEER NGA STRONG MOTION DATABASE RECORD\nbroken\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=  100, DT= .0200 SEC\n0.1 0.2\n")
    (tmp_path / "rec.yaml").write_text("file: kobe.AT2\nwindow_s: [2.0, 6.0]\nscale_to_pga_g: 0.5\n")
    inv = tmp_path / "inv.csv"
    inv.write_text("id,name,surface_width,depth,slope,freeboard,length,spectrum,record\nS01,A,6,1.0,1:2,0.30,20,jra:1:II:A,broken.AT2\n"
                   "S02,B,8,1.2,1:2,0.40,30,jra:1:II:A,broken.AT2\n")  # fmt: skip
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--tier2", "all", "--no-plots", "--record-config", str(tmp_path / "rec.yaml")])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output
    assert "not run: 2 of the queued ponds' records could not be used (errors.csv)" in r.output and "give an accelerogram" not in r.output, r.output
    assert "NPTS: must be equal to the 2 values in the file" in (tmp_path / "o" / "errors.csv").read_text(encoding="utf-8")
    (tmp_path / "rec.yaml").write_text("file: kobe.AT2\nwindow_s: [2.0, 600.0]\nscale_to_pga_g: 0.5\n")  # the record is 150 s long
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o2"), "--tier2", "all", "--no-plots", "--record-config", str(tmp_path / "rec.yaml")])
    _one_line_exit_2(r, "kobe.AT2: window_s: must be a window inside the record (0-149.98 s)")
    assert not (tmp_path / "o2").exists()
    suite = yaml.safe_load((ROOT / "configs" / "tameike_suite_ec8.yaml").read_text())["ground_motion"]
    for rec in suite["records"]:
        rec["file"] = str(ROOT / "configs" / rec["file"])
    suite["records"][7]["window_s"] = [25.0, 850.0]  # the SCT record is 163.4 s long
    (tmp_path / "suite.yaml").write_text(yaml.safe_dump({"records": suite["records"], "suite_rule": "ec8"}))
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o3"), "--tier2", "all", "--no-plots", "--records", str(tmp_path / "suite.yaml")])
    _one_line_exit_2(r, "mexico1985_SCT_t_NS_EW_V_g.txt: window_s: must be a window inside the record (0-163.4 s)")
    assert not (tmp_path / "o3").exists()


def test_build_table_with_more_workers_than_the_memory_holds_is_refused(tmp_path, monkeypatch):
    """``build-table --workers 100000`` started a process per worker until the machine's 23 GB
    were gone (measured: about 4,700 processes, then nothing else could run). Refused with the
    estimate (a 3 GB machine here: 0.12 GB per worker with its solve, so at most 25), nothing
    written; within the bound the pool never starts more processes than there are solves."""
    import reservoir_slosh.limits as L
    from reservoir_slosh.rom import table

    monkeypatch.setattr(L, "machine_memory_gb", lambda: 3.0)
    r = runner.invoke(app, ["build-table", "--workers", "100000", "--out", str(tmp_path / "t.npz")])
    _one_line_exit_2(r, "--workers: must be at most 25 on this machine: each worker process holds about 0.12 GB (its exact solve included; "
                        "the machine has 3 GB), got 100000")  # fmt: skip
    assert not (tmp_path / "t.npz").exists()
    assert table.check_build(tmp_path / "t.npz", 8, 25) == tmp_path / "t.npz"


LAUGHS = "".join(f"{k}: &{k} [{', '.join([f'*{p}'] * 9) if p else ', '.join(['lol'] * 9)}]\n"
                 for p, k in zip(["", *"abcdefgh"], "abcdefghi"))  # 9^9 values from about 600 bytes  # fmt: skip


@pytest.mark.parametrize("doc", [LAUGHS + "name: *i\n", "a: &a [1, *a]\nname: x\n"], ids=["billion laughs", "an alias inside itself"])
def test_a_yaml_whose_aliases_explode_is_refused_at_once(tmp_path, doc):
    """A kilobyte of nested YAML aliases (9^9 values once expanded) made ``check`` and ``assess``
    hang until the memory was gone (every walk of the config, its checks and its input key's JSON,
    expands the aliases); an alias inside itself never ends. Both are refused in one line (the
    document's values counted up to ``config.yamlio.MAX_VALUES``), wherever a YAML file is read: a
    config, a scene, a screen's suite."""
    p = tmp_path / "c.yaml"
    p.write_text(doc + "reservoir: {surface_width: 80, depth: 4, slope: '1:2.5', freeboard: 1.0}\nground_motion: {spectrum: 'jra:2-I:II:A'}\n")
    needle = "c.yaml: config: must be a YAML file of at most 100,000 values (docs/config.md)"
    for cmd in (["check", str(p)], ["assess", str(p)], ["simulate", str(p), "--out", str(tmp_path / "o")]):
        _one_line_exit_2(runner.invoke(app, cmd), "must be a YAML file of at most 100,000 values")
    _one_line_exit_2(runner.invoke(app, ["check", str(p)]), needle)
    r = runner.invoke(app, ["screen", str(INVENTORY), "--out", str(tmp_path / "s"), "--records", str(p)])
    _one_line_exit_2(r, "must be a YAML file of at most 100,000 values")
    assert not (tmp_path / "o").exists() and not (tmp_path / "s").exists()


def test_an_inventory_cell_too_long_is_its_rows_error_not_the_files(tmp_path):
    """One pond's name of 300,000 characters (beyond csv's 128 KiB field limit) refused the whole
    inventory ("malformed CSV (field larger than field limit)"): one bad row stopped the others.
    Now it is that row's error (a value of at most 1,000 characters) and the other ponds are
    screened; a long value in a column the screen does not read costs its row nothing."""
    good = "80,4.0,1:2.5,1.0,150,jra:2-I:II:A"
    inv = tmp_path / "inv.csv"
    inv.write_text(f"id,name,surface_width,depth,slope,freeboard,length,spectrum,notes\nA1,{'x' * 300_000},{good},\nA2,ok,{good},\nA3,n,{good},{'y' * 300_000}\n")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--no-plots"])
    assert r.exit_code == 2 and "2 ponds screened" in r.output and "1 rows rejected" in r.output, r.output
    assert _rows(tmp_path / "o" / "errors.csv") == [{"row": "2", "id": "A1", "column": "name", "value": "300,000 characters",
                                                      "why": "a value of at most 1,000 characters"}]  # fmt: skip


def test_a_spectrum_table_or_a_record_reference_stronger_than_plausible_is_refused(tmp_path):
    """A design-spectrum table of 1e6 g (a table in gal declared in g is 981 x too strong) gave
    EXCEEDS; now Sa above 15 g (three times the records' 5 g bound) is refused naming the units,
    and a negative Sa is shown as the file gives it, not converted to m/s2. A screen's
    ``record:FILE:UNITS`` reference holds the records' bound too: that row's error."""
    from reservoir_slosh.motion import design

    with pytest.raises(InputError, match=r"spectrum.table.sa: must be at most 15 g .*check the table's units, got '2000 g'"):
        design.from_table([0.1, 1.0, 10.0], [500.0, 2000.0, 100.0], units="g")
    with pytest.raises(InputError, match=r"spectrum.table.sa: must be positive Sa values \[g\], got \[0.5, -1, 0.1\]"):
        design.from_table([0.1, 1.0, 10.0], [0.5, -1.0, 0.1], units="g")
    assert design.from_table([0.1, 1.0, 10.0], [500.0, 2000.0, 100.0], units="gal").name
    cols = np.loadtxt(ROOT / "configs" / "records" / "mexico1985_SCT_t_NS_EW_V_g.txt")
    np.savetxt(tmp_path / "sct.txt", cols[:, :2] * [1.0, 981.0])  # the NS motion in gal
    inv = tmp_path / "inv.csv"
    inv.write_text("id,name,surface_width,depth,slope,freeboard,length,spectrum\nA1,gal as g,80,4,1:2.5,1,150,record:sct.txt:g\n"
                   "A2,gal,80,4,1:2.5,1,150,record:sct.txt:gal\n")  # fmt: skip
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--no-plots"])
    assert r.exit_code == 2 and "1 ponds screened" in r.output, r.output
    (err,) = _rows(tmp_path / "o" / "errors.csv")
    assert err["id"] == "A1" and "PGA: must be at most 5 g as read" in err["why"], err


def test_a_pond_length_or_crest_width_beyond_any_pond_is_refused(tmp_path):
    """``reservoir.length: 1e9`` (a million kilometres of embankment, which only scales the
    overflow volume) passed ``check``; ``crest_width: 1e9`` was refused by the SPH memory guard as
    "556 GB for 18,666 particles", a reason that hides the input. Both are held to the section's
    plausibility bound (geometry.LENGTH_RANGE_M, 100 km), in a config and in an inventory row."""
    for field in ("length", "crest_width"):
        p = _cfg(tmp_path, **{f"reservoir__{field}": 1e9})
        _one_line_exit_2(runner.invoke(app, ["check", str(p)]), f"reservoir.{field}: must be in (0, 100000] m, got 1e+09")
    inv = tmp_path / "inv.csv"
    inv.write_text("id,name,surface_width,depth,slope,freeboard,length,spectrum\nA1,a,80,4,1:2.5,1,1e9,jra:2-I:II:A\nA2,b,80,4,1:2.5,1,150,jra:2-I:II:A\n")
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--no-plots"])
    assert r.exit_code == 2 and "1 ponds screened" in r.output, r.output
    assert _rows(tmp_path / "o" / "errors.csv")[0]["why"] == "in (0, 100000] m (a physical reservoir)"


def test_spectrum_of_a_record_stronger_than_any_recorded_warns_of_its_units(tmp_path):
    """``spectrum`` only shows a record's spectrum, so a record beyond 5 g is not refused there as
    ``assess`` refuses it, but the user is told to check ``--units`` (the SCT record in gal read as
    g: 97.6 g), in the terminal and with ``--json``; the same file in gal draws no warning."""
    cols = np.loadtxt(ROOT / "configs" / "records" / "mexico1985_SCT_t_NS_EW_V_g.txt")
    np.savetxt(tmp_path / "sct_gal.txt", cols[:, :2] * [1.0, 981.0])
    for extra in ([], ["--json"]):
        r = runner.invoke(app, ["spectrum", str(tmp_path / "sct_gal.txt"), "--units", "g", "--column", "1", *extra])
        assert r.exit_code == 0 and "warning: PGA 97.6 g is beyond any recorded ground motion" in r.output and "check --units" in r.output, r.output
    r = runner.invoke(app, ["spectrum", str(tmp_path / "sct_gal.txt"), "--units", "gal", "--column", "1"])
    assert r.exit_code == 0 and "warning" not in r.output, r.output


def test_numbers_yaml_reads_as_text_are_numbers_in_lists_as_in_scalars(tmp_path):
    """YAML 1.1 reads ``8.5e1`` and ``1e-1`` (no dot, or no sign on the exponent) as text. A scalar
    field took them as numbers; a list field (``window_s``, ``bandpass_hz``, ``scale.periods_s``)
    refused them with a message about their order ("must be [t_start, t_end] with 0 <= t_start <
    t_end, got [25, '8.5e1']"). Now an item is read as a number as a scalar is; text that is no
    number is still refused."""
    data = yaml.safe_load(SCT.read_text())
    data["ground_motion"]["record"]["file"] = str(ROOT / "configs" / data["ground_motion"]["record"]["file"])
    p = tmp_path / "c.yaml"
    text = yaml.safe_dump(data).replace("- 85.0", "- 8.5e1")
    assert "8.5e1" in text
    p.write_text(text)
    r = runner.invoke(app, ["check", str(p)])
    assert r.exit_code == 0, r.output
    p.write_text(text.replace("- 8.5e1", "- abc"))
    _one_line_exit_2(runner.invoke(app, ["check", str(p)]), "ground_motion.record.window_s: must be [t_start, t_end]")


def test_yaml_is_read_by_today_s_rules_an_unquoted_slope_is_a_slope(tmp_path):
    """PyYAML reads YAML 1.1, whose base-60 numbers made an unquoted ``slope: 1:2.5`` the number
    62.5: a bank of 62.5 degrees from the vertical instead of 1:2.5 (68.2 degrees), a wrong section
    (bottom width 64.6 m instead of 60 m) without a word. The reader now takes YAML 1.2's numbers
    and booleans (config.yamlio): ``1:2.5`` is text (the slope), ``1e-3`` a number, a pond named
    ``No`` is named "No" (not False); a boolean field still takes yes / no / on / off."""
    text = CFG.read_text(encoding="utf-8").replace('slope: "1:2.5"', "slope: 1:2.5").replace("name: ", "name: No #", 1)
    assert "slope: 1:2.5" in text
    p = tmp_path / "c.yaml"
    p.write_text(text + "tier2:\n  animation: yes\n", encoding="utf-8")
    cfg, _ = config.read_yaml(p, "config")
    assert cfg["reservoir"]["slope"] == "1:2.5" and cfg["name"] == "No" and cfg["tier2"]["animation"] == "yes"
    r = runner.invoke(app, ["assess", str(p), "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    t1 = json.loads((tmp_path / "o" / "tier1.json").read_text())
    assert t1["section"]["theta_left_deg"] == pytest.approx(68.1986, abs=1e-4) and t1["section"]["bottom_width_m"] == pytest.approx(60.0)
    resolved = json.loads((tmp_path / "o" / "config.resolved.json").read_text())
    assert resolved["name"] == "No" and resolved["tier2"]["animation"] is True


def test_a_semicolon_inventory_with_decimal_commas_is_read_as_its_spreadsheet_wrote_it(tmp_path):
    """A spreadsheet in a locale whose decimal mark is the comma saves CSV with ';' and writes 4,0
    and 1:2,5. Such an inventory was refused whole ("must be a header with an 'id' column, got
    'id;name;...'"). Now ';' (or a tab) is the separator where the header holds no comma, and the
    numeric columns' decimal commas are decimal points: the same answers as the comma file; an id
    or a name keeps its commas."""
    comma = tmp_path / "comma.csv"
    comma.write_text("id,name,surface_width,depth,slope,freeboard,length,spectrum\nA1,a,80,4.0,1:2.5,1.0,150,jra:2-I:II:A\n")
    semi = tmp_path / "semi.csv"
    semi.write_text("id;name;surface_width;depth;slope;freeboard;length;spectrum\nA1;a,b;80;4,0;1:2,5;1,0;150;jra:2-I:II:A\n")
    tab = tmp_path / "tab.csv"
    tab.write_text("id\tname\tsurface_width\tdepth\tslope\tfreeboard\tlength\tspectrum\nA1\ta\t80\t4.0\t1:2.5\t1.0\t150\tjra:2-I:II:A\n")
    got = {}
    for f in (comma, semi, tab):
        r = runner.invoke(app, ["screen", str(f), "--out", str(tmp_path / f.stem), "--no-plots"])
        assert r.exit_code == 0 and "1 ponds screened" in r.output, r.output
        got[f.stem] = _rows(tmp_path / f.stem / "results.csv")[0]
    for k in ("utilisation", "wave_height_m", "period_s", "verdict"):
        assert got["semi"][k] == got["comma"][k] == got["tab"][k], k
    assert got["semi"]["name"] == "a,b"


def test_pond_ids_that_make_bad_file_names_get_a_folder_of_their_own(tmp_path):
    """A 300-character id (a file name holds 255 bytes) ended the screen at its first file; ``CON``
    is a device on Windows; ``Dup`` beside ``dup`` shares their folder on a case-insensitive file
    system (Windows, macOS), one pond's answer over the other's: the long id and the device name
    are cut or hashed, the second spelling of an id is its row's error."""
    long_id = "A" * 300
    ids = (long_id, "CON", "aux.1", "dup", "Dup", "Étang", "étang")  # the last two: hashed folders of their own, both kept
    rows = ["id,surface_width,depth,slope,freeboard,spectrum"] + [f"{i},6,1.0,1:2,0.30,jra:1:II:A" for i in ids]
    inv = tmp_path / "inv.csv"
    inv.write_text("\n".join(rows) + "\n", encoding="utf-8")
    out = tmp_path / "o"
    r = runner.invoke(app, ["screen", str(inv), "--out", str(out), "--no-plots", "--write-configs", "--tier2", "all"])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output  # 2: the row of Dup
    names = sorted(p.name for p in (out / "configs").iterdir())
    assert len(names) == 6 and all(len(n) <= 80 for n in names), names
    assert "dup.yaml" in names and not any(n.split(".")[0].upper() in ("CON", "AUX") for n in names), names
    errors = list(csv.DictReader(open(out / "errors.csv", encoding="utf-8")))
    assert [(e["id"], "differing only in case" in e["why"]) for e in errors] == [("Dup", True)], errors
    queued = [q["id"] for q in csv.DictReader(open(out / "tier2_queue.csv", encoding="utf-8"))]
    assert sorted(queued) == sorted([long_id, "CON", "aux.1", "dup", "Étang", "étang"])


def test_a_bank_slope_written_as_its_bare_n_is_warned_and_japanese_forms_are_read(tmp_path):
    """A ledger's 法勾配 is the n of 1:n: 2.5 there is a 1:2.5 bank, which the tool reads as 2.5
    degrees from the vertical (the example tameike's section with near-vertical walls: utilisation
    0.75 instead of 0.57, no word said). Now that reading is warned, in a screen (naming the rows)
    and in assess; and the forms a Japanese ledger or a full-width spreadsheet writes, 2割5分, 2.5割
    and 1：２．５, are read as 1:2.5 instead of being the row's error. An angle from a 1:n slope
    (1:0.05 is 2.862... degrees) is not warned."""
    from reservoir_slosh.units import parse_slope

    bank = parse_slope("1:2.5")
    assert all(parse_slope(v) == bank for v in ("2割5分", "２割５分", "2.5割", "１：２．５", " 1 : 2.5 "))
    assert parse_slope("1割2分5厘") == parse_slope("1:1.25") and parse_slope("2割") == parse_slope("1:2")
    for bad in ("2割x", "2.5割5分", "割"):
        with pytest.raises(InputError):
            parse_slope(bad)
    inv = tmp_path / "inv.csv"
    slopes = ("2.5", "1:2.5", "2割5分", "１：２．５", "0", "30", "1:0.05")
    inv.write_text("ため池番号,満水面幅,水深,法勾配,余裕高,スペクトル\n" + "".join(f"J{k},80,4.0,{s},1.0,jra:2-I:II:A\n" for k, s in enumerate(slopes)),
                   encoding="utf-8")  # fmt: skip
    r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--no-plots", "--tier2", "never", "--json"])
    assert r.exit_code == 0, r.output
    warned = [w for w in json.loads(r.stdout)["inventory_warnings"] if w.startswith("slope:")]
    assert len(warned) == 1 and "1 row(s)" in warned[0] and "(rows 2)" in warned[0], warned
    rows = {x["id"]: x for x in csv.DictReader(open(tmp_path / "o" / "results.csv", encoding="utf-8"))}
    assert rows["J1"]["wave_height_m"] == rows["J2"]["wave_height_m"] == rows["J3"]["wave_height_m"] != rows["J0"]["wave_height_m"]
    for slope, warns in (("2.5", True), ("'1:2.5'", False), ("'1:0.05'", False), ("0", False)):
        cfg = tmp_path / "c.yaml"
        cfg.write_text(f"name: p\nreservoir: {{surface_width: 80, depth: 4, slope: {slope}, freeboard: 1}}\nground_motion: {{spectrum: jra:2-I:II:A}}\n")
        a = runner.invoke(app, ["assess", str(cfg), "--json"])
        assert a.exit_code == 0, a.output
        assert any("degrees from the vertical" in w for w in json.loads(a.stdout)["warnings"]) == warns, (slope, a.stdout[-800:])


def test_a_plot_named_over_a_users_own_file_is_refused_and_the_tools_own_is_rewritten(tmp_path):
    """``spectrum --plot photo.png`` wrote over the user's photo.png (``frequency --plot`` too),
    where build-table refused to overwrite a file that is not its table: every figure now carries
    the tool's mark in its metadata (each format matplotlib writes), and a --plot file is written
    over only where it holds that mark."""
    from reservoir_slosh.render.plots import _MARK_KWARGS, is_marked, pyplot, save

    plt = pyplot()
    for ext in _MARK_KWARGS:
        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, 1])
        assert is_marked(save(fig, tmp_path / f"f.{ext}")), ext
    record = DATA / "elcentro1940_NS_g.dat"
    photo = tmp_path / "photo.png"
    photo.write_bytes(b"\x89PNG the user's own picture")
    for cmd in (["spectrum", str(record), "--units", "g", "--periods", "1,2"], ["frequency", "--bottom-width", "10", "--depth", "2", "--slope", "30"]):
        r = runner.invoke(app, [*cmd, "--plot", str(photo)])
        _one_line_exit_2(r, "not overwritten")
        assert photo.read_bytes() == b"\x89PNG the user's own picture"
        mine = tmp_path / "mine.png"
        for _ in range(2):  # the second run writes over the first's figure
            assert runner.invoke(app, [*cmd, "--plot", str(mine)]).exit_code == 0 and is_marked(mine)
        mine.unlink()


@pytest.mark.parametrize("encoding", ["rot13", "base64", "zlib", "no-such-codec"])
def test_an_encoding_that_is_not_of_text_is_refused_in_one_line(tmp_path, encoding):
    """``screen --encoding rot13`` (a codec Python knows, of text into text) ended in an internal
    error (LookupError, exit 1); base64 and zlib (bytes into bytes) too. Each is refused as an
    unknown name is, before anything is written."""
    r = runner.invoke(app, ["screen", str(INVENTORY), "--out", str(tmp_path / "o"), "--no-plots", "--encoding", encoding])
    _one_line_exit_2(r, "--encoding: must be a text encoding")
    assert not (tmp_path / "o").exists()


def test_a_memory_limit_raised_past_the_machine_does_not_let_the_run_exhaust_it(tmp_path, monkeypatch):
    """``limits.max_memory_gb: 100000`` let through a solve of more memory than the machine has
    (the run killed by the system, or the machine swapping for everyone on it): the guard now
    refuses an estimate beyond the machine's memory whatever the limit says, and says that no limit
    lets it run here. Made a 0.005 GB machine: the example's exact FE solve (about 0.009 GB) is
    refused by ``check`` and ``assess`` alike; a machine that does not say its memory is not guarded."""
    import reservoir_slosh.limits as L

    cfg = _cfg(tmp_path, limits__max_memory_gb=100000)
    monkeypatch.setattr(L, "machine_memory_gb", lambda: 0.005)
    for cmd in (["check", str(cfg)], ["assess", str(cfg), "--out", str(tmp_path / "o")]):
        r = runner.invoke(app, cmd)
        _one_line_exit_2(r, "over the limit of the machine's 0.0 GB; refused (no limit lets it run on this machine")
    assert not (tmp_path / "o").exists()
    monkeypatch.setattr(L, "machine_memory_gb", lambda: None)
    assert runner.invoke(app, ["check", str(cfg)]).exit_code == 0


def test_a_value_just_past_a_bound_is_shown_past_it():
    """A trapezoid 100 km wide at the bottom with 1:3 banks 1 mm deep is 100,000.006 m across: the
    error said "must be <= 100000 m, got 100000", a value inside its own bound. Numbers are shown
    with %g where that keeps them, else with 10 digits; numpy's scalars as plain numbers."""
    r = runner.invoke(app, ["frequency", "--bottom-width", "1e5", "--depth", "0.001", "--slope", "1:3"])
    _one_line_exit_2(r, "must be <= 100000 m (a physical reservoir section), got 100000.006")
    assert str(InputError("x", np.float64(0.1) + 0.2, "a number")).endswith("got 0.3")  # round-off is not shown as digits
    assert str(InputError("x", float("inf"), "finite")).endswith("got inf") and str(InputError("x", 2.5e-7, "big")).endswith("got 2.5e-07")


@pytest.mark.parametrize("value", ["0", "-1", "two"])
def test_a_numba_thread_count_that_is_no_count_is_refused_before_the_run(tmp_path, monkeypatch, value):
    """NUMBA_NUM_THREADS=0 (or -1) ended ``assess --tier 2`` in an internal error once the Tier 2
    run set its threads (exit 1, after Tier 1 was printed); a text value was reported by numba and
    ignored. Every command now refuses it first, naming the variable, and writes nothing."""
    monkeypatch.setenv("NUMBA_NUM_THREADS", value)
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(tmp_path / "o")])
    _one_line_exit_2(r, f"NUMBA_NUM_THREADS: must be a whole number of threads >= 1 (numba's own setting; unset it to use every core), got '{value}'")
    assert not (tmp_path / "o").exists()


def test_a_users_matplotlib_backend_does_not_stop_the_figures(tmp_path):
    """MPLBACKEND=foo (a misspelt backend, in a user's shell profile) ended every command that draws
    in an internal error as matplotlib was imported; the tool draws files only and sets Agg itself.
    Run in a fresh process: matplotlib reads the variable once, at its first import."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, MPLBACKEND="foo")
    plot = tmp_path / "modes.png"
    r = subprocess.run([sys.executable, "-m", "reservoir_slosh.cli.main", "frequency", "--bottom-width", "10", "--depth", "2", "--slope", "30",
                        "--plot", str(plot)], env=env, capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 0 and plot.is_file(), r.stderr


def test_a_terminal_that_cannot_show_a_ponds_name_gets_the_rest_of_the_answer(tmp_path):
    """A screen of the Japanese inventory on an ASCII or Latin-1 terminal (``PYTHONIOENCODING``, an
    old system's ``LANG=C``) ended in an internal error at its first pond's name, after the results
    were written. Now prose shows what the encoding cannot as ``?`` and ``--json`` escapes it:
    exit 0, and the JSON reads back the names as the inventory gives them. Fresh processes: the
    encoding is the interpreter's."""
    import os
    import subprocess
    import sys

    names = [r["ため池名"] for r in csv.DictReader(open(JAPANESE, encoding="utf-8-sig"))]
    for enc in ("ascii", "latin-1"):
        base = [sys.executable, "-m", "reservoir_slosh.cli.main", "screen", str(JAPANESE), "--no-plots", "--tier2", "never"]
        env = dict(os.environ, PYTHONIOENCODING=enc)
        r = subprocess.run([*base, "--out", str(tmp_path / f"{enc}-text")], env=env, capture_output=True, text=True, encoding=enc, errors="strict")
        assert r.returncode == 0 and "ponds screened" in r.stdout, r.stderr
        r = subprocess.run([*base, "--out", str(tmp_path / f"{enc}-json"), "--json"], env=env, capture_output=True, text=True, encoding=enc)
        assert r.returncode == 0 and sorted(w["name"] for w in json.loads(r.stdout)["worst"]) == sorted(names), r.stderr


def test_a_file_that_is_no_config_says_what_it_is(tmp_path):
    """``check inventory.csv`` said "config: must be a mapping of keys to values, got 'str'", and a
    screen's --record-config file given to ``check`` listed each of its keys as unknown to a scene:
    neither said what the file is. Now check, assess and simulate say it in one line: a CSV (an
    inventory: screen it), a record block, a suite file."""
    cases = ((INVENTORY, "this reads as an inventory CSV: screen it with reservoir-slosh screen"),
             (ROOT / "configs" / "records" / "sct_realistic.yaml", "this is a record block"))  # fmt: skip
    suite = tmp_path / "suite.yaml"
    suite.write_text(yaml.safe_dump({"records": [{"file": "a.txt"}], "suite_rule": "ec8"}))
    empty = tmp_path / "empty.yaml"
    empty.write_text('""\n')  # one empty string (the first version of this check failed on it)
    for path, needle in (*cases, (suite, "this is a record suite file"), (empty, "this reads as plain text")):
        for cmd in (["check", str(path)], ["assess", str(path)], ["simulate", str(path), "--out", str(tmp_path / "o")]):
            _one_line_exit_2(runner.invoke(app, cmd), needle)
    assert not (tmp_path / "o").exists()


def test_an_inventory_row_that_gives_a_dimension_twice_must_agree_with_itself(tmp_path):
    """A row with a freeboard of 1.0 m and a crest 1.5 m above its water level was screened with
    1.0 m and the crest ignored; a depth beside levels 3 m apart, a surface width beside a bottom
    width and banks that make another, the same: an answer for whichever column the code read
    first (a config accepts one of each). Disagreeing rows are now their rows' errors; rows that
    agree within a ledger's rounding (2 %, or 5 cm) are screened."""
    r, _, errors = _screen_tier1(tmp_path, "id,surface_width,bottom_width,depth,slope,freeboard,crest_level,water_level,bottom_level,spectrum\n"
                                 "A,80,,4,1:2.5,1.0,101.5,100,,jra:2-I:II:A\nB,80,60,4,1:2.5,1.0,,,,jra:2-I:II:A\nC,90,60,4,1:2.5,1.0,,,,jra:2-I:II:A\n"
                                 "D,80,,4,1:2.5,,101,100,96,jra:2-I:II:A\nE,80,,4,1:2.5,,101,100,97,jra:2-I:II:A\n"
                                 "F,80,,4,1:2.5,1.02,101,100,,jra:2-I:II:A\n")  # fmt: skip
    assert r.exit_code == 2 and "3 ponds screened" in r.output, r.output
    got = [(e["id"], e["column"], e["why"].split(":")[0]) for e in errors]
    assert got == [("A", "freeboard", "equal to the row's crest_level - water_level (1.5 m)"),
                   ("C", "surface_width", "equal to the row's bottom_width + the banks at this depth and slope (80 m)"),
                   ("E", "depth", "equal to the row's water_level - bottom_level (3 m)")], got  # fmt: skip


def test_a_japanese_documents_roman_numerals_name_the_jra_spectrum(tmp_path):
    """A Japanese ledger writes JRA's level and ground type with the Roman-numeral characters of its
    code page (Ⅰ, Ⅱ, Ⅲ) and full-width digits: `jra:2-Ⅰ:Ⅱ:A` refused the whole screen (its two bad
    parts raised a list of errors the screen's reference check did not catch: one bad reference
    stopped every pond). Now such forms are read as their ASCII (NFKC), a config's spectrum block
    too; and a reference with two bad parts is its rows' error, the other rows screened."""
    r, rows, errors = _screen_tier1(tmp_path, "id,surface_width,depth,slope,freeboard,spectrum\nA,80,4,1:2.5,1.0,jra:2-Ⅰ:Ⅱ:A\n"
                                    "B,80,4,1:2.5,1.0,jra:2-I:II:A\nC,80,4,1:2.5,1.0,jra:9:IV:A\nD,80,4,1:2.5,1.0,jra:２-Ⅱ:Ⅲ:Ｂ\n"
                                    "E,80,4,1:2.5,1.0,jra:2-II:III:B\n")  # fmt: skip
    assert r.exit_code == 2 and "4 ponds screened" in r.output, r.output
    assert rows["A"]["psa_m_s2"] == rows["B"]["psa_m_s2"] and rows["D"]["psa_m_s2"] == rows["E"]["psa_m_s2"] != rows["B"]["psa_m_s2"]
    assert [(e["id"], "spectrum.level" in e["why"] and "spectrum.ground" in e["why"]) for e in errors] == [("C", True)]
    cfg = _cfg(tmp_path, ground_motion__spectrum={"type": "jra", "level": "2-Ⅰ", "ground": "Ⅱ", "zone": "Ａ"})
    a = runner.invoke(app, ["assess", str(cfg), "--json"])
    assert a.exit_code == 0, a.output
    assert json.loads(a.stdout)["modes"][0]["psa_m_s2"] == pytest.approx(float(rows["B"]["psa_m_s2"]), rel=1e-5)  # results.csv: 7 digits


def test_full_width_numbers_of_a_japanese_spreadsheet_are_numbers(tmp_path):
    """``８０`` was read (Python's float takes full-width digits) but ``４．０``, with the full-width
    point a Japanese IME writes beside them, was the row's error "a number". Both are read (NFKC);
    a unit in the cell (``80m``) stays the row's error."""
    r, rows, errors = _screen_tier1(tmp_path, "id,surface_width,depth,slope,freeboard,spectrum\nA,８０,４．０,1:2.5,１．０,jra:2-I:II:A\n"
                                    "B,80,4.0,1:2.5,1.0,jra:2-I:II:A\nC,80m,4,1:2.5,1.0,jra:2-I:II:A\n")  # fmt: skip
    assert r.exit_code == 2 and "2 ponds screened" in r.output, r.output
    assert rows["A"]["wave_height_m"] == rows["B"]["wave_height_m"]
    assert [(e["id"], e["column"]) for e in errors] == [("C", "surface_width")]
    cfg = tmp_path / "c.yaml"  # a config written the same way
    cfg.write_text("name: p\nreservoir: {surface_width: ８０, depth: ４．０, slope: '１：２．５', freeboard: １．０}\nground_motion: {spectrum: 'jra:2-I:II:A'}\n",
                   encoding="utf-8")  # fmt: skip
    a = runner.invoke(app, ["assess", str(cfg), "--json"])
    assert a.exit_code == 0 and json.loads(a.stdout)["wave_height_m"]["max"] == pytest.approx(float(rows["B"]["wave_height_m"]), rel=1e-5), a.output


def test_an_inventory_header_may_carry_its_unit_and_any_other_unit_is_refused(tmp_path):
    """Headers with their unit (``満水面幅(m)``, ``水深（m）``, ``freeboard_m``, ``余裕高 [m]``), as
    ledgers and spreadsheets write them, were columns unknown to the screen: ignored with a warning,
    so every row failed for want of a depth. They are read now; a header in another unit
    (``depth(cm)``, ``surface_width (ft)``) refuses the file naming each such column, never read
    as metres, and ``法勾配(割)`` (its bare numbers would read as degrees) too."""
    good = "J1,80,4.0,1:2.5,1.0,jra:2-I:II:A\n"
    for header in ("ため池番号,満水面幅(m),水深（m）,法勾配,余裕高 [m],スペクトル", "id,surface_width_m,depth_m,slope,freeboard_m,spectrum",
                   "ID,Surface Width (m),Depth (m),Slope (deg),Freeboard,Spectrum"):  # fmt: skip
        inv = tmp_path / "inv.csv"
        inv.write_text(f"{header}\n{good}", encoding="utf-8")
        r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "o"), "--no-plots", "--tier2", "never", "--force"])
        assert r.exit_code == 0 and "1 ponds screened" in r.output and "not used by the screen" not in r.output, (header, r.output)
    for header, needle in (("id,surface_width (ft),depth(cm),slope,freeboard,spectrum", "'depth(cm)': the screen reads depth in m"),
                           ("ため池番号,満水面幅,水深,法勾配(割),余裕高,スペクトル", "'法勾配(割)': the screen reads slope as degrees")):  # fmt: skip
        inv.write_text(f"{header}\n{good}", encoding="utf-8")
        r = runner.invoke(app, ["screen", str(inv), "--out", str(tmp_path / "bad"), "--no-plots"])
        _one_line_exit_2(r, needle)
        assert not (tmp_path / "bad").exists()
