"""Running a screen: chunks, local or Dask execution, durability, escalation, outputs.

:func:`run` screens an inventory into a folder in named steps: read and check the inventory
(every bad row, and every row whose spectrum reference cannot be resolved, goes to
``errors.csv``; the others go on), screen the rows chunk by chunk (locally or as Dask tasks,
the same function :func:`screen_chunk`), commit each chunk to the SQLite store as it finishes,
escalate, and write ``results.csv``, ``tier2_queue.csv`` and ``summary.json``. It returns a
:class:`ScreenResult` (the CLI draws the plots).

Escalation policy ("model no more than a scene needs"), documented in
``docs/screening.md``: a pond is a Tier 2 candidate when its Tier 1 utilisation
is at least ``tier2_threshold`` (default 0.8), or at least 0.5 with a
nonlinearity flag (H/h > 0.1 or Ursell > 26). Candidates are ranked by
utilisation (highest risk first) and cut by ``--tier2-max`` and
``--tier2-budget-hours`` using a cost estimate per run.
"""

from __future__ import annotations

import csv
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..geometry import trapezoid_surface_width
from ..rom.response import STEEPNESS_LIMIT, URSELL_LIMIT
from ..runfolder import RunFolder, atomic_writer, write_text_atomic
from ..tier2.plan import cost_estimate_s
from . import references
from .inventory import Inventory, RowError, read_inventory, write_errors
from .screen import RESULT_COLUMNS, Chunk, Settings, screen
from .store import INT_COLUMNS, TEXT_COLUMNS, Store, pylist, row_hashes

OUTPUTS = ("errors.csv", "results.sqlite", "results.csv", "tier2_queue.csv", "summary.json", "utilisation_hist.png", "period_vs_utilisation.png", "map.png")
TIER2_QUEUED = "queued: assess with --tier 2 and a site accelerogram (the screen holds a spectrum only)"
#: a pond with a nonlinearity flag is a Tier 2 candidate from this utilisation on
NONLINEAR_CANDIDATE_UTILISATION = 0.5


def screen_chunk(inv: Inventory, settings: Settings) -> Chunk:
    """One task: Tier 1 screening of a chunk (picklable arguments, no I/O besides spectrum files)."""
    return screen(inv, settings)


@dataclass
class ScreenResult:
    """What a screen did: counts, verdicts, the Tier 2 queue, the worst ponds, and the result
    columns (``columns``, ``RESULT_COLUMNS``) for the renderers (not in ``to_dict``)."""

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
    inventory_warnings: list = field(default_factory=list)
    common_spectrum: str | None = None  # the reference most ponds use
    common_peak_band_s: tuple | None = None  # its peak band [s] (shaded in the plots)
    columns: dict = field(default_factory=dict, repr=False)
    settings: Settings = field(default_factory=Settings, repr=False)

    def to_dict(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k not in ("columns", "settings")}


def tier2_cost_hours(depth, freeboard, surface_width, period_s, duration_s=60.0) -> np.ndarray:
    """Estimated wall time [h] of a Tier 2 run per pond, for a record of ``duration_s``:
    the default Tier 2 plan rules and measured throughput (:func:`reservoir_slosh.tier2.plan.cost_estimate_s`)."""
    return cost_estimate_s(depth, freeboard, surface_width, period_s, duration_s) / 3600.0


def _client(scheduler: str | None):
    if not scheduler:
        return None
    from distributed import Client  # lazy: only a Dask run needs it

    try:
        if os.path.isfile(scheduler):
            return Client(scheduler_file=scheduler, timeout="10s")
        return Client(scheduler, timeout="10s")
    except (OSError, TimeoutError, ValueError) as e:
        raise InputError("--scheduler", scheduler, f"a reachable Dask scheduler address or scheduler file ({type(e).__name__}: {e})") from None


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
    worst_n: int = 10,
    force: bool = False,
    encoding: str | None = None,
) -> ScreenResult:
    """Screen an inventory into ``out`` (see module docstring). ``scheduler`` may be an address,
    a scheduler file or a ``distributed.Client``."""
    t0 = time.perf_counter()
    out = Path(out)
    folder = RunFolder(out, "screen", resume=resume, force=force)
    inv, errors, inv_warnings = read_inventory(inventory, spectrum, encoding)
    settings = Settings(damping=damping, marginal=marginal, base=str(Path(inventory).resolve().parent))
    inv, ref_errors = _check_references(inv, settings)
    errors = sorted(errors + ref_errors, key=lambda e: e.row)
    folder.claim()  # without --resume the previous screen's own files (its store included) are removed
    folder.record(*OUTPUTS)
    store = Store(out / "results.sqlite")
    try:
        hashes = row_hashes(inv.raw, settings.key())
        todo = _todo(inv, hashes, store, resume)
        mem, failed = _execute(inv, settings, todo, chunk_size, hashes, store, scheduler, progress)
        errors = sorted(errors + failed, key=lambda e: e.row)
        write_errors(errors, out / "errors.csv")
        skipped = len(inv) - len(todo)
        res = _collect(mem) if skipped == 0 else _from_store(store, inv)
        queue = _escalate(res, tier2, tier2_threshold, tier2_max, tier2_budget_hours, inv)
        _write_results(res, out / "results.csv")
        _write_queue(queue, out / "tier2_queue.csv")
        result = _summary(res, queue, inv, errors, skipped, worst_n, out, time.perf_counter() - t0, settings, inv_warnings)
        write_text_atomic(out / "summary.json", json.dumps(result.to_dict(), indent=2, default=float))
        folder.record(status="complete")
        return result
    finally:
        store.close()


def _check_references(inv: Inventory, settings: Settings) -> tuple[Inventory, list[RowError]]:
    """Resolve each distinct spectrum reference once; the rows of one that fails become row errors."""
    bad_refs = {}
    for ref in sorted(set(inv.spectrum)):
        try:
            references.demand(ref, settings.base, settings.damping)
        except InputError as e:
            bad_refs[ref] = e.expected
    if not bad_refs:
        return inv, []
    errors = [RowError(int(inv.row[k]), "spectrum", ref, bad_refs[ref]) for k, ref in enumerate(inv.spectrum) if ref in bad_refs]
    return inv.take([k for k, ref in enumerate(inv.spectrum) if ref not in bad_refs]), errors


def _todo(inv: Inventory, hashes: list[str], store: Store, resume: bool) -> np.ndarray:
    """Positions of the ponds to screen (with ``resume``, those whose stored hash differs)."""
    if not resume:
        return np.arange(len(inv))
    done = store.done()
    return np.array([k for k in range(len(inv)) if done.get(inv.id[k]) != hashes[k]], dtype=int)


def _execute(inv, settings, todo, chunk_size, hashes, store, scheduler, progress) -> tuple[list, list[RowError]]:
    """Screen ``todo`` in chunks, locally or on Dask, committing each chunk to the store as it
    finishes; returns the chunks' results ``[(positions, columns)]`` and the rows that failed."""
    chunks = [todo[i : i + chunk_size] for i in range(0, len(todo), chunk_size)]
    delay = float(os.environ.get("RESERVOIR_SLOSH_TEST_CHUNK_DELAY", "0") or 0)  # testing aid (kill tests)
    mem: list = []
    failed: list[RowError] = []
    finished = 0

    def commit(c, chunk: Chunk):
        nonlocal finished
        pos = c[chunk.index]
        store.write(chunk.columns, inv.row[pos], [hashes[k] for k in pos])
        mem.append((pos, chunk.columns))
        failed.extend(RowError(int(inv.row[c[k]]), col, val, why) for k, col, val, why in chunk.failed)
        finished += len(c)
        if progress:
            progress(finished, len(todo))

    client = scheduler if (scheduler is not None and not isinstance(scheduler, str)) else _client(scheduler)
    if client is None:
        for c in chunks:
            commit(c, screen_chunk(inv.take(c), settings))
            if delay:
                time.sleep(delay)
        return mem, failed
    from distributed import as_completed

    try:
        futs = {client.submit(screen_chunk, inv.take(c), settings, pure=False): c for c in chunks}
        for fut in as_completed(list(futs)):
            commit(futs[fut], fut.result())
    finally:
        if isinstance(scheduler, str):
            client.close()
    return mem, failed


def _collect(mem: list) -> dict:
    """The result columns of this run's chunks, in inventory order."""
    order = np.argsort(np.concatenate([c for c, _ in mem])) if mem else np.array([], int)
    res = {}
    for col in RESULT_COLUMNS:
        vals = []
        for _, r in mem:
            vals.extend(pylist(r[col]))
        res[col] = [vals[k] for k in order]
    return res


def _from_store(store: Store, inv: Inventory) -> dict:
    """The result columns of every pond of ``inv`` in the store (a resumed run)."""
    ids_now = set(inv.id)
    rows = [r for r in store.rows() if r[0] in ids_now]
    return {c: [r[i] for r in rows] for i, c in enumerate(RESULT_COLUMNS)}


def _summary(res, queue, inv, errors, skipped, worst_n, out, wall, settings, inv_warnings) -> ScreenResult:
    ut = np.array([np.inf if v is None else v for v in res["utilisation"]], float)
    order = np.argsort(-ut)[:worst_n]
    worst = [{c: res[c][k] for c in ("id", "name", "period_s", "wave_height_m", "freeboard_m", "utilisation", "verdict")} for k in order]
    bad_rows = {e.row for e in errors}
    common = max(set(res["spectrum"]), key=res["spectrum"].count) if res["spectrum"] else None
    band = tuple(references.demand(common, settings.base, settings.damping).peak_band_s) if common else None
    return ScreenResult(
        rows=len(bad_rows | {int(r) for r in inv.row}), screened=len(res["id"]), skipped_resume=skipped, failed_rows=len(bad_rows),
        verdicts={v: res["verdict"].count(v) for v in ("PASS", "MARGINAL", "EXCEEDS")}, tier2_candidates=queue["candidates"],
        tier2_queued=len(queue["rows"]), tier2_budget_hours=float(sum(r["est_cost_h"] for r in queue["rows"])), wall_time_s=wall,
        out=str(out), worst=worst, inventory_warnings=list(inv_warnings), common_spectrum=common, common_peak_band_s=band, columns=res,
        settings=settings,
    )  # fmt: skip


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
        cand = (ut >= threshold) | ((ut >= NONLINEAR_CANDIDATE_UTILISATION) & nonlinear)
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


def _write_results(res: dict, path: Path) -> None:
    """results.csv, floats to 7 significant digits (formatting is most of the write time)."""
    fmt = "{:.7g}".format
    cols = []
    for c in RESULT_COLUMNS:
        v = res[c]
        if c in TEXT_COLUMNS or c in INT_COLUMNS:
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
