"""Tier 2 over a record suite (docs/tier2.md, "Tier 2 over a record suite"): one Tier 2 run per
record (by the config's ``tier2.model``: SPH, the shallow-water model, or under ``auto`` the cheaper
valid one, record by record), each the workflow of ``assess --tier 2`` for that record alone, in its own run folder
``DIR/records/NN-<file>/``, run in parallel in a local process pool (or on Dask) with one thread
per run, as a screen runs its ponds (:mod:`.tier2`).

The suite's answer combines the records' run-ups per bank by the suite's rule
(:mod:`reservoir_slosh.motion.suite`: the mean, or the largest, with the records' log
dispersion), and their overflow volumes the same way; the verdict comes from the combined
utilisation (run-up / freeboard) against the thresholds, and is EXCEEDS whenever the combined
overflow is above zero (under a mean rule: whenever any record overflowed, the safe side).

A suite killed midway continues with ``--resume``: a record whose folder holds a complete run of
the same inputs (its ``inputs.json`` key) is read from its ``tier2.json``, not run again; an
interrupted one continues from its checkpoint; the others run.

:func:`into_folder` is the whole of it into a suite's folder (behind ``assess --tier 2`` of a
suite); :func:`screen_task` is a screen's pond, under a suite (``screen --records``) or one record.
"""

from __future__ import annotations

import copy
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import config
from ..config.keys import read_key
from ..motion import suite as S
from ..rom import response as resp
from ..runfolder import TIER1_RESULT, TIER2_RESULT, RunFolder, read_marker, write_text_atomic
from ..tier2.model_choice import MODEL_NAMES
from .tier2 import Job, Outcome, execute, outcome_of, pond_task, safe_name

#: the records' run folders, inside the suite's folder
FOLDER = "records"
KIND = "assess-suite"  # a suite's folder, used in place: records/ (a run folder each), tier1.json, tier2.json, report.html


@dataclass(frozen=True)
class RecordRun:
    """One record's Tier 2 run in a suite: its label (the file), its folder, what it gave, and
    whether this invocation ran it (``False``: read from a complete run of the same inputs)."""

    label: str
    folder: str
    outcome: Outcome
    ran: bool = True


@dataclass(frozen=True)
class SuiteTier2Result:
    """Tier 2 over a suite (module docstring)."""

    name: str
    rule: str
    statistic: str  # mean | max
    source: str
    runs: tuple[RecordRun, ...]
    runup_m: dict  # {"left", "right"}: the combined run-up [m]
    overflow_m3_per_m: float  # the combined overflow volume
    dispersion: dict  # {"left", "right"}: log standard deviation of the records' run-ups
    freeboard_m: dict
    utilisation: float
    marginal_utilisation: float
    verdict: str
    wall_time_s: float
    estimate_s: float
    tier1: object = field(default=None, repr=False)  # the suite's Tier 1 (tier1.suite.SuiteResult)

    @property
    def failed(self) -> list[RecordRun]:
        return [r for r in self.runs if r.outcome.status != "complete"]

    @property
    def models(self) -> dict[str, int]:
        """``{model: records}`` of the complete runs (``sph`` | ``swe``: the model of each record's verdict)."""
        out: dict[str, int] = {}
        for r in self.runs:
            if r.outcome.status == "complete":
                m = r.outcome.model or "sph"
                out[m] = out.get(m, 0) + 1
        return dict(sorted(out.items()))

    @property
    def models_text(self) -> str:
        """The models in words: "SPH", "the shallow-water model", or "SPH for 2, the shallow-water model for 5"."""
        m = self.models
        if len(m) <= 1:
            return MODEL_NAMES.get(next(iter(m), "sph"), "SPH")
        return ", ".join(f"{MODEL_NAMES.get(k, k)} for {n}" for k, n in m.items())

    @property
    def tier_discrepancy(self) -> dict | None:
        """The suite's Tier 2 against its Tier 1, each combined by the rule: per bank the Tier 2
        run-up over the Tier 1 height, and which tier's utilisation governs (the larger); ``None``
        without a Tier 1 suite or with a failed record."""
        t1 = self.tier1
        if t1 is None or self.failed:
            return None
        h1 = {"left": t1.height_left_m, "right": t1.height_right_m}
        ratio = {s: (self.runup_m[s] / h1[s] if h1[s] > 0 else None) for s in ("left", "right")}
        governs = "tier2" if self.utilisation > t1.check.utilisation else "tier1"
        text = " / ".join("-" if v is None else f"{v:.2f}" for v in ratio.values())
        return {"runup_over_tier1_height": ratio, "governs": governs, "tier1_utilisation": t1.check.utilisation,
                "short": f"{governs} governs; Tier 2 / Tier 1 {text} (left / right)"}  # fmt: skip

    def to_json(self) -> dict:
        t1 = self.tier1
        return {
            "name": self.name, "tier": 2, "kind": "suite", "verdict": self.verdict, "rule": self.rule, "statistic": self.statistic,
            "rule_source": self.source, "runup_max_m": dict(self.runup_m), "runup_dispersion_ln": dict(self.dispersion),
            "overflow_volume_m3_per_m": self.overflow_m3_per_m, "freeboard_m": dict(self.freeboard_m), "utilisation": self.utilisation,
            "marginal_utilisation": self.marginal_utilisation, "wall_time_s": self.wall_time_s, "estimate_s": self.estimate_s,
            "models": self.models, "tier_discrepancy": self.tier_discrepancy,
            "records": [{"record": r.label, "folder": r.folder, "ran_now": r.ran, "status": r.outcome.status, "verdict": r.outcome.verdict,
                         "model": r.outcome.model, "tier_discrepancy": r.outcome.tier_discrepancy,
                         "runup_max_m": r.outcome.runup_m_by_side, "utilisation": r.outcome.utilisation,
                         "overflow_volume_m3_per_m": r.outcome.overflow_m3_per_m, "runup_uncertainty_m": r.outcome.runup_uncertainty_m,
                         "wall_time_s": r.outcome.wall_time_s, "error": r.outcome.error} for r in self.runs],
            "tier1": None if t1 is None else {"verdict": t1.verdict, "wave_height_m": {"left": t1.height_left_m, "right": t1.height_right_m},
                                              "utilisation": t1.check.utilisation},
        }  # fmt: skip


def record_config(cfg: dict, k: int) -> dict:
    """The validated config of record ``k`` of ``cfg``'s suite alone (``ground_motion.record``),
    on one thread (the suite's runs share the cores)."""
    out = copy.deepcopy(cfg)
    out["ground_motion"]["record"] = out["ground_motion"]["records"][k]
    out["ground_motion"]["records"] = None
    out["ground_motion"]["suite"] = None  # the suite's file: each record is keyed by its own inputs, not by the others
    out["tier2"]["threads"] = 1
    return out


def record_folder(k: int, rec: dict) -> str:
    return f"{FOLDER}/{k + 1:02d}-{safe_name(Path(str(rec['file'])).stem)}"


def jobs(cfg: dict, base: Path, out: Path, estimate) -> list[Job]:
    """One :class:`~.tier2.Job` per record (``estimate(k, cfg) -> s``)."""
    js = []
    for k, rec in enumerate(cfg["ground_motion"]["records"]):
        rc = record_config(cfg, k)
        key = config.key_of(rc, base)
        folder = record_folder(k, rec)  # the job's id too: a record file may appear twice in a suite
        js.append(Job(folder, k + 2, k + 1, rc, str(base), str(out / folder), key.digest, float(estimate(k, rc))))
    return js


def stored(job: Job) -> Outcome | None:
    """The outcome of a complete run of the same inputs in the job's folder, or ``None``."""
    folder = Path(job.out)
    m = read_marker(folder)
    if m is None or m.get("status") != "complete":
        return None
    key = read_key(folder)
    if key is None or key.digest != job.config_hash:
        return None
    try:
        return Outcome.from_summary(job.id, json.loads((folder / TIER2_RESULT).read_text(encoding="utf-8")))
    except (OSError, ValueError, KeyError):
        return None


def run(cfg: dict, base: Path, out: Path, tier1_suite, estimate, workers: int | None = None, client=None, resume: bool = False,
        progress=None, worker_init=None, task=pond_task, inline: bool = False) -> SuiteTier2Result:  # fmt: skip
    """Every record's Tier 2 into ``out/records/`` and the suite's answer (module docstring); with
    ``inline`` the records run one after another in this process (a screen's pond, already in a
    worker of its own)."""
    t0 = time.perf_counter()
    js = jobs(cfg, Path(base), Path(out), estimate)
    label = {j.id: str(rec["file"]) for j, rec in zip(js, cfg["ground_motion"]["records"])}
    done: dict[str, RecordRun] = {}
    todo = []
    for j in js:
        o = stored(j) if resume else None
        if o is not None:
            done[j.id] = RecordRun(label[j.id], j.id, o, ran=False)
        else:
            todo.append(j)

    def on_outcome(job, outcome):
        done[job.id] = RecordRun(label[job.id], job.id, outcome)

    if inline:
        for k, j in enumerate(todo):
            on_outcome(j, task(j))  # the task never raises: a failure is its outcome
            if progress:
                progress(k + 1, len(todo))
    else:
        execute(todo, task, on_outcome, client=client, workers=workers, progress=progress, worker_init=worker_init)
    runs = tuple(done[j.id] for j in js)
    return combine(cfg, runs, tier1_suite, time.perf_counter() - t0, sum(j.estimate_s for j in todo))


def combine(cfg: dict, runs: tuple[RecordRun, ...], tier1_suite, wall_time_s: float = 0.0, estimate_s: float = 0.0) -> SuiteTier2Result:
    """The suite's Tier 2 answer from its records' runs (module docstring); a failed record makes
    the suite's answer unknown (verdict ``UNKNOWN``): the rule needs every record."""
    rule = cfg["ground_motion"]["suite_rule"]
    ok = [r.outcome for r in runs if r.outcome.status == "complete"]
    c1 = tier1_suite.check
    fb = {"left": c1.freeboard_left_m, "right": c1.freeboard_right_m}
    marginal = cfg["analysis"]["marginal_utilisation"]
    name = cfg.get("name", "")
    if len(ok) < len(runs):
        nan = float("nan")
        return SuiteTier2Result(name, rule, S.statistic(rule, len(runs)), S.RULES[rule].source, runs, {"left": nan, "right": nan}, nan,
                                {"left": nan, "right": nan}, fb, nan, marginal, "UNKNOWN", wall_time_s, estimate_s, tier1_suite)  # fmt: skip
    ru = {s: S.combine([o.runup_m_by_side[s] for o in ok], rule)[0] for s in ("left", "right")}
    how = S.statistic(rule, len(ok))
    vol = S.combine([o.overflow_m3_per_m for o in ok], rule)[0]
    u = resp.utilisation(ru["left"], ru["right"], fb["left"], fb["right"])[2]
    verdict = "EXCEEDS" if vol > 0 else str(resp.verdict(u, marginal))
    disp = {s: S.log_dispersion([o.runup_m_by_side[s] for o in ok]) for s in ("left", "right")}
    return SuiteTier2Result(name, rule, how, S.RULES[rule].source, runs, ru, vol, disp, fb, float(u), marginal, verdict, wall_time_s, estimate_s,
                            tier1_suite)  # fmt: skip


def into_folder(cfg: dict, base, out, tier1_suite, estimate, *, force: bool = False, resume: bool = False, workers: int | None = None, client=None,
                progress=None, worker_init=None, inline: bool = False, config_file=None, on_print=None) -> SuiteTier2Result:  # fmt: skip
    """Tier 2 over the record suite of ``cfg`` (its records scaled as ``tier1_suite`` took them:
    ``api.scaled_suite_config``) into the folder ``out``, used in place so that a killed suite
    resumes record by record: :func:`run` (``workers`` at a time, on Dask with ``client``, or one
    after another in this process with ``inline``; ``resume`` reads the complete records of the
    same inputs), then the suite's ``tier2.json`` and ``report.html`` (with ``on_print``, its A4
    print ``report.pdf``, the layout handed to ``on_print``)."""
    from ..jsonio import dumps
    from ..render.pdf import print_report
    from ..render.report import write_suite_report

    out = Path(out)
    folder = RunFolder(out, KIND, force=force, resume=resume)
    try:
        folder.claim()
        folder.record(FOLDER, TIER1_RESULT, TIER2_RESULT, "report.html", "report.pdf", "spectra.png", "config.resolved.json")
        t2 = run(cfg, base, out, tier1_suite, estimate, workers=workers, client=client, resume=resume, progress=progress, worker_init=worker_init,
                 inline=inline)  # fmt: skip
        write_text_atomic(out / TIER2_RESULT, dumps(t2))
        print_report(write_suite_report(out, tier1_suite, cfg, config_file, tier2=t2), on_print)
        folder.record(status="complete")
    finally:
        folder.release()
    return t2


def screen_task(job: Job) -> Outcome:
    """A screen's pond (``batch.tier2.pond_task`` for one record). Under a record suite: Tier 1
    over the suite, then :func:`into_folder` with the records one after another in this process
    (the screen runs its ponds in parallel); the records of a previous suite run in the pond's
    folder with the same inputs are read, not run again (each record keyed by its own inputs), so
    a killed screen loses only the record in flight. Never raises: a failure is the outcome."""
    if not job.cfg["ground_motion"].get("records"):
        return pond_task(job)
    from .. import api

    def run(t0):
        s = api.assess_suite(job.cfg, Path(job.base))
        again = (read_marker(Path(job.out)) or {}).get("kind") == KIND
        t2 = into_folder(api.scaled_suite_config(job.cfg, s.scaling), Path(job.base), job.out, s, lambda k, rc: 0.0, force=True, resume=again,
                         inline=True)  # fmt: skip
        return Outcome.from_suite(job.id, t2, job.cfg["reservoir"].get("length"), time.perf_counter() - t0)

    return outcome_of(job, run)
