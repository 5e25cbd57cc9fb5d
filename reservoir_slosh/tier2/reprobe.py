"""``reservoir-slosh probe DIR``: the probes of a finished SPH run recomputed from its snapshots
with the run's own code (:func:`reprobe`), after checking that the folder's plan, section and
snapshots are of one run (a damaged or edited folder is an :class:`InputError`, never particles
built at a spacing or crest the snapshots do not have)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..geometry import Section
from ..runfolder import TIER2_RESULT
from ..sph.scene import build_particles, crest_bed
from . import probes as PR
from .plan import Plan
from .run import UNREADABLE, npz_arrays, write_probes


def _folder_kind(out: Path) -> str | None:
    """What a run folder's ``tier2.json`` says it holds: ``"swe"`` (the shallow-water model's
    answer), ``"suite"`` (a record suite's combination), ``"sph"``, or None where there is no
    readable summary (a run that did not finish, or no run folder)."""
    try:
        s = json.loads((out / TIER2_RESULT).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(s, dict):
        return None
    return "suite" if s.get("kind") == "suite" else s.get("model")


def reprobe(out: Path) -> Path:
    """Recompute the probes from the saved snapshots with the same code (``reservoir-slosh probe``);
    writes ``probes_from_snapshots.csv`` and returns its path."""
    out = Path(out)
    kind = _folder_kind(out)
    if kind == "swe":
        raise InputError("RUN_DIR", str(out), "an SPH run folder with snapshots (this one holds the shallow-water model's answer: no particles "
                         "to probe again; its shoreline histories are in shallow_water.csv)")  # fmt: skip
    if kind == "suite":
        raise InputError("RUN_DIR", str(out), "one record's run folder (this is a record suite's: each record's run is in records/<record>/)")
    for f in ("plan.json", "reference.json", "section.json"):
        if not (out / f).is_file():
            raise InputError("RUN_DIR", str(out), f"a Tier 2 run folder (missing {f})")
    snaps = sorted((out / "snapshots").glob("*.npz"))
    if not snaps:
        raise InputError("RUN_DIR", str(out), "a run folder with snapshots/")
    try:
        plan = Plan.from_dict(json.loads((out / "plan.json").read_text(encoding="utf-8")))
        section = Section.from_dict(json.loads((out / "section.json").read_text(encoding="utf-8")))
        ref = json.loads((out / "reference.json").read_text(encoding="utf-8"))
        first = _read_snapshot(out, snaps[0])
        _plan_fits_snapshots(plan, section, first)  # before building particles at the plan's spacing
        geom = PR.ProbeGeometry.from_plan(section, plan, build_particles(section, plan.spacing_m, crest=plan.crest_m))
        geom.from_reference(ref)
    except (ValueError, KeyError, TypeError, OverflowError) as e:
        raise InputError("RUN_DIR", str(out), f"a Tier 2 run folder written by this tool ({type(e).__name__} reading it: {e})") from None
    lid = plan.lid_height_m is not None
    rows = []
    for k, sp in enumerate(snaps):
        arrays = first if k == 0 else _read_snapshot(out, sp)
        m = PR.measure(arrays["x"].astype(float), arrays["z"].astype(float), arrays["rho"].astype(float), arrays["m"], arrays["p"].astype(float),
                       arrays["is_wall"], geom)  # fmt: skip
        rows.append(m.row(float(arrays["t"])))
    return write_probes(out, rows, plan, lid, "probes_from_snapshots.csv")


def _read_snapshot(out: Path, sp: Path) -> dict:
    """One snapshot as this tool writes it (each field present, one length, every number finite),
    else an :class:`InputError` naming it."""
    try:
        arrays = npz_arrays(sp, ("x", "z", "rho", "m", "p", "is_wall", "t"))
        if len({arrays[k].shape for k in ("x", "z", "rho", "m", "p", "is_wall")}) != 1 or arrays["t"].size != 1:
            raise ValueError("its arrays differ in length")
        bad = [k for k in ("x", "z", "rho", "m", "p", "t") if not np.isfinite(arrays[k]).all()]
        if bad:
            raise ValueError(f"{', '.join(bad)} not all finite numbers")
    except UNREADABLE as e:
        raise InputError("RUN_DIR", str(out), f"a run folder whose snapshots this tool wrote ({sp.name}: {type(e).__name__}: {e})") from None
    return arrays


#: how a run's first snapshot matches its plan: the fluid fills the wet area at the plan's spacing
#: (the lattice, then packing), within this factor of the area over the spacing squared; the wall
#: particles lie within this many spacings of the bed polyline's extent (their layers, measured: 3)
FILL_FACTOR = 2.0
WALL_REACH = 5.0


def _plan_fits_snapshots(plan: Plan, section: Section, first: dict) -> None:
    """Raise ValueError where ``plan.json`` and ``section.json`` cannot be the snapshots' run (an
    edited or mixed folder): checked before particles are built from them, which a wrong spacing
    or crest can make endless or larger than the memory."""
    dx = float(plan.spacing_m)
    if not (math.isfinite(dx) and dx > 0):
        raise ValueError(f"plan.json's spacing_m {dx!r} is no positive length")
    wall = first["is_wall"].astype(bool)
    fluid = int((~wall).sum())
    expected = section.area / dx**2
    if not expected / FILL_FACTOR <= fluid <= expected * FILL_FACTOR:
        raise ValueError(f"plan.json's spacing {dx:g} m fills the wet area with about {expected:.3g} particles; the first snapshot holds {fluid:,}")
    bed = crest_bed(section, tuple(float(c) for c in plan.crest_m), plan.platform_m)
    if not wall.any() or not np.isfinite(bed).all():
        raise ValueError("the plan's crest and the section make no bed the snapshots' walls follow")
    x, z = first["x"][wall], first["z"][wall]
    box, walls = (bed[:, 0].min(), bed[:, 0].max(), bed[:, 1].min(), bed[:, 1].max()), (x.min(), x.max(), z.min(), z.max())
    if max(abs(float(a) - float(b)) for a, b in zip(box, walls)) > WALL_REACH * dx:
        raise ValueError(f"the bed of plan.json and section.json spans x {box[0]:.4g}..{box[1]:.4g} m, z {box[2]:.4g}..{box[3]:.4g} m; "
                         f"the first snapshot's walls x {walls[0]:.4g}..{walls[1]:.4g} m, z {walls[2]:.4g}..{walls[3]:.4g} m")  # fmt: skip
