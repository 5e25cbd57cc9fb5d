"""Reading a config or scene: YAML in any encoding ``textio`` accepts, duplicate keys refused,
then validated in one pass (:func:`collect`: the fields, then their combinations and files)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import InputError, InputErrors
from .checks import cross_field_errors, scene_cross_field_errors
from .fields import validate_block
from .schema import SCENE, SCHEMA
from .shorthand import expand
from .suite_file import expand_suite
from .yamlio import read_yaml


def validate(data: Any, schema: dict | None = None, path: str = "") -> dict:
    """Return ``data`` with defaults filled in; raise :class:`InputErrors` listing every problem."""
    errors: list[InputError] = []
    out = validate_block(data, SCHEMA if schema is None else schema, path, errors)
    if errors:
        raise InputErrors(errors)
    return out



#: the keys that mark a file as one of the tool's other YAML files, not a config or a scene
_OTHER_FILES = (({"records"}, "a record suite file: name it in a config (ground_motion: {suite: FILE}) or give it to screen --records"),
                ({"file", "format"}, "a record block: it belongs under a config's ground_motion.record, or is a screen's --record-config"))  # fmt: skip


def refuse_other_files(data: Any, p: Path) -> None:
    """One line for a file that is no config or scene at all: a CSV or other text (YAML reads it
    as one string), or another of the tool's YAML files (a suite, a record block) given where a
    config is asked for; each field's "unknown key" said nothing of what the file is."""
    if isinstance(data, str):
        looks = "an inventory CSV: screen it with reservoir-slosh screen" if "," in (data.splitlines() or [""])[0] else "plain text"
        raise InputError("config", p.name, f"a YAML config or scene of blocks (reservoir, ground_motion, ... or section, excitation, ...); this reads as {looks}")
    if isinstance(data, dict) and not {"reservoir", "section"} & set(data):
        for keys, what in _OTHER_FILES:
            if keys <= set(data):
                raise InputError("config", p.name, f"a config or a scene; this is {what}")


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
    refuse_other_files(data, p)
    cfg, errs = collect(data, SCHEMA, p.parent)
    if errs:
        raise InputErrors(errs)
    return cfg, p.parent


def collect(data: Any, schema: dict, base: Path) -> tuple[dict, list[InputError]]:
    """``data`` validated against ``schema`` (``SCHEMA`` or ``SCENE``) with defaults filled in, and
    every problem found: each field on its own, then the checks that combine fields or read the
    files a config names (relative to ``base``) for every block whose own fields are valid."""
    errors: list[InputError] = []
    if schema is SCHEMA:
        try:
            data = expand(data)  # an inventory's spectrum shorthand (jra:2-I:II:A) as its block
            data = expand_suite(data, base)  # ground_motion.suite: FILE as the suite's records
        except InputError as e:
            return {}, [e]
        except InputErrors as e:
            return {}, list(e.errors)
    cfg = validate_block(data, schema, "", errors)
    if isinstance(data, dict):
        errors += (cross_field_errors if schema is SCHEMA else scene_cross_field_errors)(cfg, base, errors)
    return cfg, errors


def load_scene(path: str | Path) -> tuple[dict, Path]:
    """Read and validate an SPH scene YAML (schema ``SCENE``); every problem at once."""
    data, p = read_yaml(path, "scene")
    refuse_other_files(data, p)
    cfg, errs = collect(data, SCENE, p.parent)
    if errs:
        raise InputErrors(errs)
    return cfg, p.parent
