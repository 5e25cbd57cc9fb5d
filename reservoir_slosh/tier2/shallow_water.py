"""The shallow-water model beside the SPH run (``tier2.model: both``): its answer on the same
section, record and tail (:mod:`reservoir_slosh.swe.hybrid`), written to the run folder as
``shallow_water.csv`` (time, run-up left and right [m]) and joined to the Tier 2 result with a
third height in the tier discrepancy (:func:`~.discrepancy.with_shallow_water`)."""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

from ..errors import ReservoirSloshError
from ..runfolder import atomic_writer
from .discrepancy import with_shallow_water
from .plan import Plan

FILE = "shallow_water.csv"


def wanted(cfg: dict) -> bool:
    """True if the config asks for the shallow-water model beside SPH."""
    return cfg["tier2"].get("model", "both") == "both"


def add(cfg: dict, tier1, plan: Plan, result, out: Path, vertical=None):
    """``result`` (a :class:`~.results.Tier2Result`) with the shallow-water answer of the same run
    beside it; a covered tank (a lid) keeps SPH alone, with a warning."""
    from ..swe import hybrid

    if plan.lid_height_m is not None:
        return dataclasses.replace(result, warnings=result.warnings + ("tier2.model both: the shallow-water model has no lid; SPH alone here",))
    try:
        swe = hybrid.assess(tier1.section, tier1.modal, tier1.record, plan.tail_s, tier1.settings.damping, tier1.settings.g,
                            cfg["analysis"]["marginal_utilisation"], vertical, crest_width_m=plan.crest_width_m)  # fmt: skip
    except (ReservoirSloshError, ValueError, ArithmeticError, MemoryError) as e:  # the cross-check never takes the SPH answer down
        msg = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        return dataclasses.replace(result, warnings=result.warnings + (f"tier2.model both: the shallow-water model failed ({type(e).__name__}: {msg}); "
                                                                        "SPH alone here",))  # fmt: skip
    with atomic_writer(Path(out) / FILE) as f:
        w = csv.writer(f)
        w.writerow(["time_s", "runup_left_m", "runup_right_m"])
        for t, (a, b) in zip(swe.time_s, swe.runup_m):
            w.writerow([f"{t:.6g}", f"{a:.6g}", f"{b:.6g}"])
    return dataclasses.replace(result, shallow_water=swe, discrepancy=with_shallow_water(result.discrepancy, swe, tier1.section))
