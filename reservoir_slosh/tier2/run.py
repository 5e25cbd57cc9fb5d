"""Tier 2 run: the SPH model of the section under the record, into a run folder.

:func:`execute` takes a Tier 1 result and a plan (``plan.py``), builds the particles with the
overflow zone, settles them, integrates block by block recording the probes (``probes.py``),
saves snapshots every ``plan.snapshot_interval_s`` and a checkpoint every
``plan.checkpoint_interval_s`` of wall time, and returns the :class:`~.results.Tier2Result`
(written as ``tier2.json``). ``Ctrl-C`` writes a checkpoint and the partial probes and
re-raises; ``execute(..., resume=True)`` continues from it to the same answer. ``out`` is the
staging folder of a :class:`~reservoir_slosh.runfolder.RunFolder`.

A run continues from its checkpoint only with the inputs it started with: ``inputs.json`` keeps
the run's input key (:mod:`reservoir_slosh.config.keys`: the config, the content of every file it
reads, the tool version) and :func:`check_resume` refuses a resume whose key differs, saying what
changed; the plan is made again from the config (the cost guards apply) and must equal the
interrupted run's.

Run folder::

    inputs.json  config.resolved.yaml  plan.json  section.json  reference.json (the settled still-water zero of the probes)
    probes.csv  tier2.json  checkpoint.npz  checkpoint_probes.npy
    snapshots/NNNNN.npz   (t, x, z, u, w, rho, m, p, is_wall)

``reservoir-slosh probe DIR`` recomputes the probes from the snapshots: :mod:`.reprobe`.
"""

from __future__ import annotations

import csv
import json
import math
import time
import zipfile
from pathlib import Path

import numpy as np

from ..config.checks import refuse_suite
from ..config.keys import KEY_FILE, InputKey, read_key
from ..errors import InputError, SolverError
from ..geometry import Section
from ..jsonio import dumps
from ..provenance import Provenance
from ..rom.response import modal_time_history
from ..rom.response import verdict as verdict_of
from ..runfolder import TIER2_RESULT, atomic_writer, write_text_atomic
from ..sph.interrupt import uninterrupted
from ..sph.identify import first_mode
from ..sph.scene import build_particles
from ..sph.state import check_state
from . import failure
from . import probes as PR
from . import uncertainty as UN
from .discrepancy import tier_discrepancy
from .plan import Plan, solver_settings
from .results import Tier2Result, Timing


def require_record(cfg: dict) -> None:
    """Tier 2 needs a time history: a spectrum-only config is bad input; a suite runs record by record (batch.suite_tier2)."""
    refuse_suite(cfg, "a single ground_motion.record for one Tier 2 run (assess --tier 2 runs a suite record by record: batch.suite_tier2)")
    if cfg["ground_motion"]["record"] is None:
        raise InputError("ground_motion.record", "missing (a design spectrum only)", "a ground-motion record for Tier 2 (a spectrum has no time history)")


def excitation(rec, vert):
    """Tank-frame excitation from the horizontal record and an optional vertical one."""
    from ..sph.solver import Excitation  # numba

    av = np.zeros(rec.n) if vert is None else vert.samples(rec.dt, rec.n)
    return Excitation(np.asarray(rec.acc, float), av, rec.dt)


def build(section, plan: Plan, exc, settle: bool = True):
    """Particles (packed), simulation (settled: ``plan.settle_s``) and probe geometry of a plan;
    the probes' zero is the settled still water. Returns (sim, geom, build seconds, settle seconds)."""
    from ..sph.solver import Simulation  # numba

    t0 = time.perf_counter()
    st = solver_settings(plan)
    P = build_particles(section, plan.spacing_m, crest=plan.crest_m, platform=plan.platform_m, lid=plan.lid_height_m, packed=True, h_factor=st.h_factor,
                        threads=st.threads)  # fmt: skip
    sim = Simulation(P, st, exc, depth=section.depth, sinks=plan.sinks_x_m, margin=4 * 2.2 * st.h_factor * plan.spacing_m)
    sim.ready_after_start_s = since_process_start()
    t1 = time.perf_counter()
    sim.settle_steps = sim.settle(plan.settle_s, 2.0 * plan.omega_1_rad_s) if settle and plan.settle_s > 0 else 0
    geom = PR.ProbeGeometry.from_plan(section, plan, sim.P)
    return sim, geom, t1 - t0, time.perf_counter() - t1


def since_process_start() -> float | None:
    """Seconds since this process started (Linux ``/proc``; ``None`` elsewhere)."""
    try:
        import os

        ticks = float(open("/proc/self/stat").read().rsplit(")", 1)[1].split()[19])
        uptime = float(open("/proc/uptime").read().split()[0])
        return uptime - ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def _write_json(path: Path, obj) -> None:
    write_text_atomic(path, dumps(obj))


def write_inputs(cfg: dict, section: Section, out: Path, key: InputKey | None) -> None:
    """A run folder's inputs: the input key (first), ``config.resolved.yaml``, ``section.json``."""
    import yaml

    if key is not None:
        _write_json(out / KEY_FILE, key.to_json())
    write_text_atomic(out / "config.resolved.yaml", yaml.safe_dump(cfg, sort_keys=False, allow_unicode=True))
    _write_json(out / "section.json", section.to_dict())


#: what reading a file this tool wrote (JSON, .npy, .npz) raises when the file is damaged, cut short or replaced
UNREADABLE = (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile)


def npz_arrays(p: Path, keys=None) -> dict:
    """The arrays ``keys`` (default: all) of the ``.npz`` archive ``p``, every one read (so a
    damaged archive raises here, one of :data:`UNREADABLE`); no pickles."""
    with np.load(p, allow_pickle=False) as d:
        return {k: d[k] for k in (d.files if keys is None else keys)}


def _read_checkpoint(out: Path) -> tuple[dict, dict, list]:
    """An interrupted run's checkpoint as this tool wrote it: the probes' still-water zero
    (``reference.json``), the particle state (``checkpoint.npz``, every array read, so a damaged
    archive shows here), the probe rows so far (``checkpoint_probes.npy``). A file that cannot be
    read so (damaged, cut short, replaced) is an :class:`InputError` naming it."""

    def rows_of(p: Path) -> list:
        r = np.load(p, allow_pickle=False)
        if r.ndim != 2:
            raise ValueError(f"probe rows of shape {r.shape}")
        return r.tolist()

    def state_of(p: Path) -> dict:
        d = npz_arrays(p)
        check_state(d)  # its numbers too: a NaN in it ran on as an SPH blow-up
        return d

    got = []
    for name, read in (("reference.json", lambda p: json.loads(p.read_text(encoding="utf-8"))), ("checkpoint.npz", state_of), ("checkpoint_probes.npy", rows_of)):
        try:
            got.append(read(out / name))
        except UNREADABLE as e:
            raise _damaged(out, name, e) from None
    return got[0], got[1], got[2]


def _damaged(out: Path, name: str, e: Exception) -> InputError:
    folder = out.parent if out.name.startswith(".partial") else out
    return InputError("--resume", str(folder), f"a run whose checkpoint can be read ({name}: {type(e).__name__}: {e}); run it afresh without --resume")


def _restore(sim, geom, out: Path) -> list:
    """The checkpoint of ``out`` (:func:`_read_checkpoint`) into ``sim`` and ``geom``; returns the probe rows."""
    ref, state, rows = _read_checkpoint(out)
    for name, apply in (("reference.json", lambda: geom.from_reference(ref)), ("checkpoint.npz", lambda: sim.restore(state))):
        try:
            apply()
        except (ValueError, KeyError, TypeError, IndexError) as e:
            raise _damaged(out, name, e) from None
    return rows


def execute(cfg: dict, tier1, plan: Plan, out: Path, vertical=None, progress=None, resume: bool = False,
            provenance: Provenance | None = None, key: InputKey | None = None) -> Tier2Result:  # fmt: skip
    """Run the Tier 2 ``plan`` of ``cfg`` (validated) under ``tier1``'s processed record (and an
    optional ``vertical`` record) into ``out``; ``key`` (the run's input key) is written first, so
    that a checkpoint is never continued under other inputs (:func:`check_resume`). See the module
    docstring."""
    t_start = time.perf_counter()
    out = Path(out)
    section, rec = tier1.section, tier1.record
    (out / "snapshots").mkdir(parents=True, exist_ok=True)
    if not resume:
        write_inputs(cfg, section, out, key)
        _write_json(out / "plan.json", plan.to_dict())
    exc = excitation(rec, vertical)
    try:
        sim, geom, t_build, t_settle = build(section, plan, exc, settle=not resume)
    except SolverError as e:
        raise _failed(out, plan, str(e), None) from None
    if not resume:
        _write_json(out / "reference.json", {**geom.to_reference(), "settle_steps": sim.settle_steps})
    lid = plan.lid_height_m is not None
    rows: list = []
    if resume:
        rows = _restore(sim, geom, out)
        n_snap = len(list((out / "snapshots").glob("*.npz")))
    else:
        rows.append(_measure(sim, geom).row(0.0))
        _snapshot(sim, out, 0)
        n_snap = 1
        _checkpoint(sim, rows, out)  # from here on a Ctrl-C leaves a run that --resume continues
    t_loop = time.perf_counter()
    last_ckpt = t_loop

    def on_block(sim):
        nonlocal n_snap, last_ckpt
        rows.append(_measure(sim, geom).row(sim.t))
        with uninterrupted():  # a Ctrl-C during a write is raised after it (sph.interrupt): no half-written zip, then the checkpoint below
            if sim.t >= n_snap * plan.snapshot_interval_s - 0.5 * sim.dt:
                _snapshot(sim, out, n_snap)
                n_snap += 1
            if time.perf_counter() - last_ckpt > plan.checkpoint_interval_s:
                _checkpoint(sim, rows, out)
                last_ckpt = time.perf_counter()
        if progress:
            progress(sim.t, plan.duration_s, sim.step, sim.wall_time_s)

    try:
        sim.run_steps(int(math.ceil(plan.duration_s / sim.dt)), on_block)
    except KeyboardInterrupt:
        with uninterrupted():  # a second Ctrl-C waits for the checkpoint
            _checkpoint(sim, rows, out)
            write_probes(out, rows, plan, lid)
        raise
    except SolverError as e:
        write_probes(out, rows, plan, lid)
        raise _failed(out, plan, str(e), sim) from None
    _checkpoint(sim, rows, out)
    write_probes(out, rows, plan, lid)
    t_end = time.perf_counter()
    timing = Timing(plan.wall_time_estimate_s, t_build, t_settle, t_end - t_loop, t_end - t_start, sim.ready_after_start_s, sim.threads.describe())
    result = summarise(cfg, tier1, plan, sim, np.asarray(rows, float), timing, provenance)
    _write_json(out / TIER2_RESULT, result)
    return result


def _failed(out: Path, plan: Plan, message: str, sim) -> "Tier2Failed":
    """Write what a failed run leaves (``failure.json``, ``log.txt``, the state at failure; the
    plan and the partial probes are already there) and return the error to raise."""
    f = failure.describe(message, plan, sim)
    _write_json(out / "failure.json", f.to_json())
    if sim is not None:
        sim.save(out / "state_at_failure.npz")
    (out / "checkpoint.npz").unlink(missing_ok=True)  # a failed run is not resumed: it would fail again
    left = sorted(p.name for p in out.iterdir() if p.is_file() and not p.name.startswith("."))
    write_text_atomic(out / "log.txt", f.log(left + ["the Tier 1 result (tier1.json and its figures)"]))
    return Tier2Failed(f"{message}; {f.suggestion}", f)


class Tier2Failed(SolverError):
    """A Tier 2 run that stopped (:mod:`.failure`); ``failure`` says where and what to try next."""

    def __init__(self, message: str, failure_: "failure.Failure"):
        super().__init__(message)
        self.failure = failure_

    def __reduce__(self):  # picklable (a process pool or a Dask worker hands it back): both arguments
        return type(self), (str(self), self.failure)


def write_summary(out: Path, result: Tier2Result) -> None:
    """``tier2.json`` of a result (the answer of several resolutions replaces the first run's)."""
    _write_json(Path(out) / TIER2_RESULT, result)


def check_resume(out: Path, key: InputKey) -> None:
    """Refuse (:class:`InputError`, exit 2) to continue the interrupted run in ``out`` unless it
    started with the inputs of ``key`` (the message lists what changed) and its checkpoint can be read."""
    before = read_key(out)
    if before is None:
        raise InputError("--resume", str(out), f"a checkpoint that records its inputs ({KEY_FILE} is missing or damaged: written by an older "
                                               "version?); run without --resume to start again")  # fmt: skip
    changed = key.changes(before)
    if changed:
        shown = "; ".join(changed[:8]) + (f"; and {len(changed) - 8} more" if len(changed) > 8 else "")
        raise InputError("--resume", str(out), f"a checkpoint of the same inputs (changed since the interrupted run started: {shown}); "
                                               "run without --resume to start again")  # fmt: skip
    _read_checkpoint(Path(out))  # a damaged checkpoint is refused here, before the plan is printed or anything is built


def can_resume(stage: Path, key: InputKey) -> bool:
    """True if ``stage`` holds a readable checkpoint of a run started with the inputs of ``key``
    (a damaged one is not continued: the run starts again)."""
    before = read_key(stage)
    if not ((Path(stage) / "checkpoint.npz").is_file() and before is not None and not key.changes(before)):
        return False
    try:
        _read_checkpoint(Path(stage))
    except InputError:
        return False
    return True


#: plan fields that say how a run executes, not what it computes: they may change on a resume
_EXECUTION = ("checkpoint_interval_s", "warnings", "wall_time_estimate_s")


def check_same_plan(out: Path, plan: Plan) -> None:
    """Refuse a resume whose plan, made again from the same inputs, differs from the interrupted
    run's (``plan.json``) in anything but how it executes (threads, checkpoint interval)."""
    old, new = load_plan(out).to_dict(), plan.to_dict()
    for d in (old, new):
        for k in _EXECUTION:
            d.pop(k, None)
        d["settings"] = {k: v for k, v in d["settings"].items() if k != "threads"}
    diff = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
    if diff:
        raise InputError("--resume", str(out), f"a checkpoint of the same plan (the plan made now differs in {', '.join(diff)}); "
                                               "run without --resume to start again")  # fmt: skip


def load_plan(out: Path) -> Plan:
    """The plan of an interrupted run (to resume it exactly as it started)."""
    out = Path(out)
    if not (out / "checkpoint.npz").is_file() or not (out / "plan.json").is_file():
        raise InputError("--resume", str(out), "a run folder with checkpoint.npz and plan.json")
    return Plan.from_dict(json.loads((out / "plan.json").read_text(encoding="utf-8")))


def _measure(sim, geom) -> PR.Measurement:
    P = sim.P
    return PR.measure(P.x, P.z, P.rho, P.m, P.p, P.is_wall, geom)


def _snapshot(sim, out: Path, k: int) -> None:
    """Snapshot ``k`` (through a temporary file and a rename: a reader, or a resume counting the
    snapshots, never sees half of one)."""
    P = sim.P
    path = out / "snapshots" / f"{k:05d}.npz"
    tmp = path.with_name(f".{path.name}.tmp")  # not *.npz: never counted as a snapshot
    with open(tmp, "wb") as f:
        np.savez_compressed(f, t=sim.t, x=P.x.astype(np.float32), z=P.z.astype(np.float32),
                            u=P.u.astype(np.float32), w=P.w.astype(np.float32), rho=P.rho.astype(np.float32), m=P.m, p=P.p.astype(np.float32),
                            is_wall=P.is_wall, overflow_volume=sim.overflow_volume)  # fmt: skip
    tmp.replace(path)


def _checkpoint(sim, rows, out: Path) -> None:
    sim.save(out / "checkpoint.npz")
    tmp = out / "checkpoint_probes.tmp.npy"
    np.save(tmp, np.asarray(rows, float))
    tmp.replace(out / "checkpoint_probes.npy")


def write_probes(out: Path, rows, plan: Plan, lid: bool, name: str = "probes.csv") -> Path:
    """Write probe rows as CSV (atomically) and return the path."""
    path = out / name
    with atomic_writer(path) as f:
        w = csv.writer(f)
        w.writerow(PR.header(plan.stations_x_m, lid))
        for r in rows:
            w.writerow([f"{v:.6g}" for v in r])
    return path


def linear_history(tier1, plan: Plan, damping: float | None = None):
    """Tier 1's linear modal time history under the same record and over the same duration as the
    SPH run, at Tier 1's damping (``analysis.damping``) or at ``damping`` [of critical] (0: the
    inviscid linear theory of the fluid the SPH engine models, for a verification)."""
    rec = tier1.record
    zeta = tier1.settings.damping if damping is None else damping
    return modal_time_history(tier1.modal, rec.padded(plan.tail_s).acc, rec.dt, zeta, tier1.settings.g)


def summarise(cfg, tier1, plan: Plan, sim, rows: np.ndarray, timing: Timing, provenance: Provenance | None = None) -> Tier2Result:
    """The result of a finished run from its probe rows and final state."""
    section = tier1.section
    t = rows[:, PR.col("time_s")]
    ru = {s: rows[:, PR.col(f"runup_{s}_m")] for s in ("left", "right")}
    exc = {s: rows[:, PR.col(f"exceedance_{s}_m")] for s in ("left", "right")}
    ns = len(plan.stations_x_m)
    eta = rows[:, PR.ETA_FIRST : PR.ETA_FIRST + ns]
    events = PR.events(t, exc["left"], "left") + PR.events(t, exc["right"], "right")
    events.sort(key=lambda e: e["start_s"])
    fb = section.freeboard_m
    spread = {s: rows[:, PR.col(f"runup_spread_{s}_m")] for s in ("left", "right")}
    particle = {s: rows[:, PR.col(f"runup_particle_{s}_m")] for s in ("left", "right")}
    peaks = UN.bank_peaks(t, ru, spread, particle, 2 * math.pi / float(tier1.modal.omega_rad_s[-1]))
    runup_max = {s: peaks[s].peak_m for s in ru}
    vol = sim.overflow_volume
    vol_m = float(vol.sum())
    mass_now = float(np.sum(sim.P.m[~sim.P.is_wall]))
    mass_out = float(sim.overflow_mass.sum())
    util = max(runup_max[s] / fb[s] if fb[s] > 0 else math.inf for s in fb)
    verdict = "EXCEEDS" if (vol_m > 0 or events) else verdict_of(util, cfg["analysis"]["marginal_utilisation"])
    fm = first_mode(t, eta[:, 0], eta[:, 2], plan.omega_1_rad_s, t_start=plan.record_duration_s)  # the shore stations, free-decay tail
    lin = linear_history(tier1, plan)
    warnings = list(plan.warnings) + sim.flags()
    for side, zone, k in (("left", plan.overflow_zone[0], 0), ("right", plan.overflow_zone[1], 1)):
        if vol[k] > 0 and not zone:
            warnings.append(f"water overtopped the {side} crest, where Tier 1 did not expect it (no crest platform was built there): "
                            f"the volume is counted at the crest line; rerun with tier2.overflow_zone: both")  # fmt: skip
    if not fm.identified:
        warnings.append(f"omega_1 could not be identified from the free-decay tail ({fm.reason}): raise tier2.tail_s")
    level = UN.Level(plan.particles_per_depth, plan.spacing_m, runup_max, {s: peaks[s].own_uncertainty_m for s in peaks}, util, vol_m, len(events),
                     verdict, float(sim.wall_time_s), ".")  # fmt: skip
    unc = UN.combine([level], fb, cfg["analysis"]["marginal_utilisation"], cfg["tier2"]["overflow_tolerance"])
    free = linear_history(tier1, plan, damping=0.0)  # the fluid SPH models has no damping (tier2.discrepancy)
    disc = tier_discrepancy(tier1, lin, max(runup_max.values()), vol_m, len(events), fm.omega_rad_s, fm.damping_ratio, unc.uncertainty_m,
                            linear_undamped_m=free.rise_m())  # fmt: skip
    return Tier2Result(
        name=cfg.get("name", ""), tier1=tier1, plan=plan, section=section, rows=rows, linear=lin, verdict=verdict, runup_max_m=runup_max,
        utilisation=util, exceedance_events=tuple(events), overflow_m3_per_m_by_side={"left": float(vol[0]), "right": float(vol[1])},
        mass_balance={"initial_kg_per_m": sim.mass0, "in_basin_kg_per_m": mass_now, "overflowed_kg_per_m": mass_out,
                      "relative_error": (mass_now + mass_out - sim.mass0) / sim.mass0, "particles": sim.particle_account()},
        first_mode=fm, particles=int(sim.P.n), fluid_particles=int(sim.P.n_fluid), steps=int(sim.step),
        settle_steps=int(getattr(sim, "settle_steps", 0)), wall_time_s=float(sim.wall_time_s), max_density_variation=float(sim.max_var),
        max_density_variation_time_s=float(sim.max_var_t),
        discrepancy=disc, warnings=tuple(warnings), timing=timing, provenance=provenance, wall=sim.wall_report(), peaks=peaks, uncertainty=unc,
    )  # fmt: skip
