"""Benchmark: our 2D dam break against PySPH's own, back to back on the same machine.

    python benchmarks/vs_pysph.py --pysph PATH/TO/VENV/bin/pysph [--dx 0.017] [--ppd 116] [--repeat 2] [--json]

PySPH is never a dependency of this project: install it into a separate virtual environment
(PySPH 1.0b2 builds with Cython < 3, ``numpy < 2`` and ``cyarray``; its GPU modules need the
``NPY_NO_DEPRECATED_API`` macro removed from ``pysph/base/*gpu*.pyx``), then point ``--pysph``
at its ``pysph`` command. Each repeat runs ``pysph run dam_break_2d --openmp --dx DX --tf 0.02``
(WCSPH, cubic spline, ``h = 1.3 dx``) and reads its particle-steps per second from its own
profile (the time of its step functions only, which favours it), then
``benchmarks/sph_throughput.py`` on a dam break of similar size on all threads (Wendland C2,
``h = 2 dx``: about 2.4 times the neighbours per particle). Prints both rates and their ratio,
with ``/proc/loadavg``.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
STEP_FUNCTIONS = ("acceleration_eval_0", "nnps.update", "Integrator.stage1", "Integrator.stage2", "Integrator.initialize", "Solver._get_timestep")


from _load import loadavg as _loadavg  # noqa: E402 (the benchmarks' folder is on sys.path when run as a script)


def pysph_rate(pysph: str, dx: float) -> dict:
    with tempfile.TemporaryDirectory() as d:
        r = subprocess.run([pysph, "run", "dam_break_2d", "--openmp", "--dx", str(dx), "--tf", "0.02", "--disable-output", "-d", d],
                           capture_output=True, text=True, check=True)  # fmt: skip
        n = int(next(ln.split(":")[1] for ln in r.stdout.splitlines() if ln.strip().startswith("Total:")))
        prof = {row["function"]: row for row in csv.DictReader(open(Path(d) / "profile_info.csv"))}
    steps = int(prof["acceleration_eval_0"]["calls"])
    t = sum(float(prof[k]["time"]) for k in STEP_FUNCTIONS if k in prof)
    return {"particles": n, "steps": steps, "particle_steps_per_s": n * steps / t, "loadavg": _loadavg()}


def ours_rate(ppd: int) -> dict:
    r = subprocess.run([sys.executable, str(HERE / "sph_throughput.py"), "--ppd", str(ppd), "--threads", "auto", "--json"], capture_output=True, text=True,
                       check=True)  # fmt: skip
    d = json.loads(r.stdout)
    return {"particles": d["particles"], "particle_steps_per_s": d["particle_steps_per_s"], "loadavg": d["loadavg"]}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--pysph", required=True, help="the pysph command of a separate venv")
    ap.add_argument("--dx", type=float, default=0.017, help="PySPH spacing (0.017: 9,846 particles)")
    ap.add_argument("--ppd", type=int, default=116, help="our column resolution (116: 9,180 particles)")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    runs = []
    for _ in range(a.repeat):
        p, o = pysph_rate(a.pysph, a.dx), ours_rate(a.ppd)
        runs.append({"pysph": p, "ours": o, "ratio": o["particle_steps_per_s"] / p["particle_steps_per_s"]})
    if a.json:
        print(json.dumps(runs))
        return
    for r in runs:
        p, o = r["pysph"], r["ours"]
        print(f"PySPH {p['particles']} particles {p['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s (load {p['loadavg']}); "
              f"ours {o['particles']} particles {o['particle_steps_per_s'] / 1e6:.2f} M (load {o['loadavg']}): {r['ratio']:.1f} x")  # fmt: skip


if __name__ == "__main__":
    main()
