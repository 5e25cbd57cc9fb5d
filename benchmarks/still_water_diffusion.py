"""Benchmark: what moves still water (issue 22: "still water moves less than 5 % of a 1 cm wave
over 3 periods" in a surveyed bowl), against the delta-SPH coefficient.

    python benchmarks/still_water_diffusion.py [--ppd 8] [--deltas 0 0.02 0.05 0.1 0.2]
    python benchmarks/still_water_diffusion.py --tameike --ppd 8 16 [--interior-only]

Two still-water runs through the Tier 2 workflow (packed, settled, one thread each;
``validation.curved_bed.still_water``) at each delta: the 41-point surveyed bowl (0.4 m deep, 10 m
across) over 3 first-mode periods, and the 1:2 / 1:2.5 tank of ``tests/test_gauge.py`` (1 m
bottom, 0.25 m deep) over 5. Prints the bowl's largest station elevation and gauge run-up [mm],
the tank's gauge value at the end [spacings] (its drift), each run's wall time and the load.

Then the gauge test's forced run at each delta (the same tank shaken at omega_1, table motion 2
mm, 5 periods, ``tests/test_gauge.py``): the gauge's peak against the inviscid linear modal
shoreline history, with the same run unforced taken out (as the test does) and without, and
against Tier 1's history at the config's damping (0.5 %).

``--tameike``: instead, the example tameike's section (``configs/tameike_jra_level2.yaml``: 80 m
at the surface, 4 m deep, banks 1:2.5, freeboard 1 m) still over 3 first-mode periods at each
``--ppd`` with the default delta: what the still water's creep is on a pond of real size, against
its freeboard.

``--interior-only``: every run with ``delta_surface: false`` (the diffusion only between particles
whose kernel support is complete, ``sph.kernels._support_pass``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from _load import loadavg

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ppd", type=int, nargs="+", default=[8])
    ap.add_argument("--deltas", type=float, nargs="+", default=[0.0, 0.02, 0.05, 0.1, 0.2])
    ap.add_argument("--tameike", action="store_true", help="the example tameike still at each --ppd (default delta) instead")
    ap.add_argument("--interior-only", action="store_true", help="delta_surface: false in every run")
    a = ap.parse_args()
    extra = {"delta_surface": False} if a.interior_only else {}
    from reservoir_slosh.validation.curved_bed import SLOPING_BANKS, gauge_against_linear, still_water

    print(f"load average {loadavg()} at the start")
    if a.tameike:
        _tameike(a.ppd, still_water, extra)
        print(f"load average {loadavg()} at the end")
        return
    print("| delta | bowl: stations [mm] | bowl: run-up left / right [mm] | tank: gauge drift left / right [dx] | wall time bowl / tank [s] |")
    print("|---|---|---|---|---|")
    for delta in a.deltas:
        bowl = still_water(a.ppd[0], 3, tier2={"delta": delta, **extra})
        tank = still_water(a.ppd[0], 5, reservoir=SLOPING_BANKS, tier2={"delta": delta, **extra})
        b, t = bowl["banks"], tank["banks"]
        dx = tank["spacing_m"]
        print(f"| {delta:g} | {1000 * bowl['stations_max_m']:.1f} | {1000 * b['left']['max_m']:.1f} / {1000 * b['right']['max_m']:.1f} | "
              f"{t['left']['end_m'] / dx:+.3f} / {t['right']['end_m'] / dx:+.3f} | {bowl['wall_time_s']:.0f} / {tank['wall_time_s']:.0f} |", flush=True)  # fmt: skip
    print("\n| delta | gauge / inviscid linear - 1, left / right (still run taken out) | the same, raw | against Tier 1's damped history |")
    print("|---|---|---|---|")
    for delta in a.deltas:
        g = gauge_against_linear(a.ppd[0], tier2={"delta": delta, **extra})
        net, raw, damped = (" / ".join(f"{100 * g[side][k]:+.1f}" for side in ("left", "right")) for k in ("gauge", "raw", "gauge_damped"))
        print(f"| {delta:g} | {net} % | {raw} % | {damped} % |", flush=True)
    print(f"load average {loadavg()} at the end")


#: the example tameike's section (configs/tameike_jra_level2.yaml: 80 m at the surface = 60 m + 2 x 4 m x 2.5)
TAMEIKE = {"bottom_width": 60.0, "depth": 4.0, "slope": "1:2.5", "freeboard": 1.0}


def _tameike(ppds, still_water, tier2: dict) -> None:
    print("| per depth | spacing [m] | stations [mm] | gauge run-up left / right, largest [mm] | at the end [mm] | of the freeboard | wall time [s] |")
    print("|---|---|---|---|---|---|---|")
    for ppd in ppds:
        r = still_water(ppd, 3, reservoir=TAMEIKE, tier2=tier2)
        b = r["banks"]
        worst = max(b["left"]["max_m"], b["right"]["max_m"]) / TAMEIKE["freeboard"]
        print(f"| {ppd} | {r['spacing_m']:.3g} | {1000 * r['stations_max_m']:.1f} | {1000 * b['left']['max_m']:.1f} / {1000 * b['right']['max_m']:.1f} | "
              f"{1000 * b['left']['end_m']:+.1f} / {1000 * b['right']['end_m']:+.1f} | {100 * worst:.1f} % | {r['wall_time_s']:.0f} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
