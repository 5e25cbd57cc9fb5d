"""Benchmark: the example tameike's Tier 2 by the shallow-water answer against the default SPH run, in one run.

    python benchmarks/tier2_models.py [--repeats 2] [--threads auto] [--json]

The example tameike (``configs/tameike_sct1985.yaml``: 80 x 4 m, 1:2.5 banks, 60 s of SCT 1985 EW at
0.4 g), numba's cache warm: the shallow-water answer (``tier2.shallow_water.compute``: both grids,
the split, the linear histories) and the default SPH Tier 2 run (``api.run_tier2`` with
``tier2.model: sph``, into a temporary folder), alternated ``--repeats`` times; prints each wall
time, their run-ups, the ratio of the medians and ``/proc/loadavg`` (docs/swe.md holds the numbers).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from _load import loadavg as _loadavg  # noqa: E402 (the benchmarks' folder is on sys.path when run as a script)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--threads", default="auto")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    from reservoir_slosh import api, config
    from reservoir_slosh.config import parse_threads
    from reservoir_slosh.tier2 import shallow_water as S
    from reservoir_slosh.tier2.plan import make_plan

    cfg, base = config.load(ROOT / "configs" / "tameike_sct1985.yaml")
    cfg["tier2"]["threads"] = parse_threads(a.threads, "--threads")
    t1 = api.assess(cfg, base)
    plan = make_plan(cfg, t1, t1.record.duration)
    S.compute(cfg, t1, plan)  # the kernels loaded
    sph_cfg = {**cfg, "tier2": {**cfg["tier2"], "model": "sph"}}
    out = {"load_before": _loadavg(), "swe_s": [], "sph_s": []}
    with tempfile.TemporaryDirectory() as d:
        for k in range(a.repeats):
            t0 = time.perf_counter()
            w = S.compute(cfg, t1, plan)
            out["swe_s"].append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            r = api.run_tier2(sph_cfg, base, Path(d) / f"sph{k}", t1)
            out["sph_s"].append(time.perf_counter() - t0)
    out |= {"load_after": _loadavg(), "swe_runup_m": w.runup_max_m, "swe_uncertainty_m": w.uncertainty_m, "sph_runup_m": r.runup_max_m,
            "ratio_sph_over_swe": statistics.median(out["sph_s"]) / statistics.median(out["swe_s"])}  # fmt: skip
    if a.json:
        print(json.dumps(out))
        return
    print(f"shallow-water answer: {', '.join(f'{x:.3f}' for x in out['swe_s'])} s; run-up {w.runup_max_m['left']:.3f} / {w.runup_max_m['right']:.3f} m "
          f"+- {w.uncertainty_m:.3f}")  # fmt: skip
    print(f"default SPH Tier 2:   {', '.join(f'{x:.1f}' for x in out['sph_s'])} s; run-up {r.runup_max_m['left']:.3f} / {r.runup_max_m['right']:.3f} m")
    print(f"SPH / shallow water: {out['ratio_sph_over_swe']:.0f} x (medians); load {out['load_before']} -> {out['load_after']}")


if __name__ == "__main__":
    main()
