"""Running a screen: chunks, local or Dask execution, durability, escalation, outputs.

The same function screens a chunk locally or as a Dask task
(:func:`screen_chunk`); results go to the SQLite store as each chunk finishes.

Escalation policy ("model no more than a scene needs"), documented in
``docs/screening.md``: a pond is a Tier 2 candidate when its Tier 1 utilisation
is at least ``tier2_threshold`` (default 0.8), or at least 0.5 with a
nonlinearity flag (H/h > 0.1 or Ursell > 26). Candidates are ranked by
utilisation (highest risk first) and cut by ``--tier2-max`` and
``--tier2-budget-hours`` using a cost estimate per run.
"""

from __future__ import annotations

import csv
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..geometry import trapezoid_surface_width
from ..rom.response import STEEPNESS_LIMIT, URSELL_LIMIT
from ..runfolder import RunFolder, atomic_writer, write_text_atomic
from .inventory import Inventory, read_inventory, write_errors
from .screen import RESULT_COLUMNS, Settings, screen
from .store import Store, row_hashes

OUTPUTS = ("errors.csv", "results.sqlite", "results.csv", "tier2_queue.csv", "summary.json", "utilisation_hist.png", "period_vs_utilisation.png", "map.png")
TIER2_QUEUED = "queued: assess with --tier 2 and a site accelerogram (the screen holds a spectrum only)"


def screen_chunk(inv: Inventory, settings: Settings) -> dict:
    """One task: Tier 1 screening of a chunk (picklable arguments, no I/O besides spectrum files)."""
    return screen(inv, settings)


@dataclass
class RunSummary:
    rows: int
    screened: int
    skipped_resume: int
    failed_rows: int
    verdicts: dict
    tier2_candidates: int
    tier2_queued: int
    tier2_budget_hours: float
    wall_time_s: float
    out: str
    worst: list = field(default_factory=list)

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def tier2_cost_hours(depth, freeboard, surface_width, period_s, duration_s=60.0) -> np.ndarray:
    """Estimated wall time [h] of a Tier 2 run per pond, for a record of ``duration_s``:
    the default Tier 2 plan rules and measured throughput (:func:`reservoir_slosh.tier2.plan.cost_estimate_s`)."""
    from ..tier2.plan import cost_estimate_s

    return cost_estimate_s(depth, freeboard, surface_width, period_s, duration_s) / 3600.0


def _client(scheduler: str | None):
    if not scheduler:
        return None
    from distributed import Client

    if os.path.isfile(scheduler):
        return Client(scheduler_file=scheduler)
    return Client(scheduler)


def run(
    inventory: str | Path,
    out: str | Path,
    spectrum: str | None = None,
    tier2: str = "auto",
    scheduler=None,
    resume: bool = False,
    chunk_size: int = 20_000,
    damping: float = 0.005,
    marginal: float = 0.8,
    tier2_threshold: float = 0.8,
    tier2_max: int | None = None,
    tier2_budget_hours: float | None = None,
    progress=None,
    plots: bool = True,
    worst_n: int = 10,
    force: bool = False,
) -> RunSummary:
    """Screen an inventory into ``out`` (see module docstring). ``scheduler`` may be an address,
    a scheduler file or a ``distributed.Client``."""
    t0 = time.perf_counter()
    out = Path(out)
    folder = RunFolder(out, "screen", resume=resume, force=force)
    inv, errors = read_inventory(inventory, spectrum)
    folder.claim()  # without --resume the previous screen's own files (its store included) are removed
    folder.record(*OUTPUTS)
    write_errors(errors, out / "errors.csv")
    settings = Settings(damping=damping, marginal=marginal, base=str(Path(inventory).resolve().parent))
    store = Store(out / "results.sqlite")
    try:
        hashes = row_hashes(inv.raw, settings.key())
        todo = np.arange(len(inv))
        if resume:
            done = store.done()
            todo = np.array([k for k in range(len(inv)) if done.get(inv.id[k]) != hashes[k]], dtype=int)
        skipped = len(inv) - len(todo)
        chunks = [todo[i : i + chunk_size] for i in range(0, len(todo), chunk_size)]
        delay = float(os.environ.get("RESERVOIR_SLOSH_TEST_CHUNK_DELAY", "0") or 0)  # testing aid (kill tests)
        client = scheduler if (scheduler is not None and not isinstance(scheduler, str)) else _client(scheduler)
        finished = 0
        mem: list = []  # results of this run, to avoid re-reading the store when nothing was skipped
        if client is None:
            for c in chunks:
                res = screen_chunk(inv.take(c), settings)
                store.write(res, inv.row[c], [hashes[k] for k in c])
                mem.append((c, res))
                finished += len(c)
                if progress:
                    progress(finished, len(todo))
                if delay:
                    time.sleep(delay)
        else:
            from distributed import as_completed

            futs = {client.submit(screen_chunk, inv.take(c), settings, pure=False): c for c in chunks}
            for fut in as_completed(list(futs)):
                c = futs[fut]
                res = fut.result()
                store.write(res, inv.row[c], [hashes[k] for k in c])
                mem.append((c, res))
                finished += len(c)
                if progress:
                    progress(finished, len(todo))
            if isinstance(scheduler, str):
                client.close()
        if skipped == 0:
            order = np.argsort(np.concatenate([c for c, _ in mem])) if mem else np.array([], int)
            res = {}
            for col in RESULT_COLUMNS:
                vals = []
                for _, r in mem:
                    v = r[col]
                    vals.extend(_to_list(v))
                res[col] = [vals[k] for k in order]
            n_rows = len(order)
        else:
            rows = store.rows()
            ids_now = set(inv.id)
            rows = [r for r in rows if r[0] in ids_now]
            res = {c: [r[i] for r in rows] for i, c in enumerate(RESULT_COLUMNS)}
            n_rows = len(rows)
        queue = _escalate(res, tier2, tier2_threshold, tier2_max, tier2_budget_hours, inv)
        _write_results(res, out / "results.csv")
        _write_queue(queue, out / "tier2_queue.csv")
        if plots and n_rows:
            from ..render.screening import plot_screening

            plot_screening(res, out, settings)
        ut = np.array([np.inf if v is None else v for v in res["utilisation"]], float)
        order = np.argsort(-ut)[:worst_n]
        worst = [{c: res[c][k] for c in ("id", "name", "period_s", "wave_height_m", "freeboard_m", "utilisation", "verdict")} for k in order]
        verdicts = {v: res["verdict"].count(v) for v in ("PASS", "MARGINAL", "EXCEEDS")}
        summary = RunSummary(
            rows=len(inv) + len({e.row for e in errors}),
            screened=n_rows,
            skipped_resume=skipped,
            failed_rows=len({e.row for e in errors}),
            verdicts=verdicts,
            tier2_candidates=queue["candidates"],
            tier2_queued=len(queue["rows"]),
            tier2_budget_hours=float(sum(r["est_cost_h"] for r in queue["rows"])),
            wall_time_s=time.perf_counter() - t0,
            out=str(out),
            worst=worst,
        )
        import json

        write_text_atomic(out / "summary.json", json.dumps(summary.to_dict(), indent=2, default=float))
        folder.record(status="complete")
        return summary
    finally:
        store.close()


def _escalate(res, mode, threshold, tier2_max, budget_h, inv) -> dict:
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
        cand = (ut >= threshold) | ((ut >= 0.5) & nonlinear)
    idx = np.flatnonzero(cand)
    idx = idx[np.argsort(-ut[idx], kind="stable")]
    pos = {pid: k for k, pid in enumerate(inv.id)}
    at = np.array([pos[res["id"][k]] for k in idx], dtype=int)  # inventory rows of the candidates
    depth = inv.depth[at]
    W = trapezoid_surface_width(inv.bottom_width[at], depth, inv.theta_left[at], inv.theta_right[at])
    fb = np.array([res["freeboard_m"][k] for k in idx], float)
    T1 = np.array([res["period_s"][k] for k in idx], float)
    cost = tier2_cost_hours(depth, fb, W, T1) if idx.size else np.array([])
    rows = []
    total = 0.0
    for j, k in enumerate(idx):
        if tier2_max is not None and len(rows) >= tier2_max:
            break
        if budget_h is not None and total + cost[j] > budget_h:
            continue
        total += cost[j]
        rows.append({"rank": len(rows) + 1, "id": res["id"][k], "utilisation": ut[k], "verdict": res["verdict"][k], "est_cost_h": float(cost[j]), "status": TIER2_QUEUED})
        res["tier2"][k] = TIER2_QUEUED
    return {"candidates": int(idx.size), "rows": rows}


def _to_list(v) -> list:
    """Column values as Python scalars, non-finite floats as None (same as the store returns)."""
    from .store import _pylist

    return _pylist(v)


def _write_results(res: dict, path: Path) -> None:
    """results.csv, floats to 7 significant digits (formatting is most of the write time)."""
    from .store import _INT, _TEXT

    fmt = "{:.7g}".format
    cols = []
    for c in RESULT_COLUMNS:
        v = res[c]
        if c in _TEXT or c in _INT:
            cols.append(["" if x is None else x for x in v])
        else:
            cols.append([fmt(x) if x is not None else "" for x in v])
    with atomic_writer(path) as f:
        w = csv.writer(f)
        w.writerow(RESULT_COLUMNS)
        w.writerows(zip(*cols))


def _write_queue(queue: dict, path: Path) -> None:
    with atomic_writer(path) as f:
        w = csv.writer(f)
        w.writerow(["rank", "id", "utilisation", "verdict", "est_cost_h", "status"])
        for r in queue["rows"]:
            w.writerow([r["rank"], r["id"], f"{r['utilisation']:.4g}", r["verdict"], f"{r['est_cost_h']:.3g}", r["status"]])
