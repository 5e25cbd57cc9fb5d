"""Benchmark: response spectrum of 500 periods x 30,000 samples (issue 3 target: well under 1 s).

    python benchmarks/spectrum_speed.py [--json]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from reservoir_slosh.motion.record import Record
from reservoir_slosh.motion.spectra import response_spectrum


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--periods", type=int, default=500)
    ap.add_argument("--samples", type=int, default=30_000)
    a = ap.parse_args()
    rec = Record(0.01, np.random.default_rng(0).normal(size=a.samples))
    T = np.geomspace(0.02, 200.0, a.periods)
    response_spectrum(rec, T[:5])  # import + warm
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        response_spectrum(rec, T, 0.005)
        best = min(best, time.perf_counter() - t0)
    out = {"periods": a.periods, "samples": a.samples, "wall_time_s": best, "period_samples_per_s": a.periods * a.samples / best}
    print(json.dumps(out) if a.json else f"{a.periods} periods x {a.samples} samples: {best:.3f} s ({out['period_samples_per_s'] / 1e6:.1f} M period-samples/s)")


if __name__ == "__main__":
    main()
