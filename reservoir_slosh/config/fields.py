"""Config fields: the :class:`F` descriptor, the range checks, and the validation of one block
against its schema (defaults filled in, every problem collected with its full path)."""

from __future__ import annotations

import math
import re
import unicodedata
from dataclasses import dataclass
from typing import Any, Callable

from ..errors import InputError
from ..units import parse_slope


@dataclass(frozen=True)
class F:
    """One config field: kind, default (``REQUIRED`` if none), unit, range check, description.

    ``file``: the field names a file whose content is an input of the run (its hash is part of
    the run's input key, :mod:`.keys`). ``keyed = False``: the field says how a run executes or
    what it refuses (threads, checkpoints, extra outputs, cost guards), never what it answers, so
    it is left out of the input key and may change between an interrupted run and its resume."""

    kind: str  # number | int | str | slope | choice | list | map | bool | threads | modes
    default: Any = None
    unit: str = ""
    doc: str = ""
    check: Callable[[Any], str | None] | None = None
    choices: tuple = ()
    sub: dict | None = None
    file: bool = False
    keyed: bool = True


REQUIRED = object()

#: keys that earlier versions accepted, with what to do instead (refused with that message)
REMOVED = {"contact_factor": "deleted (no longer a setting: the bed is a watertight wall, see wall_gap in docs/sph.md)"}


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
    from ..motion.design import jra_level as norm

    return None if norm(v) is not None else "1, 2-I or 2-II"


def between(lo, hi, open_hi=False):
    def c(v):
        ok = lo <= v < hi if open_hi else lo <= v <= hi
        return None if ok else f"in [{lo:g}, {hi:g}{')' if open_hi else ']'}"

    return c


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


_BOOL_WORDS = {"yes": True, "on": True, "true": True, "no": False, "off": False, "false": False}


def _validate_value(v, f: F, p: str, errors):
    unit = f" {f.unit}" if f.unit and f.kind in ("number", "int") else ""
    if f.kind == "map":
        return validate_block(v, f.sub, p, errors)
    if f.kind == "bool":  # the YAML 1.1 words for a boolean, which the reader leaves as text elsewhere (config.yamlio)
        if isinstance(v, str) and v.strip().lower() in _BOOL_WORDS:
            v = _BOOL_WORDS[v.strip().lower()]
        if not isinstance(v, bool):
            errors.append(InputError(p, v, "true or false"))
        return v
    if f.kind in ("number", "int"):
        text = unicodedata.normalize("NFKC", v).strip() if isinstance(v, str) else None  # full-width (４．０) as a Japanese IME writes it
        if text is not None and _NUMBER.fullmatch(text):
            v = float(text)  # a number given as text: a caller's mapping (the Python API), or YAML read by another reader's rules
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
        if key not in f.choices:  # lower case, or full-width as a Japanese document writes it (NFKC: Ａ is A)
            plain = unicodedata.normalize("NFKC", key)
            key = next((k for k in (key.upper(), plain, plain.upper()) if k in f.choices), key)
        if key not in f.choices:
            errors.append(InputError(p, v, "one of " + ", ".join(map(str, f.choices))))
        return key
    if f.kind in ("threads", "slope", "modes"):
        try:
            return {"threads": parse_threads, "slope": parse_slope, "modes": parse_modes}[f.kind](v, p)
        except InputError as e:
            errors.append(e)
            return None
    if f.kind == "maplist":  # a list of blocks of one schema (a record suite), each checked as a block
        if not isinstance(v, (list, tuple)) or not v:
            errors.append(InputError(p, v, "a list of blocks (one per entry)"))
            return None
        return [validate_block(item, f.sub, f"{p}[{i}]", errors) for i, item in enumerate(v)]
    if f.kind == "list":  # every list field is a list of numbers: an item given as text ("8.5e1") is read as a number, as a scalar is
        if not isinstance(v, (list, tuple)):
            errors.append(InputError(p, v, "a list"))
            return None
        return [float(x) if isinstance(x, str) and _NUMBER.fullmatch(x.strip()) else x for x in v]
    if f.kind == "str":
        if not isinstance(v, (str, int, float)) or isinstance(v, bool):
            errors.append(InputError(p, v, "a text value"))
        elif f.check:
            msg = f.check(v)
            if msg:
                errors.append(InputError(p, v, msg))
        return str(v)
    raise AssertionError(f.kind)


MAX_MODES = 20  # rom.modes.natural_modes' limit


def parse_modes(value, field: str = "analysis.modes"):
    """``"auto"`` or a whole number of modes in [1, 20]."""
    if isinstance(value, str) and value.strip().lower() == "auto":
        return "auto"
    ok = not isinstance(value, bool) and isinstance(value, (int, float, str))
    try:
        f = float(str(value).strip()) if ok else math.nan
    except ValueError:
        f = math.nan
    if not (1 <= f <= MAX_MODES and f == int(f)):
        raise InputError(field, value, f"auto or a whole number of modes in [1, {MAX_MODES}]")
    return int(f)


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
    if not (math.isfinite(f) and f >= 1 and f == int(f) and f < 1e6):
        raise InputError(field, value, "auto or a whole number of threads >= 1")
    return int(f)


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key
