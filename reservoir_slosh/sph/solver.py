"""The SPH time loop: settings resolved from the scene, probes, stability checks.

``run(particles, settings, excitation, duration, probes)`` integrates in
blocks; between blocks it re-sorts particles for memory locality, records the
probes and checks for blow-up (NaN/inf, particles leaving the domain, density
variation past ``max_density_variation``, kinetic-energy growth without
forcing), stopping with :class:`~reservoir_slosh.errors.SolverError` that names
the cause, the time and the likely fix.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, SolverError
from ..motion.synthetic import harmonic_acceleration
from . import kernels as K
from .interrupt import uninterrupted
from .scene import NEIGHBOUR_CAP as K_NEIGHBOUR_CAP
from .scene import Particles, max_neighbours
from .settings import Settings, auto_c0, paper_settings, time_step
from .state import STATE_ARRAYS, check_state
from .threads import Policy, set_numba_threads

__all__ = ["Excitation", "RunResult", "Settings", "Simulation", "paper_settings", "run"]


@dataclass
class RunResult:
    time_s: np.ndarray
    probes: np.ndarray  # (n_t, n_probes) column heights [m]
    steps: int
    wall_time_s: float
    max_density_variation: float
    dt: float
    c0: float
    particles: int
    flags: list = field(default_factory=list)
    energy_start_j_per_m: float = 0.0  # kinetic + potential energy of the fluid [J/m]
    energy_end_j_per_m: float = 0.0
    neighbour_builds: int = 0
    wall: dict = field(default_factory=dict)  # the no-penetration wall: Simulation.wall_report()


@dataclass(frozen=True)
class Excitation:
    """Tabulated ground acceleration [m/s^2] at step ``dt`` [s]: horizontal ``ag`` and vertical ``av``.

    Zero after the table ends. ``Excitation.none()`` is free decay.
    """

    ag: np.ndarray
    av: np.ndarray
    dt: float

    def __post_init__(self):
        # the compiled loop takes its own writeable C float64 copies: numba compiles a separate
        # specialisation of the whole time loop for a read-only array (a record's samples are
        # read-only), which the warm-up's does not cover; a copy costs microseconds, that a minute
        for name in ("ag", "av"):
            object.__setattr__(self, name, np.require(getattr(self, name), np.float64, ["C", "W"]))

    @staticmethod
    def none() -> "Excitation":
        return Excitation(np.zeros(0), np.zeros(0), 1.0)

    @staticmethod
    def harmonic(amplitude_m: float, period_s: float, duration_s: float, dt: float = 1e-3, phase_rad: float = 0.0) -> "Excitation":
        """Horizontal displacement ``A sin(2 pi t / T + phase)``: acceleration ``-A w^2 sin(w t + phase)``."""
        _, ag = harmonic_acceleration(amplitude_m, period_s, duration_s + 0.5 * dt, dt, phase_rad)
        return Excitation(ag, np.zeros_like(ag), dt)

    @staticmethod
    def from_record(record, vertical=None) -> "Excitation":
        av = np.zeros(record.n) if vertical is None else np.asarray(vertical.acc[: record.n], float)
        return Excitation(np.asarray(record.acc, float), av, record.dt)

    def __call__(self, t: float) -> tuple[float, float]:
        """(a_g, a_v) at time ``t`` [m/s^2], interpolated exactly as the compiled loop does."""
        return K.excitation_at(self.ag, self.dt, t), K.excitation_at(self.av, self.dt, t)


def _energies(P: Particles, g: float) -> tuple[float, float]:
    """Kinetic and mechanical (kinetic + potential) energy of the fluid [J/m]."""
    f = ~P.is_wall
    ke = 0.5 * float(np.sum(P.m[f] * (P.u[f] ** 2 + P.w[f] ** 2)))
    return ke, ke + g * float(np.sum(P.m[f] * P.z[f]))


class Simulation:
    """One SPH run that can be advanced block by block, checkpointed and resumed.

    ``sinks = (x_left, x_right)``: fluid particles that pass beyond these abscissae
    (outside the crests: the overflow zone) are removed between blocks and their mass and
    volume are counted as overflow on that side; within the block they fall freely (the wall
    constraint leaves them alone). Without ``sinks``, a run with a bed puts them at the bed
    polyline's two ends (the wall tops): water that goes over a wall has left the basin (it
    would otherwise fall behind the wall, on the wrong side of the bed), and a flag says how
    much; sinks given beyond the bed's ends are brought in to them, for the same reason. Walls
    are fixed in the tank frame.
    """

    def __init__(self, P: Particles, settings: Settings, excitation: "Excitation", depth: float = 1.0,
                 sinks: tuple[float, float] | None = None, margin: float = 0.0, threads=None):  # fmt: skip
        s = self.settings = settings
        self.P = P
        self.excitation = excitation
        self.depth = depth
        self.sinks = sinks
        dx = P.dx
        self.h = h = s.h_factor * dx
        self.kind = K.WENDLAND if s.kernel == "wendland" else K.CUBIC
        self.c0 = c0 = s.c0 if s.c0 > 0 else auto_c0(depth, 0.0, s.g)
        if not c0 > 0:
            raise InputError("settings.c0", c0, "> 0 m/s (give c0 when there is no gravity)")
        self.B = s.rho0 * c0 * c0 / s.gamma
        if P.p0 is not None:
            P.init_density(s.rho0, self.B, s.gamma)
        dt = time_step(h, c0, s.cfl, s.g, s.viscosity, s.dt)
        self.dt = dt
        self.skin = s.skin_factor * h
        bed = np.zeros((0, 2)) if P.bed is None else np.asarray(P.bed, float)
        self.bed_x, self.bed_z = np.ascontiguousarray(bed[:, 0]), np.ascontiguousarray(bed[:, 1])
        self.wall_top_sinks = sinks is None and bed.shape[0] > 1  # sinks at the wall tops, not an overflow zone the caller built
        if self.wall_top_sinks:
            self.sinks = (float(bed[0, 0]), float(bed[-1, 0]))
        elif sinks is not None and bed.shape[0] > 1:  # beyond the bed's ends there is no wall: the water there has left the basin
            self.sinks = (max(float(sinks[0]), float(bed[0, 0])), min(float(sinks[1]), float(bed[-1, 0])))
        self.wall_gap = s.wall_gap * dx if bed.shape[0] > 1 else 0.0  # [m] (kernels._kick_drift_pass)
        self.wall_hits = 0  # times the no-penetration constraint put a particle back
        self.min_bed_distance = math.inf  # the smallest distance of a fluid particle to the bed seen after a block [m]
        self.cell = cell = 2.0 * h + self.skin
        pad = max(cell, margin)
        self.x0 = float(P.x.min() - pad)
        self.z0 = float(P.z.min() - cell)
        self.x1 = float(P.x.max() + pad)
        z1 = float(P.z.max() + 40 * cell)
        self.nx = int((self.x1 - self.x0) / cell) + 1
        self.nz = int((z1 - self.z0) / cell) + 1
        self.p_min = s.p_min_factor * self.B
        # the bed's segment index over the domain (kernels.bed_index), its reach that of the near test (kernels._near_pass)
        (self.seg_start, self.seg_list, self.col_start, self.col_list), grid = K.bed_index(self.bed_x, self.bed_z, self.wall_gap + self.skin + h, self.x0, self.z0,
                                                                           self.x1, z1)  # fmt: skip
        lid = P.lid if (P.lid is not None and self.wall_gap > 0.0) else (K.FAR, 0.0, 0.0)
        self.max_neighbours = max_neighbours(2.0 * h + self.skin, dx)
        self.params = K.Params(
            h=h, kind=self.kind, c0=c0, rho0=s.rho0, B=self.B, gamma=s.gamma, alpha=s.alpha, alpha_w=s.alpha_w, delta=s.delta,
            delta_surface=bool(s.delta_surface), p_min=self.p_min,
            wall_gap=self.wall_gap, g=s.g, dt=dt, skin=self.skin, summation=s.scheme == "paper", x0=self.x0, z0=self.z0, cell=cell, nx=self.nx,
            nz=self.nz, nu=float(s.viscosity), no_slip=bool(s.no_slip), max_neighbours=self.max_neighbours, sg_x0=grid[0], sg_z0=grid[1],
            sg_cell=grid[2], sg_nx=grid[3], sg_nz=grid[4], lid_z=float(lid[0]), lid_x0=float(lid[1]), lid_x1=float(lid[2]),
            sink_x0=-K.FAR if self.sinks is None else self.sinks[0], sink_x1=K.FAR if self.sinks is None else self.sinks[1],
        )  # fmt: skip
        self.t = 0.0
        self.step = 0
        self.builds = 0
        self.max_var = 0.0
        self.max_var_t = 0.0  # simulated time [s] of the largest density variation
        self.overflow_mass = np.zeros(2)  # kg/m removed on the left / right
        self.removed_ids = np.zeros(0, np.int64)  # the particles the sinks removed (Particles.id)
        self.wall_time_s = 0.0
        self.mass0 = float(np.sum(P.m[~P.is_wall]))
        self.fluid_ids0 = np.sort(P.id[~P.is_wall])  # for the independent count of particle_account()
        self.mass_of = dict(zip(P.id[~P.is_wall].tolist(), P.m[~P.is_wall].tolist()))  # each fluid particle's mass at the start [kg/m]
        self.threads = Policy(s.threads if threads is None else threads, P.n)
        self._fluid_first()
        self._allocate()
        self._reorder()
        self._initial_accelerations()
        self.ke_max, self.e_start = _energies(P, s.g)
        self.e_free = None  # mechanical energy when the forcing ended [J/m] (_check)

    # ------------------------------------------------------------------ set-up
    def _fluid_first(self) -> None:
        """Store the fluid first and the walls after, the walls sorted by cell once (they never move)."""
        P = self.P
        walls = np.flatnonzero(P.is_wall)
        _, _, _, cid = K.build_cells(P.x[walls], P.z[walls], self.x0, self.z0, self.cell, self.nx, self.nz)
        P.reorder(np.concatenate([np.flatnonzero(~P.is_wall), walls[np.argsort(cid, kind="stable")]]))
        self.nf = P.n_fluid
        self.ax, self.az = np.zeros(P.n), np.zeros(P.n)

    def _allocate(self) -> None:
        n, nc = self.P.n, self.nx * self.nz
        self.c_order = np.empty(n, np.int64)
        self.c_start = np.empty(nc, np.int64)
        self.c_end = np.empty(nc, np.int64)
        self.c_cid = np.empty(n, np.int64)
        self.c_count = np.empty(nc, np.int64)
        self.nnb = np.zeros(n, np.int64)
        self.rho_next = np.empty(n)
        self.xb, self.zb = np.empty(n), np.empty(n)
        r = 2.0 * self.h + self.skin
        cap = int(1.5 * math.pi * (r / self.P.dx) ** 2) + 16  # ~1.5 x the neighbours of a regular lattice
        self.nbr = np.empty((n, cap), np.int32)
        self.near = np.zeros(n, np.uint8)
        self.full = np.ones(n)  # written each step only with delta_surface off (kernels._support_pass)

    def _reorder(self) -> None:
        """Sort the fluid by cell (memory locality), keeping the walls after it."""
        P, nf = self.P, self.nf
        _, _, _, cid = K.build_cells(P.x[:nf], P.z[:nf], self.x0, self.z0, self.cell, self.nx, self.nz)
        order = np.concatenate([np.argsort(cid, kind="stable"), np.arange(nf, P.n)])
        P.reorder(order)
        self.ax, self.az = self.ax[order], self.az[order]
        self.fluid = ~P.is_wall

    def arrays(self) -> K.Arrays:
        P = self.P
        return K.Arrays(
            x=P.x, z=P.z, u=P.u, w=P.w, rho=P.rho, rho_next=self.rho_next, p=P.p, m=P.m, ax=self.ax, az=self.az, xb=self.xb, zb=self.zb, nnb=self.nnb,
            c_order=self.c_order, c_start=self.c_start, c_end=self.c_end, c_cid=self.c_cid, c_count=self.c_count, bed_x=self.bed_x, bed_z=self.bed_z,
            seg_start=self.seg_start, seg_list=self.seg_list, col_start=self.col_start, col_list=self.col_list, near=self.near,
            full=self.full,
        )  # fmt: skip

    def _initial_accelerations(self) -> None:
        """Pressures and accelerations at the current time (``advance`` expects them on entry)."""
        ex = self.excitation
        with uninterrupted():
            set_numba_threads(self.threads.threads if self.threads.parallel else 1)
            self.nbr, status = K.prepare(self.arrays(), self.nbr, self.nf, self.t, self.params, ex.ag, ex.av, ex.dt)
        self._status(status)

    # ------------------------------------------------------------------ stepping
    def advance(self, n_steps: int) -> None:
        """Advance ``n_steps`` steps, then check for blow-up, apply the sinks and re-sort."""
        with uninterrupted():  # a Ctrl-C is raised after the whole block, on a consistent state (sph.interrupt)
            t_wall = time.perf_counter()
            parallel = self.threads.variant()
            set_numba_threads(self.threads.threads if parallel else 1)
            ex = self.excitation
            self.t, self.nbr, nb_, hits, status = K.advance(self.arrays(), self.nbr, self.nf, self.t, n_steps, self.params, ex.ag, ex.av, ex.dt)
            self._status(status)
            t_block = time.perf_counter() - t_wall
            self.builds += nb_
            self.wall_hits += hits
            self.step += n_steps
            removed = self._apply_sinks()
            self._check()
            self._reorder()
            if removed:
                self._allocate()
            self.threads.record(parallel, t_block, n_steps)
            self.wall_time_s += time.perf_counter() - t_wall

    def _status(self, status: int) -> None:
        if status == K.NEIGHBOURS:
            raise SolverError(f"SPH blow-up at t = {self.t:.4g} s: a particle has more than {self.max_neighbours} neighbours (about "
                              f"{K_NEIGHBOUR_CAP:g} times a regular arrangement's: the particles clumped); reduce the time step (cfl) or raise the speed "
                              "of sound")  # fmt: skip

    def run_steps(self, n_steps: int, on_block=None, block: int | None = None) -> None:
        """The time loop: advance until ``self.step == n_steps`` in blocks of ``block`` steps
        (default ``settings.block_steps``), calling ``on_block(self)`` after each block."""
        block = block or self.settings.block_steps
        while self.step < n_steps:
            self.advance(min(block, n_steps - self.step))
            if on_block is not None:
                on_block(self)

    def _apply_sinks(self) -> bool:
        if self.sinks is None:
            return False
        P = self.P
        out_l = self.fluid & (P.x < self.sinks[0])
        out_r = self.fluid & (P.x > self.sinks[1])
        if not (out_l.any() or out_r.any()):
            return False
        for k, sel in enumerate((out_l, out_r)):
            self.overflow_mass[k] += float(P.m[sel].sum())
        self.removed_ids = np.concatenate([self.removed_ids, P.id[out_l | out_r]])
        keep = ~(out_l | out_r)
        self.P.reorder(np.flatnonzero(keep))  # the fluid stays first
        self.ax, self.az, self.nnb = self.ax[keep], self.az[keep], self.nnb[keep]
        self.nf = P.n_fluid
        self.fluid = ~self.P.is_wall
        return True

    def _check(self) -> None:
        P, s, t, c0 = self.P, self.settings, self.t, self.c0
        fluid = self.fluid
        rf = P.rho[fluid]
        if not (np.all(np.isfinite(rf)) and np.all(np.isfinite(P.x)) and np.all(np.isfinite(P.z))):
            raise SolverError(f"SPH blow-up at t = {t:.4g} s: NaN/inf in the particle state; reduce the time step (cfl) or raise the speed of sound")
        if rf.size == 0:
            return
        # compression is what the speed of sound must keep small; splashing free-surface particles
        # expand (their pressure is clipped at p_min), so expansion is checked with a looser bound
        var = float(rf.max() / s.rho0 - 1.0)
        # expansion is checked on particles inside the water (at least 0.8 x the median neighbour count);
        # splash droplets expand freely (their pressure is clipped at p_min) and are floored at rho0 / 2
        nn = self.nnb[fluid]
        inside = nn >= 0.8 * np.median(nn)
        if rf[inside].min() / s.rho0 - 1.0 < -0.3:
            raise SolverError(f"SPH blow-up at t = {t:.4g} s: density fell by {100 * (1 - rf[inside].min() / s.rho0):.0f} %; reduce the time step")
        low = fluid & (P.rho < 0.5 * s.rho0)
        if low.any():
            P.rho[low] = 0.5 * s.rho0
        if var > self.max_var:
            self.max_var, self.max_var_t = var, float(t)
        if var > s.max_density_variation:
            raise SolverError(
                f"SPH blow-up at t = {t:.4g} s: density varies by {100 * var:.1f} % (> {100 * s.max_density_variation:g} %, compression); "
                f"raise the speed of sound (c0 = {c0:.3g} m/s) or reduce the time step"
            )
        if self.bed_x.size > 1:
            d = K.bed_distances(P.x[: self.nf], P.z[: self.nf], self.arrays(), self.params)
            k = int(np.argmin(d)) if d.size else 0
            if d.size and d[k] < self.min_bed_distance:
                self.min_bed_distance = float(d[k])
            if self.wall_gap > 0.0 and d.size and d[k] < 0.0:  # the constraint makes this impossible: a defect, never a result
                depth = f"{-d[k] / P.dx:.2f} dx" if d[k] > -0.5 * K.FAR else "far"
                raise SolverError(f"SPH defect at t = {t:.4g} s: a particle crossed the bed at x = {P.x[k]:.4g} m, z = {P.z[k]:.4g} m "
                                  f"({depth} inside) although the wall constraint is on; please report it")  # fmt: skip
        lid = self.params.lid_z
        if self.wall_gap > 0.0 and lid < K.FAR:
            under = (P.x[: self.nf] >= self.params.lid_x0) & (P.x[: self.nf] <= self.params.lid_x1)
            if np.any(P.z[: self.nf][under] > lid):
                raise SolverError(f"SPH defect at t = {t:.4g} s: a particle went through the lid although the wall constraint is on; please report it")
        if P.x.min() < self.x0 or P.x.max() > self.x1 or P.z.min() < self.z0:
            raise SolverError(f"SPH blow-up at t = {t:.4g} s: particles left the domain (through a wall); reduce the time step or check the wall layers")  # fmt: skip
        ke, em = _energies(P, s.g)  # mechanical energy (no compression part)
        self.ke_max = max(self.ke_max, ke)
        # once the forcing is over (or with none), a rise of the mechanical energy by more than 2 % of
        # m g depth above its value then is not physics (sinks remove energy, so the bound stays
        # conservative with overflow); the reference is the energy when the excitation table ended,
        # not at the start, since the forcing has put energy in
        ex = self.excitation
        n_tab = max(ex.ag.size, ex.av.size)
        if n_tab == 0 or t > (n_tab - 1) * ex.dt:
            if self.e_free is None:
                self.e_free = self.e_start if n_tab == 0 else em
            if (em - self.e_free) > 0.02 * float(np.sum(P.m[fluid])) * s.g * self.depth + self.ke_max:
                raise SolverError(f"SPH blow-up at t = {t:.4g} s: mechanical energy grew by {em - self.e_free:.3g} J/m with no forcing; reduce the time step")

    @property
    def overflow_volume(self) -> np.ndarray:
        """Overflowed volume (left, right) [m^2 per metre of embankment] at the rest density."""
        return self.overflow_mass / self.settings.rho0

    def settle(self, duration: float, rate: float, block: int = 10) -> int:
        """Damped settling before the run: integrate ``duration`` [s] without forcing,
        multiplying velocities by ``exp(-rate * block * dt)`` every ``block`` steps
        (``rate = 2 omega_1`` damps the first mode critically), then zero the velocities and
        restart the clock at t = 0. The water finds the discrete equilibrium of its particle
        arrangement (on sloping banks the lattice start is off it: docs/tier2.md); returns the
        settling steps."""
        exc, self.excitation = self.excitation, Excitation.none()
        fac = math.exp(-rate * block * self.dt)

        def damp(sim):
            sim.P.u *= fac
            sim.P.w *= fac

        self.run_steps(self.step + block * int(math.ceil(duration / self.dt / block)), damp, block)
        steps = self.step
        self.P.u[:] = 0.0
        self.P.w[:] = 0.0
        self.excitation = exc
        self.t, self.step, self.wall_time_s = 0.0, 0, 0.0
        self._initial_accelerations()
        self.ke_max, self.e_start = _energies(self.P, self.settings.g)
        self.e_free = None
        return steps

    def particle_account(self) -> dict:
        """Mass conservation by an independent count (not the run's own bookkeeping): every fluid
        particle of the start is either in the basin or among those the sinks removed, exactly once;
        the mass of each group from each particle's own mass at the start, against what the run
        holds (the fluid's mass now) and counted (the overflow). ``lost`` and ``duplicated`` are
        particle counts; the ``*_error_kg_per_m`` are differences [kg/m]."""
        basin = self.P.id[~self.P.is_wall]
        seen = np.concatenate([basin, self.removed_ids])
        ids, counts = np.unique(seen, return_counts=True)
        m_basin = float(sum(self.mass_of.get(int(i), 0.0) for i in basin))
        m_removed = float(sum(self.mass_of.get(int(i), 0.0) for i in self.removed_ids))
        return {
            "initial": int(self.fluid_ids0.size), "in_basin": int(basin.size), "removed": int(self.removed_ids.size),
            "lost": int(np.setdiff1d(self.fluid_ids0, ids).size), "duplicated": int((counts > 1).sum()),
            "unknown": int(np.setdiff1d(ids, self.fluid_ids0).size),
            "basin_mass_error_kg_per_m": float(np.sum(self.P.m[~self.P.is_wall])) - m_basin,
            "overflow_mass_error_kg_per_m": float(self.overflow_mass.sum()) - m_removed,
        }  # fmt: skip

    def wall_report(self) -> dict:
        """The no-penetration wall of the run: its gap [m], how many times it put a particle back,
        and the smallest distance of a fluid particle to the bed after any block [m] (never below
        zero when the gap is on)."""
        return {"gap_m": self.wall_gap, "constraint_hits": int(self.wall_hits),
                "min_bed_distance_m": None if not math.isfinite(self.min_bed_distance) else self.min_bed_distance}

    def flags(self) -> list[str]:
        out = []
        if self.max_var > 0.01:
            out.append(f"maximum density variation {100 * self.max_var:.2f} % exceeds 1 %: raise the speed of sound for accuracy")
        lost = float(self.overflow_mass.sum())
        if self.wall_top_sinks and lost > 0.0:
            out.append(f"{lost:.4g} kg/m of water ({100 * lost / self.mass0:.2g} % of it) went over a wall top and left the run: "
                       "the walls end lower than the water reached (raise the crest for a closed tank)")  # fmt: skip
        av, g = np.asarray(self.excitation.av, float), self.settings.g
        lifted = g + av < 0.0  # the tank frame's body force -g - a_v points up: the ground falls faster than the water
        if lifted.any():
            out.append(f"the vertical ground acceleration exceeds g downwards ({float(av.min()) / g:.2f} g) for {lifted.sum() * self.excitation.dt:.3g} s "
                       "in all: the water is thrown off the bed then, where this engine (which holds no tension) is untested "
                       "against experiment; check the vertical record's units and scale")  # fmt: skip
        return out

    # ------------------------------------------------------------------ checkpoints
    _STATE = STATE_ARRAYS

    def save(self, path) -> None:
        """Write the full state to ``path`` (.npz), atomically."""
        import os

        P = self.P
        arrays = {k: getattr(P, k) for k in self._STATE if getattr(P, k) is not None}
        arrays.update(ax=self.ax, az=self.az, overflow_mass=self.overflow_mass, removed_ids=self.removed_ids, fluid_ids0=self.fluid_ids0,
                      fluid_mass0=np.array([self.mass_of[int(i)] for i in self.fluid_ids0]))  # fmt: skip
        scalars = np.array([self.t, self.step, self.builds, self.max_var, self.wall_time_s, self.ke_max, self.e_start, self.mass0, P.dx, self.wall_hits, self.max_var_t])
        tmp = str(path) + ".tmp.npz"
        np.savez(tmp, scalars=scalars, **arrays)
        os.replace(tmp, path)

    def restore(self, state) -> None:
        """Continue from a state written by :meth:`save` (same scene and settings): its path, or
        its arrays as a mapping (read already)."""
        d = np.load(state, allow_pickle=False) if isinstance(state, (str, os.PathLike)) else state
        check_state(d)  # never handed to the compiled engine otherwise
        P = self.P
        for k in self._STATE:
            if k in d:
                setattr(P, k, np.ascontiguousarray(d[k]))
        P.p0 = None
        self.ax, self.az = d["ax"].copy(), d["az"].copy()
        self.overflow_mass = d["overflow_mass"].copy()
        self.removed_ids = d["removed_ids"].copy() if "removed_ids" in d else np.zeros(0, np.int64)
        if "fluid_ids0" in d:
            self.fluid_ids0 = d["fluid_ids0"].copy()
            self.mass_of = dict(zip(self.fluid_ids0.tolist(), d["fluid_mass0"].tolist()))
        sc = d["scalars"]
        self.t, self.step, self.builds = float(sc[0]), int(sc[1]), int(sc[2])
        self.max_var, self.wall_time_s, self.ke_max, self.e_start, self.mass0 = map(float, sc[3:8])
        self.wall_hits = int(sc[9]) if sc.size > 9 else 0
        self.max_var_t = float(sc[10]) if sc.size > 10 else 0.0
        self.e_free = None  # taken again at the next check once the forcing is over
        self.fluid = ~P.is_wall
        self.nf = P.n_fluid
        self._allocate()


def run(P: Particles, settings: Settings, excitation: "Excitation", duration: float, probe_x=None, depth: float = 1.0, progress=None) -> RunResult:
    """Integrate ``duration`` seconds under ``excitation`` (an :class:`Excitation`),
    recording water-column heights at ``probe_x`` after every block."""
    if duration <= 0:
        raise InputError("duration", duration, "> 0 s")
    sim = Simulation(P, settings, excitation, depth)
    probe_x = np.asarray([] if probe_x is None else probe_x, float)
    times, probes = [], []

    def record(sim):
        P = sim.P
        if probe_x.size:
            probes.append(K.column_height(P.x, P.z, P.rho, P.m, P.is_wall, probe_x, 2.0 * P.dx))
        times.append(sim.t)
        if progress:
            progress(sim.t, duration, sim.step, sim.wall_time_s)

    sim.run_steps(int(math.ceil(duration / sim.dt)), record)
    e_end = _energies(sim.P, settings.g)[1]
    pr = np.array(probes) if probes else np.zeros((len(times), probe_x.size))
    return RunResult(np.array(times), pr, sim.step, sim.wall_time_s, sim.max_var, sim.dt, sim.c0, sim.P.n, sim.flags(), sim.e_start, e_end, sim.builds, sim.wall_report())
