"""An SPH scene (``reservoir-slosh simulate SCENE``): a section shaken by free decay from a mode
shape, harmonic table motion or a record, with the first mode identified against the exact one
(``docs/sph.md``)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import SolverError
from ..limits import Limits, enforce
from ..motion.synthetic import HARMONIC_TABLE_DT_S
from ..rom.modes import natural_modes
from ..sph.identify import first_mode
from ..sph.scene import BED_TOLERANCE, build_particles, crest_bed, impose_surface
from ..sph.settings import auto_c0, from_block, settings_warnings
from .plan import WALL_FACTOR, sph_cost, step_count, time_step, wall_constraint_particles
from .results import SceneResult

#: free decay after the forcing, in first-mode periods (``excitation.tail_s``)
TAIL_PERIODS = 6.0
#: free decay from a mode shape: periods of that mode (``excitation.duration_s``)
FREE_DECAY_PERIODS = 8.0
#: the two wall stations, this fraction of the surface width in from each shore
STATION_INSET = 0.1


def excitation_duration(scene: dict, modal, record=None) -> float:
    """The run duration of a scene [s]: forcing and free decay (as :func:`excitation_of`), numba-free."""
    ex = scene["excitation"]
    T1 = 2 * math.pi / modal.omega_rad_s[0]
    tail = TAIL_PERIODS * T1 if ex["tail_s"] is None else ex["tail_s"]
    if ex["type"] == "free_decay":
        return ex["duration_s"] or FREE_DECAY_PERIODS * 2 * math.pi / modal.modes[ex["mode"] - 1].omega_rad_s
    if ex["type"] == "harmonic":
        return ex["duration_s"] + tail
    return record.duration + tail


def excitation_of(scene: dict, modal, record=None):
    """(initial surface eta0(x) or None, the solver excitation, forcing duration [s], run duration [s])."""
    from ..sph import solver  # numba

    ex = scene["excitation"]
    duration = excitation_duration(scene, modal, record)
    if ex["type"] == "free_decay":
        m = modal.modes[ex["mode"] - 1]
        A = ex["amplitude_m"]
        return (lambda x: A * np.interp(x, m.surface_x_m, m.surface_shape)), solver.Excitation.none(), 0.0, duration
    if ex["type"] == "harmonic":
        return None, solver.Excitation.harmonic(ex["amplitude_m"], ex["period_s"], ex["duration_s"], HARMONIC_TABLE_DT_S), ex["duration_s"], duration
    return None, solver.Excitation.from_record(record), record.duration, duration


def scene_cost(section, dx: float, settings, duration_s: float):
    """The :class:`~reservoir_slosh.limits.CostEstimate` of a scene: its particles (fluid and walls,
    ``plan.WALL_FACTOR``) over its steps at the engine's time step (no snapshots)."""
    c0 = settings.c0 if settings.c0 > 0 else auto_c0(section.depth, 0.0, settings.g)
    steps = step_count(duration_s, float(time_step(dx, c0, settings.cfl, settings.h_factor, settings.g, settings.viscosity)), "scene", "the scene's run")
    crest = tuple(f if f == f else 0.0 for f in (section.freeboard_left, section.freeboard_right))  # NaN: no crest given
    bed = crest_bed(section, crest, tolerance=BED_TOLERANCE * dx)
    wall = float(wall_constraint_particles(float(np.hypot(*np.diff(bed, axis=0).T).sum()), len(bed) - 1, dx, settings.h_factor, settings.wall_gap))
    return sph_cost(WALL_FACTOR * section.area / dx**2 + wall, steps, 0.0, "the SPH scene")


def run_scene(section, scene: dict, record=None, progress=None) -> SceneResult:
    """Run a validated scene on ``section`` (``record``: the processed record of a ``record`` excitation)."""
    from ..sph import kernels as K  # numba
    from ..sph import solver  # numba

    h = section.depth
    res = scene["resolution"]
    dx = res["spacing_m"] or h / res["particles_per_depth"]
    limits = Limits.from_block(scene.get("limits"))
    modal = natural_modes(section, "exact", max(3, scene["excitation"]["mode"]), limits=limits)
    w1 = modal.omega_rad_s[0]
    settings = from_block(dict(scene["settings"], scheme=scene["scheme"]))
    enforce(scene_cost(section, dx, settings, excitation_duration(scene, modal, record)), limits, "tier2")  # before the excitation's table is built
    eta0, excitation, forcing, duration = excitation_of(scene, modal, record)
    crest = max(max(section.freeboard_left, section.freeboard_right), 2 * dx)
    pack = bool(res.get("pack"))
    # elevation = column height minus the still-water column of the same particle arrangement (removes
    # the bias of the lattice along sloping banks): built, and packed, once
    still = build_particles(section, dx, crest=crest, packed=pack)
    P = still if eta0 is None else impose_surface(still, eta0)
    W = section.surface_width
    xs = np.array([section.x_left + STATION_INSET * W, section.x_right - STATION_INSET * W])
    col0 = K.column_height(still.x, still.z, np.full(still.n, 1000.0), 1000.0 * still.vol, still.is_wall, xs, 2.0 * dx)
    pre = settings_warnings(settings, h)
    try:
        r = solver.run(P, settings, excitation, duration, probe_x=xs, depth=h, progress=progress)
    except SolverError as e:
        raise SolverError(str(e) + "".join(f"\nnote: {w}" for w in pre)) from None
    eta = r.probes - col0[None, :]
    fm = first_mode(r.time_s, eta[:, 0], eta[:, 1], w1, t_start=forcing)
    hint = "" if fm.identified or pack else "; on sloping banks, resolution.pack: true removes the lattice's still-water drift"
    flags = pre + r.flags + ([] if fm.identified else [f"omega_1 not identified: {fm.reason}{hint}"])
    resolved = {
        "spacing_m": dx, "particles_per_depth": h / dx, "h_factor": settings.h_factor, "c0_m_s": r.c0, "dt_s": r.dt, "duration_s": duration,
        "forcing_s": forcing, "packed": pack, "scheme": settings.scheme, "kernel": settings.kernel, "alpha": settings.alpha, "alpha_w": settings.alpha_w,
        "delta": settings.delta, "cfl": settings.cfl,
    }  # fmt: skip
    return SceneResult(
        scene.get("name", ""), section, resolved, w1, fm, r.particles, int((~P.is_wall).sum()), r.steps, r.wall_time_s, r.max_density_variation,
        r.energy_end_j_per_m - r.energy_start_j_per_m, tuple(flags), (float(xs[0]), float(xs[1])), r.time_s, eta, wall=r.wall,
    )  # fmt: skip
