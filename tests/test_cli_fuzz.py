"""Property-based fuzz of the real CLI entry point (issue 13).

Generated configs, scenes, inventories and record files -- the shipped examples mutated: values
replaced by extremes, markup characters and long text, lines dropped or duplicated, bytes
truncated or replaced by garbage, the whole re-encoded in another encoding -- go through
``reservoir_slosh.cli.main:app`` as a user would call it. Whatever the input:

* the exit code is 0 (done), 2 (bad input, one line per problem) or 3 (the documented
  EXCEEDS verdict of assess and screen): never 1 or 4, which are a defect or a crash;
* no traceback is printed;
* nothing outside ``--out`` is touched: the input files keep their bytes and the working
  folder holds nothing new but ``--out``.

Each example runs in its own temporary folder. Every property runs twice: on a fixed set of
examples (``derandomize``, the same in every run) and on a random batch whose seed is printed in
the test header (``RESERVOIR_SLOSH_FUZZ_SEED=N`` repeats it). The example counts keep the whole
file near a minute on the 2-core CI machine; ``HYPOTHESIS_PROFILE=fuzz-long`` runs many more.
"""

from __future__ import annotations

import os
import tempfile
import warnings
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from reservoir_slosh.cli.main import app

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
runner = CliRunner()

ALLOWED_EXIT = {0, 2, 3}
LONG = os.environ.get("HYPOTHESIS_PROFILE") == "fuzz-long"


#: the seed of the random batch (printed by conftest.py's report header)
SEED = int(os.environ.get("RESERVOIR_SLOSH_FUZZ_SEED") or int.from_bytes(os.urandom(4), "little"))


def _fuzz(n: int, *strategies):
    """Two tests of one property: ``n`` fixed examples, and ``n // 2`` (at least 3) drawn with
    :data:`SEED`; returns (fixed, random)."""

    def make(f):
        common = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
        fixed = settings(max_examples=n * (20 if LONG else 1), derandomize=True, **common)(given(*strategies)(f))
        rnd = seed(SEED)(settings(max_examples=max(3, n // 2) * (20 if LONG else 1), derandomize=False, **common)(given(*strategies)(f)))
        return fixed, rnd

    return make


# values a field may be replaced with: extremes, wrong types, markup, text of other scripts
EXTREMES = [0, -1, -1e-300, 1e-300, 1e300, float("nan"), float("inf"), "", "abc", "[/]", "[bold", ":thumbs_up:", "1:0", "1:-2",
            "90", "溜池", "x" * 500, None, [], {}, [1, 2, 3], True, 1e-3, 0.5, 2, 7, 25]  # fmt: skip
MARKUP = ["[/]", "[bold red]", ":thumbs_up:", "[link=x]", "\x1b[31m", "%s%n", "{0}", "\u202e", "\r", "\t", "</style><i>", "$\\frac{x$"]
ENCODINGS = ["utf-8", "utf-8-sig", "utf-16", "cp932", "latin-1"]


def _limits_seed(cfg: dict) -> dict:
    # a seed's exact FE solve is refused beyond 5 s (its answer is not the point here; the guard is)
    cfg = dict(cfg)
    cfg["limits"] = {"max_tier1_time_s": 5.0, "max_memory_gb": 1.0}
    return cfg


SEED_CONFIGS = [_limits_seed(yaml.safe_load((ROOT / "configs" / n).read_text(encoding="utf-8"))) for n in ("tameike_jra_level2.yaml",)]
SEED_CONFIGS.append(_limits_seed({
    "name": "record pond",
    "reservoir": {"bottom_width": 30.0, "depth": 5.0, "slope": "1:0.5", "freeboard": 0.6, "length": 60.0},
    "ground_motion": {"record": {"file": "rec.txt", "format": "columns", "units": "g", "time_column": 0, "column": 1}},
}))  # fmt: skip
SEED_SCENES = [yaml.safe_load(p.read_text(encoding="utf-8")) for p in sorted((ROOT / "configs" / "scenes").glob("*.yaml"))]
SEED_INVENTORIES = [(ROOT / "configs" / n).read_text(encoding="utf-8-sig") for n in ("inventory_example.csv", "inventory_japanese.csv")]
SEED_RECORD = "".join(f"{0.02 * k:.2f} {0.3 * ((k * 7919) % 13 - 6) / 6:.4f}\n" for k in range(300))


# ---------------------------------------------------------------------- strategies
def _paths(d, prefix=()):
    """Every key path of a nested dict."""
    for k, v in d.items():
        yield (*prefix, k)
        if isinstance(v, dict):
            yield from _paths(v, (*prefix, k))


@st.composite
def mutated_mapping(draw, seeds):
    """A seed config or scene with some values replaced, keys dropped or added."""
    import copy

    d = copy.deepcopy(draw(st.sampled_from(seeds)))
    for _ in range(draw(st.integers(0, 4))):
        paths = list(_paths(d))
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = d
        for k in path[:-1]:
            parent = parent[k]
        action = draw(st.sampled_from(["replace", "replace", "drop", "add"]))
        if action == "replace":
            parent[path[-1]] = draw(st.sampled_from(EXTREMES))
        elif action == "drop":
            del parent[path[-1]]
        else:
            parent[draw(st.sampled_from(["extra", "[bold]", "depth", "ｓｌｏｐｅ"]))] = draw(st.sampled_from(EXTREMES))
    return yaml.safe_dump(d, allow_unicode=True, sort_keys=False)


@st.composite
def mutated_csv(draw):
    lines = draw(st.sampled_from(SEED_INVENTORIES)).splitlines()
    for _ in range(draw(st.integers(0, 6))):
        k = draw(st.integers(0, len(lines) - 1)) if lines else 0
        action = draw(st.sampled_from(["cell", "cell", "cell", "drop", "dup", "markup", "columns"]))
        if not lines:
            break
        cells = lines[k].split(",")
        if action == "cell":
            j = draw(st.integers(0, len(cells) - 1))
            cells[j] = str(draw(st.sampled_from(EXTREMES)))
            lines[k] = ",".join(cells)
        elif action == "drop":
            del lines[k]
        elif action == "dup":
            lines.insert(k, lines[k])
        elif action == "markup":
            lines[k] = lines[k] + draw(st.sampled_from(MARKUP))
        else:
            lines[k] = ",".join(cells[: draw(st.integers(0, len(cells)))])
    return "\n".join(lines) + "\n"


@st.composite
def mutated_record(draw):
    lines = SEED_RECORD.splitlines()
    for _ in range(draw(st.integers(0, 4))):
        k = draw(st.integers(0, len(lines) - 1))
        lines[k] = draw(st.sampled_from(["nan nan", "0.0", "1e308 1e308", "0.02 abc", "", "# comment", "0 0 0", lines[k] + " 1",
                                         "-1 0.1", "1e-30 0"]))  # fmt: skip
    if draw(st.booleans()):
        lines = lines[: draw(st.integers(0, len(lines)))]
    return "\n".join(lines) + "\n"


@st.composite
def as_bytes(draw, text_strategy):
    """Text encoded in some encoding, then perhaps truncated, spliced with garbage, or replaced by noise."""
    text = draw(text_strategy)
    data = text.encode(draw(st.sampled_from(ENCODINGS)), errors="replace")
    how = draw(st.sampled_from(["as is", "as is", "as is", "truncate", "garbage", "noise"]))
    if how == "truncate" and data:
        data = data[: draw(st.integers(0, len(data)))]
    elif how == "garbage" and data:
        k = draw(st.integers(0, len(data)))
        data = data[:k] + draw(st.binary(min_size=1, max_size=64)) + data[k:]
    elif how == "noise":
        data = draw(st.binary(max_size=2048))
    return data


# ---------------------------------------------------------------------- the property
def _snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _run(files: dict[str, bytes], args: list[str]):
    """Write ``files`` into a fresh folder, run the CLI there with ``args`` (``OUT`` stands for the
    output folder) and check the contract."""
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        inp = d / "in"
        inp.mkdir()
        for name, data in files.items():
            (inp / name).write_bytes(data)
        before = _snapshot(inp)
        argv = [str(d / "out") if a == "OUT" else str(inp / a) if a in files else a for a in args]
        cwd = os.getcwd()
        os.chdir(d)
        try:
            with warnings.catch_warnings(record=True) as seen:  # a Python warning is one more line on the user's terminal
                warnings.simplefilter("always")
                r = runner.invoke(app, argv, env={"COLUMNS": "200"})
        finally:
            os.chdir(cwd)
        out = r.output
        shown = [f"{w.category.__name__}: {w.message} ({w.filename}:{w.lineno})" for w in seen if not issubclass(w.category, DeprecationWarning)]
        assert not shown, f"warnings for {argv}: {shown}\n{out}"
        assert r.exit_code in ALLOWED_EXIT, f"exit {r.exit_code} for {argv}:\n{out}\n{r.exception!r}"
        assert "Traceback" not in out, out
        assert _snapshot(inp) == before, "an input file was changed"
        assert {p.name for p in d.iterdir()} <= {"in", "out"}, sorted(p.name for p in d.iterdir())
        if r.exit_code == 2:
            assert out.strip(), "exit 2 without a message"
        return r


def _configs_check_and_assess(data):
    files = {"c.yaml": data, "rec.txt": SEED_RECORD.encode()}
    r = _run(files, ["check", "c.yaml"])
    _run(files, ["assess", "c.yaml", "--out", "OUT", "--json"])
    if r.exit_code == 2:  # a config check refuses is refused by assess --tier 2 before any SPH work
        assert _run(files, ["assess", "c.yaml", "--tier", "2", "--out", "OUT"]).exit_code == 2


test_fuzzed_configs_check_and_assess, test_fuzzed_configs_check_and_assess_random = _fuzz(30, as_bytes(mutated_mapping(SEED_CONFIGS)))(
    _configs_check_and_assess
)


def _scenes(data):
    files = {"s.yaml": data}
    r = _run(files, ["check", "s.yaml"])
    if r.exit_code != 0:  # a valid scene would run the SPH engine: its validation is what is fuzzed here
        assert _run(files, ["simulate", "s.yaml", "--out", "OUT"]).exit_code == 2


test_fuzzed_scenes, test_fuzzed_scenes_random = _fuzz(20, as_bytes(mutated_mapping(SEED_SCENES)))(_scenes)


def _inventories(data):
    _run({"inv.csv": data}, ["screen", "inv.csv", "--out", "OUT", "--no-plots", "--tier2", "never"])


test_fuzzed_inventories, test_fuzzed_inventories_random = _fuzz(25, as_bytes(mutated_csv()))(_inventories)


def _records(data, options):
    _run({"rec.txt": data}, ["spectrum", "rec.txt", "--periods", "0.1,1,10", *options])


test_fuzzed_records, test_fuzzed_records_random = _fuzz(
    30, as_bytes(mutated_record()), st.sampled_from([["--units", "g", "--dt", "0.02"], ["--units", "gal"], ["--format", "at2"], ["--format", "knet"], []])
)(_records)


def _frequency_options(names, values):
    args = ["frequency", "-L", "2", "--depth", "1"]
    for n, v in zip(names, values):
        args += [n, v]
    _run({}, args)


test_fuzzed_frequency_options, test_fuzzed_frequency_options_random = _fuzz(
    40,
    st.lists(st.sampled_from(["-L", "--depth", "--slope", "--slope-right", "--modes", "--resolution", "--method", "--max-memory-gb"]), max_size=6),
    st.lists(st.sampled_from(["0", "-1", "1e-9", "1e9", "nan", "inf", "1:2.5", "90", "all", "exact", "3", "abc", "[/]", "1e308"]), max_size=6),
)(_frequency_options)


# ---------------------------------------------------------------------- inventories built from values across and beyond the ranges (issue 21)
#: per column: values inside the valid range, at its bounds, and beyond them (freeboard 0 among them)
COLUMN_VALUES = {
    "surface_width": ["5", "80", "1e-3", "1e5", "2e5", "0", "-3", ""],
    "bottom_width": ["0", "40", "1e-3", "1e5", "-1", ""],
    "depth": ["4", "1e-3", "1e5", "1.5e5", "0", "-2", "0.5", "1e-4"],
    "slope": ["0", "1:2.5", "89.9", "90", "1:0", "1:1e4", "45", "-5"],
    "slope_right": ["", "1:3", "0", "89", "1:-1"],
    "freeboard": ["0", "0", "0.0", "1", "1e-9", "1e5", "2e5", "-0.1", ""],
    "length": ["", "50", "0", "-1", "1e5"],
    "azimuth_deg": ["", "0", "360", "361", "-360"],
}


@st.composite
def bounded_inventory(draw):
    cols = ["id", "spectrum", *COLUMN_VALUES]
    rows = [",".join(cols)]
    for k in range(draw(st.integers(1, 8))):
        vals = [f"P{k}", draw(st.sampled_from(["jra:2-I:II:A", "ec8:0.3:C:1:II", "asce7:1.0:0.6:8", "jra:1:III:C"]))]
        vals += [draw(st.sampled_from(v)) for v in COLUMN_VALUES.values()]
        rows.append(",".join(vals))
    return ("\n".join(rows) + "\n").encode()


def _bounded_inventories(data):
    """Exit 0 or 2 (a bad row is reported, the others screened), 3 with --fail-on-exceed; a
    resumed screen of the same inventory takes the same path through the store."""
    _run({"inv.csv": data}, ["screen", "inv.csv", "--out", "OUT", "--tier2", "never"])
    _run({"inv.csv": data}, ["screen", "inv.csv", "--out", "OUT", "--no-plots", "--json", "--fail-on-exceed"])


test_inventories_across_and_beyond_the_ranges, test_inventories_across_and_beyond_the_ranges_random = _fuzz(20, bounded_inventory())(
    _bounded_inventories
)
