"""Benchmark: exact FE solve time per section and table lookups per second.

Prints one JSON object. Targets (issue 2): exact solve <= 50 ms per section at
<= 0.05 % error; table >= 1e6 sections/s.

    python benchmarks/modes_speed.py [--repeat 5] [--json]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from reservoir_slosh.geometry import Section
from reservoir_slosh.rom import table
from reservoir_slosh.rom.fem import DEFAULT_RESOLUTION, solve_surface_modes

# a spread of practical sections: (L, h, theta)
CASES = [
    (60.0, 10.0, 40.0),
    (60.0, 30.0, 20.0),
    (0.0, 1.0, 80.0),
    (10.0, 1.0, 70.0),
    (200.0, 1.0, 80.0),
    (75.0, 4.0, 68.2),  # a tameike with 1:2.5 banks
    (20.0, 5.0, 33.7),
    (0.0, 1.0, 5.0),
]


def bench_exact(repeat: int) -> dict:
    per_case = {}
    worst_err = 0.0
    for L, h, th in CASES:
        s = Section.trapezoid(L, h, th)
        ref = np.sqrt(9.81 * solve_surface_modes(s, 3, 20).lam)
        solve_surface_modes(s, 3)  # warm
        t0 = time.perf_counter()
        for _ in range(repeat):
            m = solve_surface_modes(s, 3)
        dt = (time.perf_counter() - t0) / repeat
        err = float(np.abs(np.sqrt(9.81 * m.lam) / ref - 1).max() * 100)
        worst_err = max(worst_err, err)
        per_case[f"L={L:g},h={h:g},theta={th:g}"] = {"ms": dt * 1e3, "max_err_pct_modes1to3": err, "elements": m.n_elements}
    times = [v["ms"] for v in per_case.values()]
    return {
        "resolution": DEFAULT_RESOLUTION,
        "exact_ms_mean": float(np.mean(times)),
        "exact_ms_median": float(np.median(times)),
        "exact_ms_max": float(np.max(times)),
        "exact_max_err_pct": worst_err,
        "cases": per_case,
    }


def bench_table(n: int = 1_000_000) -> dict:
    rng = np.random.default_rng(0)
    L = rng.uniform(0, 500, n)
    h = rng.uniform(0.5, 20, n)
    th = rng.uniform(0, 80, n)
    table.lookup(L[:10], h[:10], th[:10])
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        table.lookup(L, h, th)
        best = min(best, time.perf_counter() - t0)
    return {"table_sections": n, "table_s": best, "table_sections_per_s": n / best}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json", action="store_true", help="print JSON only")
    a = ap.parse_args()
    out = {**bench_exact(a.repeat), **bench_table()}
    if a.json:
        print(json.dumps(out, indent=2))
        return
    for k, v in out["cases"].items():
        print(f"{k:28s} {v['ms']:7.1f} ms  err {v['max_err_pct_modes1to3']:.4f} %  ({v['elements']} elements)")
    print(f"exact: mean {out['exact_ms_mean']:.1f} ms, median {out['exact_ms_median']:.1f} ms, max {out['exact_ms_max']:.1f} ms; worst error {out['exact_max_err_pct']:.4f} %")
    print(f"table: {out['table_sections_per_s'] / 1e6:.2f} million sections/s")


if __name__ == "__main__":
    main()
