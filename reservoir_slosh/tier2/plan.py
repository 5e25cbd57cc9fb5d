"""The Tier 2 plan: everything the SPH run needs, resolved from the assessment config.

No more than the answer needs (``docs/tier2.md``):

* **spacing**: ``dx = min(h / n_h, f_min / n_f)`` with ``n_h = min_particles_per_depth``
  (8: docs/sph.md, the sloping-tank frequencies against resolution)
  and ``n_f = min_particles_over_freeboard`` (2) over the smaller freeboard ``f_min``, so
  that the crest is resolved, or ``min_particles_over_freeboard_overflow`` (6) when an
  overflow zone is built (the overflow volume converges with the particles over the
  freeboard, docs/tier2.md); never finer than ``h / max_particles_per_depth`` (30), with a
  warning when that cap leaves the freeboard under-resolved;
* **duration**: the (windowed) record plus a free-decay tail of two first-mode periods,
  enough to identify omega_1 from the wall elevations;
* **overflow zone**: a crest platform of ``reservoir.crest_width`` with a sink beyond it,
  only on a side where Tier 1's linear wave reaches half the freeboard (``auto``); on the
  other sides the bank stops at the crest, and water that still gets over it is caught at
  the crest line and reported;
* **stations**: the centre line, 10 % of the surface width in from each shore, and any
  the config adds;
* **settling**: 0.6 T_1 of damped motion without forcing before the record (damping
  2 omega_1, critical for the first mode), so the shaking starts from the particles'
  equilibrium and not from the lattice (``Simulation.settle``);
* **snapshots**: every ``T_1 / 8`` (for the probe recomputation, plots and animation).

Every resolved value is written to the run folder (``plan.json``) and shown before the
run; every one can be overridden in the config's ``tier2`` block.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from ..config import SCHEMA
from ..errors import InputError
from ..sph.scene import BED_TOLERANCE, crest_bed, modelled_bed
from ..sph.settings import from_block, settings_warnings
from ..sph.settings import time_step as sph_time_step

#: the cost model of a Tier 2 run (:func:`run_cost_s`), from benchmarks/tier2_tameike.py (docs/tier2.md holds the numbers):
EXPECTED_PPS = 2.5e6  # particle-steps/s of the SPH loop on one thread of the 2-core machine (more with two, idle)
PACKING_STEPS = 600  # particle packing and neighbour set-up cost about this many steps
STARTUP_S = 0.5  # loading the compiled engine from numba's cache [s] (the first run on a machine compiles it first: docs/sph.md)
WALL_FACTOR = 1.5  # all particles / fluid particles (the walls add about half again on the example configs)
MIN_PARTICLES_PER_DEPTH = 4  # coarser than this the water column is not resolved at all
TAIL_PERIODS = 2.0  # default free-decay tail after the record [first-mode periods]
SETTLE_PERIODS = 0.6  # default damped settling before the record [first-mode periods]


@dataclass
class Plan:
    spacing_m: float
    particles_per_depth: float
    particles_over_freeboard: float
    spacing_rule: str
    record_duration_s: float
    tail_s: float
    settle_s: float
    duration_s: float
    omega_1_rad_s: float
    period_1_s: float
    crest_m: tuple  # (left, right) above still water
    crest_width_m: float
    overflow_zone: tuple  # (left, right) booleans: crest platform built
    sinks_x_m: tuple  # (left, right): fluid beyond these has overflowed
    lid_height_m: float | None
    stations_x_m: list
    snapshot_interval_s: float
    checkpoint_interval_s: float
    settings: dict
    c0_m_s: float
    dt_s: float
    fluid_particles_estimate: int
    steps_estimate: int
    wall_time_estimate_s: float
    pond_length_m: float | None
    warnings: list = field(default_factory=list)
    memory_estimate_gb: float = 0.0
    disk_estimate_gb: float = 0.0
    bed_points: int = 0  # points of the section's bed (a surveyed profile's)
    bed_points_modelled: int = 0  # the points the SPH bed keeps (sph.scene.modelled_bed)
    bed_tolerance_m: float = 0.0  # the largest distance of a dropped point from the modelled bed [m]

    @property
    def platform_m(self) -> tuple[float, float]:
        """The crest platforms' widths (left, right) [m]: ``crest_width_m`` where an overflow zone is built, else 0."""
        return tuple(float(self.crest_width_m) if z else 0.0 for z in self.overflow_zone)

    def cost(self):
        """The run's :class:`~reservoir_slosh.limits.CostEstimate` (what the cost guard compares)."""
        from ..limits import CostEstimate

        return CostEstimate("the Tier 2 SPH run", f"about {WALL_FACTOR * self.fluid_particles_estimate:,.0f} particles (fluid and wall) over {self.steps_estimate:,} steps",
                            self.memory_estimate_gb, self.wall_time_estimate_s, self.disk_estimate_gb)  # fmt: skip

    def to_dict(self) -> dict:
        return asdict(self)

    @staticmethod
    def from_dict(d: dict) -> "Plan":
        d = dict(d)
        for k in ("crest_m", "overflow_zone", "sinks_x_m"):
            d[k] = tuple(d[k])
        return Plan(**d)


def spacing(depth: float, freeboard_min: float, t2: dict, overflow: bool = False) -> tuple[float, str, list]:
    """Particle spacing [m] by the documented rule; returns (dx, rule, warnings). ``overflow``: an
    overflow zone is built, and the freeboard takes ``min_particles_over_freeboard_overflow``."""
    warnings = []
    if t2.get("spacing_m"):
        return float(t2["spacing_m"]), "given (tier2.spacing_m)", warnings
    if t2.get("particles_per_depth"):
        return depth / float(t2["particles_per_depth"]), "given (tier2.particles_per_depth)", warnings
    n_h, n_f, n_max = t2["min_particles_per_depth"], t2["min_particles_over_freeboard"], t2["max_particles_per_depth"]
    if overflow:
        n_f = max(n_f, t2["min_particles_over_freeboard_overflow"])
    dx = depth / n_h
    rule = f"h / {n_h:g}"
    if n_f > 0 and freeboard_min > 0 and freeboard_min / n_f < dx:
        dx = freeboard_min / n_f
        rule = f"freeboard / {n_f:g}"
    if dx < depth / n_max:
        dx = depth / n_max
        rule = f"h / {n_max:g} (cap)"
        if freeboard_min > 0:
            warnings.append(
                f"the freeboard ({freeboard_min:.3g} m) is resolved by only {freeboard_min / dx:.1f} particles "
                f"(cap tier2.max_particles_per_depth = {n_max:g}); overflow volumes are coarse"
            )
    return dx, rule, warnings


def time_step(dx, c0, cfl: float, h_factor: float, g: float = 9.81, viscosity: float = 0.0):
    """The engine's time step [s] for spacing ``dx`` (:func:`reservoir_slosh.sph.settings.time_step`
    with ``h = h_factor dx``: the acoustic, body-force and viscous limits); works on arrays."""
    return sph_time_step(h_factor * np.asarray(dx, float), c0, cfl, g, viscosity)


def with_defaults(tier2: dict | None) -> dict:
    """A ``tier2`` block's fields (those given, not None) over the schema's defaults."""
    return {k: f.default for k, f in SCHEMA["tier2"].sub.items()} | {k: v for k, v in (tier2 or {}).items() if v is not None}


def refines(tier2: dict) -> bool:
    """True if a (complete) ``tier2`` block lets the verdict choose the resolution: ``resolution:
    auto`` with neither ``particles_per_depth`` nor ``spacing_m`` fixing it (``resolution.py``)."""
    return tier2["resolution"] == "auto" and not tier2.get("particles_per_depth") and not tier2.get("spacing_m")


def cost_estimate_s(depth, freeboard, surface_width, period_s, record_s=60.0, g: float = 9.81, wave_height=None, tier2: dict | None = None):
    """Estimated wall time [s] of a Tier 2 run with the default plan rules, for screening many
    ponds at once (arrays): the spacing rule of :func:`spacing` with the ``tier2`` block's
    defaults (``min(h / 8, f / 2)`` but not under ``h / 30``); fluid particles ``W h / dx^2``
    (the surface width times the depth: an upper bound on the wet area) and ``WALL_FACTOR``
    times that in all; ``c0`` by :func:`sound_speed`; the default CFL and ``h_factor``;
    ``SETTLE_PERIODS`` T_1 of settling + the record + ``TAIL_PERIODS`` T_1; the cost model of
    :func:`run_cost_s` with the watertight wall's (:func:`wall_constraint_particles`). ``wave_height`` [m] (Tier 1's): the
    default ``resolution: auto`` (``resolution.py``) runs the first resolution without the overflow zone's finer freeboard
    rule and refines where the answer is near a threshold or water crosses the crest; the expected cost adds the refinements
    of :func:`refinement_factor` by Tier 1's height over the freeboard. ``tier2``: fields
    of the ``tier2`` block that replace the defaults (a screen's ``--tier2-config``): ``spacing_m`` or ``particles_per_depth``
    fix the spacing, ``c0``, ``cfl``, ``h_factor``, ``viscosity`` (its step limit), ``settle_s``, ``tail_s`` and the spacing rule's fields
    apply, ``resolution: fixed`` (or a fixed spacing) adds no refinement."""
    t2 = with_defaults(tier2)
    h = np.asarray(depth, float)
    f = np.maximum(np.asarray(freeboard, float), 0.0)
    n_f = np.full(np.shape(f), float(t2["min_particles_over_freeboard"]))
    if t2["resolution"] != "auto" and wave_height is not None and t2["overflow_zone"] != "none":
        # one fixed run: where the overflow zone is built (Tier 1 reaches half the freeboard) its freeboard rule holds
        zone = (np.asarray(wave_height, float) >= 0.5 * f) | (t2["overflow_zone"] == "both")
        n_f = np.where(zone, np.maximum(n_f, float(t2["min_particles_over_freeboard_overflow"])), n_f)
    by_freeboard = np.where((f > 0) & (n_f > 0), f / np.maximum(n_f, 1e-300), np.inf)
    dx = np.maximum(np.minimum(h / t2["min_particles_per_depth"], by_freeboard), h / t2["max_particles_per_depth"])
    if t2.get("spacing_m"):
        dx = np.full(np.shape(h), float(t2["spacing_m"]))
    elif t2.get("particles_per_depth"):
        dx = h / float(t2["particles_per_depth"])
    c0 = np.full(np.shape(h), float(t2["c0"])) if t2.get("c0") else sound_speed(h, f, g)
    T = np.asarray(period_s, float)
    settle = SETTLE_PERIODS * T if t2.get("settle_s") is None else float(t2["settle_s"])  # as make_plan takes them
    tail = TAIL_PERIODS * T if t2.get("tail_s") is None else float(t2["tail_s"])
    steps = (np.asarray(record_s, float) + settle + tail) / time_step(dx, c0, t2["cfl"], t2["h_factor"], g, float(t2.get("viscosity") or 0.0))
    W = np.asarray(surface_width, float)
    bed = W + 2.0 * (h + f)  # the bed to the crests, at most (banks steeper than 1:1 are shorter)
    first = run_cost_s(WALL_FACTOR * W * h / dx**2 + wall_constraint_particles(bed, 3, dx, t2["h_factor"], t2["wall_gap"]), steps)
    if wave_height is None or not refines(t2):
        return first
    with np.errstate(divide="ignore", invalid="ignore"):  # no freeboard: water over the crest (an infinite ratio)
        ratio = np.where(f > 0, np.asarray(wave_height, float) / np.where(f > 0, f, 1.0), np.inf)
    return first * refinement_factor(ratio, h / dx, t2)


#: expected refinements of ``resolution: auto`` by Tier 1's height over the freeboard: none below
#: half the freeboard (the verdict is clear), one from there to the crest (a run-up near a
#: threshold: docs/tier2.md's matrix, M02-M06), 1.5 from the crest up, where water is expected over
#: it: the overflow volume refines until it converges, whatever the verdict (two refinements in 7
#: of 14 such runs measured: the matrix's M07-M12 and a screen's suite records, docs/screening.md)
EXPECTED_REFINEMENTS = ((1.0, 1.5), (0.5, 1.0))  # (from this ratio up, expected refinements), highest first


def refinement_ladder(first_ppd: float, t2: dict) -> list[tuple[float, float]]:
    """The refinements ``resolution: auto`` may add after a first run at ``first_ppd`` particles
    per depth: ``(particles per depth, cost over the first run's)`` of each, growing by
    ``refine_factor`` up to ``max_particles_per_depth``, at most ``max_refinements``."""
    r, cap = float(t2["refine_factor"]), float(t2["max_particles_per_depth"])
    ladder, ppd = [], float(first_ppd)
    for _ in range(int(t2["max_refinements"])):
        if ppd >= cap:
            break
        ppd = min(ppd * r, cap)
        ladder.append((ppd, (ppd / first_ppd) ** 3))
    return ladder


def refinement_factor(ratio, first_ppd, t2: dict):
    """The expected cost of ``resolution: auto`` over its first run's (arrays): the
    :func:`refinement_ladder` after the first run, each rung counted by :data:`EXPECTED_REFINEMENTS`
    (``ratio``: Tier 1's height / freeboard; a fractional count weighs the last rung)."""
    ratio, ppd0 = np.broadcast_arrays(np.asarray(ratio, float), np.asarray(first_ppd, float))
    expected = np.select([ratio >= lo for lo, _ in EXPECTED_REFINEMENTS], [n for _, n in EXPECTED_REFINEMENTS], 0.0)
    factor = np.ones(ratio.shape)
    for i in np.ndindex(ratio.shape):
        for k, (_, cost) in enumerate(refinement_ladder(ppd0[i], t2)):
            factor[i] += min(max(expected[i] - k, 0.0), 1.0) * cost  # the expected count of the (k+1)-th refinement
    return factor


#: memory of an SPH run: the engine's arrays, cell lists and neighbour work space per particle (fluid
#: and walls) and the process it runs in (numba's runtime, the compiled engine), from the peak resident
#: set of scenes of 7,000 to 416,000 particles (docs/tier2.md)
SPH_BYTES_PER_PARTICLE = 1000.0
SPH_BASE_GB = 0.3
SNAPSHOT_BYTES_PER_PARTICLE = 33.0  # x, z, u, w, rho, p as float32, m as float64, is_wall (before compression)


def step_count(seconds: float, dt: float, field: str, what: str) -> int:
    """The steps of ``seconds`` of simulated time at ``dt`` [s]; a count of :data:`MAX_STEPS` or more
    (or one that is not finite) is an :class:`InputError` on ``field`` (``what``: the run's parts),
    refused outright before it overflows an integer: no cost guard would let it run."""
    n = seconds / dt
    if not (math.isfinite(n) and n < MAX_STEPS):
        raise InputError(field, f"{seconds:.3g} s of simulated time ({what}) at a time step of {dt:.3g} s", f"a run of fewer than {MAX_STEPS:.0e} steps")
    return int(math.ceil(n))


def sph_cost(particles: float, steps: float, snapshots: float = 0.0, work: str = "the SPH run"):
    """The :class:`~reservoir_slosh.limits.CostEstimate` of an SPH run of ``particles`` (fluid and
    walls) over ``steps`` steps writing ``snapshots`` snapshots: :func:`run_cost_s` and the memory and
    disk models above."""
    from ..limits import CostEstimate

    return CostEstimate(
        work, f"about {particles:,.0f} particles over {steps:,.0f} steps", SPH_BASE_GB + SPH_BYTES_PER_PARTICLE * particles / 1e9,
        float(run_cost_s(particles, steps)), SNAPSHOT_BYTES_PER_PARTICLE * particles * snapshots / 1e9,
    )  # fmt: skip


#: the watertight wall's cost (kernels._bed_distance through kernels.bed_index): each step, every fluid
#: particle within its reach of the bed tests the segments its cell lists, each test this fraction of
#: a particle-step (5.4 ns against 313 ns, benchmarks/sph_throughput.py --bowl with the bed unsimplified)
WALL_SEGMENT_COST = 0.017


def wall_constraint_particles(bed_length_m, segments, dx, h_factor: float = 2.0, wall_gap: float = 0.25):
    """The watertight wall's cost as extra particles of the cost model (arrays work): the fluid
    within its reach ``(wall_gap + 1.1 h_factor) dx`` of a bed of ``bed_length_m`` [m] in
    ``segments`` segments, times the segments a query tests (``1 + 3 reach / segment length``:
    the segments within 1.5 cell diagonals), times :data:`WALL_SEGMENT_COST`."""
    dx = np.asarray(dx, float)
    reach = (wall_gap + 1.1 * h_factor) * dx
    seg_len = np.asarray(bed_length_m, float) / np.maximum(np.asarray(segments, float), 1.0)
    near = np.asarray(bed_length_m, float) / dx * reach / dx
    return WALL_SEGMENT_COST * near * (1.0 + 3.0 * reach / seg_len)


def run_cost_s(particles, steps):
    """Estimated wall time [s] of a Tier 2 run of ``particles`` (fluid and walls) over ``steps``
    steps, settling included: start-up, packing and the SPH loop at ``EXPECTED_PPS`` (arrays work)."""
    return STARTUP_S + (np.asarray(steps, float) + PACKING_STEPS) * np.asarray(particles, float) / EXPECTED_PPS


MAX_STEPS = 1e15  # a plan of more steps is refused outright (a million years at the engine's speed; the cost guard never sees it)
HYDROSTATIC_COMPRESSION = 0.008  # target hydrostatic density variation g h / c0^2 (the 1 % flag stays clear)


def sound_speed(depth: float, freeboard: float, g: float = 9.81) -> float:
    """Speed of sound for a sloshing run [m/s]: 10 x the fastest expected flow, a run-up tongue or
    bore of the freeboard height (``2 sqrt(g f)``), and at least ``sqrt(g h / 0.008)`` so the
    hydrostatic compression ``g h / c0^2`` stays at 0.8 %. (The engine's generic default,
    ``10 sqrt(2 g h)``, is the dam-break speed: 27 % more steps than sloshing needs.) Works on arrays."""
    return np.maximum(10.0 * 2.0 * np.sqrt(g * np.maximum(freeboard, 0.0)), np.sqrt(g * np.asarray(depth, float) / HYDROSTATIC_COMPRESSION))


def make_plan(cfg: dict, tier1, record_duration_s: float) -> Plan:
    """Resolve the Tier 2 run from the validated config and its Tier 1 result
    (:class:`~reservoir_slosh.tier1.results.Tier1Result`: the section, the modes, the heights)."""
    section = tier1.section
    t2 = cfg["tier2"]
    res = cfg["reservoir"]
    g = cfg["analysis"]["g"]
    h = section.depth
    fb = (section.freeboard_left, section.freeboard_right)
    heights = (tier1.heights.left_m, tier1.heights.right_m)
    oz = t2["overflow_zone"]
    zone = tuple(oz == "both" or (oz == "auto" and hh >= 0.5 * f) for hh, f in zip(heights, fb))
    # auto: the first run resolves the freeboard coarsely; the verdict decides on finer runs (resolution.py)
    dx, rule, warnings = spacing(h, min(fb), t2, overflow=any(zone) and t2["resolution"] == "fixed")
    if dx > h / MIN_PARTICLES_PER_DEPTH * (1 + 1e-12):
        raise InputError("tier2.spacing_m", dx, f"<= {h / MIN_PARTICLES_PER_DEPTH:g} m (at least {MIN_PARTICLES_PER_DEPTH} particles over the depth {h:g} m)")
    w1 = tier1.modal.omega_rad_s[0]
    T1 = 2 * math.pi / w1
    tail = TAIL_PERIODS * T1 if t2["tail_s"] is None else float(t2["tail_s"])
    duration = record_duration_s + tail
    settle = SETTLE_PERIODS * T1 if t2.get("settle_s") is None else float(t2["settle_s"])
    # crest height: at least 2 spacings above still water so the walls contain the fluid
    crest = tuple(max(f, 2 * dx) for f in fb)
    if min(fb) < 2 * dx:
        warnings.append(f"freeboard {min(fb):.3g} m is under 2 particle spacings ({2 * dx:.3g} m): the SPH crest is raised to {2 * dx:.3g} m; "
                        "refine tier2.particles_per_depth for overflow volumes")  # fmt: skip
    cw = float(res.get("crest_width") or 3.0)
    platform = tuple(cw if z else 0.0 for z in zone)
    bed = crest_bed(section, crest, platform)
    sinks = (float(bed[0, 0]), float(bed[-1, 0]))
    n_bed, n_kept, bed_dev = modelled_bed(section, dx)
    modelled = crest_bed(section, crest, platform, BED_TOLERANCE * dx)
    bed_length = float(np.hypot(*np.diff(modelled, axis=0).T).sum())
    W = section.surface_width
    xc = 0.5 * (section.x_left + section.x_right)
    stations = [section.x_left + 0.1 * W, xc, section.x_right - 0.1 * W]
    for x in t2["stations_x_m"] or []:
        x = float(x)
        if not section.x_left < x < section.x_right:
            raise InputError("tier2.stations_x_m", x, f"inside the free surface ({section.x_left:g} to {section.x_right:g} m)")
        stations.append(x)
    snap = t2["snapshot_interval_s"] or max(0.02, T1 / 8)
    c0 = t2["c0"] or float(sound_speed(h, max(fb), g))
    st = from_block(t2, c0)
    settings = st.to_block()
    dt = float(time_step(dx, c0, st.cfl, st.h_factor, g, st.viscosity))
    n_fluid = max(1, round(section.area / dx**2))  # the packed particles fill the wet area (sph.scene.build_particles)
    steps = step_count(duration + settle, dt, "tier2", "settling, record and tail")
    wall = float(wall_constraint_particles(bed_length, len(modelled) - 1, dx, st.h_factor, st.wall_gap))
    cost = sph_cost(WALL_FACTOR * n_fluid + wall, steps, (duration + settle) / snap + 1.0, "the Tier 2 SPH run")
    lid = res.get("lid_height")
    warnings += settings_warnings(st, h)
    return Plan(
        spacing_m=dx, particles_per_depth=h / dx, particles_over_freeboard=min(fb) / dx, spacing_rule=rule,
        record_duration_s=record_duration_s, tail_s=tail, settle_s=settle, duration_s=duration, omega_1_rad_s=w1, period_1_s=T1,
        crest_m=crest, crest_width_m=cw, overflow_zone=zone, sinks_x_m=sinks, lid_height_m=lid, stations_x_m=stations,
        snapshot_interval_s=snap, checkpoint_interval_s=t2["checkpoint_interval_s"], settings=settings, c0_m_s=c0, dt_s=dt,
        fluid_particles_estimate=n_fluid, steps_estimate=steps, wall_time_estimate_s=cost.time_s, pond_length_m=res.get("length"),
        warnings=warnings, memory_estimate_gb=cost.memory_gb, disk_estimate_gb=cost.disk_gb, bed_points=n_bed, bed_points_modelled=n_kept,
        bed_tolerance_m=bed_dev,
    )  # fmt: skip


def solver_settings(plan: Plan):
    """The :class:`~reservoir_slosh.sph.settings.Settings` of a plan."""
    return from_block(plan.settings, plan.c0_m_s)
