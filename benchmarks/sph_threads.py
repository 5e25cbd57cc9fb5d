"""Benchmark: where threads pay. SPH particle-steps/s on 1 and on all threads against the scene
size, idle and beside busy processes (the crossover behind ``sph.threads.SERIAL_BELOW``).

    python benchmarks/sph_threads.py [--sizes 15,30,60,100,140] [--load 1] [--steps 300] [--json]

Each size is the dam-break column of ``sph_throughput.py`` at that many particles over its
height (15 -> ~500 particles, 140 -> ~12,800). For each it times ``steps`` steps on one thread
and on all cores, best of three, idle and then beside ``--load`` CPU-bound processes, and prints
the ratio threads / one thread (above 1: threads pay). All numbers of one table come from one
run; ``/proc/loadavg`` is printed with them.
"""

from __future__ import annotations

import argparse
import copy
import json
import subprocess
import sys
import time


from _load import loadavg as _loadavg  # noqa: E402 (the benchmarks' folder is on sys.path when run as a script)


def _rate(P, threads, steps, depth) -> float:
    from reservoir_slosh.sph import solver

    best = 0.0
    for _ in range(3):
        sim = solver.Simulation(copy.deepcopy(P), solver.Settings(alpha=0.02, threads=threads), solver.Excitation.none(), depth)
        sim.advance(10)
        t0 = time.perf_counter()
        sim.run_steps(sim.step + steps)
        best = max(best, sim.P.n * steps / (time.perf_counter() - t0))
    return best


def table(sizes, steps, cores) -> list[dict]:
    from reservoir_slosh.geometry import Section
    from reservoir_slosh.sph.scene import build_particles

    H = 0.1
    rows = []
    for ppd in sizes:
        P = build_particles(Section.trapezoid(4 * H, H, 0.0), H / ppd, crest=0.5 * H, fluid_x_max=-2 * H + 0.5 * H)
        one, many = _rate(P, 1, steps, H), _rate(P, cores, steps, H)
        rows.append({"particles": P.n, "one_thread_pps": one, "all_threads_pps": many, "ratio": many / one, "loadavg": _loadavg()})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="15,30,60,100,140")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--load", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    from reservoir_slosh.sph.threads import cores

    sizes = [int(s) for s in a.sizes.split(",")]
    n = cores()
    out = {"cores": n, "idle": table(sizes, a.steps, n)}
    if a.load:
        busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(a.load)]
        try:
            time.sleep(1.0)
            out["loaded"] = table(sizes, a.steps, n)
            out["load"] = a.load
        finally:
            for b in busy:
                b.kill()
    if a.json:
        print(json.dumps(out))
        return
    for k in ("idle", "loaded"):
        if k not in out:
            continue
        print(f"{k}{f' (beside {a.load} busy process)' if k == 'loaded' else ''}: particles, 1 thread, {n} threads [M particle-steps/s], {n} / 1, load")
        for r in out[k]:
            print(f"  {r['particles']:6d}  {r['one_thread_pps'] / 1e6:5.2f}  {r['all_threads_pps'] / 1e6:5.2f}  {r['ratio']:4.2f}  {r['loadavg']}")


if __name__ == "__main__":
    main()
