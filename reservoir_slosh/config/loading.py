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


def validate(data: Any, schema: dict | None = None, path: str = "") -> dict:
    """Return ``data`` with defaults filled in; raise :class:`InputErrors` listing every problem."""
    errors: list[InputError] = []
    out = validate_block(data, SCHEMA if schema is None else schema, path, errors)
    if errors:
        raise InputErrors(errors)
    return out



def read_yaml(path: str | Path, what: str) -> tuple[Any, Path]:
    """The YAML document of ``path`` and its path (``what`` names it in errors). The file may be
    in any encoding :func:`~reservoir_slosh.textio.read_text` accepts; a key given twice in one
    mapping is an error (YAML would silently keep the last)."""
    import yaml

    from ..textio import read_text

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
    if schema is SCHEMA:
        try:
            data = expand(data)  # an inventory's spectrum shorthand (jra:2-I:II:A) as its block
        except InputError as e:
            return {}, [e]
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
