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
    cfg, errs = collect(data, SCENE, p.parent)
    if errs:
        raise InputErrors(errs)
    return cfg, p.parent
