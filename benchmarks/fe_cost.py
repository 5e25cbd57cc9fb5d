"""The exact FE solver's cost estimate against measurement (the cost guard of ``limits``).

For trapezoids from narrow and deep to 20,000 depths wide and resolutions 5 to 60, each solve runs
in its own process; prints the estimated and measured peak memory (the solve's increment of the
process's maximum resident set) and wall time, and their ratios. The guard refuses a solve whose
*estimate* is over the limit, so the estimate should not be far below the measurement.

    python benchmarks/fe_cost.py            # about 5 minutes on the 2-core machine
    python benchmarks/fe_cost.py --quick    # the smaller half
"""

from __future__ import annotations

import json
import subprocess
import sys

CASES = [  # surface width W [m], depth h [m], wall angle from the vertical [deg], modes, resolution
    (80, 4, 68.2, 3, 5), (1, 10, 10, 3, 5), (1, 10, 10, 3, 30), (1000, 4, 68.2, 3, 5), (80, 4, 68.2, 30, 5),
    (10000, 2, 68.2, 3, 5), (80, 4, 68.2, 3, 20), (20000, 2, 68.2, 3, 5),
    (40000, 2, 68.2, 3, 5), (80, 4, 68.2, 3, 40), (80, 4, 68.2, 3, 60),
]

CHILD = r"""
import json, math, resource, sys, time
from reservoir_slosh.geometry import Section
from reservoir_slosh.limits import Limits
from reservoir_slosh.rom import fem
W, h, th, nm, res = json.loads(sys.argv[1])
sec = Section.trapezoid(max(W - 2 * h * math.tan(math.radians(th)), 0.0), h, th, th, 1.0)
est = fem.estimate_cost(sec, nm, res)
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
t = time.perf_counter()
sm = fem.solve_surface_modes(sec, nm, res, limits=Limits(max_memory_gb=1e9, max_tier1_time_s=1e9))
dt = time.perf_counter() - t
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"nodes": sm.n_nodes, "surface": len(sm.x), "est_gb": est.memory_gb, "est_s": est.time_s,
                  "gb": (peak - base) / 1024, "s": dt, "size": est.size}))
"""


def main() -> None:
    quick = "--quick" in sys.argv
    cases = CASES[:8] if quick else CASES
    print(open("/proc/loadavg").read().strip(), "(load average)")
    print(f"{'W m':>7} {'h m':>4} {'deg':>5} {'modes':>5} {'res':>4} {'nodes':>8} {'surf':>6} {'est GB':>8} {'GB':>8} {'ratio':>6} {'est s':>7} {'s':>7} {'ratio':>6}")
    for case in cases:
        out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(case)], capture_output=True, text=True, check=True)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        W, h, th, nm, res = case
        print(f"{W:7g} {h:4g} {th:5.1f} {nm:5d} {res:4d} {r['nodes']:8d} {r['surface']:6d} {r['est_gb']:8.3f} {r['gb']:8.3f} "
              f"{r['est_gb'] / max(r['gb'], 1e-3):6.2f} {r['est_s']:7.2f} {r['s']:7.2f} {r['est_s'] / max(r['s'], 1e-3):6.2f}")
    print(open("/proc/loadavg").read().strip(), "(load average)")


if __name__ == "__main__":
    main()
