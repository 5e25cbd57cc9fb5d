"""PySPH's side of benchmarks/speed_accuracy_peer.py: a free decay of the particles it is given.

    PYSPH_VENV/bin/python benchmarks/peer/pysph_free_decay.py --case CASE.npz --result RESULT.npz -d WORKDIR [--openmp] [--alpha 0.1]

Runs under PySPH 1.0b2 in its own virtual environment (never a dependency of this project; it
imports nothing of reservoir_slosh). ``CASE.npz`` holds the initial particles that this project's
own free decay starts from (fluid and wall positions [m], volumes [m^2], hydrostatic pressures
[Pa]; x along the section, z up, still water at z = 0), the spacing ``dx``, the speed of sound
``c0``, the duration ``tf``, the probe abscissae ``xs`` and the sampling interval ``every_s``.
PySPH then runs them as its own 2D dam-break example runs WCSPH (pysph/examples/dam_break_2d.py:
Tait equation of state, Wendland C2 kernel with h = 1.3 dx, artificial viscosity alpha 0.1 and
beta 0, the Hughes-Graham correction, variable h, the PEC integrator with an adaptive step
from dt = 0.125 h / c0), the wall particles as its boundary array. Every ``every_s`` the free
surface at each probe is the top of the highest fluid particle within dx of it. Writes
``t_s``, ``eta_m`` (samples x probes) and the wall time of the steps (``run_s``, without PySPH's
set-up and code generation) into ``RESULT.npz``.
"""

from __future__ import annotations

import time

import numpy as np
from pysph.base.kernels import WendlandQuintic
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.sph.integrator import PECIntegrator
from pysph.sph.scheme import WCSPHScheme

RHO0, G, GAMMA, HDX = 1000.0, 9.81, 7.0, 1.3


class FreeDecay(Application):
    def add_user_options(self, group):
        group.add_argument("--case", required=True, help="the initial particles (npz)")
        group.add_argument("--result", required=True, help="where the probe history goes (npz)")

    def consume_user_options(self):
        d = np.load(self.options.case)
        self.case = {k: d[k] for k in d.files}
        self.dx = float(self.case["dx"])
        self.c0 = float(self.case["c0"])
        self.h = HDX * self.dx
        self.samples, self.next_sample, self.t_first = [], 0.0, None

    def create_scheme(self):
        return WCSPHScheme(["fluid"], ["boundary"], dim=2, rho0=RHO0, c0=10.0, h0=0.01, hdx=HDX, gy=-G, alpha=0.1, beta=0.0, gamma=GAMMA,
                           hg_correction=True, update_h=True)

    def configure_scheme(self):
        self.scheme.configure(c0=self.c0, h0=self.h, hdx=HDX)  # alpha: the scheme's own --alpha (0.1 as PySPH's dam break)
        self.scheme.configure_solver(kernel=WendlandQuintic(dim=2), integrator_cls=PECIntegrator, tf=float(self.case["tf"]),
                                     dt=0.125 * self.h / self.c0, adaptive_timestep=True, n_damp=0, fixed_h=False, pfreq=10**9)

    def create_particles(self):
        B = self.c0**2 * RHO0 / GAMMA
        arrays = []
        for name, key in (("fluid", "fluid"), ("boundary", "wall")):
            p0 = self.case[f"{key}_p0"]
            rho = RHO0 * (1.0 + p0 / B) ** (1.0 / GAMMA)  # hydrostatic start for PySPH's own equation of state
            arrays.append(get_particle_array(name=name, x=self.case[f"{key}_x"], y=self.case[f"{key}_z"], h=self.h,
                                             m=rho * self.case[f"{key}_vol"], rho=rho))
        self.scheme.setup_properties(arrays)
        return arrays

    def post_step(self, solver):
        t = solver.t
        if self.t_first is None:
            self.t_first = time.perf_counter()
        if t + 1e-12 < self.next_sample:
            return
        self.next_sample += float(self.case["every_s"])
        f = self.particles[0]
        x, y = f.get("x"), f.get("y")
        eta = []
        for xp in self.case["xs"]:
            near = np.abs(x - xp) < self.dx
            eta.append(y[near].max() + 0.5 * self.dx if near.any() else np.nan)
        self.samples.append((t, eta))


if __name__ == "__main__":
    app = FreeDecay()
    app.run()
    run_s = time.perf_counter() - app.t_first
    t = np.array([s[0] for s in app.samples])
    eta = np.array([s[1] for s in app.samples])
    np.savez(app.options.result, t_s=t, eta_m=eta, run_s=run_s, particles=sum(a.get_number_of_particles() for a in app.particles),
             steps=app.solver.count)
