"""The Tier 2 result: one typed object with its live parts as fields, and its JSON form
(``summary.json``, every key listed in ``docs/tier2.md``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..geometry import Section
from ..provenance import Provenance
from ..rom.response import ModalTimeHistory
from ..sph.identify import FirstMode
from .discrepancy import Discrepancy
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

    @property
    def freeboard_m(self) -> dict:
        return {"left": self.section.freeboard_left, "right": self.section.freeboard_right}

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
            "name": self.name,
            "tier": 2,
            "status": self.status,
            "verdict": self.verdict,
            "run_folder": self.folder,
            "section": self.section.describe(),
            "runup_max_m": dict(self.runup_max_m),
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
            "tier1": {"verdict": t1.verdict, "wave_height_m": {"left": t1.heights.left_m, "right": t1.heights.right_m, "max": t1.heights.max_m},
                      "utilisation": t1.check.utilisation},  # fmt: skip
            "warnings": list(self.warnings),
            "tier_discrepancy": self.discrepancy.to_json(),
            "shallow_water": None if self.shallow_water is None else self.shallow_water.to_json(),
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
