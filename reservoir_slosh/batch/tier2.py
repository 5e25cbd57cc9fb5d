"""Tier 2 for the ponds of a screen that need it (``docs/screening.md``, "Tier 2 in a screen").

The escalated ponds (ranked, within ``--tier2-max`` and ``--tier2-budget-hours``) that have a
ground-motion record (``--record`` for the whole inventory, or the row's ``record`` column)
each become a :class:`Job`: the pond's assessment config, validated exactly as ``assess``
validates a YAML file, and its run folder ``DIR/tier2/<id>/``. :func:`execute` runs the jobs
with a task function the caller supplies (the CLI's: the same code path as ``assess --tier
2``), in a local process pool or on Dask, one task per pond and one thread per task, and
commits each :class:`Outcome` to the store as it arrives. A pond that fails is recorded with
its cause and never stops the others; a killed screen loses only the ponds in flight, and
``--resume`` skips every pond whose result is stored with the same inputs (an interrupted
pond continues from its run's checkpoint).
"""

from __future__ import annotations

import hashlib
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import config
from ..errors import InputError, InputErrors, ReservoirSloshError
from ..config.suite_file import is_suite
from .keys import tier2_key
from .worker_start import worker_start

#: folder of the per-pond run folders, inside the screen's --out
FOLDER = "tier2"
NEEDS_RECORD = "queued: needs an accelerogram for Tier 2 (give --record, or a record column in the inventory)"


@dataclass(frozen=True)
class Job:
    """One pond's Tier 2 run: its validated config and the folder it runs in."""

    id: str
    row: int  # the pond's row in the inventory file
    rank: int
    cfg: dict
    base: str  # the folder the config's relative paths start from
    out: str  # DIR/tier2/<id>
    config_hash: str  # the pond's Tier 2 key (batch.keys)
    estimate_s: float
    files: tuple = ()  # (config path, file name, content): the inputs a worker without the client's files needs (portable)


@dataclass(frozen=True)
class Outcome:
    """What a pond's Tier 2 run gave (picklable: it travels back from a worker)."""

    id: str
    status: str  # complete | failed
    verdict: str | None = None
    utilisation: float | None = None
    runup_max_m: float | None = None
    overflow_m3_per_m: float | None = None
    overflow_m3: float | None = None
    wall_time_s: float | None = None  # the whole task: Tier 1, plan, SPH, figures, report
    estimate_s: float | None = None  # the pond's plan's estimate of its Tier 2 run
    tier_discrepancy: str | None = None
    governs: str | None = None
    error: str | None = None
    runup_uncertainty_m: float | None = None  # the answer's numerical uncertainty (tier2.uncertainty)
    verdict_stable: str | None = None  # yes | no
    resolutions: str | None = None  # the particles per depth run, coarse to fine
    runup_m_by_side: dict | None = None  # {"left", "right"} [m]
    overflow_m3_per_m_by_side: dict | None = None  # {"left", "right"}
    swe_runup_m: float | None = None  # the shallow-water model's peak run-up (beside SPH, or alone)
    swe_verdict: str | None = None
    model: str | None = None  # the model of the verdict: sph | swe (tier2.model_choice); a suite's: every record's, or "sph+swe"
    suite: str | None = None  # a pond under a record suite: its rule, statistic and record count, e.g. "ec8: mean of 8"

    @staticmethod
    def from_summary(job_id: str, d: dict, wall_time_s: float | None = None) -> "Outcome":
        """The outcome a completed run's ``tier2.json`` (``d``) records: an SPH result's, or a
        shallow-water answer's (``model`` swe: its two grids are its resolutions)."""
        u = d.get("uncertainty") or {}
        sw = d.get("shallow_water")
        if d.get("model") == "swe":
            res = " ".join(f"{lv['cells']}c" for lv in sw["levels"])
        else:
            res = " ".join(f"{v['particles_per_depth']:.3g}" for v in (u.get("levels") or [])) or None
        td = d.get("tier_discrepancy") or {}
        stable = d.get("verdict_stable")
        return Outcome(job_id, "complete", d["verdict"], d["utilisation"], max(d["runup_max_m"].values()), d["overflow_volume_m3_per_m"],
                       d.get("overflow_volume_m3"), wall_time_s, (d.get("timing") or {}).get("estimate_s"),
                       td.get("short"), td.get("governs"),
                       runup_uncertainty_m=d.get("runup_uncertainty_m"), verdict_stable=None if stable is None else ("yes" if stable else "no"),
                       resolutions=res, runup_m_by_side=dict(d["runup_max_m"]), overflow_m3_per_m_by_side=dict(d["overflow_volume_m3_per_m_by_side"]),
                       swe_runup_m=max(sw["runup_max_m"].values()) if sw else None, swe_verdict=sw["verdict"] if sw else None,
                       model=d.get("model") or "sph")  # fmt: skip

    @staticmethod
    def from_suite(job_id: str, t2, length_m: float | None, wall_time_s: float | None = None) -> "Outcome":
        """The outcome of a pond's Tier 2 over a record suite (``t2``: a
        :class:`~.suite_tier2.SuiteTier2Result`): the rule's run-up per bank, its overflow, the
        verdict by the rule; failed (with the first record's error) when a record failed."""
        if t2.failed:
            r = t2.failed[0]
            return Outcome(job_id, "failed", error=f"{len(t2.failed)} of {len(t2.runs)} records failed; {r.label}: {r.outcome.error}",
                           wall_time_s=wall_time_s)  # fmt: skip
        vol = t2.overflow_m3_per_m
        td = t2.tier_discrepancy or {}
        return Outcome(job_id, "complete", t2.verdict, t2.utilisation, max(t2.runup_m.values()), vol, None if length_m is None else vol * length_m,
                       wall_time_s, t2.estimate_s or None, td.get("short"), td.get("governs"), runup_m_by_side=dict(t2.runup_m),
                       model="+".join(t2.models) or None, suite=f"{t2.rule}: {t2.statistic} of {len(t2.runs)}")  # fmt: skip

    @staticmethod
    def failed(job: Job, error: BaseException, wall_time_s: float | None = None) -> "Outcome":
        msg = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        return Outcome(job.id, "failed", error=f"{type(error).__name__}: {msg}", wall_time_s=wall_time_s)


def pond_task(job: Job) -> Outcome:
    """One pond of a screen: ``assess --tier 2`` of its config into its run folder, the same
    workflow (``workflow.pond``: an interrupted run of the same inputs continues, a stale one is
    replaced), on one thread (a pond under a record suite: ``suite_tier2.screen_task``). Never raises: a failure is the outcome, with its cause. Runs in a
    worker process (a local pool or Dask), which imports neither typer nor rich."""
    from .. import workflow

    def run(t0):
        r = workflow.pond(job.cfg, Path(job.base), job.out, Path(job.out) / "config.resolved.yaml")
        return Outcome.from_summary(job.id, r.to_json(), time.perf_counter() - t0)

    return outcome_of(job, run)


def outcome_of(job: Job, run) -> Outcome:
    """``run(t0)``'s outcome for ``job`` (``t0``: its start, ``time.perf_counter()``), or a failed
    one with the cause and the time taken when it raises a failure of the run (bad input, a
    blow-up, a file, arithmetic, memory): a pond's task never raises."""
    t0 = time.perf_counter()
    try:
        return run(t0)
    except (ReservoirSloshError, OSError, ValueError, ArithmeticError, MemoryError) as e:
        return Outcome.failed(job, e, time.perf_counter() - t0)


#: the longest id kept as its own folder name; a longer one is cut and hashed (a file name holds at
#: most 255 bytes, and the folder's files add their own names and a temporary suffix to it)
MAX_NAME_CHARS = 60
#: names Windows reserves for devices, with or without an extension (case-insensitive)
WINDOWS_RESERVED = frozenset({"CON", "PRN", "AUX", "NUL", *(f"COM{k}" for k in range(1, 10)), *(f"LPT{k}" for k in range(1, 10))})


def safe_name(pond_id: str) -> str:
    """A folder name for a pond id: letters, digits, ``-_.`` kept, anything else as ``_``, and a
    short hash when that changed the id, when the id is longer than ``MAX_NAME_CHARS`` (cut to it)
    and with ``_`` before a name Windows reserves (two ids never share a folder)."""
    s = re.sub(r"[^A-Za-z0-9._-]", "_", pond_id).strip(".") or "pond"
    if s.split(".")[0].upper() in WINDOWS_RESERVED:  # "aux.1" too: Windows reads the name before the first dot
        s = f"_{s}"
    if s != pond_id or len(s) > MAX_NAME_CHARS:
        s = f"{s[:MAX_NAME_CHARS]}-{hashlib.blake2b(pond_id.encode(), digest_size=4).hexdigest()}"
    return s


def record_block(record: str | None, record_config: str | Path | None) -> dict | None:
    """The inventory-wide ``record`` block: ``record_config`` (a YAML file holding the fields of
    a config's ``ground_motion.record`` block, its ``file`` relative to it) and/or ``record``
    (the file, overriding the snippet's). Validated like a config's record block."""
    if record is None and record_config is None:
        return None
    block: dict = {}
    base = Path(".")
    if record_config is not None:
        data, p = config.read_yaml(record_config, "--record-config")
        if isinstance(data, dict) and "record" in data and isinstance(data["record"], dict):
            data = data["record"]
        if not isinstance(data, dict):
            raise InputError("--record-config", str(record_config), "a YAML mapping of record fields (file, format, units, window_s, ...)")
        block = dict(data)
        base = p.parent
        if block.get("file") is not None:
            block["file"] = str((base / str(block["file"])).resolve())
    if record is not None:
        block["file"] = str(Path(record).resolve())
    if block.get("file") is None:
        raise InputError("--record-config", str(record_config), "a 'file' field (or give --record FILE)")
    errors: list = []
    out = config.validate_block(block, config.RECORD, "record", errors)
    if errors:
        raise InputErrors(errors)
    if not Path(out["file"]).is_file():
        raise InputError("--record", out["file"], "an existing record file")
    return out


def pond_config(inv, k: int, record: dict, settings, tier2: dict | None = None) -> dict:
    """The validated assessment config of pond ``k`` of ``inv`` (the inventory's geometry, the
    record, or a record suite (``config.suite_block``), the screen's Tier 1 settings and one thread:
    ``tier2.threads = 1``)."""
    fb = float(inv.freeboard[k])
    raw = {
        "name": str(inv.name[k] or inv.id[k]),
        "reservoir": {
            "bottom_width": float(inv.bottom_width[k]), "depth": float(inv.depth[k]), "slope": float(inv.theta_left[k]),
            "slope_right": float(inv.theta_right[k]), "freeboard": fb, "azimuth_deg": float(inv.azimuth_deg[k]),
        },
        "ground_motion": {k_: v for k_, v in record.items() if v is not None} if is_suite(record) else {"record": dict(record)},
        "analysis": {"damping": settings.damping, "marginal_utilisation": settings.marginal, "g": settings.g},
        "tier2": {"threads": 1, **(tier2 or {})},
    }  # fmt: skip
    L = inv.length[k]
    if L == L:  # not NaN
        raw["reservoir"]["length"] = float(L)
    cfg = config.validate(raw)
    config.check_cross_fields(cfg, Path(settings.base))
    return cfg


def current_keys(inv, ids, records: dict, settings, tier2: dict | None) -> dict[str, str]:
    """``{pond id: Tier 2 key}`` (``batch.keys``) of the ponds ``ids`` as they are now (the row,
    its record block and the record's content, the screen's settings); a pond with no record, or
    whose config cannot be built, has no key: no stored Tier 2 row is its answer."""
    pos = {pid: k for k, pid in enumerate(inv.id)}
    out = {}
    for pid in ids:
        if pid not in pos or records.get(pid) is None:
            continue
        try:
            out[pid] = tier2_key(pond_config(inv, pos[pid], records[pid], settings, tier2), settings.base)
        except (InputError, InputErrors):
            continue
    return out


def jobs(inv, queue_rows, records: dict, settings, out: Path, tier2: dict | None, estimate) -> tuple[list[Job], dict]:
    """The jobs of the queued ponds that have a record; returns (jobs, {id: reason}) where the
    reason says why a pond cannot run (no record, or a config error with its field)."""
    pos = {pid: k for k, pid in enumerate(inv.id)}
    out_jobs, skipped = [], {}
    for r in queue_rows:
        k = pos[r["id"]]
        rec = records.get(r["id"])
        if rec is None:
            skipped[r["id"]] = NEEDS_RECORD
            continue
        try:
            cfg = pond_config(inv, k, rec, settings, tier2)
            key = tier2_key(cfg, settings.base)
        except (InputError, InputErrors) as e:
            skipped[r["id"]] = f"failed: {str(e).splitlines()[0]}"
            continue
        out_jobs.append(Job(r["id"], int(inv.row[k]), r["rank"], cfg, settings.base, str(out / FOLDER / safe_name(r["id"])), key,
                            float(estimate(k, cfg))))  # fmt: skip
    return out_jobs, skipped


@dataclass
class Progress:
    done: int = 0
    failed: int = 0
    seconds: list = field(default_factory=list)


def execute(job_list: list[Job], task, on_outcome, client=None, workers: int | None = None, progress=None, worker_init=None) -> Progress:
    """Run ``task(job) -> Outcome`` for every job, in rank order: on Dask when ``client`` (a
    ``distributed.Client``) is given, else in a local process pool of ``workers`` processes
    (default: the cores). ``on_outcome(job, outcome)`` is called in this process as each result
    arrives (to commit it); a task that raises becomes a failed outcome, and so does one whose
    worker process dies (in a local pool: twice, the second time alone, :func:`_run_pool`; on Dask:
    as often as the scheduler's allowed failures), the others running on.
    ``worker_init`` is the local pool's initializer (picklable; the CLI's sets one thread)."""
    prog = Progress()

    def done(job, outcome):
        prog.done += 1
        prog.failed += outcome.status != "complete"
        if outcome.wall_time_s is not None:
            prog.seconds.append(outcome.wall_time_s)
        on_outcome(job, outcome)
        if progress:
            progress(prog.done, len(job_list))

    if not job_list:
        return prog
    if client is not None:
        _run_dask(job_list, task, done, client)
    else:
        _run_pool(job_list, task, done, workers, worker_init)
    return prog


class WorkerDied(RuntimeError):
    """A pond's worker process died while it ran (killed: out of memory, a signal; or crashed)."""


def _run_pool(job_list, task, done, workers, worker_init=None) -> None:
    """The jobs in a local process pool. A worker that dies (killed, out of memory, a crash) breaks
    the whole pool: every job in it raises ``BrokenProcessPool``. So the jobs not finished run again
    in a fresh pool: first the ones that may have been in flight (the earliest not finished: a pool
    takes its jobs in order), one at a time, so that a second death names its job, which fails
    alone ("its worker process died"); then the rest, in parallel again. A death that does not
    recur (another process's memory, a stray signal) fails nothing."""
    n = max(1, workers or os.cpu_count() or 1)
    todo = list(job_list)
    isolate = 0  # > 0: run the first ``isolate`` jobs one at a time
    while todo:
        batch = todo[:isolate] if isolate else todo
        finished, broken = _pool_round(batch, task, done, 1 if isolate else min(n, len(batch)), worker_init)
        left = [j for k, j in enumerate(batch) if k not in finished]
        rest = todo[len(batch):]
        if broken and isolate:  # one at a time, in order: the first job not finished was running when its worker died
            culprit = left.pop(0)
            done(culprit, Outcome.failed(culprit, WorkerDied("its worker process died while running it, twice (killed: out of memory? or "
                                                             "crashed); the other ponds ran on")))  # fmt: skip
            isolate = 0
        elif broken:
            isolate = min(n, len(left)) + 1  # the jobs in flight, and the one queued behind them
        else:
            isolate = 0
        todo = left + rest


def _pool_round(batch, task, done, width: int, worker_init) -> tuple[set, bool]:
    """Run ``batch`` in one pool of ``width`` processes; ``done`` for every job that finished (a
    task that raised is a failed outcome); returns (the positions finished, whether the pool broke)."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    with ProcessPoolExecutor(max_workers=width, mp_context=mp.get_context("spawn"), initializer=worker_start, initargs=(os.getpid(), worker_init)) as ex:
        unfinished = _gather({ex.submit(task, j): j for j in batch}, as_completed, done, retry=BrokenProcessPool)
    lost = {id(j) for j in unfinished}
    return {k for k, j in enumerate(batch) if id(j) not in lost}, bool(unfinished)


def _run_dask(job_list, task, done, client) -> None:
    """Each job as a :class:`PortableTask` (a Dask worker need not see the client's files): the
    job carries its input files, the worker runs it in a folder of its own and returns the run
    folder as bytes, which the client publishes into the job's folder."""
    from distributed import as_completed  # lazy: only a Dask run needs it

    portable = PortableTask(task)

    def unpack(job, result):
        if isinstance(result, Outcome):  # the task raised or its worker died (_gather made the outcome)
            return done(job, result)
        outcome, folder = result
        if folder is not None:
            publish_folder(job.out, folder, outcome.status == "complete")
        done(job, outcome)

    _gather({client.submit(portable, with_files(j), pure=False, key=f"tier2-{j.rank}-{j.config_hash}"): j for j in job_list}, as_completed,
            unpack)  # fmt: skip


def with_files(job: Job) -> Job:
    """``job`` carrying the content of every file its config names (config.keys: the fields marked
    ``file``), for a worker that cannot read them."""
    from dataclasses import replace

    key = config.key_of(job.cfg, job.base)
    files = tuple((p, Path(f["path"]).name, Path(f["path"]).read_bytes()) for p, f in sorted(key.files.items()))
    return replace(job, files=files)


@dataclass(frozen=True)
class PortableTask:
    """``task(job)`` on a worker that shares no file system with the client: the job's files are
    written into a temporary folder of the worker and the config pointed at them (the input key
    is the same: files are keyed by content), the run goes into a temporary folder, and the
    result is ``(outcome, the run folder as tar bytes)`` (``None`` if nothing was written)."""

    task: object

    def __call__(self, job: Job):
        import copy
        import io
        import tarfile
        import tempfile
        from dataclasses import replace

        from ..config.keys import set_field
        from ..runfolder import MARKER

        with tempfile.TemporaryDirectory(prefix="reservoir-slosh-task-") as tmp:
            tmp = Path(tmp)
            inputs = tmp / "inputs"
            inputs.mkdir()
            cfg = copy.deepcopy(job.cfg)
            for k, (path, name, data) in enumerate(job.files):
                f = inputs / f"{k:02d}" / name  # a folder each: two files of one name stay apart, and each keeps its name (reports, run folders)
                f.parent.mkdir()
                f.write_bytes(data)
                set_field(cfg, path, str(f))
            run = tmp / "run"
            outcome = self.task(replace(job, cfg=cfg, base=str(inputs), out=str(run), files=()))
            if not run.is_dir():
                return outcome, None
            buf = io.BytesIO()
            with tarfile.open(fileobj=buf, mode="w") as tar:
                for p in sorted(run.iterdir()):
                    if p.name != MARKER:
                        tar.add(p, arcname=p.name)
            return outcome, buf.getvalue()


def publish_folder(out: str, data: bytes, complete: bool) -> None:
    """Write a run folder a worker returned (tar bytes) into ``out``, through the run folder's
    staging and marker (``complete``: else marked failed)."""
    import io
    import tarfile

    from ..workflow import open_folder

    with open_folder(out).staging(status="complete" if complete else "failed") as stage, tarfile.open(fileobj=io.BytesIO(data), mode="r") as tar:
        tar.extractall(stage, filter="data")


def _gather(futs: dict, as_completed, done, retry=()) -> list:
    """``done(job, outcome)`` for each future as it completes (a local pool's or Dask's); a future
    that raised ``retry`` (a broken local pool) is not done: its job is returned, to run again."""
    unfinished = []
    for f in as_completed(list(futs)):
        j = futs[f]
        try:
            outcome = f.result()
        except retry:
            unfinished.append(j)
            continue
        except Exception as e:  # noqa: BLE001 - a dead or lost worker, or an unexpected error, fails this pond only
            outcome = Outcome.failed(j, e)
        done(j, outcome)
    return unfinished
