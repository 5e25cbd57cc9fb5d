"""The shallow-water model in Tier 2 (``tier2.model``, :mod:`.model_choice`): its answer on the
same section, record and tail as the SPH run (:mod:`reservoir_slosh.swe.hybrid`), written to the
run folder as ``shallow_water.csv`` (time, run-up left and right [m]), and either joined to the SPH
result as a third height in the tier discrepancy (:func:`beside`; ``both``, or ``auto`` where SPH
decides) or the Tier 2 answer alone (:func:`alone`; ``swe``, or ``auto`` where it decides)."""

from __future__ import annotations

import csv
import dataclasses
import time
from pathlib import Path

from ..errors import ReservoirSloshError
from ..runfolder import atomic_writer
from .discrepancy import tier_discrepancy, with_shallow_water
from .model_choice import ModelChoice
from .results import ShallowWaterTier2

FILE = "shallow_water.csv"
FAILURES = (ReservoirSloshError, ValueError, ArithmeticError, MemoryError)  # what a failing shallow-water run raises


def compute(cfg: dict, tier1, plan, vertical=None):
    """The shallow-water answer (:class:`~reservoir_slosh.swe.hybrid.ShallowWaterResult`) of a
    validated config with its Tier 1 result, over the SPH ``plan``'s tail and crest platforms (the
    same scene whichever model runs); raises what the model raises (``FAILURES``)."""
    from ..swe import hybrid

    return hybrid.assess(tier1.section, tier1.modal, tier1.record, plan.tail_s, tier1.settings.damping, tier1.settings.g,
                         cfg["analysis"]["marginal_utilisation"], vertical, crest_width_m=plan.crest_width_m)  # fmt: skip


def failed_reason(e: BaseException) -> str:
    """One line for a failed shallow-water run."""
    msg = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
    return f"the shallow-water model failed ({type(e).__name__}: {msg})"


def write_csv(swe, out: Path) -> None:
    """``shallow_water.csv``: the answer's shoreline histories."""
    with atomic_writer(Path(out) / FILE) as f:
        w = csv.writer(f)
        w.writerow(["time_s", "runup_left_m", "runup_right_m"])
        for t, (a, b) in zip(swe.time_s, swe.runup_m):
            w.writerow([f"{t:.6g}", f"{a:.6g}", f"{b:.6g}"])


def beside(result, swe, choice: ModelChoice, out: Path, failure: str | None = None):
    """The SPH ``result`` (a :class:`~.results.Tier2Result`) with the shallow-water answer ``swe``
    beside it and the model choice; ``swe`` ``None``: SPH alone, with the reason (a lid, or
    ``failure``, the failed run's line) as a warning where the config asked for the cross-check."""
    if swe is None:
        warn = () if choice.requested == "sph" else (f"tier2.model {choice.requested}: {failure or '; '.join(choice.reasons)}; SPH alone here",)
        return dataclasses.replace(result, model_choice=choice, warnings=result.warnings + warn)
    write_csv(swe, out)
    return dataclasses.replace(result, shallow_water=swe, model_choice=choice,
                               discrepancy=with_shallow_water(result.discrepancy, swe, result.section))  # fmt: skip


def alone(cfg: dict, tier1, swe, choice: ModelChoice, out: Path, tail: float, provenance=None) -> ShallowWaterTier2:
    """The Tier 2 answer of the shallow-water model alone (:class:`~.results.ShallowWaterTier2`;
    ``tail`` [s] of free motion after the record, as ``swe`` was computed), with
    ``shallow_water.csv`` written into ``out``."""
    t0 = time.perf_counter()
    linear = swe.linear  # the same record, tail, modes and damping as Tier 1's history over them
    d = tier_discrepancy(tier1, linear, swe.runup_m_max, swe.overflow_m3_per_m, swe.exceedance_events, None, None, swe.uncertainty_m,
                         model="shallow water")  # fmt: skip
    warnings = tuple(f"outside the shallow-water model's validity rule (docs/swe.md): {o}; this verdict is not defensible without SPH "
                     "(tier2.model auto or both)" for o in (choice.validity.outside if choice.validity else ()))  # fmt: skip
    write_csv(swe, out)
    return ShallowWaterTier2(cfg.get("name", ""), tier1, tier1.section, linear, swe, choice, d, tier1.record.duration, tail,
                             cfg["reservoir"].get("length"), swe.wall_time_s + time.perf_counter() - t0, warnings + tuple(swe.notes),
                             provenance)  # fmt: skip
