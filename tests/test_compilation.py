"""The warm-up compiles what a run uses (reservoir_slosh.sph.warmup, reservoir_slosh.swe.warmup).

numba compiles one specialisation of a function per argument type, and a read-only array is a
type of its own: a record's samples are read-only (motion.record), and when they reached the SPH
time loop as they were, every fresh install compiled the loop a second time (measured: 78 s of a
90 s Tier 2 run on an idle machine, in the first test of each pytest worker and in a user's first
``assess``). This test runs the warm-ups and then a small Tier 2 of a record file (SPH and the
shallow-water answer beside it) in a fresh process, and fails if the run needed any
specialisation the warm-ups did not make.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

SCRIPT = r"""
import math, sys
from pathlib import Path
import numpy as np, yaml
from reservoir_slosh.sph import warmup as sph_warmup, kernels as SK
from reservoir_slosh.swe import warmup as swe_warmup, kernels as WK

def signatures():
    out = set()
    for mod in (SK, WK):
        for name in dir(mod):
            f = getattr(mod, name)
            if hasattr(f, "signatures") and hasattr(f, "py_func"):
                out |= {(mod.__name__ + "." + name, str(s)) for s in f.signatures}
    return out

sph_warmup.warm("default")
swe_warmup.warm()
warm = signatures()

from reservoir_slosh import api, config
d = Path(sys.argv[1])
t = np.arange(0.0, 3.0, 0.01)
np.savetxt(d / "r.txt", np.column_stack([t, 0.3 * np.sin(2 * math.pi * t / 1.5)]))
(d / "cfg.yaml").write_text(yaml.safe_dump({
    "name": "warm", "reservoir": {"bottom_width": 0.6, "depth": 0.15, "slope": "1:2", "freeboard": 0.1},
    "analysis": {"modes": 2, "damping": 0.005}, "tier2": {"particles_per_depth": 5, "tail_s": 0.0},
    "ground_motion": {"record": {"file": "r.txt", "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}}}))
cfg, base = config.load(d / "cfg.yaml")
r = api.run_tier2(cfg, base, d / "run")
assert r.shallow_water is not None
for name, sig in sorted(signatures() - warm):
    print(name, sig)
"""


def test_a_tier2_run_of_a_record_needs_no_compilation_beyond_the_warm_ups(tmp_path):
    r = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.strip() == "", "specialisations compiled beyond the warm-ups:\n" + r.stdout



def test_the_cache_check_tells_a_compiled_engine_from_a_fresh_one(tmp_path, monkeypatch):
    """``sph.warmup.compiled``: True after the warm-ups (conftest ran them), False for an engine
    source with no cache index for it (a fresh install, an edited engine, another numba's index),
    True for an index numba would load even where the source is newer than it (a checkout that
    touched the file without changing it: the suite failed so in a working copy once); where it is
    False, ``assess --tier 2`` says that the first run compiles the engine before it runs."""
    import hashlib
    import pickle
    import shutil

    import numba
    import yaml
    from typer.testing import CliRunner

    from reservoir_slosh.cli.main import app
    from reservoir_slosh.motion.synthetic import write_harmonic_record
    from reservoir_slosh.sph import warmup

    assert warmup.compiled("default") and warmup.compiled("paper")
    fresh = tmp_path / "fresh" / "kernels.py"
    fresh.parent.mkdir()
    shutil.copy(ROOT / "reservoir_slosh" / "sph" / "kernels.py", fresh)
    assert not warmup.compiled("default", fresh)
    (fresh.parent / "__pycache__").mkdir()
    index = fresh.parent / "__pycache__" / "kernels.advance_wendland-949.py311.nbi"

    def write_index(version, stamp):
        index.write_bytes(pickle.dumps(version) + pickle.dumps((stamp, {})))

    index.write_bytes(b"")  # unreadable
    assert not warmup.compiled("default", fresh)
    write_index(numba.__version__, hashlib.sha256(b"another engine").digest())  # the engine edited since
    assert not warmup.compiled("default", fresh)
    write_index("0.1.0", hashlib.sha256(fresh.read_bytes()).digest())  # another numba's
    assert not warmup.compiled("default", fresh)
    write_index(numba.__version__, hashlib.sha256(fresh.read_bytes()).digest())
    os.utime(fresh, (index.stat().st_mtime + 60, index.stat().st_mtime + 60))  # touched after, unchanged
    assert warmup.compiled("default", fresh) and not warmup.compiled("paper", fresh)
    write_index(numba.__version__, (fresh.stat().st_mtime, fresh.stat().st_size))  # numba's stamp before 0.68 (numba PR 10659)
    assert warmup.compiled("default", fresh)

    monkeypatch.setattr(warmup, "compiled", lambda scheme="default", source=None: False)
    write_harmonic_record(tmp_path / "r.txt", 0.002, 1.5, 1.5, 0.01)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({
        "reservoir": {"bottom_width": 0.6, "depth": 0.15, "slope": "1:2", "freeboard": 0.1}, "tier2": {"particles_per_depth": 5, "tail_s": 0.0},
        "ground_motion": {"record": {"file": "r.txt", "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}}}))  # fmt: skip
    r = CliRunner().invoke(app, ["assess", str(tmp_path / "c.yaml"), "--tier", "2", "--out", str(tmp_path / "run"), "--model", "sph"])
    assert r.exit_code == 0, r.output
    assert "the SPH engine is not in numba's cache yet" in r.output
