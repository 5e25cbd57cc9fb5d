"""Benchmark: SPH particle-steps per second on a 2D dam break (~12,000 particles).

    python benchmarks/sph_throughput.py [--json] [--threads N] [--steps 400] [--repeat 3] [--tank]

Prints one object with ``particles`` (fluid + wall), ``steps``, ``threads`` and
``particle_steps_per_s``. Issue 4's goal: >= 4.3 million particle-steps/s on 2 cores.
``--tank`` adds the time to solution of the rectangular-tank frequency test (L = 1 m,
h = 0.5 m, 20 particles per depth, 6 periods of free decay: ``tank_wall_time_s``,
``tank_omega_error_pct``, ``tank_damping_ratio``), the accuracy the throughput comes with.

The machines are shared: the same build measured 1.4 to 3.0 million particle-steps/s in
consecutive runs. The same run (``steps`` steps of the dam break from rest) is therefore
repeated ``repeat`` times from the same initial state; ``particle_steps_per_s`` is the best
repeat (the least disturbed, as ``timeit`` reports) and ``median_particle_steps_per_s`` the
median.
"""

from __future__ import annotations

import argparse
import copy
import json
import statistics
import time


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--threads", type=int, default=0, help="numba threads (0: all cores)")
    ap.add_argument("--steps", type=int, default=400, help="steps per timed run")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs")
    ap.add_argument("--tank", action="store_true", help="also time the rectangular-tank frequency test at 20 per depth")
    ap.add_argument("--ppd", type=int, default=140, help="particles over the column height (140 -> ~12,000 fluid particles)")
    a = ap.parse_args()
    import numba

    if a.threads:
        numba.set_num_threads(a.threads)
    from reservoir_slosh.geometry import Section
    from reservoir_slosh.sph import solver
    from reservoir_slosh.sph.scene import build_particles

    H = 0.1  # column height [m]; column width H/2 (2:1), tank 4 H wide
    dx = H / a.ppd
    sec = Section.trapezoid(4 * H, H, 0.0)
    P = build_particles(sec, dx, crest=0.5 * H, fluid_x_max=-2 * H + 0.5 * H)
    warm = build_particles(Section.trapezoid(0.04, 0.01, 0.0), 0.002, crest=0.005)
    solver.run(warm, solver.Settings(alpha=0.02, block_steps=10), solver.Excitation.none(), 10 * 1e-5, depth=0.01)  # compile
    settings = solver.Settings(alpha=0.02)
    rates = []
    for _ in range(a.repeat):
        sim = solver.Simulation(copy.deepcopy(P), settings, solver.Excitation.none(), H)
        t0 = time.perf_counter()
        sim.advance(a.steps)  # one block: includes the blow-up checks and the re-sort after it
        rates.append(sim.P.n * a.steps / (time.perf_counter() - t0))
    out = {"particles": sim.P.n, "fluid_particles": int((~sim.P.is_wall).sum()), "steps": a.steps, "repeats": a.repeat, "threads": numba.get_num_threads(),
           "neighbour_builds": sim.builds, "wall_time_s": sim.wall_time_s, "particle_steps_per_s": max(rates),
           "median_particle_steps_per_s": statistics.median(rates), "block_rates": rates}  # fmt: skip
    if a.tank:
        from reservoir_slosh.validation.cases import free_decay

        r = free_decay(Section.trapezoid(1.0, 0.5, 0.0), 20, periods=6)
        out.update(tank_wall_time_s=r["wall_time_s"], tank_particles=r["particles"], tank_steps=r["steps"],
                   tank_omega_error_pct=r["error_pct"], tank_damping_ratio=r["damping_ratio"])  # fmt: skip
    if a.json:
        print(json.dumps(out))
    else:
        print(f"{out['particles']} particles x {out['steps']} steps on {out['threads']} threads: "
              f"{out['particle_steps_per_s'] / 1e6:.2f} million particle-steps/s (best of the repeats; median {out['median_particle_steps_per_s'] / 1e6:.2f})")  # fmt: skip
        if a.tank:
            print(f"rectangular tank, 20 per depth, 6 periods: {out['tank_wall_time_s']:.1f} s wall, omega_1 {out['tank_omega_error_pct']:+.2f} %, "
                  f"damping {100 * out['tank_damping_ratio']:.2f} %")  # fmt: skip


if __name__ == "__main__":
    main()
