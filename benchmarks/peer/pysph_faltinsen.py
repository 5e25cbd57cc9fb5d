"""PySPH's side of benchmarks/faltinsen_peer.py: PySPH's own example of Faltinsen et al. (2000)
Fig. 7, run as it ships, and the elevation 0.05 m from its left wall.

    PYSPH_VENV/bin/python benchmarks/peer/pysph_faltinsen.py --result RESULT.npz --dx 0.02 --tf 9.9 --openmp -d WORKDIR

Runs under PySPH 1.0b2 in its own virtual environment (it imports nothing of reservoir_slosh):
``pysph.examples.sloshing_tank_horizontal`` (WCSPH, cubic spline with h = 1.3 dx, alpha 0.1,
the walls moved as x = A cos(2 pi t / T) by a body force on the solid particles), with every
other option passed to it. Afterwards, from its output files, the elevation at the probe
(0.05 m from the inner face of the left wall) is the highest fluid particle within h of it less
the still water's 0.6 m, as the example's own post-processing takes it (its rows of particles
run from 0 to 0.6 m: the water is 0.6 m + dx deep by volume, and the top row is at 0.6 m at
rest); written with the steps' wall time (``run_s``, without the set-up
and code generation) into ``RESULT.npz``.
"""

from __future__ import annotations

import sys
import time

import numpy as np


def main() -> None:
    args = sys.argv[1:]
    k = args.index("--result")
    result = args[k + 1]
    sys.argv = [sys.argv[0], *args[:k], *args[k + 2 :]]
    from pysph.examples import sloshing_tank_horizontal as st
    from pysph.solver.utils import iter_output

    clock = {}

    class Timed(st.SloshingTank):
        def pre_step(self, solver):  # the first step's start: the set-up and code generation are done
            clock.setdefault("first", time.perf_counter())

    app = Timed()
    app.run()
    run_s = time.perf_counter() - clock["first"]
    app.read_info(app.info_filename)
    t, eta = [], []
    for sd, fluid, solid in iter_output(app.output_files, "fluid", "solid"):
        probe_x = solid.x.min() + 0.05 + app.dx * (st.n_layers - 1)  # the inner face of the wall + 0.05 m, as its own post-processing
        near = np.abs(fluid.x - probe_x) < app.h0
        t.append(sd["t"])
        eta.append(fluid.y[near].max() - st.h_liquid if near.any() else np.nan)  # its own post-processing's elevation (zero at rest)
    np.savez(result, t_s=np.array(t), eta_m=np.array(eta), run_s=run_s, dx=app.dx)


if __name__ == "__main__":
    main()
