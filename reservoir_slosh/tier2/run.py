"""Tier 2 run: the SPH model of the section under the record, into a run folder.

``run(cfg, base, out)`` resolves the plan (``plan.py``), builds the particles with the
overflow zone, integrates block by block recording the probes (``probes.py``), saves
snapshots every ``plan.snapshot_interval_s`` and a checkpoint every
``plan.checkpoint_interval_s`` of wall time, and finally writes ``summary.json`` with
the verdict and the tier discrepancy (``discrepancy.py``). ``Ctrl-C`` writes a
checkpoint and the partial probes and re-raises; ``run(..., resume=True)`` continues from it.
``out`` is the staging folder of a :class:`~reservoir_slosh.runfolder.RunFolder`.

Run folder::

    config.resolved.yaml  plan.json  reference.json (the settled still-water zero of the probes)
    probes.csv  summary.json  checkpoint.npz
    snapshots/NNNNN.npz   (t, x, z, u, w, rho, m, p, is_wall)
    runup.png  snapshots.png  [animation.gif]  [vtk/*.vtk]
"""

from __future__ import annotations

import csv
import json
import math
import time
from pathlib import Path

import numpy as np

from ..errors import InputError
from . import probes as PR
from .plan import Plan, make_plan, solver_settings


def require_record(cfg: dict) -> None:
    """Tier 2 needs a time history: a spectrum-only config is bad input."""
    if cfg["ground_motion"]["record"] is None:
        raise InputError("ground_motion.record", "missing (a design spectrum only)", "a ground-motion record for Tier 2 (a spectrum has no time history)")


def prepare(cfg: dict, base: Path, tier1: dict | None = None):
    """Tier 1 result (computed unless given), records, section and plan of a validated assessment config."""
    from .. import api

    gm = cfg["ground_motion"]
    require_record(cfg)
    tier1 = tier1 if tier1 is not None else api.assess(cfg, base)
    section = tier1["_section"]
    rec = tier1["_record"]
    vert = api.load_record(gm["vertical"], base, 0.0) if gm.get("vertical") else None
    plan = make_plan(cfg, section, tier1, rec.duration)
    return tier1, rec, vert, section, plan


def excitation(rec, vert):
    """Tank-frame excitation from the horizontal record and an optional vertical one."""
    from ..sph.solver import Excitation

    av = None
    if vert is not None:
        v = vert if math.isclose(vert.dt, rec.dt, rel_tol=1e-9) else vert.resampled(rec.dt)
        av = np.zeros(rec.n)
        k = min(rec.n, v.n)
        av[:k] = v.acc[:k]
    return Excitation(np.asarray(rec.acc, float), np.zeros(rec.n) if av is None else av, rec.dt)


def build(section, plan: Plan, exc, settle: bool = True):
    """Particles (packed), simulation (settled: ``plan.settle_s``) and probe geometry of a plan;
    the probes' zero is the settled still water."""
    from ..sph.scene import build_particles
    from ..sph.solver import Simulation

    platform = tuple(plan.crest_width_m if z else 0.0 for z in plan.overflow_zone)
    P = build_particles(section, plan.spacing_m, crest=plan.crest_m, platform=platform, lid=plan.lid_height_m,
                        packed=True, h_factor=plan.settings["h_factor"])  # fmt: skip
    sim = Simulation(P, solver_settings(plan), exc, depth=section.depth, sinks=plan.sinks_x_m, margin=4 * 2.2 * plan.settings["h_factor"] * plan.spacing_m)
    sim.settle_steps = sim.settle(plan.settle_s, 2.0 * plan.omega_1_rad_s) if settle and plan.settle_s > 0 else 0
    geom = PR.ProbeGeometry.from_plan(section, plan, sim.P)
    return sim, geom


def _write_json(path: Path, obj) -> None:
    from ..render.jsonout import dumps

    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(dumps(obj))
    tmp.replace(path)


def run(cfg: dict, base: Path, out: Path, progress=None, resume: bool = False, on_plan=None, config_file: Path | None = None,
        tier1: dict | None = None) -> dict:  # fmt: skip
    """Run Tier 2 into ``out``; returns the summary (with ``_`` keys for the renderers).
    ``tier1``: the Tier 1 result of the same config, if already computed."""
    import yaml

    out = Path(out)
    tier1, rec, vert, section, plan = prepare(cfg, base, tier1)
    if resume:
        if not (out / "checkpoint.npz").is_file():
            raise InputError("--resume", str(out), "a run folder with checkpoint.npz")
        plan = Plan.from_dict(json.loads((out / "plan.json").read_text()))
    if on_plan:
        on_plan(plan)
    (out / "snapshots").mkdir(parents=True, exist_ok=True)
    if not resume:
        (out / "config.resolved.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
        _write_json(out / "plan.json", plan.to_dict())
    exc = excitation(rec, vert)
    sim, geom = build(section, plan, exc, settle=not resume)
    if resume:
        ref = json.loads((out / "reference.json").read_text())
        geom.still_runup, geom.still_column = tuple(ref["still_runup_m"]), np.asarray(ref["still_column_m"])
    else:
        _write_json(out / "reference.json", {"still_runup_m": list(geom.still_runup), "still_column_m": list(map(float, geom.still_column)),
                                             "settle_steps": sim.settle_steps, "config_dir": str(Path(base).resolve())})  # fmt: skip
    lid = plan.lid_height_m is not None
    rows: list = []
    n_snap = 0
    if resume:
        sim.restore(out / "checkpoint.npz")
        rows = np.load(out / "checkpoint_probes.npy").tolist()
        n_snap = len(list((out / "snapshots").glob("*.npz")))
    else:
        rows.append(PR.row(0.0, _measure(sim, geom), lid))
        _snapshot(sim, out, 0)
        n_snap = 1
        _checkpoint(sim, rows, out)  # from here on a Ctrl-C leaves a run that --resume continues
    last_ckpt = time.perf_counter()

    def on_block(sim):
        nonlocal n_snap, last_ckpt
        rows.append(PR.row(sim.t, _measure(sim, geom), lid))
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
        _checkpoint(sim, rows, out)
        _write_probes(out, rows, plan, lid)
        raise
    _checkpoint(sim, rows, out)
    _write_probes(out, rows, plan, lid)
    summary = summarise(cfg, tier1, rec, section, plan, sim, np.asarray(rows, float))
    _write_json(out / "summary.json", {k: v for k, v in summary.items() if not k.startswith("_")})
    return summary


def _measure(sim, geom) -> dict:
    P = sim.P
    return PR.measure(P.x, P.z, P.rho, P.m, P.p, P.is_wall, geom)


def _snapshot(sim, out: Path, k: int) -> None:
    P = sim.P
    np.savez_compressed(out / "snapshots" / f"{k:05d}.npz", t=sim.t, x=P.x.astype(np.float32), z=P.z.astype(np.float32),
                        u=P.u.astype(np.float32), w=P.w.astype(np.float32), rho=P.rho.astype(np.float32), m=P.m, p=P.p.astype(np.float32),
                        is_wall=P.is_wall, overflow_volume=sim.overflow_volume)  # fmt: skip


def _checkpoint(sim, rows, out: Path) -> None:
    sim.save(out / "checkpoint.npz")
    tmp = out / "checkpoint_probes.tmp.npy"
    np.save(tmp, np.asarray(rows, float))
    tmp.replace(out / "checkpoint_probes.npy")


def _write_probes(out: Path, rows, plan: Plan, lid: bool, name: str = "probes.csv") -> Path:
    """Write probe rows as CSV (atomically) and return the path."""
    path = out / name
    tmp = path.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(PR.header(plan.stations_x_m, lid))
        for r in rows:
            w.writerow([f"{v:.6g}" for v in r])
    tmp.replace(path)
    return path


def linear_history(tier1: dict, rec, plan: Plan, g: float):
    """Tier 1 linear modal time history over the same duration as the SPH run."""
    from ..rom.response import modal_time_history

    return modal_time_history(tier1["_modal"], rec.padded(plan.tail_s).acc, rec.dt, tier1["damping"], g)


def summarise(cfg, tier1, rec, section, plan: Plan, sim, rows: np.ndarray) -> dict:
    """summary.json of a finished run."""
    from ..rom.response import verdict as verdict_of
    from ..sph.identify import first_mode
    from .discrepancy import tier_discrepancy

    t = rows[:, PR.col("time_s")]
    ru = {s: rows[:, PR.col(f"runup_{s}_m")] for s in ("left", "right")}
    exc = {s: rows[:, PR.col(f"exceedance_{s}_m")] for s in ("left", "right")}
    ns = len(plan.stations_x_m)
    eta = rows[:, PR.ETA_FIRST : PR.ETA_FIRST + ns]
    events = PR.events(t, exc["left"], "left") + PR.events(t, exc["right"], "right")
    events.sort(key=lambda e: e["start_s"])
    fb = {"left": section.freeboard_left, "right": section.freeboard_right}
    runup_max = {s: float(np.nanmax(ru[s])) for s in ru}
    vol = sim.overflow_volume
    vol_m = float(vol.sum())
    length = plan.pond_length_m
    mass_now = float(np.sum(sim.P.m[~sim.P.is_wall]))
    mass_out = float(sim.overflow_mass.sum())
    util = max(runup_max[s] / fb[s] if fb[s] > 0 else math.inf for s in fb)
    verdict = "EXCEEDS" if (vol_m > 0 or events) else verdict_of(util, cfg["analysis"]["marginal_utilisation"])
    # identified first mode: antisymmetric part of the shore stations over the free-decay tail
    fm = first_mode(t, eta[:, 0], eta[:, 2], plan.omega_1_rad_s, t_start=plan.record_duration_s)
    omega, zeta = fm.omega_rad_s, fm.damping_ratio
    g = cfg["analysis"]["g"]
    lin = linear_history(tier1, rec, plan, g)
    warnings = list(plan.warnings) + sim.flags()
    for side, zone, k in (("left", plan.overflow_zone[0], 0), ("right", plan.overflow_zone[1], 1)):
        if vol[k] > 0 and not zone:
            warnings.append(f"water overtopped the {side} crest, where Tier 1 did not expect it (no crest platform was built there): "
                            f"the volume is counted at the crest line; rerun with tier2.overflow_zone: both")  # fmt: skip
    if omega is None:
        warnings.append(f"omega_1 could not be identified from the free-decay tail ({fm.reason}): raise tier2.tail_s")
    summary = {
        "name": cfg.get("name", ""),
        "tier": 2,
        "status": "complete",
        "verdict": verdict,
        "section": section.describe(),
        "runup_max_m": runup_max,
        "freeboard_m": fb,
        "utilisation": util,
        "exceedance_events": events,
        "overflow_volume_m3_per_m": vol_m,
        "overflow_volume_m3_per_m_by_side": {"left": float(vol[0]), "right": float(vol[1])},
        "overflow_volume_m3": vol_m * length if length else None,
        "pond_length_m": length,
        "mass_balance": {
            "initial_kg_per_m": sim.mass0,
            "in_basin_kg_per_m": mass_now,
            "overflowed_kg_per_m": mass_out,
            "relative_error": (mass_now + mass_out - sim.mass0) / sim.mass0,
        },
        "omega_identified_rad_s": omega,
        "damping_ratio_identified": zeta,
        "particles": int(sim.P.n),
        "fluid_particles": int(sim.P.n_fluid),
        "steps": int(sim.step),
        "settle_steps": int(getattr(sim, "settle_steps", 0)),
        "wall_time_s": float(sim.wall_time_s),
        "max_density_variation": float(sim.max_var),
        "plan": plan.to_dict(),
        "tier1": {"verdict": tier1["verdict"], "wave_height_m": tier1["wave_height_m"], "utilisation": tier1["utilisation"]["max"]},
        "warnings": warnings,
    }
    summary["tier_discrepancy"] = tier_discrepancy(tier1, lin, summary, plan)
    summary["_rows"] = rows
    summary["_linear"] = lin
    summary["_section"] = section
    summary["_plan"] = plan
    return summary


def reprobe(out: Path) -> Path:
    """Recompute the probes from the saved snapshots with the same code (``reservoir-slosh probe``);
    writes ``probes_from_snapshots.csv`` and returns its path."""
    import yaml

    from .. import api, config

    out = Path(out)
    for f in ("plan.json", "reference.json", "config.resolved.yaml"):
        if not (out / f).is_file():
            raise InputError("RUN_DIR", str(out), f"a Tier 2 run folder (missing {f})")
    plan = Plan.from_dict(json.loads((out / "plan.json").read_text()))
    cfg = config.validate(yaml.safe_load((out / "config.resolved.yaml").read_text()))
    ref = json.loads((out / "reference.json").read_text())
    section = api.build_section(cfg["reservoir"], Path(ref.get("config_dir", out)))
    from ..sph.scene import build_particles

    geom = PR.ProbeGeometry.from_plan(section, plan, build_particles(section, plan.spacing_m, crest=plan.crest_m))
    geom.still_runup, geom.still_column = tuple(ref["still_runup_m"]), np.asarray(ref["still_column_m"])
    lid = plan.lid_height_m is not None
    rows = []
    snaps = sorted((out / "snapshots").glob("*.npz"))
    if not snaps:
        raise InputError("RUN_DIR", str(out), "a run folder with snapshots/")
    for sp in snaps:
        d = np.load(sp)
        m = PR.measure(d["x"].astype(float), d["z"].astype(float), d["rho"].astype(float), d["m"], d["p"].astype(float), d["is_wall"], geom)
        rows.append(PR.row(float(d["t"]), m, lid))
    return _write_probes(out, rows, plan, lid, "probes_from_snapshots.csv")
