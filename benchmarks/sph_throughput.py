"""Benchmark: SPH particle-steps per second on a 2D dam break (~12,000 particles).

    python benchmarks/sph_throughput.py [--json] [--threads N] [--steps 400]

Prints one object with ``particles`` (fluid + wall), ``steps``, ``threads`` and
``particle_steps_per_s``. Issue 4's goal: >= 4.3 million particle-steps/s on 2 cores.
"""

from __future__ import annotations

import argparse
import json
import time


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--threads", type=int, default=0, help="numba threads (0: all cores)")
    ap.add_argument("--steps", type=int, default=400)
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
    st = solver.Settings(alpha=0.02, block_steps=a.steps)
    warm = build_particles(Section.trapezoid(0.04, 0.01, 0.0), 0.002, crest=0.005)
    solver.run(warm, st, solver.Excitation.none(), 10 * 1e-5, depth=0.01)  # compile
    r0 = solver.run(P, solver.Settings(alpha=0.02, block_steps=10), solver.Excitation.none(), 1e-9, depth=H)
    t0 = time.perf_counter()
    dt = r0.dt
    r = solver.run(P, st, solver.Excitation.none(), a.steps * dt * 0.999, depth=H)
    wall = time.perf_counter() - t0
    out = {"particles": r.particles, "fluid_particles": int((~P.is_wall).sum()), "steps": r.steps, "threads": numba.get_num_threads(),
           "wall_time_s": wall, "particle_steps_per_s": r.particles * r.steps / wall}
    print(json.dumps(out) if a.json else f"{out['particles']} particles x {out['steps']} steps on {out['threads']} threads: {out['particle_steps_per_s'] / 1e6:.2f} million particle-steps/s")


if __name__ == "__main__":
    main()
