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
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .. import config
from ..errors import InputError, InputErrors
from ..jsonio import dumps
from ..geometry import trapezoid_surface_width
from ..rom.response import STEEPNESS_LIMIT, URSELL_LIMIT
from ..runfolder import RunFolder, atomic_writer, write_text_atomic
from ..tier2.plan import cost_estimate_s
from . import references
from . import tier2 as T2
from .inventory import Inventory, RowError, read_inventory, write_errors
from .screen import RESULT_COLUMNS, Chunk, Settings, screen
from .keys import tier1_keys
from .store import INT_COLUMNS, TEXT_COLUMNS, Store, pylist

OUTPUTS = ("errors.csv", "results.sqlite", "results.csv", "tier2_queue.csv", "summary.json", "utilisation_hist.png", "period_vs_utilisation.png",
           "map.png", "tier1_vs_tier2.png", T2.FOLDER)  # fmt: skip
#: the Tier 2 columns of results.csv, and the verdict that counts
CSV_TIER2 = ("tier2_verdict", "runup_max_m", "overflow_m3_per_m", "overflow_m3", "tier2_wall_time_s", "tier_discrepancy")
CSV_COLUMNS = RESULT_COLUMNS + CSV_TIER2 + ("final_verdict",)
VERDICTS = ("PASS", "MARGINAL", "EXCEEDS")
TIER2_QUEUED = "queued"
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
    tier2_runs: int = 0  # Tier 2 runs in this screen (resumed ones not counted)
    tier2_complete: int = 0
    tier2_failed: int = 0
    tier2_skipped_resume: int = 0
    tier2_wall_time_s: float = 0.0  # measured, summed over this screen's Tier 2 runs
    tier2_estimate_s: float = 0.0  # their estimates, summed
    verdicts_by_tier: dict = field(default_factory=dict)
    tier2_utilisation: dict = field(default_factory=dict)  # {pond id: Tier 2 run-up utilisation} of the ponds Tier 2 ran
    common_spectrum: str | None = None  # the reference most ponds use
    common_peak_band_s: tuple | None = None  # its peak band [s] (shaded in the plots)
    columns: dict = field(default_factory=dict, repr=False)
    settings: Settings = field(default_factory=Settings, repr=False)

    def to_dict(self) -> dict:
        d = {k: v for k, v in self.__dict__.items() if k not in ("columns", "settings")}
        d["tier2_measured_over_estimate"] = self.tier2_wall_time_s / self.tier2_estimate_s if self.tier2_estimate_s > 0 else None
        return d


def tier2_cost_hours(depth, freeboard, surface_width, period_s, duration_s=60.0, wave_height=None) -> np.ndarray:
    """Estimated wall time [h] of a Tier 2 run per pond, for a record of ``duration_s``:
    the default Tier 2 plan rules and measured throughput (:func:`reservoir_slosh.tier2.plan.cost_estimate_s`)."""
    return cost_estimate_s(depth, freeboard, surface_width, period_s, duration_s, wave_height=wave_height) / 3600.0


@dataclass(frozen=True)
class ScreenOptions:
    """What a screen does (the ``screen`` command's options; ``docs/screening.md``)."""

    spectrum: str | None = None  # default spectrum reference for rows without one
    tier2: str = "auto"  # auto | all | never: which ponds are escalated
    tier2_threshold: float = 0.8
    tier2_max: int | None = None
    tier2_budget_hours: float | None = None
    record: str | None = None  # the inventory-wide accelerogram for Tier 2
    record_config: str | None = None  # a YAML file of record fields (format, units, window_s, ...)
    tier2_config: dict | None = None  # overrides of the ponds' tier2 block (e.g. particles_per_depth)
    workers: int | None = None  # Tier 2 processes (local pool), or the LocalCluster's workers with scheduler "local"
    chunk_size: int = 20_000
    damping: float = 0.005
    marginal: float = 0.8
    worst_n: int = 10
    encoding: str | None = None
    chunk_delay_s: float = 0.0  # a pause after each local Tier 1 chunk [s]: a testing aid (the kill tests stop a screen between chunks)


def run(inventory: str | Path, out: str | Path, options: ScreenOptions | None = None, *, scheduler=None, resume: bool = False,
        force: bool = False, progress=None, tier2_task=None, tier2_progress=None, worker_init=None, **overrides) -> ScreenResult:  # fmt: skip
    """Screen an inventory into ``out`` (see module docstring). ``options`` (or keyword overrides
    of its fields) say what to do; ``scheduler`` may be an address, a scheduler file, a
    ``distributed.Client``, or ``"local"`` (a ``LocalCluster`` of ``options.workers``).
    ``tier2_task(job) -> Outcome`` runs one pond's Tier 2 (default :func:`~.tier2.pond_task`, the
    workflow of ``assess --tier 2``); without a record, escalated ponds are queued only.
    ``worker_init`` runs first in each local worker process (the CLI's sets one thread)."""
    o = replace(options or ScreenOptions(), **overrides)
    t0 = time.perf_counter()
    out = Path(out)
    folder = RunFolder(out, "screen", resume=resume, force=force)
    site_record = T2.record_block(o.record, o.record_config)
    inv, errors, inv_warnings = read_inventory(inventory, o.spectrum, o.encoding)
    settings = Settings(damping=o.damping, marginal=o.marginal, base=str(Path(inventory).resolve().parent))
    inv, ref_errors = _check_references(inv, settings)
    errors = sorted(errors + ref_errors, key=lambda e: e.row)
    # connect before anything is written: an unreachable scheduler leaves the folder as it was
    client, owned = dask_client(scheduler, o.workers) if scheduler is not None else (None, False)
    store = None
    try:
        folder.claim()  # without --resume the previous screen's own files (its store included) are removed
        folder.record(*OUTPUTS)
        store = Store(out / "results.sqlite")
        hashes = tier1_keys(inv, settings)
        todo = _todo(inv, hashes, store, resume)
        mem, failed = _execute(inv, settings, todo, o.chunk_size, hashes, store, client, progress, o.chunk_delay_s)
        errors = sorted(errors + failed, key=lambda e: e.row)
        skipped = len(inv) - len(todo)
        res = _collect(mem) if skipped == 0 else _from_store(store, inv)
        records, durations, record_errors = _records(inv, site_record, settings)
        queue = _escalate(res, o.tier2, o.tier2_threshold, o.tier2_max, o.tier2_budget_hours, inv, durations)
        _retire_stale_tier2(inv, records, settings, o, store)
        t2 = _tier2(inv, queue, records, record_errors, settings, o, out, store, client, resume, tier2_task, tier2_progress, worker_init)
        errors = sorted(errors + t2.errors, key=lambda e: e.row)
        write_errors(errors, out / "errors.csv")
        u2 = _merge_tier2(res, store)
        _write_results(res, out / "results.csv")
        _write_queue(queue, out / "tier2_queue.csv")
        result = _summary(res, queue, inv, errors, skipped, o.worst_n, out, time.perf_counter() - t0, settings, inv_warnings, t2, u2)
        write_text_atomic(out / "summary.json", dumps(result.to_dict()))
        folder.record(status="complete")
        return result
    finally:
        if store is not None:
            store.close()
        if owned:
            client.close()


def dask_client(scheduler, workers: int | None = None):
    """(a ``distributed.Client``, whether this run owns it): ``scheduler`` a client (used as it
    is), an address or a scheduler file, or ``"local"`` (a ``LocalCluster`` of ``workers``
    one-thread worker processes, closed with the client)."""
    if scheduler is None or not isinstance(scheduler, str):
        return scheduler, False
    from distributed import Client, LocalCluster  # lazy: only a Dask run needs it

    if scheduler == "local":
        cluster = LocalCluster(n_workers=max(1, workers or os.cpu_count() or 1), threads_per_worker=1, processes=True, dashboard_address=None,
                               env={"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"})  # one thread per worker  # fmt: skip
        client = Client(cluster)
        client.close = _closing(client, cluster)
        return client, True
    try:
        if os.path.isfile(scheduler):
            return Client(scheduler_file=scheduler, timeout="10s"), True
        return Client(scheduler, timeout="10s"), True
    except Exception as e:  # noqa: BLE001 -- refused, timed out, a malformed address, or garbage from something that is not Dask
        raise InputError("--scheduler", scheduler, f"a reachable Dask scheduler address or scheduler file ({type(e).__name__}: {str(e)[:200]})") from None


def _closing(client, cluster):
    close = client.close

    def both(*a, **k):
        close(*a, **k)
        cluster.close()

    return both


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


def _execute(inv, settings, todo, chunk_size, hashes, store, client, progress, chunk_delay_s: float = 0.0) -> tuple[list, list[RowError]]:
    """Screen ``todo`` in chunks, locally or on Dask, committing each chunk to the store as it
    finishes; returns the chunks' results ``[(positions, columns)]`` and the rows that failed."""
    chunks = [todo[i : i + chunk_size] for i in range(0, len(todo), chunk_size)]
    delay = chunk_delay_s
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

    if client is None:
        for c in chunks:
            commit(c, screen_chunk(inv.take(c), settings))
            if delay:
                time.sleep(delay)
        return mem, failed
    from distributed import as_completed

    futs = {client.submit(screen_chunk, inv.take(c), settings, pure=False): c for c in chunks}
    for fut in as_completed(list(futs)):
        commit(futs[fut], fut.result())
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


def _records(inv: Inventory, site: dict | None, settings: Settings):
    """Each pond's record block (the row's ``record`` column, read with the site block's options,
    else the site record), each record's processed duration [s], and the ponds whose record cannot
    be read (``{id: reason}``): a bad record fails that pond's Tier 2 only."""
    from .. import api

    blocks, durations, bad = {}, {}, {}
    cache: dict = {}
    for k, pid in enumerate(inv.id):
        if inv.record[k]:
            blk = dict(site or {}, file=str((Path(settings.base) / inv.record[k]).resolve()))
        elif site is not None:
            blk = site
        else:
            continue
        key = json.dumps(blk, sort_keys=True, default=str)
        if key not in cache:
            try:
                errs: list = []
                v = config.validate_block(blk, config.RECORD, "record", errs)
                if errs:
                    raise InputErrors(errs)
                cache[key] = (v, api.load_record(v, Path(settings.base), float(inv.azimuth_deg[k])).duration, None)
            except (InputError, InputErrors) as e:
                cache[key] = (None, None, str(e).splitlines()[0])
        v, dur, why = cache[key]
        if why:
            bad[pid] = why
        else:
            blocks[pid], durations[pid] = v, dur
    return blocks, durations, bad


@dataclass
class Tier2Stage:
    """What the Tier 2 stage of a screen did."""

    candidates_with_record: int = 0
    runs: int = 0  # ponds run in this screen
    complete: int = 0
    failed: int = 0
    skipped_resume: int = 0
    wall_time_s: float = 0.0  # summed over the ponds run
    estimate_s: float = 0.0  # their summed estimates
    errors: list = field(default_factory=list)


def _tier2(inv, queue, records, record_errors, settings, o, out, store, client, resume, task, progress, worker_init=None) -> Tier2Stage:
    """Run the queued ponds' Tier 2 (see ``batch.tier2``), committing each result to the store;
    updates the queue rows' status."""
    stage = Tier2Stage()
    rows = {r["id"]: r for r in queue["rows"]}
    pos = {pid: k for k, pid in enumerate(inv.id)}
    for pid, why in record_errors.items():
        if pid in rows:
            rows[pid]["status"] = f"failed: {why}"
            stage.errors.append(RowError(int(inv.row[pos[pid]]), "record", inv.record[pos[pid]] or (o.record or ""), why))
    if o.tier2 == "never":
        return stage
    task = task or T2.pond_task
    runnable = [r for r in queue["rows"] if r["id"] not in record_errors]

    def estimate(k, cfg):
        return 3600.0 * next(r["est_cost_h"] for r in queue["rows"] if r["id"] == inv.id[k])

    jobs, skipped = T2.jobs(inv, runnable, records, settings, out, o.tier2_config, estimate)
    for pid, why in skipped.items():
        rows[pid]["status"] = why
        if why.startswith("failed"):
            stage.errors.append(RowError(int(inv.row[pos[pid]]), "tier2", pid, why))
    stage.candidates_with_record = len(jobs)
    done = store.tier2_rows() if resume else {}
    todo = []
    for j in jobs:
        prev = done.get(j.id)
        if prev is not None and prev["config_hash"] == j.config_hash and prev["status"] in ("complete", "failed"):
            rows[j.id]["status"] = prev["status"] if prev["status"] == "complete" else f"failed: {prev['error']}"
            stage.skipped_resume += 1
        else:
            todo.append(j)

    def commit(job, outcome):
        values = {"tier2_verdict": outcome.verdict, "tier2_utilisation": outcome.utilisation, "runup_max_m": outcome.runup_max_m,
                  "overflow_m3_per_m": outcome.overflow_m3_per_m, "overflow_m3": outcome.overflow_m3, "tier2_wall_time_s": outcome.wall_time_s,
                  "tier2_estimate_s": outcome.estimate_s or job.estimate_s, "tier_discrepancy": outcome.tier_discrepancy}  # fmt: skip
        store.write_tier2(job.id, str(inv.name[pos[job.id]]), job.row, job.config_hash, values, outcome.status, outcome.error or "")
        rows[job.id]["status"] = outcome.status if outcome.status == "complete" else f"failed: {outcome.error}"
        stage.runs += 1
        stage.wall_time_s += outcome.wall_time_s or 0.0
        stage.estimate_s += outcome.estimate_s or job.estimate_s
        if outcome.status == "complete":
            stage.complete += 1
        else:
            stage.failed += 1

    T2.execute(todo, task, commit, client, o.workers, progress, worker_init)
    for pid, prev in store.tier2_rows().items():  # the failures of this run and of the runs it resumes
        if prev["status"] == "failed" and pid in pos:
            stage.errors.append(RowError(int(inv.row[pos[pid]]), "tier2", pid, prev["error"] or "failed"))
    return stage


def _retire_stale_tier2(inv: Inventory, records: dict, settings: Settings, o: ScreenOptions, store: Store) -> None:
    """Move every stored Tier 2 row whose key is not its pond's current Tier 2 key (the pond, its
    record or the record's content changed, or it has no record now) to the store's history: it is
    never an answer again, whether or not the pond is run again in this screen."""
    stored = store.tier2_rows()
    ids = [pid for pid in stored if pid in set(inv.id)]
    now = T2.current_keys(inv, ids, records, settings, o.tier2_config)
    store.retire([pid for pid in ids if now.get(pid) != stored[pid]["config_hash"]], 2)


def _merge_tier2(res: dict, store: Store) -> dict:
    """Add the stored Tier 2 results (current ones only: :func:`_retire_stale_tier2` has moved the
    others to the history) and the final verdict (Tier 2 where it ran, else Tier 1) to the result
    columns; returns ``{pond id: Tier 2 utilisation}`` of the ponds it ran."""
    t2 = store.tier2_rows()
    for c in CSV_TIER2:
        res[c] = [t2.get(pid, {}).get(c) if t2.get(pid, {}).get("status") == "complete" else None for pid in res["id"]]
    res["final_verdict"] = [v2 if v2 else v1 for v1, v2 in zip(res["verdict"], res["tier2_verdict"])]
    for k, pid in enumerate(res["id"]):
        if pid in t2:
            res["tier"][k] = 2 if t2[pid]["status"] == "complete" else res["tier"][k]
            res["tier2"][k] = t2[pid]["status"] if t2[pid]["status"] == "complete" else f"failed: {t2[pid]['error']}"
    return {pid: r["tier2_utilisation"] for pid, r in t2.items() if r["status"] == "complete" and r["tier2_utilisation"] is not None}


def _summary(res, queue, inv, errors, skipped, worst_n, out, wall, settings, inv_warnings, t2: Tier2Stage, u2: dict) -> ScreenResult:
    ut = np.array([np.inf if v is None else v for v in res["utilisation"]], float)
    order = np.argsort(-ut)[:worst_n]
    worst = [{c: res[c][k] for c in ("id", "name", "period_s", "wave_height_m", "freeboard_m", "utilisation", "verdict")} for k in order]
    bad_rows = {e.row for e in errors}
    common = max(set(res["spectrum"]), key=res["spectrum"].count) if res["spectrum"] else None
    band = tuple(references.demand(common, settings.base, settings.damping).peak_band_s) if common else None
    return ScreenResult(
        rows=len(bad_rows | {int(r) for r in inv.row}), screened=len(res["id"]), skipped_resume=skipped, failed_rows=len(bad_rows),
        verdicts={v: res["verdict"].count(v) for v in VERDICTS}, tier2_candidates=queue["candidates"],
        tier2_queued=len(queue["rows"]), tier2_budget_hours=float(sum(r["est_cost_h"] for r in queue["rows"])), wall_time_s=wall,
        out=str(out), worst=worst, inventory_warnings=list(inv_warnings), common_spectrum=common, common_peak_band_s=band, columns=res,
        settings=settings, tier2_runs=t2.runs, tier2_complete=t2.complete, tier2_failed=t2.failed, tier2_skipped_resume=t2.skipped_resume,
        tier2_wall_time_s=t2.wall_time_s, tier2_estimate_s=t2.estimate_s, tier2_utilisation=u2,
        verdicts_by_tier={"tier1": {v: res["verdict"].count(v) for v in VERDICTS},
                          "tier2": {v: res["tier2_verdict"].count(v) for v in VERDICTS},
                          "final": {v: res["final_verdict"].count(v) for v in VERDICTS}},
    )  # fmt: skip


def _escalate(res, mode, threshold, tier2_max, budget_h, inv, durations: dict | None = None) -> dict:
    """The Tier 2 candidates, ranked by utilisation and cut by the count and the budget (each
    pond's cost estimated for its record's duration, 60 s where it has none)."""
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
    dur = np.array([(durations or {}).get(res["id"][k], 60.0) for k in idx], float)
    wave = np.array([res["wave_height_m"][k] for k in idx], float)
    cost = tier2_cost_hours(depth, fb, W, T1, dur, wave) if idx.size else np.array([])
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
    for c in CSV_COLUMNS:
        v = res[c]
        if c in TEXT_COLUMNS or c in INT_COLUMNS or c == "final_verdict":
            cols.append(["" if x is None else x for x in v])
        else:
            cols.append([fmt(x) if x is not None else "" for x in v])
    with atomic_writer(path) as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        w.writerows(zip(*cols))


def _write_queue(queue: dict, path: Path) -> None:
    with atomic_writer(path) as f:
        w = csv.writer(f)
        w.writerow(["rank", "id", "utilisation", "verdict", "est_cost_h", "status"])
        for r in queue["rows"]:
            w.writerow([r["rank"], r["id"], f"{r['utilisation']:.4g}", r["verdict"], f"{r['est_cost_h']:.3g}", r["status"]])
