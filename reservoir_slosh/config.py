"""Assessment configuration: the documented YAML schema, validated all at once.

Every field has a unit, a default and a range (``SCHEMA`` below is the single
source; ``docs/config.md`` is generated from it by ``reservoir-slosh schema``).
Unknown keys are rejected. All problems are collected and reported together,
each with its path, e.g. ``reservoir.depth: must be > 0 m, got -3``.
"""

from __future__ import annotations

import math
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


def gt(lo):
    return lambda v: None if v > lo else f"> {lo:g}"


def ge(lo):
    return lambda v: None if v >= lo else f">= {lo:g}"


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
    "dt": F("number", None, "s", "Time step of a column file without a time column.", gt(0)),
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
    "level": F("str", "2-I", "", "JRA: 1, 2-I or 2-II."),
    "ground": F("str", None, "", "Ground type: JRA I-III (default II); Eurocode 8 A-E (default B)."),
    "zone": F("choice", "A", "", "JRA zone (c_Z: A 1.0, B 0.85, C 0.7).", choices=("A", "B", "C")),
    "ec8_type": F("int", 1, "", "Eurocode 8 spectrum type 1 or 2.", between(1, 2)),
    "agR_g": F("number", None, "g", "Eurocode 8 reference PGA on rock.", between(0.0, 2.0)),
    "importance": F("choice", "II", "", "Eurocode 8 importance class.", choices=("I", "II", "III", "IV")),
    "SDS_g": F("number", None, "g", "ASCE 7 S_DS.", gt(0)),
    "SD1_g": F("number", None, "g", "ASCE 7 S_D1.", gt(0)),
    "TL_s": F("number", None, "s", "ASCE 7 long-period transition T_L.", gt(0)),
    "file": F("str", None, "", "Spectrum table file (period [s], Sa), relative to the config file."),
    "units": F("choice", "g", "", "Units of the table's Sa.", choices=("g", "gal", "m/s2")),
    "damping": F("number", 0.05, "", "Damping ratio the table is given at.", between(0.0, 0.5)),
}


def _sph_numerics(alpha: tuple, cfl: tuple, c0: str) -> dict:
    """The SPH numerical settings shared by the ``tier2`` block and scene ``settings``
    (``sph.solver.Settings``); the two differ only in their defaults and documentation."""
    return {
        "h_factor": F("number", 2.0, "", "Smoothing length / spacing.", between(1.0, 3.0)),
        "alpha": F("number", alpha[0], "", alpha[1], between(0.0, 1.0)),
        "delta": F("number", 0.1, "", "delta-SPH coefficient.", between(0.0, 1.0)),
        "cfl": F("number", cfl[0], "", cfl[1], between(0.01, 3.0)),
        "c0": F("number", 0.0, "m/s", c0, ge(0)),
        "contact_factor": F("number", 0.0, "", "Wall contact radius / spacing (0: off; 0.55 stops a thin film creeping through a vertical wall "
                            "but lowers overflow over a crest, docs/sph.md).", between(0.0, 1.0)),
        "threads": F("threads", "auto", "", "Threads of the SPH run: auto (chosen by measurement as it runs, docs/sph.md) or a number; "
                     "--threads overrides it, RESERVOIR_SLOSH_THREADS applies when it is auto."),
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
        if key not in schema:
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
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            errors.append(InputError(p, v, "a number" + unit))
            return None
        if f.kind == "int" and int(v) != v:
            errors.append(InputError(p, v, "an integer"))
            return None
        v = int(v) if f.kind == "int" else float(v)
        if f.kind == "number" and not math.isfinite(v):
            errors.append(InputError(p, v, "a finite number" + unit))
            return None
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
    """The YAML document of ``path`` and its path (``what`` names it in errors)."""
    import yaml

    p = Path(path)
    if not p.is_file():
        raise InputError(what, str(p), "an existing YAML file")
    try:
        return yaml.safe_load(p.read_text(encoding="utf-8")), p
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark else what
        raise InputError(where, getattr(e, "problem", str(e)), "valid YAML", source=str(p)) from None


def load_any(path: str | Path) -> tuple[str, dict, Path]:
    """An assessment config (``"assess"``, it has a ``reservoir`` block) or an SPH scene
    (``"scene"``), validated; returns (kind, the resolved dict, the file's folder)."""
    data, p = read_yaml(path, "config")
    if isinstance(data, dict) and "reservoir" in data:
        return "assess", *load(p)
    return "scene", *load_scene(p)


def load(path: str | Path) -> tuple[dict, Path]:
    """Read and validate a YAML config; returns the resolved dict and the config's folder."""
    data, p = read_yaml(path, "config")
    cfg = validate(data)
    check_cross_fields(cfg, p.parent)
    return cfg, p.parent


def check_cross_fields(cfg: dict, base: Path) -> None:
    """The checks that involve several fields or the files a config names (relative to ``base``)."""
    errs = []
    r = cfg["reservoir"]
    if r["profile"] is None:
        if r["depth"] is None:
            errs.append(InputError("reservoir.depth", "missing", "given (> 0 m) unless reservoir.profile is used"))
        if (r["bottom_width"] is None) == (r["surface_width"] is None):
            errs.append(InputError("reservoir.bottom_width", "both or neither of bottom_width/surface_width", "exactly one of them"))
    else:
        if r["water_level"] is None:
            errs.append(InputError("reservoir.water_level", "missing", "given with reservoir.profile"))
        if not (base / r["profile"]).is_file():
            errs.append(InputError("reservoir.profile", r["profile"], "an existing file (relative to the config)"))
    gm = cfg["ground_motion"]
    if (gm["spectrum"] is None) == (gm["record"] is None):
        errs.append(InputError("ground_motion", "both or neither of spectrum/record", "exactly one of spectrum or record"))
    sp = gm["spectrum"]
    if sp is not None:
        need = {"eurocode8": ["agR_g"], "asce7": ["SDS_g", "SD1_g", "TL_s"], "table": ["file"], "jra": []}[sp["type"]]
        for k in need:
            if sp[k] is None:
                errs.append(InputError(f"ground_motion.spectrum.{k}", "missing", f"given for type {sp['type']}"))
        if sp["type"] == "table" and sp["file"] and not (base / sp["file"]).is_file():
            errs.append(InputError("ground_motion.spectrum.file", sp["file"], "an existing file (relative to the config)"))
    rec = gm["record"]
    if rec is not None:
        for k in ("file", "file_2"):
            if rec[k] is not None and not (base / rec[k]).is_file():
                errs.append(InputError(f"ground_motion.record.{k}", rec[k], "an existing file (relative to the config)"))
        if rec["scale_to_pga"] is not None and rec["scale_to_pga_g"] is not None:
            errs.append(InputError("ground_motion.record.scale_to_pga", "both scale_to_pga and scale_to_pga_g", "only one of them"))
        if rec["bandpass_hz"] is not None and len(rec["bandpass_hz"]) != 2:
            errs.append(InputError("ground_motion.record.bandpass_hz", rec["bandpass_hz"], "[f_low, f_high]"))
        errs += _window_errors(rec, "ground_motion.record")
    vert = gm.get("vertical")
    if vert is not None:
        if rec is None:
            errs.append(InputError("ground_motion.vertical", "given without a horizontal record", "ground_motion.record as well"))
        if not (base / vert["file"]).is_file():
            errs.append(InputError("ground_motion.vertical.file", vert["file"], "an existing file (relative to the config)"))
        errs += _window_errors(vert, "ground_motion.vertical")
    t2 = cfg["tier2"]
    if t2["min_particles_per_depth"] > t2["max_particles_per_depth"]:
        errs.append(InputError("tier2.min_particles_per_depth", t2["min_particles_per_depth"], f"<= tier2.max_particles_per_depth ({t2['max_particles_per_depth']:g})"))
    if t2["stations_x_m"] is not None and not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in t2["stations_x_m"]):
        errs.append(InputError("tier2.stations_x_m", t2["stations_x_m"], "a list of numbers (m)"))
    if errs:
        raise InputErrors(errs)


def _window_errors(rec: dict, path: str) -> list:
    w = rec.get("window_s")
    if w is None:
        return []
    ok = len(w) == 2 and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in w) and 0 <= w[0] < w[1]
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
}


def load_scene(path: str | Path) -> tuple[dict, Path]:
    """Read and validate an SPH scene YAML (schema ``SCENE``)."""
    data, p = read_yaml(path, "scene")
    cfg = validate(data, SCENE)
    ex = cfg["excitation"]
    errs = []
    if ex["type"] == "free_decay" and ex["amplitude_m"] is None:
        errs.append(InputError("excitation.amplitude_m", "missing", "given for free_decay (m)"))
    if ex["type"] == "harmonic":
        for k in ("amplitude_m", "period_s", "duration_s"):
            if ex[k] is None:
                errs.append(InputError(f"excitation.{k}", "missing", "given for harmonic"))
    if ex["type"] == "record":
        if ex["record"] is None:
            errs.append(InputError("excitation.record", "missing", "a record block for type record"))
        elif not (p.parent / ex["record"]["file"]).is_file():
            errs.append(InputError("excitation.record.file", ex["record"]["file"], "an existing file (relative to the scene)"))
    if cfg["section"]["freeboard"] is None:
        errs.append(InputError("section.freeboard", "missing", "given (m): the walls reach the crest"))
    if errs:
        raise InputErrors(errs)
    return cfg, p.parent
