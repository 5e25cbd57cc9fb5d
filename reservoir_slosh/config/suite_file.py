"""A record suite in a file of its own: the suite fields of a config's ``ground_motion`` block
(``records``, ``suite_rule``, ``scale``) in a YAML file, named by a config's
``ground_motion.suite`` or by ``screen --records`` (docs/tier1.md, "Record suites";
docs/screening.md). The records' files are relative to the suite file."""

from __future__ import annotations

import copy
from pathlib import Path

from ..errors import InputError, InputErrors
from .checks import suite_errors
from .fields import validate_block
from .keys import key_of, set_field
from .schema import SCHEMA
from .yamlio import read_yaml

#: the fields of a suite file: a config's ground_motion suite fields
SUITE_FIELDS = ("records", "suite_rule", "scale")


def suite_block(path: str | Path, what: str = "--records") -> dict:
    """A record suite from the YAML file ``path``: the suite fields of a config's ``ground_motion``
    block, at its top level or under ``ground_motion`` (so an assessment config with a suite is a
    suite file too). Validated as a config's suite is (its fields, then ``checks.suite_errors``:
    each record's files and fields, the count its rule needs, the scaling); returns the block with
    every file it names made absolute. ``what``: the option or field named in errors."""
    data, p = read_yaml(path, what)
    if isinstance(data, dict) and isinstance(data.get("ground_motion"), dict):
        data = data["ground_motion"]
    if not isinstance(data, dict) or not isinstance(data.get("records"), list):
        raise InputError(what, str(path), "a YAML suite: a mapping with 'records' (a list of record blocks), and optionally 'suite_rule' and 'scale'")
    data = {k: v for k, v in data.items() if k in SUITE_FIELDS or v is not None}  # a config's resolved block carries its other fields as null
    errors: list = []
    out = validate_block(dict(data), {k: SCHEMA["ground_motion"].sub[k] for k in SUITE_FIELDS}, "ground_motion", errors)
    errors += suite_errors(out, p.parent, errors, f"the suite file {p.name}")
    if errors:
        raise InputErrors(errors)
    # every file the suite names (each record's, its second component's, a scale target's table), made absolute
    for field, f in key_of({"ground_motion": out}, p.parent).files.items():
        set_field(out, field.removeprefix("ground_motion."), f["path"])
    return out


def is_suite(motion: dict | None) -> bool:
    """Is a Tier 2 ground motion (a record block, or a suite block) a record suite?"""
    return isinstance(motion, dict) and isinstance(motion.get("records"), list)


def expand_suite(data, base: Path):
    """``data`` (a raw config) with ``ground_motion.suite: FILE`` read into the suite's fields
    (:func:`suite_block`, the file relative to ``base``; a copy, other data unchanged): the
    resolved config lists every record, and the file stays named (keyed by its content). Given
    beside ``records``, ``record`` or ``spectrum`` it is refused."""
    gm = data.get("ground_motion") if isinstance(data, dict) else None
    if not isinstance(gm, dict) or gm.get("suite") is None:
        return data
    if not isinstance(gm["suite"], str):
        raise InputError("ground_motion.suite", gm["suite"], "the path of a YAML suite file (records, suite_rule, scale)")
    given = [k for k in ("records", "record", "spectrum", "suite_rule", "scale") if gm.get(k) is not None]
    if given:
        raise InputError("ground_motion.suite", gm["suite"], f"given alone: the suite file holds the records, their rule and scaling ({', '.join(given)} given too)")
    block = suite_block(Path(base) / gm["suite"], "ground_motion.suite")
    out = copy.deepcopy(data)
    out["ground_motion"].update(block)
    return out
