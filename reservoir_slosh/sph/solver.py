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
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, SolverError
from . import kernels as K
from .scene import Particles


@dataclass(frozen=True)
class Settings:
    """Numerical settings (defaults in ``docs/sph.md``)."""

    h_factor: float = 2.0  # smoothing length / dx (1.3 gives +4 % in omega_1; see docs/sph.md)
    kernel: str = "wendland"  # or "cubic"
    c0: float = 0.0  # speed of sound [m/s]; 0 = automatic (10 x expected max speed)
    alpha: float = 0.0  # artificial viscosity (fluid-fluid); 0.01 adds ~0.7 % damping to sloshing
    delta: float = 0.1  # delta-SPH coefficient
    cfl: float = 0.25
    rho0: float = 1000.0
    g: float = 9.81
    gamma: float = 7.0
    dt: float = 0.0  # 0 = from CFL / force criteria
    max_density_variation: float = 0.05  # blow-up threshold (1 % is the accuracy flag)
    block_steps: int = 50
    scheme: str = "default"  # or "paper" (Ono et al. 2008): see paper_settings()
    alpha_w: float = 0.0  # artificial viscosity fluid-wall (paper: 3.4)
    p_min_factor: float = 0.0  # clip p below p_min_factor x B (0: no tension; -inf: none)


def paper_settings(**over) -> "Settings":
    """The formulation of Ono, Ogata & Scawthorn (2008): summation density, cubic spline,
    Tait gamma = 7, artificial viscosity alpha'_t = 0.49 (fluid-fluid) and alpha'_w = 3.4
    (fluid-wall), beta = 0, negative pressure clipped to zero. (Their laminar viscosity,
    mu = 0.001 Pa s, is negligible at these scales and omitted; their wall particles are
    replaced by this engine's dummy walls.)"""
    base = dict(scheme="paper", kernel="cubic", h_factor=1.3, alpha=0.49, alpha_w=3.4, delta=0.0, p_min_factor=0.0)
    base.update(over)
    return Settings(**base)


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


def auto_c0(depth: float, extra_speed: float = 0.0, g: float = 9.81) -> float:
    """Speed of sound: 10 x the larger of sqrt(2 g depth) and any expected flow speed [m/s]."""
    return 10.0 * max(math.sqrt(2.0 * g * depth), extra_speed)


@dataclass(frozen=True)
class Excitation:
    """Tabulated ground acceleration [m/s^2] at step ``dt`` [s]: horizontal ``ag`` and vertical ``av``.

    Zero after the table ends. ``Excitation.none()`` is free decay.
    """

    ag: np.ndarray
    av: np.ndarray
    dt: float

    @staticmethod
    def none() -> "Excitation":
        return Excitation(np.zeros(0), np.zeros(0), 1.0)

    @staticmethod
    def harmonic(amplitude_m: float, period_s: float, duration_s: float, dt: float = 1e-3) -> "Excitation":
        """Horizontal displacement ``A sin(2 pi t / T)``: acceleration ``-A w^2 sin(w t)``."""
        t = np.arange(0.0, duration_s + dt, dt)
        w = 2 * math.pi / period_s
        ag = -amplitude_m * w * w * np.sin(w * t)
        return Excitation(ag, np.zeros_like(ag), dt)

    @staticmethod
    def from_record(record, vertical=None) -> "Excitation":
        av = np.zeros(record.n) if vertical is None else np.asarray(vertical.acc[: record.n], float)
        return Excitation(np.asarray(record.acc, float), av, record.dt)

    def __call__(self, t: float) -> tuple[float, float]:
        """(a_g, a_v) at time ``t`` [m/s^2], interpolated exactly as the compiled loop does."""
        return K.interp(self.ag, self.dt, t), K.interp(self.av, self.dt, t)


def _energies(P: Particles, g: float) -> tuple[float, float]:
    """Kinetic and mechanical (kinetic + potential) energy of the fluid [J/m]."""
    f = ~P.is_wall
    ke = 0.5 * float(np.sum(P.m[f] * (P.u[f] ** 2 + P.w[f] ** 2)))
    return ke, ke + g * float(np.sum(P.m[f] * P.z[f]))


def run(P: Particles, settings: Settings, excitation: "Excitation", duration: float, probe_x=None, depth: float = 1.0, progress=None) -> RunResult:
    """Integrate ``duration`` seconds under ``excitation`` (an :class:`Excitation`)."""
    s = settings
    if duration <= 0:
        raise InputError("duration", duration, "> 0 s")
    dx = P.dx
    h = s.h_factor * dx
    kind = K.WENDLAND if s.kernel == "wendland" else K.CUBIC
    c0 = s.c0 if s.c0 > 0 else auto_c0(depth, 0.0, s.g)
    if not c0 > 0:
        raise InputError("settings.c0", c0, "> 0 m/s (give c0 when there is no gravity)")
    B = s.rho0 * c0 * c0 / s.gamma
    if P.p0 is not None:
        P.init_density(s.rho0, B, s.gamma)
    dt = s.dt if s.dt > 0 else s.cfl * h / c0
    if s.g > 0:
        dt = min(dt, 0.25 * math.sqrt(h / s.g))  # force criterion
    cell = 2.0 * h
    x0 = float(P.x.min() - cell)
    z0 = float(P.z.min() - cell)
    x1 = float(P.x.max() + cell)
    z1 = float(P.z.max() + 40 * cell)
    nx = int((x1 - x0) / cell) + 1
    nz = int((z1 - z0) / cell) + 1
    n_steps = int(math.ceil(duration / dt))
    probe_x = np.asarray([] if probe_x is None else probe_x, float)
    n_out = n_steps // s.block_steps + 2
    times = np.zeros(n_out)
    probes = np.zeros((n_out, probe_x.size))
    flags: list[str] = []
    max_var = 0.0
    t = 0.0
    k_out = 0

    p_min = s.p_min_factor * B

    # initial sort for locality, then the accelerations at t = 0 (advance() expects them on entry)
    order, _, _, _ = K.build_cells(P.x, P.z, x0, z0, cell, nx, nz)
    P.reorder(order)
    ax = np.zeros(P.n)
    az = np.zeros(P.n)
    drho = np.zeros(P.n)
    fluid = ~P.is_wall
    c_order = np.empty(P.n, np.int64)
    c_start = np.empty(nx * nz, np.int64)
    c_end = np.empty(nx * nz, np.int64)
    c_cid = np.empty(P.n, np.int64)
    c_count = np.empty(nx * nz, np.int64)
    nnb = np.empty(P.n, np.int64)
    cap = int(1.5 * math.pi * (2.0 * h / dx) ** 2) + 16  # ~1.5 x the neighbours of a regular lattice
    nbr = np.empty((P.n, cap), np.int64)
    nbr = K.neighbours(P.x, P.z, x0, z0, cell, nx, nz, h, c_order, c_start, c_end, c_cid, c_count, nbr, nnb)
    if s.scheme == "paper":
        K.summation_density(P.x, P.z, P.m, P.is_wall, nbr, nnb, h, kind, P.rho)
    ag0, av0 = excitation(0.0)
    bx, bz = -ag0, -s.g - av0
    K.eos(P.rho, s.rho0, B, s.gamma, P.p, P.is_wall, p_min)
    K.wall_pressure(P.x, P.z, P.rho, P.p, P.is_wall, nbr, nnb, h, kind, bx, bz, s.rho0, B, s.gamma)
    K.accelerations(P.x, P.z, P.u, P.w, P.rho, P.p, P.m, P.is_wall, nbr, nnb, h, kind, c0, s.alpha, s.alpha_w, bx, bz, ax, az)
    ke_max, e_start = _energies(P, s.g)
    t_wall = time.perf_counter()
    step = 0
    while step < n_steps:
        nb = min(s.block_steps, n_steps - step)
        t, nbr = K.advance(
            P.x, P.z, P.u, P.w, P.rho, P.p, P.m, P.is_wall, ax, az, drho, t, dt, nb,
            excitation.ag, excitation.av, excitation.dt, s.g, x0, z0, cell, nx, nz, h, kind, c0, s.rho0, B, s.gamma,
            s.alpha, s.alpha_w, s.delta, p_min, s.scheme == "paper", c_order, c_start, c_end, c_cid, c_count, nbr, nnb,
        )  # fmt: skip
        step += nb
        # --- checks
        rf = P.rho[fluid]
        if not (np.all(np.isfinite(rf)) and np.all(np.isfinite(P.x)) and np.all(np.isfinite(P.z))):
            raise SolverError(f"SPH blow-up at t = {t:.4g} s: NaN/inf in the particle state; reduce the time step (cfl) or raise the speed of sound")
        # compression is what the speed of sound must keep small; splashing free-surface particles
        # expand (their pressure is clipped at p_min), so expansion is checked with a looser bound
        var = float(rf.max() / s.rho0 - 1.0)
        if rf.min() / s.rho0 - 1.0 < -0.3:
            raise SolverError(
                f"SPH blow-up at t = {t:.4g} s: density fell by {100 * (1 - rf.min() / s.rho0):.0f} %; reduce the time step"
            )
        max_var = max(max_var, var)
        if var > s.max_density_variation:
            raise SolverError(
                f"SPH blow-up at t = {t:.4g} s: density varies by {100 * var:.1f} % (> {100 * s.max_density_variation:g} %, compression); "
                f"raise the speed of sound (c0 = {c0:.3g} m/s) or reduce the time step"
            )
        if P.x.min() < x0 or P.x.max() > x1 or P.z.min() < z0:
            raise SolverError(f"SPH blow-up at t = {t:.4g} s: particles left the domain (through a wall); reduce the time step or check the wall layers")
        ke, em = _energies(P, s.g)  # mechanical energy (no compression part)
        ke_max = max(ke_max, ke)
        ag, av = excitation(t)
        # a rise of the centre of mass by 2 % of the depth without forcing is not physics
        if ag == 0.0 and av == 0.0 and (em - e_start) > 0.02 * float(np.sum(P.m[fluid])) * s.g * depth + ke_max:
            raise SolverError(
                f"SPH blow-up at t = {t:.4g} s: mechanical energy grew by {em - e_start:.3g} J/m with no forcing; reduce the time step"
            )
        # re-sort for locality
        order, _, _, _ = K.build_cells(P.x, P.z, x0, z0, cell, nx, nz)
        P.reorder(order)
        ax, az, drho = ax[order], az[order], drho[order]
        fluid = ~P.is_wall
        if probe_x.size:
            probes[k_out] = K.column_height(P.x, P.z, P.rho, P.m, P.is_wall, probe_x, 1.0 * dx)
        times[k_out] = t
        k_out += 1
        if progress:
            progress(t, duration, step, time.perf_counter() - t_wall)
    wall = time.perf_counter() - t_wall
    e_end = _energies(P, s.g)[1]
    if max_var > 0.01:
        flags.append(f"maximum density variation {100 * max_var:.2f} % exceeds 1 %: raise the speed of sound for accuracy")
    return RunResult(times[:k_out], probes[:k_out], step, wall, max_var, dt, c0, P.n, flags, e_start, e_end)
