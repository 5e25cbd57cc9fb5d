"""Benchmark: SPH particle-steps per second on a 2D dam break, idle and beside busy processes.

    python benchmarks/sph_throughput.py [--json] [--threads 1|2|auto] [--ppd 140] [--steps 400]
                                        [--repeat 3] [--load N] [--tank] [--wall-gap G] [--bowl N]

Prints one object with ``particles`` (fluid + wall), ``steps``, the thread setting and
``particle_steps_per_s`` (best of ``repeat`` runs of ``steps`` steps from the same initial
state; ``median_particle_steps_per_s`` beside it). ``--load N`` starts N CPU-bound processes
(``while True: pass``) and measures again with them running: ``loaded_particle_steps_per_s``
and ``loaded_over_idle``, both measured in this one run (the machine's absolute speed varies
2-5x from hour to hour, so compare ratios). ``--ppd`` sets the particles over the column height
(140 gives about 12,800 particles, 30 about 1,600: the size of a Tier 2 pond scene). ``--bowl N``
runs a sloshing bowl 100 m x 4 m given as a surveyed profile of N points instead (``--ppd`` over
its depth): the cost of the watertight wall with many bed segments. ``--tank``
adds the time to solution of the rectangular-tank frequency test (L = 1 m, h = 0.5 m, 20 per
depth, 6 periods: ``tank_wall_time_s``, ``tank_omega_error_pct``, ``tank_damping_ratio``).
``/proc/loadavg`` is printed with every result.
"""

from __future__ import annotations

import argparse
import copy
import json
import statistics
import subprocess
import sys
import time


from _load import loadavg as _loadavg  # noqa: E402 (the benchmarks' folder is on sys.path when run as a script)


def _rates(P, settings, steps: int, repeat: int, depth: float) -> list[float]:
    from reservoir_slosh.sph import solver

    rates = []
    for _ in range(repeat):
        sim = solver.Simulation(copy.deepcopy(P), settings, solver.Excitation.none(), depth)
        sim.advance(10)  # the first block of a variant loads its compiled code: not timed
        t0 = time.perf_counter()
        sim.run_steps(sim.step + steps)
        rates.append(sim.P.n * steps / (time.perf_counter() - t0))
    return rates


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--threads", default="auto", help="1 (serial), N, or auto (the thread policy, sph.threads)")
    ap.add_argument("--steps", type=int, default=400, help="steps per timed run")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs")
    ap.add_argument("--load", type=int, default=0, help="also measure beside N busy processes")
    ap.add_argument("--tank", action="store_true", help="also time the rectangular-tank frequency test at 20 per depth")
    ap.add_argument("--ppd", type=int, default=140, help="particles over the column height (140 -> ~12,800 particles)")
    ap.add_argument("--wall-gap", type=float, default=None, help="the no-penetration gap / dx (default: the engine's; 0: off)")
    ap.add_argument("--bowl", type=int, default=0, help="instead of the dam break, a sloshing bowl given by this many profile points (--ppd over its depth)")
    a = ap.parse_args()
    from reservoir_slosh.geometry import Section
    from reservoir_slosh.sph import solver
    from reservoir_slosh.sph.scene import build_particles

    if a.bowl:
        # a pond-like scene: a bowl 100 m wide and 4 m deep given as a profile of --bowl points (5 cm of survey
        # noise), its surface tilted by 0.2 m so that it sloshes; the wall constraint's cost grows with the
        # bed segments a particle near the bed is tested against
        import numpy as np

        xs = np.linspace(-50, 50, a.bowl)
        sec = Section.from_profile(xs, 4 * (xs / 45) ** 2 - 4 + 0.05 * np.sin(0.7 * xs), 0.0, 1.0)
        H = sec.depth
        dx = H / a.ppd
        P = build_particles(sec, dx, crest=1.0, eta0=lambda x: 0.2 * x / 50)
    else:
        H = 0.1  # column height [m]; column width H/2 (2:1), tank 4 H wide
        dx = H / a.ppd
        sec = Section.trapezoid(4 * H, H, 0.0)
        P = build_particles(sec, dx, crest=0.5 * H, fluid_x_max=-2 * H + 0.5 * H)
    settings = solver.Settings(alpha=0.02, threads=a.threads, **({} if a.wall_gap is None else {"wall_gap": a.wall_gap}))
    rates = _rates(P, settings, a.steps, a.repeat, H)
    out = {"particles": P.n, "fluid_particles": int((~P.is_wall).sum()), "steps": a.steps, "repeats": a.repeat, "threads": a.threads,
           "wall_gap": settings.wall_gap, "particle_steps_per_s": max(rates), "median_particle_steps_per_s": statistics.median(rates), "loadavg": _loadavg()}  # fmt: skip
    if a.load:
        busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(a.load)]
        try:
            time.sleep(1.0)
            loaded = _rates(P, settings, a.steps, a.repeat, H)
            out.update(load=a.load, loaded_particle_steps_per_s=max(loaded), loaded_median_particle_steps_per_s=statistics.median(loaded),
                       loaded_loadavg=_loadavg())  # fmt: skip
            out["loaded_over_idle"] = out["loaded_particle_steps_per_s"] / out["particle_steps_per_s"]
        finally:
            for b in busy:
                b.kill()
    if a.tank:
        from reservoir_slosh.validation.cases import free_decay

        r = free_decay(Section.trapezoid(1.0, 0.5, 0.0), 20, periods=6)
        out.update(tank_wall_time_s=r["wall_time_s"], tank_particles=r["particles"], tank_steps=r["steps"],
                   tank_omega_error_pct=r["error_pct"], tank_damping_ratio=r["damping_ratio"])  # fmt: skip
    if a.json:
        print(json.dumps(out))
        return
    print(f"{out['particles']} particles x {out['steps']} steps, threads {a.threads}: {out['particle_steps_per_s'] / 1e6:.2f} million "
          f"particle-steps/s (best of {a.repeat}; median {out['median_particle_steps_per_s'] / 1e6:.2f}), load {out['loadavg']}")  # fmt: skip
    if a.load:
        print(f"beside {a.load} busy process(es): {out['loaded_particle_steps_per_s'] / 1e6:.2f} million ({out['loaded_over_idle']:.2f} x idle), "
              f"load {out['loaded_loadavg']}")  # fmt: skip
    if a.tank:
        print(f"rectangular tank, 20 per depth, 6 periods: {out['tank_wall_time_s']:.1f} s wall, omega_1 {out['tank_omega_error_pct']:+.2f} %, "
              f"damping {100 * out['tank_damping_ratio']:.2f} %")  # fmt: skip


if __name__ == "__main__":
    main()
