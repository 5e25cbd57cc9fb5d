"""Benchmark: screen a synthetic inventory end to end (write CSV is not timed; read, screen, write is).

    python benchmarks/screen_inventory.py --rows 150000 [--json]

Target (issue 6): 150,000 ponds in under 10 s on 2 cores. Prints ``rows`` and ``wall_time_s``.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from reservoir_slosh.batch.runner import run


def synthetic_inventory(path: Path, rows: int, seed: int = 0) -> None:
    rng = np.random.default_rng(seed)
    W = rng.uniform(15, 400, rows)
    h = rng.uniform(1.0, 12.0, rows)
    n = rng.choice([1.5, 2.0, 2.5, 3.0], rows)
    h = np.minimum(h, W / (2 * n) * 0.95)
    fb = rng.uniform(0.3, 2.5, rows)
    lat = rng.uniform(34.0, 35.0, rows)
    lon = rng.uniform(134.5, 135.5, rows)
    spectra = np.array(["jra:2-I:II:A", "jra:2-II:II:A", "jra:1:II:A", "ec8:0.3:C:1:II"])[rng.integers(0, 4, rows)]
    with path.open("w") as f:
        f.write("id,name,lat,lon,surface_width,depth,slope,freeboard,length,spectrum\n")
        for k in range(rows):
            f.write(f"P{k:06d},pond {k},{lat[k]:.5f},{lon[k]:.5f},{W[k]:.2f},{h[k]:.2f},1:{n[k]:g},{fb[k]:.2f},{W[k] * 2:.0f},{spectra[k]}\n")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=150_000)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--plots", action="store_true", help="include the plots in the timing")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        inv = Path(d) / "inventory.csv"
        synthetic_inventory(inv, a.rows)
        t0 = time.perf_counter()
        s = run(inv, Path(d) / "out")
        if a.plots:
            from reservoir_slosh.render.screening import plot_screening

            plot_screening(s, Path(d) / "out")
        wall = time.perf_counter() - t0
    out = {"rows": s.screened, "wall_time_s": wall, "rows_per_s": s.screened / wall, "verdicts": s.verdicts, "plots": a.plots}
    print(json.dumps(out) if a.json else f"{s.screened} ponds screened end to end in {wall:.2f} s ({s.screened / wall:,.0f} ponds/s); {s.verdicts}")


if __name__ == "__main__":
    main()
