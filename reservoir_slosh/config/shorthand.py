"""An inventory's spectrum shorthand in an assessment config (``docs/config.md``): a pond escalated
from a screen is assessed alone with the reference its row used, e.g.

    ground_motion:
      spectrum: jra:2-I:II:A

is the block ``{type: jra, level: 2-I, ground: II, zone: A}``. The forms are those of the
inventory's ``spectrum`` column (``batch.references``): ``jra:LEVEL:GROUND:ZONE``,
``ec8:AGR_G:GROUND:TYPE:IMPORTANCE``, ``asce7:SDS:SD1:TL``, ``table:FILE[:DAMPING[:UNITS]]``;
``record:FILE[:UNITS]`` becomes a ``ground_motion.record`` block.
"""

from __future__ import annotations

import copy

from ..errors import InputError

FORMS = "jra:LEVEL:GROUND:ZONE, ec8:AGR_G:GROUND:TYPE:IMPORTANCE, asce7:SDS:SD1:TL, table:FILE[:DAMPING[:UNITS]] or record:FILE[:UNITS]"
#: the block fields of each form, in the order the shorthand gives them
FIELDS = {
    "jra": ("level", "ground", "zone"),
    "eurocode8": ("agR_g", "ground", "ec8_type", "importance"),
    "asce7": ("SDS_g", "SD1_g", "TL_s"),
    "table": ("file", "damping", "units"),
}
NUMBERS = {"agR_g", "SDS_g", "SD1_g", "TL_s", "damping"}


def block_of(ref: str) -> tuple[str, dict]:
    """``("spectrum" | "record", block)`` of a shorthand reference; :class:`InputError` if it is none."""
    parts = [p.strip() for p in str(ref).strip().split(":")]
    kind = {"ec8": "eurocode8"}.get(parts[0].lower(), parts[0].lower())
    if kind == "record":
        if len(parts) < 2 or not parts[1]:
            raise InputError("ground_motion.spectrum", ref, "a file name after 'record:'")
        return "record", {"file": parts[1], **({"units": parts[2]} if len(parts) > 2 and parts[2] else {})}
    if kind not in FIELDS:
        raise InputError("ground_motion.spectrum", ref, f"a spectrum block or a reference {FORMS}")
    names = FIELDS[kind]
    if len(parts) - 1 > len(names):
        raise InputError("ground_motion.spectrum", ref, f"at most {len(names)} fields after '{parts[0]}:' ({FORMS})")
    out: dict = {"type": kind}
    for name, v in zip(names, parts[1:]):
        if v == "":
            continue
        if name in NUMBERS:
            try:
                out[name] = float(v)
            except ValueError:
                raise InputError("ground_motion.spectrum", ref, f"a number for {name}, got {v!r}") from None
        elif name == "ec8_type":
            out[name] = int(v) if v.isdigit() else v
        else:
            out[name] = v
    return "spectrum", out


def expand(data):
    """``data`` with a shorthand ``ground_motion.spectrum`` written out as its block (a copy; other
    data unchanged). A shorthand beside a ``record`` block of its own is left for the checks."""
    gm = data.get("ground_motion") if isinstance(data, dict) else None
    if not isinstance(gm, dict) or not isinstance(gm.get("spectrum"), str):
        return data
    kind, block = block_of(gm["spectrum"])
    out = copy.deepcopy(data)
    g = out["ground_motion"]
    if kind == "record":
        if g.get("record") is not None:
            raise InputError("ground_motion.spectrum", gm["spectrum"], "a spectrum (a record is given in ground_motion.record already)")
        del g["spectrum"]
        g["record"] = block
    else:
        g["spectrum"] = block
    return out
