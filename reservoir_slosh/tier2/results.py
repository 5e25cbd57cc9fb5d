"""The Tier 2 result: one typed object with its live parts as fields, and its JSON form
(``tier2.json``, every key listed in ``docs/tier2.md``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..geometry import Section
from ..provenance import Provenance
from ..rom.response import ModalTimeHistory
from ..sph.identify import FirstMode
from .discrepancy import Discrepancy
from .model_choice import ModelChoice
from .plan import Plan
from .uncertainty import Uncertainty


@dataclass(frozen=True)
class Timing:
    """Where the wall time of a Tier 2 run went [s], and what the plan estimated."""

    estimate_s: float  # the plan's estimate of the whole run (compile, packing, settling, SPH loop)
    build_s: float  # particles, packing and the first compile or cache load
    settle_s: float  # damped settling
    run_s: float  # the SPH time loop with its probes, snapshots and checkpoints
    total_s: float  # all of the above
    first_step_after_start_s: float | None = None  # from the process's start to the engine's first step (None: unknown)
    threads: dict | None = None  # what the thread policy did (sph.threads)

    def to_json(self) -> dict:
        return {"estimate_s": self.estimate_s, "build_s": self.build_s, "settle_s": self.settle_s, "run_s": self.run_s, "total_s": self.total_s,
                "measured_over_estimate": self.total_s / self.estimate_s if self.estimate_s > 0 else None,
                "first_step_after_start_s": self.first_step_after_start_s, "threads": self.threads}  # fmt: skip


def tier1_brief(t1) -> dict:
    """The Tier 1 answer a Tier 2 summary repeats: verdict, wave heights [m], utilisation."""
    return {"verdict": t1.verdict, "wave_height_m": {"left": t1.heights.left_m, "right": t1.heights.right_m, "max": t1.heights.max_m},
            "utilisation": t1.check.utilisation}  # fmt: skip


def summary_head(r) -> dict:
    """The first keys of a Tier 2 ``tier2.json``, the same for every model's result ``r``."""
    return {"name": r.name, "tier": 2, "model": r.model, "status": r.status, "verdict": r.verdict, "run_folder": r.folder,
            "section": r.section.describe(), "runup_max_m": dict(r.runup_max_m)}  # fmt: skip


@dataclass(frozen=True)
class Tier2Result:
    """A Tier 2 assessment (``docs/tier2.md``). ``tier1``, ``plan``, ``section``, ``rows`` (the
    probe table, columns as ``probes.csv``) and ``linear`` (Tier 1's modal history over the same
    duration) are the live parts the renderers use."""

    name: str
    tier1: object  # Tier1Result
    plan: Plan
    section: Section
    rows: np.ndarray
    linear: ModalTimeHistory
    verdict: str
    runup_max_m: dict  # {"left", "right"} [m] above still water
    utilisation: float  # run-up / freeboard, the larger side
    exceedance_events: tuple[dict, ...]
    overflow_m3_per_m_by_side: dict  # {"left", "right"} [m^3 per metre of embankment]
    mass_balance: dict
    first_mode: FirstMode
    particles: int
    fluid_particles: int
    steps: int
    settle_steps: int
    wall_time_s: float  # the SPH time loop
    max_density_variation: float
    discrepancy: Discrepancy
    warnings: tuple[str, ...]
    timing: Timing
    provenance: Provenance | None = None
    status: str = "complete"
    wall: dict | None = None  # the no-penetration wall (sph.solver.Simulation.wall_report)
    peaks: dict | None = None  # per side, the run-up peak of this run (tier2.uncertainty.BankPeak)
    uncertainty: Uncertainty | None = None  # the answer's numerical uncertainty over its resolutions
    folder: str = "."  # the run folder of this result, relative to the answer's (tier2.resolution)
    max_density_variation_time_s: float | None = None  # when the largest density variation occurred [s of simulated time]
    shallow_water: object | None = None  # the shallow-water model's answer beside SPH (swe.hybrid.ShallowWaterResult; tier2.model: both)
    model_choice: ModelChoice | None = None  # which model gives the verdict and why (tier2.model_choice)
    model: str = "sph"  # the model of this result's verdict

    @property
    def freeboard_m(self) -> dict:
        return self.section.freeboard_m

    @property
    def overflow_m3_per_m(self) -> float:
        return float(sum(self.overflow_m3_per_m_by_side.values()))

    @property
    def overflow_m3(self) -> float | None:
        L = self.plan.pond_length_m
        return self.overflow_m3_per_m * L if L else None

    def to_json(self) -> dict:
        t1 = self.tier1
        d = {
            **summary_head(self),
            "runup_uncertainty_m": None if self.uncertainty is None else self.uncertainty.uncertainty_m,
            "runup_peaks": None if self.peaks is None else {s: p.to_json() for s, p in self.peaks.items()},
            "freeboard_m": self.freeboard_m,
            "utilisation": self.utilisation,
            "exceedance_events": [dict(e) for e in self.exceedance_events],
            "overflow_volume_m3_per_m": self.overflow_m3_per_m,
            "overflow_volume_band_m3_per_m": None if self.uncertainty is None or self.uncertainty.overflow_band_m3_per_m is None
            else list(self.uncertainty.overflow_band_m3_per_m),
            "verdict_stable": None if self.uncertainty is None else self.uncertainty.verdict_stable,
            "uncertainty": None if self.uncertainty is None else self.uncertainty.to_json(),
            "overflow_volume_m3_per_m_by_side": dict(self.overflow_m3_per_m_by_side),
            "overflow_volume_m3": self.overflow_m3,
            "pond_length_m": self.plan.pond_length_m,
            "mass_balance": dict(self.mass_balance),
            "omega_identified_rad_s": self.first_mode.omega_rad_s,
            "damping_ratio_identified": self.first_mode.damping_ratio,
            "particles": self.particles,
            "fluid_particles": self.fluid_particles,
            "steps": self.steps,
            "settle_steps": self.settle_steps,
            "wall_time_s": self.wall_time_s,
            "max_density_variation": self.max_density_variation,
            "max_density_variation_time_s": self.max_density_variation_time_s,
            "wall_constraint": self.wall,
            "timing": self.timing.to_json(),
            "plan": self.plan.to_dict(),
            "tier1": tier1_brief(t1),
            "warnings": list(self.warnings),
            "tier_discrepancy": self.discrepancy.to_json(),
            "shallow_water": None if self.shallow_water is None else self.shallow_water.to_json(),
            "model_choice": None if self.model_choice is None else self.model_choice.to_json(),
        }
        if self.provenance is not None:
            d["provenance"] = self.provenance.to_json()
        return d


@dataclass(frozen=True)
class ShallowWaterTier2:
    """A Tier 2 assessment by the shallow-water answer alone (``tier2.model: swe``, or ``auto``
    where the validity rule and the verdict's clearance chose it: :mod:`.model_choice`): the
    answer (``swe``, a :class:`~reservoir_slosh.swe.hybrid.ShallowWaterResult`) with the verdict's
    quantities, the tier discrepancy against Tier 1 and the choice. ``linear`` is Tier 1's modal
    history over the same duration (the renderers' live part). Its JSON form is ``tier2.json``
    with the SPH result's keys where they have a meaning here (docs/swe.md)."""

    name: str
    tier1: object  # Tier1Result
    section: Section
    linear: ModalTimeHistory
    swe: object  # swe.hybrid.ShallowWaterResult
    model_choice: ModelChoice
    discrepancy: Discrepancy
    record_duration_s: float
    tail_s: float
    pond_length_m: float | None
    wall_time_s: float  # the whole answer: both grids and the linear histories
    warnings: tuple[str, ...] = ()
    provenance: Provenance | None = None
    status: str = "complete"
    model: str = "swe"
    folder: str = "."

    @property
    def verdict(self) -> str:
        return self.swe.verdict

    runup_max_m = property(lambda self: dict(self.swe.runup_max_m), doc="peak run-up per side [m above still water]")
    utilisation = property(lambda self: self.swe.utilisation, doc="run-up / freeboard, the larger side")
    overflow_m3_per_m_by_side = property(lambda self: dict(self.swe.overflow_m3_per_m_by_side), doc="the long waves' overflow per side [m^3/m]")
    overflow_m3_per_m = property(lambda self: self.swe.overflow_m3_per_m, doc="the long waves' overflow, both sides [m^3/m]")

    @property
    def freeboard_m(self) -> dict:
        return self.section.freeboard_m

    @property
    def overflow_m3(self) -> float | None:
        L = self.pond_length_m
        return self.overflow_m3_per_m * L if L else None

    def to_json(self) -> dict:
        t1, w = self.tier1, self.swe
        d = {
            **summary_head(self),
            "runup_uncertainty_m": w.uncertainty_m,
            "freeboard_m": self.freeboard_m,
            "utilisation": self.utilisation,
            "exceedance_event_count": w.exceedance_events,  # the events themselves are the SPH probes'; the answer counts them
            "overflow_volume_m3_per_m": self.overflow_m3_per_m,
            "overflow_volume_m3_per_m_by_side": self.overflow_m3_per_m_by_side,
            "overflow_volume_m3": self.overflow_m3,
            "pond_length_m": self.pond_length_m,
            "record_duration_s": self.record_duration_s,
            "tail_s": self.tail_s,
            "wall_time_s": self.wall_time_s,
            "timing": {"estimate_s": None, "total_s": self.wall_time_s},
            "tier1": tier1_brief(t1),
            "warnings": list(self.warnings),
            "tier_discrepancy": self.discrepancy.to_json(),
            "shallow_water": w.to_json(),
            "model_choice": self.model_choice.to_json(),
        }
        if self.provenance is not None:
            d["provenance"] = self.provenance.to_json()
        return d


@dataclass(frozen=True)
class SceneResult:
    """An SPH scene run (``reservoir-slosh simulate SCENE``): resolved settings, the identified
    first mode against the exact one, and the wall probes (``time_s``, ``eta_m`` of shape
    ``(n_t, 2)``, left and right station)."""

    name: str
    section: Section
    resolved: dict
    omega_exact_rad_s: float
    first_mode: FirstMode
    particles: int
    fluid_particles: int
    steps: int
    wall_time_s: float
    max_density_variation: float
    mechanical_energy_change_j_per_m: float
    flags: tuple[str, ...]
    probe_x_m: tuple[float, float]
    time_s: np.ndarray = field(repr=False, default=None)
    eta_m: np.ndarray = field(repr=False, default=None)
    wall: dict | None = None  # the no-penetration wall (sph.solver.Simulation.wall_report)

    def to_json(self) -> dict:
        w = self.first_mode.omega_rad_s
        return {
            "name": self.name,
            "section": self.section.describe(),
            "resolved": dict(self.resolved),
            "omega_exact_rad_s": self.omega_exact_rad_s,
            "omega_identified_rad_s": w,
            "damping_ratio_identified": self.first_mode.damping_ratio,
            "omega_error_pct": None if w is None else 100 * (w / self.omega_exact_rad_s - 1),
            "particles": self.particles,
            "fluid_particles": self.fluid_particles,
            "steps": self.steps,
            "wall_time_s": self.wall_time_s,
            "max_density_variation": self.max_density_variation,
            "mechanical_energy_change_j_per_m": self.mechanical_energy_change_j_per_m,
            "wall_constraint": self.wall,
            "flags": list(self.flags),
            "probe_x_m": list(self.probe_x_m),
        }
