"""Escalation ("model no more than a scene needs", ``docs/screening.md``): which ponds go to Tier 2.

A pond is a Tier 2 candidate when its Tier 1 utilisation is at least ``tier2_threshold``
(default 0.8), or at least 0.5 with a nonlinearity flag (H/h > 0.1 or Ursell > 26).
Candidates are ranked by utilisation (highest risk first) and cut by ``--tier2-max`` and
``--tier2-budget-hours`` (:data:`DEFAULT_BUDGET_H` when not given) using a cost estimate per run
(:func:`tier2_cost_hours`).
"""

from __future__ import annotations

import numpy as np

from ..geometry import trapezoid_surface_width
from ..rom.response import STEEPNESS_LIMIT, URSELL_LIMIT
from ..tier2.plan import TAIL_PERIODS, cost_estimate_s

#: the queue's status of a pond waiting for its Tier 2 run
TIER2_QUEUED = "queued"


#: the run folder of one Tier 2 run beside its model's own time [s]: its Tier 1, figures and report
#: (docs/screening.md, "Escalation policy", has the measurement); negligible beside SPH, most of a
#: shallow-water run's time
RUN_FOLDER_S = 1.5

#: a pond with a nonlinearity flag is a Tier 2 candidate from this utilisation on
NONLINEAR_CANDIDATE_UTILISATION = 0.5

#: the total estimated Tier 2 hours a screen runs when ``--tier2-budget-hours`` is not given (the
#: limit of one run, ``limits.max_tier2_time_h``): a screen never starts days of Tier 2 unasked;
#: the candidates past it are counted with their estimate, and ``--tier2-budget-hours`` runs them
DEFAULT_BUDGET_H = 24.0


def tier2_cost_hours(depth, freeboard, surface_width, period_s, duration_s=60.0, wave_height=None, tier2: dict | None = None,
                     theta_left_deg=None, theta_right_deg=None, marginal: float = 0.8) -> np.ndarray:  # fmt: skip
    """Estimated wall time [h] of a Tier 2 run per pond, for a record of ``duration_s``, by the
    model of ``tier2["model"]`` (the screen's ``--tier2-config`` fields ``tier2`` over the defaults):
    SPH by the Tier 2 plan rules and measured throughput
    (:func:`reservoir_slosh.tier2.plan.cost_estimate_s`), the shallow-water answer by its cost
    model (:func:`reservoir_slosh.swe.cost.cost_s`); ``both`` is the two, and ``auto`` the
    shallow-water answer plus SPH where the pond is outside the validity rule (its first period,
    depth and banks ``theta_*_deg``) or Tier 1's utilisation, taken as the forecast of the
    shallow-water one, would not give one verdict over the rule's band (``swe.validity``)."""
    from ..swe import cost as swe_cost
    from ..swe import validity as swe_validity

    model = (tier2 or {}).get("model") or "both"
    sph = cost_estimate_s(depth, freeboard, surface_width, period_s, duration_s, wave_height=wave_height, tier2=tier2)
    if model == "sph":
        return sph / 3600.0
    tail = (tier2 or {}).get("tail_s")
    simulated = np.asarray(duration_s, float) + (TAIL_PERIODS * np.asarray(period_s, float) if tail is None else float(tail))
    swe = swe_cost.cost_s(depth, surface_width, simulated)
    if model == "swe":
        return swe / 3600.0
    if model == "both" or theta_left_deg is None or wave_height is None:
        return (swe + sph) / 3600.0
    f = np.asarray(freeboard, float)
    ratio = np.asarray(wave_height, float) / np.where(f > 0, f, np.nan)
    alone = swe_validity.inside_arrays(period_s, depth, theta_left_deg, theta_right_deg) & swe_validity.clear_arrays(ratio, marginal)
    return (swe + np.where(alone, 0.0, sph)) / 3600.0


def escalate(res, mode, threshold, tier2_max, budget_h, inv, durations: dict | None = None, tier2: dict | None = None,
             marginal: float = 0.8) -> dict:  # fmt: skip
    """The Tier 2 candidates, ranked by utilisation and cut by the count and the budget (each
    pond's cost estimated for its record's duration, 60 s where it has none, summed over the runs
    of a suite's records (``durations``: a tuple per pond), under the screen's
    ``--tier2-config`` fields ``tier2`` and its MARGINAL utilisation ``marginal``)."""
    n = len(res["id"])
    ut = np.array([np.inf if v is None else v for v in res["utilisation"]], float)
    urs = np.array([0.0 if v is None else v for v in res["ursell"]], float)
    hod = np.array([0.0 if v is None else v for v in res["height_over_depth"]], float)
    if mode == "never":
        cand = np.zeros(n, bool)
    elif mode == "all":
        cand = np.ones(n, bool)
    else:
        nonlinear = (urs > URSELL_LIMIT) | (hod > STEEPNESS_LIMIT)
        cand = (ut >= threshold) | ((ut >= NONLINEAR_CANDIDATE_UTILISATION) & nonlinear)
    idx = np.flatnonzero(cand)
    idx = idx[np.argsort(-ut[idx], kind="stable")]
    pos = {pid: k for k, pid in enumerate(inv.id)}
    at = np.array([pos[res["id"][k]] for k in idx], dtype=int)  # inventory rows of the candidates
    depth = inv.depth[at]
    W = trapezoid_surface_width(inv.bottom_width[at], depth, inv.theta_left[at], inv.theta_right[at])
    fb = np.array([res["freeboard_m"][k] for k in idx], float)
    T1 = np.array([res["period_s"][k] for k in idx], float)
    # a record's duration, or a suite's (one per record: a run each, so their costs add)
    durs = [(durations or {}).get(res["id"][k], 60.0) for k in idx]
    durs = [d if isinstance(d, tuple) else (d,) for d in durs]
    wave = np.array([res["wave_height_m"][k] for k in idx], float)
    cost = np.zeros(idx.size)
    for j in range(max((len(d) for d in durs), default=0)):
        has = np.array([j < len(d) for d in durs])
        dur = np.array([d[j] if j < len(d) else 60.0 for d in durs], float)
        run = tier2_cost_hours(depth, fb, W, T1, dur, wave, tier2, inv.theta_left[at], inv.theta_right[at], marginal) + RUN_FOLDER_S / 3600.0
        cost += np.where(has, run, 0.0)
    rows = []
    total = 0.0
    budget = DEFAULT_BUDGET_H if budget_h is None else float(budget_h)
    over, over_h = 0, 0.0  # the candidates the budget leaves out, and their estimate
    for j, k in enumerate(idx):
        if tier2_max is not None and len(rows) >= tier2_max:
            break
        if total + cost[j] > budget:
            over, over_h = over + 1, over_h + float(cost[j])
            continue
        total += cost[j]
        rows.append({"rank": len(rows) + 1, "id": res["id"][k], "utilisation": ut[k], "verdict": res["verdict"][k], "est_cost_h": float(cost[j]),
                     "status": TIER2_QUEUED, "reason": reason(mode, threshold, ut[k], urs[k], hod[k])})  # fmt: skip
        res["tier2"][k] = TIER2_QUEUED
    return {"candidates": int(idx.size), "rows": rows, "over_budget": over, "over_budget_hours": over_h, "budget_hours": budget,
            "budget_given": budget_h is not None}  # fmt: skip


def reason(mode: str, threshold: float, utilisation: float, ursell: float, height_over_depth: float) -> str:
    """Why a pond is a Tier 2 candidate, in words (``tier2_queue.csv``'s ``reason``)."""
    if mode == "all":
        return "--tier2 all"
    if utilisation >= threshold:
        return f"Tier 1 utilisation {utilisation:.2f} >= {threshold:g}"
    flags = ([f"Ursell {ursell:.0f} > {URSELL_LIMIT:g}"] if ursell > URSELL_LIMIT else []) + (
        [f"H/h {height_over_depth:.2f} > {STEEPNESS_LIMIT:g}"] if height_over_depth > STEEPNESS_LIMIT else [])
    return f"Tier 1 utilisation {utilisation:.2f} >= {NONLINEAR_CANDIDATE_UTILISATION:g} with " + " and ".join(flags) + " (linear theory in doubt)"
