"""Benchmark (issue 22, curved beds): a free oscillation with moving shorelines in a smooth surveyed
bowl, through the whole Tier 2 workflow, at several resolutions (``validation/curved_bed.py``
says what is measured).

    python benchmarks/curved_bed_oscillation.py [--ppd 8 16 24 32] [--shoreline-m 0.024] [--json]
    python benchmarks/curved_bed_oscillation.py --wall-and-bank --ppd 8 16 --shoreline-m 0.015

The default wave (Tier 1's linear shoreline peak 24 mm, a/h 0.06) moves each shoreline about 3
particle spacings at 8 per depth, 6 at 16, 9 at 24 and 12 at 32. Prints one row per resolution
(one thread each) with ``/proc/loadavg``; ``--json`` prints the rows.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from _load import loadavg

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def main() -> None:
    from reservoir_slosh.validation.curved_bed import FREE_PERIODS, WALL_AND_BANK, oscillation

    ap = argparse.ArgumentParser()
    ap.add_argument("--ppd", type=int, nargs="+", default=[8, 16])
    ap.add_argument("--shoreline-m", type=float, default=0.024)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--save", default=None, help="a folder for each run's probe rows (bowl_<ppd>.npz)")
    ap.add_argument("--wall-and-bank", action="store_true", help="the asymmetric section (a vertical wall facing a 1:2 bank) instead of the bowl")
    a = ap.parse_args()
    rows = []
    for ppd in a.ppd:
        load0 = loadavg()
        row = oscillation(ppd, a.shoreline_m, a.save, WALL_AND_BANK if a.wall_and_bank else None)
        row["loadavg"] = [load0, loadavg()]
        rows.append(row)
        f, b = row["surface"], row["banks"]
        print(f"{ppd:3d}/depth  {row['wall_time_s']:7.1f} s  surface: omega {f['omega_error_pct']:+.2f} %, zeta {100 * f['damping_ratio']:.3f} %, "
              f"amplitude kept over {FREE_PERIODS} periods {f['amplitude_kept']:.3f}; shorelines (left / right): excursion "
              f"{b['left']['excursion_dx']:.1f} / {b['right']['excursion_dx']:.1f} dx, last crest / first {b['left']['kept']:.3f} / "
              f"{b['right']['kept']:.3f}, run-up omega {b['left']['omega_error_pct']:+.2f} / {b['right']['omega_error_pct']:+.2f} %; density variation "
              f"{100 * row['max_density_variation']:.2f} %; load {load0} -> {row['loadavg'][1]}", flush=True)  # fmt: skip
    if a.json:
        print(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
