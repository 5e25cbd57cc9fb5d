"""Resolution chosen by the verdict (``tier2.resolution: auto``, docs/tier2.md).

The first run takes the spacing rule of ``plan.py`` without the overflow zone's finer freeboard
rule (the coarsest run that resolves the answer's scale). After each run the answer's
uncertainty over the runs so far (``uncertainty.py``) decides: a run whose verdict is stable and
whose overflow volume (if any) has converged is the answer; otherwise the particles per depth
grow by ``tier2.refine_factor`` and the pond runs again (unless, from two runs on, a run finer by
that factor would still leave a threshold inside its band: its band is expected to shrink by
``refine_factor^p`` about the same value), in ``refinements/ppd_<N>/`` inside the
run folder (each a complete run folder, resumable on its own inputs), until the verdict settles,
``tier2.max_refinements`` runs were added, the cap ``tier2.max_particles_per_depth`` is reached or
the cost guard refuses the next run. The answer is the finest run, with the uncertainty over all; where refining stopped with the
verdict unsettled, the verdict is that of the utilisation band's upper end when that is worse
(the safe side), and the reason says so.
A given ``tier2.particles_per_depth`` or ``tier2.spacing_m``, or ``resolution: fixed``, is one run.
"""

from __future__ import annotations

import copy
import dataclasses

from . import uncertainty as UN
from ..rom.response import verdict as verdict_of
from .discrepancy import tier_discrepancy

RANK = {"PASS": 0, "MARGINAL": 1, "EXCEEDS": 2}

REFINE_DIR = "refinements"


def level_config(cfg: dict, particles_per_depth: float) -> dict:
    """The config of one refinement: ``cfg`` at ``particles_per_depth``, one run."""
    c = copy.deepcopy(cfg)
    c["tier2"]["particles_per_depth"] = float(particles_per_depth)
    c["tier2"]["resolution"] = "fixed"
    return c


def level_folder(particles_per_depth: float) -> str:
    """The refinement's run folder, relative to the answer's."""
    return f"{REFINE_DIR}/ppd_{particles_per_depth:.4g}"


def next_resolution(cfg: dict, results: list, unc) -> tuple[float | None, str]:
    """The particles per depth of the next run after ``results`` (coarse to fine) whose
    uncertainty over all is ``unc``, or None and why the answer stands."""
    t2 = cfg["tier2"]
    last = results[-1]
    if unc.settled:
        return None, "settled"
    if len(results) - 1 >= t2["max_refinements"]:
        return None, f"not settled after {t2['max_refinements']} refinement(s) (tier2.max_refinements)"
    ppd = last.plan.particles_per_depth
    r = t2["refine_factor"]
    if unc.volume_converged is not False and len(results) >= 2:
        # a finer run shrinks the band by about r^p about the same value: if a threshold would still be
        # inside it, the run cannot settle the verdict and is not worth its cost
        p = unc.observed_order or UN.ASSUMED_ORDER
        lo, hi = unc.utilisation_band
        mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo) / r**p
        held = [c for c in (cfg["analysis"]["marginal_utilisation"], 1.0) if lo < c < hi and abs(mid - c) < half]
        if held:
            return None, (f"a finer run would still hold the threshold {held[0]:g} (its band about {mid - half:.2f}-{mid + half:.2f}): "
                          "not refined further")  # fmt: skip
    nxt = min(ppd * r, float(t2["max_particles_per_depth"]))
    if nxt <= ppd * (1 + 1e-9):
        return None, f"not settled at the cap of {t2['max_particles_per_depth']:g} particles per depth (tier2.max_particles_per_depth)"
    return nxt, f"refining to {nxt:.3g} particles per depth: {unc.reason}"


def over_levels(cfg: dict, results: list, folders: list, stop: str | None = None):
    """The finest of ``results`` (Tier 2 results, coarse to fine, run in ``folders``) with the
    uncertainty over all of them, and ``stop`` (why refining ended unsettled) in its reason."""
    levels = [dataclasses.replace(r.uncertainty.levels[-1], folder=f) for r, f in zip(results, folders)]
    fine = results[-1]
    fb = fine.freeboard_m
    unc = UN.combine(levels, fb, cfg["analysis"]["marginal_utilisation"], cfg["tier2"]["overflow_tolerance"])
    verdict = fine.verdict
    if stop and stop != "settled":
        unc = dataclasses.replace(unc, reason=f"{unc.reason}; {stop}")
    if not unc.verdict_stable:
        upper = verdict_of(unc.utilisation_band[1], cfg["analysis"]["marginal_utilisation"])
        if RANK[upper] > RANK[verdict]:
            verdict = upper
            unc = dataclasses.replace(unc, reason=f"{unc.reason}; the verdict is the band's upper end's ({upper}), the safe side")
    disc = tier_discrepancy(fine.tier1, fine.linear, max(fine.runup_max_m.values()), fine.overflow_m3_per_m, len(fine.exceedance_events),
                            fine.first_mode.omega_rad_s, fine.first_mode.damping_ratio, unc.uncertainty_m,
                            linear_undamped_m=fine.discrepancy.height_tier1_linear_undamped)  # fmt: skip
    return dataclasses.replace(fine, uncertainty=unc, discrepancy=disc, folder=folders[-1], verdict=verdict)
