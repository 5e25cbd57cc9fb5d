"""Assessment configuration: the documented YAML schema, validated all at once.

Every field has a unit, a default and a range (``SCHEMA`` below is the single
source; ``docs/config.md`` is generated from it by ``reservoir-slosh schema``).
Unknown keys are rejected. All problems are collected and reported together,
each with its path, e.g. ``reservoir.depth: must be > 0 m, got -3``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from .errors import InputError, InputErrors
from .units import parse_slope


@dataclass(frozen=True)
class F:
    """One config field: kind, default (``REQUIRED`` if none), unit, range check, description."""

    kind: str  # number | int | str | slope | choice | list | map | bool | threads
    default: Any = None
    unit: str = ""
    doc: str = ""
    check: Callable[[Any], str | None] | None = None
    choices: tuple = ()
    sub: dict | None = None


REQUIRED = object()
#: a number written in a way YAML 1.1 leaves as text (``1e7``, ``+3``)
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def gt(lo):
    return lambda v: None if v > lo else f"> {lo:g}"


def ge(lo):
    return lambda v: None if v >= lo else f">= {lo:g}"


def within(lo, hi, open_lo=False, open_hi=False):
    """A range check with either end open or closed."""

    def c(v):
        ok = (lo < v if open_lo else lo <= v) and (v < hi if open_hi else v <= hi)
        return None if ok else f"in {'(' if open_lo else '['}{lo:g}, {hi:g}{')' if open_hi else ']'}"

    return c


def jra_level(v):
    from .motion.design import jra_level as norm

    return None if norm(v) is not None else "1, 2-I or 2-II"


def between(lo, hi, open_hi=False):
    def c(v):
        ok = lo <= v < hi if open_hi else lo <= v <= hi
        return None if ok else f"in [{lo:g}, {hi:g}{')' if open_hi else ']'}"

    return c


RECORD = {
    "file": F("str", REQUIRED, "", "Record file (K-NET/KiK-net, PEER AT2 or columns), relative to the config file."),
    "file_2": F("str", None, "", "Second horizontal component (for projection onto the section axis)."),
    "components_azimuth_deg": F("list", [0.0, 90.0], "deg", "Azimuths of file and file_2 (clockwise from north)."),
    "format": F("choice", "auto", "", "File format.", choices=("auto", "knet", "at2", "columns")),
    "units": F("choice", None, "", "Units of a column file.", choices=("g", "gal", "m/s2")),
    "dt": F("number", None, "s", "Time step of a column file without a time column.", within(1e-5, 1.0)),
    "column": F("int", None, "", "0-based acceleration column of a column file.", ge(0)),
    "time_column": F("int", None, "", "0-based time column of a column file.", ge(0)),
    "baseline": F("int", 0, "", "Baseline removal: 0 mean, 1 linear, 2 quadratic.", between(0, 2)),
    "bandpass_hz": F("list", None, "Hz", "Butterworth band-pass [f_low, f_high] (either may be null)."),
    "scale_to_pga": F("number", None, "m/s2", "Scale the (projected) record to this PGA.", gt(0)),
    "scale_to_pga_g": F("number", None, "g", "Scale the (projected) record to this PGA in g.", gt(0)),
    "tail_s": F("number", None, "s", "Free-vibration tail for the time history (default: 3 first-mode periods).", ge(0)),
    "window_s": F("list", None, "s", "Use only [t_start, t_end] of the record (before baseline correction and scaling)."),
}

SPECTRUM = {
    "type": F("choice", REQUIRED, "", "Spectrum type.", choices=("jra", "eurocode8", "asce7", "table")),
    "level": F("str", "2-I", "", "JRA: 1, 2-I or 2-II.", jra_level),
    "ground": F("str", None, "", "Ground type: JRA I-III (default II); Eurocode 8 A-E (default B)."),
    "zone": F("choice", "A", "", "JRA zone (c_Z: A 1.0, B 0.85, C 0.7).", choices=("A", "B", "C")),
    "ec8_type": F("int", 1, "", "Eurocode 8 spectrum type 1 or 2.", between(1, 2)),
    "agR_g": F("number", None, "g", "Eurocode 8 reference PGA on rock.", within(0.0, 2.0, True, True)),
    "importance": F("choice", "II", "", "Eurocode 8 importance class.", choices=("I", "II", "III", "IV")),
    "SDS_g": F("number", None, "g", "ASCE 7 S_DS.", within(0.0, 5.0, open_lo=True)),
    "SD1_g": F("number", None, "g", "ASCE 7 S_D1.", within(0.0, 5.0, open_lo=True)),
    "TL_s": F("number", None, "s", "ASCE 7 long-period transition T_L.", within(1.0, 100.0, open_lo=True)),
    "file": F("str", None, "", "Spectrum table file (period [s], Sa), relative to the config file."),
    "units": F("choice", "g", "", "Units of the table's Sa.", choices=("g", "gal", "m/s2")),
    "damping": F("number", 0.05, "", "Damping ratio the table is given at.", within(0.0, 0.5, True, True)),
}


#: keys that earlier versions accepted, with what to do instead (refused with that message)
REMOVED = {"contact_factor": "deleted (no longer a setting: the bed is a watertight wall, see wall_gap in docs/sph.md)"}


def _sph_numerics(alpha: tuple, cfl: tuple, c0: str) -> dict:
    """The SPH numerical settings shared by the ``tier2`` block and scene ``settings``
    (``sph.solver.Settings``); the two differ only in their defaults and documentation."""
    return {
        "h_factor": F("number", 2.0, "", "Smoothing length / spacing.", between(1.0, 3.0)),
        "alpha": F("number", alpha[0], "", alpha[1], between(0.0, 1.0)),
        "delta": F("number", 0.1, "", "delta-SPH coefficient.", between(0.0, 1.0)),
        "cfl": F("number", cfl[0], "", cfl[1], between(0.01, 3.0)),
        "c0": F("number", 0.0, "m/s", c0, ge(0)),
        "viscosity": F("number", 0.0, "m2/s", "Laminar kinematic viscosity, Morris et al. (1997) form (water: 1.0e-6; 0: inviscid, the default).", between(0.0, 1.0)),
        "no_slip": F("bool", False, "", "With a viscosity: the walls hold the water's velocity along them at zero (no-slip, Adami et al. 2012); otherwise free slip."),
        "wall_gap": F("number", 0.25, "", "No-penetration gap to the bed / spacing: a particle that would end a step closer to the bed "
                      "is put back and its velocity into the bed removed (0: off; docs/sph.md).", between(0.0, 0.5)),
        "threads": F("threads", "auto", "", "Threads of the SPH run: auto (chosen by measurement as it runs, docs/sph.md) or a number; "
                     "--threads overrides it, RESERVOIR_SLOSH_THREADS applies when it is auto."),
    }

LIMITS = {
    "max_memory_gb": F("number", 4.0, "GB", "Refuse a solve (Tier 1 exact FE or an SPH run) whose estimated peak memory is over this.", gt(0)),
    "max_tier1_time_s": F("number", 600.0, "s", "Refuse an exact FE solve whose estimated time is over this.", gt(0)),
    "max_tier2_time_h": F("number", 24.0, "h", "Refuse an SPH run whose estimated time (one core) is over this.", gt(0)),
    "max_disk_gb": F("number", 20.0, "GB", "Refuse an SPH run whose snapshots would take more disk than this.", gt(0)),
}

SCHEMA = {
    "name": F("str", "", "", "A name for the reservoir (shown in reports)."),
    "reservoir": F(
        "map",
        REQUIRED,
        doc="The cross-section.",
        sub={
            "bottom_width": F("number", None, "m", "Bed width L (give this or surface_width).", ge(0)),
            "surface_width": F("number", None, "m", "Free-surface width W at still water.", gt(0)),
            "depth": F("number", None, "m", "Still-water depth h.", gt(0)),
            "slope": F("slope", 0.0, "deg or 1:n", "Wall angle from the vertical, or bank slope '1:n'."),
            "slope_right": F("slope", None, "deg or 1:n", "Right wall, if different."),
            "freeboard": F("number", REQUIRED, "m", "Crest height above still water.", ge(0)),
            "freeboard_right": F("number", None, "m", "Right crest, if different.", ge(0)),
            "profile": F("str", None, "", "Surveyed bed profile CSV (x, z), instead of a trapezoid."),
            "water_level": F("number", None, "m", "Water level in the profile's datum (with profile)."),
            "length": F("number", None, "m", "Pond length along the embankment (for volumes).", gt(0)),
            "azimuth_deg": F("number", 0.0, "deg", "Azimuth of the section axis (clockwise from north).", between(-360, 360)),
            "crest_width": F("number", 3.0, "m", "Tier 2: crest width; water that crosses it has overflowed.", gt(0)),
            "lid_height": F("number", None, "m", "Tier 2: a lid (cover) this far above still water, over the whole surface.", gt(0)),
        },
    ),
    "ground_motion": F(
        "map",
        REQUIRED,
        doc="Either a design spectrum or a record.",
        sub={
            "spectrum": F("map", None, doc="A design spectrum.", sub=SPECTRUM),
            "record": F("map", None, doc="A ground-motion record.", sub=RECORD),
            "vertical": F("map", None, doc="Tier 2: vertical component (same fields as record; azimuth ignored).", sub=RECORD),
        },
    ),
    "analysis": F(
        "map",
        {},
        doc="Tier 1 settings.",
        sub={
            "modes": F("int", 3, "", "Number of sloshing modes.", between(1, 20)),
            "damping": F("number", 0.005, "", "Sloshing damping ratio (of critical).", between(0.0001, 0.2)),
            "mode_method": F("choice", "exact", "", "Natural-mode method.", choices=("exact", "table", "equivalent")),
            "combination": F("choice", "srss", "", "Modal combination.", choices=("srss", "abs")),
            "marginal_utilisation": F("number", 0.8, "", "Utilisation above which the verdict is MARGINAL.", between(0.1, 1.0)),
            "g": F("number", 9.81, "m/s2", "Gravitational acceleration.", between(9.7, 9.9)),
        },
    ),
    "tier2": F(
        "map",
        {},
        doc="Tier 2 (SPH) run; every value left empty is resolved by the documented rule (docs/tier2.md).",
        sub={
            "particles_per_depth": F("number", None, "", "Particles over the depth (default: the spacing rule).", between(4, 200)),
            "spacing_m": F("number", None, "m", "Particle spacing (overrides the rule and particles_per_depth).", gt(0)),
            "min_particles_per_depth": F("number", 8, "", "Spacing rule: at least this many particles over the depth.", between(4, 100)),
            "min_particles_over_freeboard": F("number", 2, "", "Spacing rule: at least this many particles over the smaller freeboard.", between(0, 20)),
            "min_particles_over_freeboard_overflow": F("number", 6, "", "Spacing rule where an overflow zone is built: at least this many particles "
                                                       "over the smaller freeboard (the overflow volume is within about 4 % from 5.6, docs/tier2.md).", between(0, 40)),
            "max_particles_per_depth": F("number", 30, "", "Spacing rule: never finer than this (caps the cost when the freeboard is tiny).", between(4, 400)),
            "tail_s": F("number", None, "s", "Free decay after the record (default: 2 first-mode periods, enough to identify omega_1).", ge(0)),
            "settle_s": F("number", None, "s", "Damped settling before the record (default 0.6 first-mode periods).", ge(0)),
            "stations_x_m": F("list", None, "m", "Extra free-surface stations (x from the section centre line)."),
            "snapshot_interval_s": F("number", None, "s", "Snapshot interval (default: T_1 / 8, at least 0.02 s)).", gt(0)),
            "checkpoint_interval_s": F("number", 30.0, "s", "Wall-clock time between checkpoints (for --resume).", gt(0)),
            "scheme": F("choice", "default", "", "SPH scheme (docs/sph.md).", choices=("default", "paper")),
            **_sph_numerics(
                alpha=(0.01, "Artificial viscosity (a little keeps splashing run-up stable)."),
                cfl=(0.5, "CFL number (measured stable to 1.0, docs/validation.md; 0.5 leaves a factor 2)."),
                c0="Speed of sound (0: automatic, max(20 sqrt(g f), sqrt(g h / 0.008)), tier2.plan.sound_speed).",
            ),
            "overflow_zone": F("choice", "auto", "", "Crest platform + sink: auto (where Tier 1 reaches half the freeboard), both, none.", choices=("auto", "both", "none")),
            "animation": F("bool", False, "", "Write animation.gif from the snapshots."),
            "vtk": F("bool", False, "", "Write the snapshots as VTK files (ParaView)."),
        },
    ),
    "limits": F("map", {}, doc="Cost guards: work estimated beyond these is refused before it starts (reservoir_slosh.limits).", sub=LIMITS),
}


def validate(data: Any, schema: dict | None = None, path: str = "") -> dict:
    """Return ``data`` with defaults filled in; raise :class:`InputErrors` listing every problem."""
    errors: list[InputError] = []
    out = validate_block(data, SCHEMA if schema is None else schema, path, errors)
    if errors:
        raise InputErrors(errors)
    return out


def validate_block(data, schema: dict, path: str, errors: list) -> dict:
    """One block of the config (``schema`` a mapping of :class:`F`) with defaults filled in; every
    problem is appended to ``errors`` with its full path."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        errors.append(InputError(path or "config", type(data).__name__, "a mapping of keys to values"))
        return {}
    out = {}
    for key in data:
        if key in REMOVED and key not in schema:
            errors.append(InputError(_join(path, str(key)), data[key], REMOVED[key]))
        elif key not in schema:
            errors.append(InputError(_join(path, str(key)), "unknown key", "one of: " + ", ".join(schema)))
    for key, f in schema.items():
        p = _join(path, key)
        if key not in data or data[key] is None:
            if f.default is REQUIRED:
                errors.append(InputError(p, "missing", "given" + (f" ({f.unit})" if f.unit else "")))
                continue
            if f.kind == "map" and f.default is not None:
                out[key] = validate_block(f.default, f.sub, p, errors)
            else:
                out[key] = f.default
            continue
        out[key] = _validate_value(data[key], f, p, errors)
    return out


def _validate_value(v, f: F, p: str, errors):
    unit = f" {f.unit}" if f.unit and f.kind in ("number", "int") else ""
    if f.kind == "map":
        return validate_block(v, f.sub, p, errors)
    if f.kind == "bool":
        if not isinstance(v, bool):
            errors.append(InputError(p, v, "true or false"))
        return v
    if f.kind in ("number", "int"):
        if isinstance(v, str) and _NUMBER.fullmatch(v.strip()):
            v = float(v)  # YAML 1.1 reads 1e7 (no dot, no sign on the exponent) as text
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            errors.append(InputError(p, v, "a number" + unit))
            return None
        if not math.isfinite(v):
            errors.append(InputError(p, v, "a finite number" + unit))
            return None
        if f.kind == "int" and int(v) != v:
            errors.append(InputError(p, v, "an integer"))
            return None
        v = int(v) if f.kind == "int" else float(v)
        if f.check:
            msg = f.check(v)
            if msg:
                errors.append(InputError(p, v, msg + unit))
        return v
    if f.kind == "choice":
        key = str(v)
        if key not in f.choices and key.upper() in f.choices:
            key = key.upper()
        if key not in f.choices:
            errors.append(InputError(p, v, "one of " + ", ".join(map(str, f.choices))))
        return key
    if f.kind == "threads":
        try:
            return parse_threads(v, p)
        except InputError as e:
            errors.append(e)
            return None
    if f.kind == "slope":
        try:
            return parse_slope(v, p)
        except InputError as e:
            errors.append(e)
            return None
    if f.kind == "list":
        if not isinstance(v, (list, tuple)):
            errors.append(InputError(p, v, "a list"))
        return list(v) if isinstance(v, (list, tuple)) else None
    if f.kind == "str":
        if not isinstance(v, (str, int, float)) or isinstance(v, bool):
            errors.append(InputError(p, v, "a text value"))
        elif f.check:
            msg = f.check(v)
            if msg:
                errors.append(InputError(p, v, msg))
        return str(v)
    raise AssertionError(f.kind)


def parse_threads(value, field: str = "threads"):
    """``"auto"`` or a positive integer (a config value, a CLI option or the environment)."""
    if value is None or (isinstance(value, str) and value.strip().lower() in ("", "auto")):
        return "auto"
    if isinstance(value, bool):
        raise InputError(field, value, "auto or a whole number of threads >= 1")
    try:
        f = float(str(value).strip())
    except ValueError:
        raise InputError(field, value, "auto or a whole number of threads >= 1") from None
    if not (f >= 1 and f == int(f) and f < 1e6):
        raise InputError(field, value, "auto or a whole number of threads >= 1")
    return int(f)


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def read_yaml(path: str | Path, what: str) -> tuple[Any, Path]:
    """The YAML document of ``path`` and its path (``what`` names it in errors). The file may be
    in any encoding :func:`~reservoir_slosh.textio.read_text` accepts; a key given twice in one
    mapping is an error (YAML would silently keep the last)."""
    import yaml

    from .textio import read_text

    p = Path(path)
    if not p.is_file():
        raise InputError(what, str(p), "an existing YAML file" + (" (this is a folder)" if p.is_dir() else ""))
    text = read_text(p, what)
    try:
        return yaml.load(text, Loader=_loader()), p
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        where = f"line {mark.line + 1}" if mark else what
        raise InputError(where, getattr(e, "problem", None) or str(e).splitlines()[0], "valid YAML", source=str(p)) from None
    except RecursionError:
        raise InputError(what, "nesting too deep", "a YAML config (docs/config.md)", source=str(p)) from None


_LOADER = None


def _loader():
    """yaml's safe loader, refusing a key that appears twice in one mapping."""
    global _LOADER
    if _LOADER is None:
        import yaml

        class Loader(yaml.SafeLoader):
            pass

        def mapping(loader, node, deep=False):
            seen = set()
            for key_node, _ in node.value:
                key = loader.construct_object(key_node, deep=deep)
                try:
                    dup = key in seen
                except TypeError:  # an unhashable key: the constructor reports it
                    dup = False
                if dup:
                    raise yaml.constructor.ConstructorError(None, None, f"the key {key!r} is given twice", key_node.start_mark)
                try:
                    seen.add(key)
                except TypeError:
                    pass
            return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)

        Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
        _LOADER = Loader
    return _LOADER


def load_any(path: str | Path) -> tuple[str, dict, Path]:
    """An assessment config (``"assess"``, it has a ``reservoir`` block) or an SPH scene
    (``"scene"``), validated; returns (kind, the resolved dict, the file's folder)."""
    data, p = read_yaml(path, "config")
    if isinstance(data, dict) and "reservoir" in data:
        return "assess", *load(p)
    return "scene", *load_scene(p)


def load(path: str | Path) -> tuple[dict, Path]:
    """Read and validate a YAML config; returns the resolved dict and the config's folder. Every
    problem of the fields and of their combinations is reported at once (:class:`InputErrors`)."""
    data, p = read_yaml(path, "config")
    cfg, errs = collect(data, SCHEMA, p.parent)
    if errs:
        raise InputErrors(errs)
    return cfg, p.parent


def collect(data: Any, schema: dict, base: Path) -> tuple[dict, list[InputError]]:
    """``data`` validated against ``schema`` (``SCHEMA`` or ``SCENE``) with defaults filled in, and
    every problem found: each field on its own, then the checks that combine fields or read the
    files a config names (relative to ``base``) for every block whose own fields are valid."""
    errors: list[InputError] = []
    cfg = validate_block(data, schema, "", errors)
    if isinstance(data, dict):
        errors += (cross_field_errors if schema is SCHEMA else scene_cross_field_errors)(cfg, base, errors)
    return cfg, errors


def check_cross_fields(cfg: dict, base: Path) -> None:
    """Raise :class:`InputErrors` for every problem of :func:`cross_field_errors`."""
    errs = cross_field_errors(cfg, base, [])
    if errs:
        raise InputErrors(errs)


def clean(errors: list, path: str) -> bool:
    """True if none of ``errors`` is at ``path`` or below it."""
    return not any(e.field == path or e.field.startswith(path + ".") for e in errors)


def _complete(cfg: dict, key: str, schema: dict, errors: list, path: str | None = None):
    """The block ``cfg[key]`` if it validated into a full mapping with no errors of its own, else None."""
    blk = cfg.get(key)
    path = path or key
    if not isinstance(blk, dict) or not clean(errors, path) or set(blk) != set(schema):
        return None
    return blk


def cross_field_errors(cfg: dict, base: Path, errors: list) -> list[InputError]:
    """The checks of an assessment config that involve several fields or the files it names
    (relative to ``base``), for every block with no field errors (``errors``)."""
    errs: list[InputError] = []
    r = _complete(cfg, "reservoir", SCHEMA["reservoir"].sub, errors)
    if r is not None:
        errs += _section_errors(r, base, "reservoir")
    gm = cfg.get("ground_motion")
    if isinstance(gm, dict) and clean(errors, "ground_motion"):
        if (gm.get("spectrum") is None) == (gm.get("record") is None):
            errs.append(InputError("ground_motion", "both or neither of spectrum/record", "exactly one of spectrum or record"))
    gsub = SCHEMA["ground_motion"].sub
    if isinstance(gm, dict):
        sp = _complete(gm, "spectrum", gsub["spectrum"].sub, errors, "ground_motion.spectrum")
        if sp is not None:
            errs += _spectrum_errors(sp, base, "ground_motion.spectrum")
        rec = _complete(gm, "record", gsub["record"].sub, errors, "ground_motion.record")
        if rec is not None:
            errs += _record_errors(rec, base, "ground_motion.record", "the config")
        vert = _complete(gm, "vertical", gsub["vertical"].sub, errors, "ground_motion.vertical")
        if vert is not None:
            if gm.get("record") is None:
                errs.append(InputError("ground_motion.vertical", "given without a horizontal record", "ground_motion.record as well"))
            errs += _record_errors(vert, base, "ground_motion.vertical", "the config")
    t2 = _complete(cfg, "tier2", SCHEMA["tier2"].sub, errors)
    if t2 is not None:
        if t2["min_particles_per_depth"] > t2["max_particles_per_depth"]:
            errs.append(InputError("tier2.min_particles_per_depth", t2["min_particles_per_depth"],
                                   f"<= tier2.max_particles_per_depth ({t2['max_particles_per_depth']:g})"))  # fmt: skip
        if t2["stations_x_m"] is not None and not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in t2["stations_x_m"]):
            errs.append(InputError("tier2.stations_x_m", t2["stations_x_m"], "a list of numbers (m)"))
    return errs


def _section_errors(r: dict, base: Path, path: str) -> list[InputError]:
    errs = []
    if r["profile"] is None:
        if r["depth"] is None:
            errs.append(InputError(f"{path}.depth", "missing", f"given (> 0 m) unless {path}.profile is used"))
        if (r["bottom_width"] is None) == (r["surface_width"] is None):
            errs.append(InputError(f"{path}.bottom_width", "both or neither of bottom_width/surface_width", "exactly one of them"))
    else:
        if r["water_level"] is None:
            errs.append(InputError(f"{path}.water_level", "missing", f"given with {path}.profile"))
        if not (base / r["profile"]).is_file():
            errs.append(InputError(f"{path}.profile", r["profile"], "an existing file (relative to the config)"))
    return errs


#: the ground types of each spectrum that has them
GROUND_TYPES = {"jra": ("I", "II", "III"), "eurocode8": ("A", "B", "C", "D", "E")}


def _spectrum_errors(sp: dict, base: Path, path: str) -> list[InputError]:
    errs = []
    t = sp["type"]
    need = {"eurocode8": ["agR_g"], "asce7": ["SDS_g", "SD1_g", "TL_s"], "table": ["file"], "jra": []}[t]
    for k in need:
        if sp[k] is None:
            errs.append(InputError(f"{path}.{k}", "missing", f"given for type {t}"))
    if t in GROUND_TYPES and sp["ground"] is not None:
        g = str(sp["ground"]).upper()
        g = {"1": "I", "2": "II", "3": "III"}.get(g, g) if t == "jra" else g
        if g not in GROUND_TYPES[t]:
            errs.append(InputError(f"{path}.ground", sp["ground"], f"one of {', '.join(GROUND_TYPES[t])} for type {t}"))
    if t == "table" and sp["file"] and not (base / sp["file"]).is_file():
        errs.append(InputError(f"{path}.file", sp["file"], "an existing file (relative to the config)"))
    return errs


def _record_errors(rec: dict, base: Path, path: str, relative_to: str) -> list[InputError]:
    errs = []
    for k in ("file", "file_2"):
        if k in rec and rec[k] is not None and not (base / rec[k]).is_file():
            errs.append(InputError(f"{path}.{k}", rec[k], f"an existing file (relative to {relative_to})"))
    if rec["scale_to_pga"] is not None and rec["scale_to_pga_g"] is not None:
        errs.append(InputError(f"{path}.scale_to_pga", "both scale_to_pga and scale_to_pga_g", "only one of them"))
    bp = rec["bandpass_hz"]
    if bp is not None and not (len(bp) == 2 and all(v is None or (_is_number(v) and v > 0) for v in bp)):
        errs.append(InputError(f"{path}.bandpass_hz", bp, "[f_low, f_high] in Hz (either may be null)"))
    az = rec["components_azimuth_deg"]
    if az is not None and not (len(az) == 2 and all(_is_number(v) and math.isfinite(v) for v in az)):
        errs.append(InputError(f"{path}.components_azimuth_deg", az, "two azimuths in degrees"))
    errs += _window_errors(rec, path)
    return errs


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _window_errors(rec: dict, path: str) -> list:
    w = rec.get("window_s")
    if w is None:
        return []
    ok = len(w) == 2 and all(_is_number(v) and math.isfinite(v) for v in w) and 0 <= w[0] < w[1]
    return [] if ok else [InputError(f"{path}.window_s", w, "[t_start, t_end] with 0 <= t_start < t_end (s)")]


def schema_markdown(schema: dict = SCHEMA, prefix: str = "") -> str:
    """The schema as a Markdown table (for ``docs/config.md``)."""
    rows = []
    for key, f in schema.items():
        p = _join(prefix, key)
        if f.kind == "map":
            rows.append(f"| `{p}` | section | | {'required' if f.default is REQUIRED else 'optional'} | {f.doc} |")
            rows.append(schema_markdown(f.sub, p))
            continue
        default = "required" if f.default is REQUIRED else ("" if f.default is None else f"`{f.default}`")
        rng = ""
        if f.check is not None:
            rng = f.check(float("nan")) or ""
        if f.choices:
            rng = ", ".join(map(str, f.choices))
        rows.append(f"| `{p}` | {f.unit} | {rng} | {default} | {f.doc} |")
    return "\n".join(r for r in rows if r)


# ---------------------------------------------------------------------- SPH scenes (reservoir-slosh simulate)
SCENE = {
    "name": F("str", "", "", "A name for the scene."),
    "section": F("map", REQUIRED, doc="The cross-section (same fields as `reservoir`).", sub=SCHEMA["reservoir"].sub),
    "resolution": F(
        "map",
        {},
        doc="Particle spacing.",
        sub={
            "particles_per_depth": F("int", 20, "", "Particles over the still-water depth.", between(4, 400)),
            "spacing_m": F("number", None, "m", "Particle spacing (overrides particles_per_depth).", gt(0)),
            "pack": F("bool", False, "", "Relax the particles against the walls before the run, as Tier 2 does (removes the still-water drift "
                      "of the lattice on the sloping banks of large sections; docs/sph.md)."),
        },
    ),
    "scheme": F("choice", "default", "", "SPH scheme: default, or paper (Ono et al. 2008; ignores h_factor, alpha, delta).", choices=("default", "paper")),
    "excitation": F(
        "map",
        REQUIRED,
        doc="free_decay, harmonic or record.",
        sub={
            "type": F("choice", REQUIRED, "", "Excitation type.", choices=("free_decay", "harmonic", "record")),
            "amplitude_m": F("number", None, "m", "free_decay: initial surface amplitude; harmonic: displacement amplitude.", gt(0)),
            "mode": F("int", 1, "", "free_decay: mode number of the initial surface.", between(1, 5)),
            "period_s": F("number", None, "s", "harmonic: period of the table motion.", gt(0)),
            "duration_s": F("number", None, "s", "Forcing duration (free_decay: whole run; default 8 periods).", gt(0)),
            "tail_s": F("number", None, "s", "Free decay after the forcing (default 6 first-mode periods).", ge(0)),
            "record": F("map", None, doc="record: a ground-motion record.", sub=RECORD),
        },
    ),
    "settings": F(
        "map",
        {},
        doc="Numerical settings (docs/sph.md).",
        sub={
            **_sph_numerics(
                alpha=(0.0, "Artificial viscosity."),
                cfl=(0.25, "CFL number (measured stable to 1.0; a warning above)."),
                c0="Speed of sound (0: automatic, 10 x sqrt(2 g h), sph.settings.auto_c0).",
            ),
        },
    ),
    "limits": F("map", {}, doc="Cost guards (same fields as the assessment's limits).", sub=LIMITS),
}


def load_scene(path: str | Path) -> tuple[dict, Path]:
    """Read and validate an SPH scene YAML (schema ``SCENE``); every problem at once."""
    data, p = read_yaml(path, "scene")
    cfg, errs = collect(data, SCENE, p.parent)
    if errs:
        raise InputErrors(errs)
    return cfg, p.parent


def scene_cross_field_errors(cfg: dict, base: Path, errors: list) -> list[InputError]:
    """The checks of a scene that involve several fields or the files it names."""
    errs: list[InputError] = []
    sec = _complete(cfg, "section", SCENE["section"].sub, errors)
    if sec is not None:
        errs += _section_errors(sec, base, "section")
        if sec["freeboard"] is None:
            errs.append(InputError("section.freeboard", "missing", "given (m): the walls reach the crest"))
    ex = _complete(cfg, "excitation", SCENE["excitation"].sub, errors)
    if ex is not None:
        if ex["type"] == "free_decay" and ex["amplitude_m"] is None:
            errs.append(InputError("excitation.amplitude_m", "missing", "given for free_decay (m)"))
        if ex["type"] == "harmonic":
            for k in ("amplitude_m", "period_s", "duration_s"):
                if ex[k] is None:
                    errs.append(InputError(f"excitation.{k}", "missing", "given for harmonic"))
        if ex["type"] == "record":
            if ex["record"] is None:
                errs.append(InputError("excitation.record", "missing", "a record block for type record"))
            else:
                errs += _record_errors(ex["record"], base, "excitation.record", "the scene")
    return errs
