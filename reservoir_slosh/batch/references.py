"""Ground-motion references of an inventory's ``spectrum`` column (``docs/screening.md``):

* ``jra:LEVEL:GROUND:ZONE`` (``jra:2-I:II:A``), ``ec8:AGR_G:GROUND:TYPE:IMPORTANCE``
  (``ec8:0.3:C:1:II``), ``asce7:SDS:SD1:TL`` (``asce7:1.0:0.6:8``): design spectra;
* ``table:FILE[:DAMPING[:UNITS]]``: a spectrum table; ``record:FILE[:UNITS]``: a record (its mean removed, as ``assess`` reads one) whose
  spectrum is computed once on a log grid and interpolated (files relative to the inventory).

Each distinct reference is resolved once per run into a
:class:`~reservoir_slosh.motion.site.SpectralDemand`; a reference that cannot be resolved raises
:class:`~reservoir_slosh.errors.InputError` with the reason, which the runner records against
every row that uses it (the other rows are screened).
"""

from __future__ import annotations

import functools
from pathlib import Path

from ..errors import InputError
from ..motion import design, site
from ..provenance import file_sha256

KINDS = ("jra", "ec8", "eurocode8", "asce7", "table", "record")
FORMS = "jra:LEVEL:GROUND:ZONE, ec8:AGR_G:GROUND:TYPE:IMPORTANCE, asce7:SDS:SD1:TL, table:FILE[:DAMPING[:UNITS]] or record:FILE[:UNITS]"


def _number(parts, k, name, ref):
    try:
        return float(parts[k])
    except IndexError:
        raise InputError("spectrum", ref, f"{name} as field {k + 1} ({FORMS})") from None
    except ValueError:
        raise InputError("spectrum", ref, f"a number for {name}, got {parts[k]!r}") from None


def file_of(ref: str, base: str) -> Path | None:
    """The file a ``table:`` or ``record:`` reference reads (``None`` for a design spectrum)."""
    parts = [p.strip() for p in ref.strip().split(":")]
    if parts[0].lower() in ("table", "record") and len(parts) > 1 and parts[1]:
        return Path(base) / parts[1]
    return None


def content_digest(ref: str, base: str) -> str:
    """SHA-256 of the file a reference reads ("" for a design spectrum or a file that cannot be
    read: the reference then fails when it is resolved, with the reason)."""
    f = file_of(ref, base)
    if f is None:
        return ""
    try:
        return file_sha256(f)
    except InputError:
        return ""


def demand(ref: str, base: str, damping: float) -> site.SpectralDemand:
    """The site demand of a reference (see module docstring); cached per reference, folder,
    damping and the content of the file it reads (an edited spectrum table is read again)."""
    return _demand(ref, base, damping, content_digest(ref, base))


@functools.lru_cache(maxsize=256)
def _demand(ref: str, base: str, damping: float, digest: str) -> site.SpectralDemand:
    parts = [p.strip() for p in ref.strip().split(":")]
    kind = parts[0].lower()
    if kind not in KINDS:
        raise InputError("spectrum", ref, f"one of {FORMS}")
    try:
        if kind == "jra":
            s = design.jra(*(parts[1:4] if len(parts) > 1 else []))
        elif kind in ("ec8", "eurocode8"):
            agr = _number(parts, 1, "AGR_G", ref)
            typ = parts[3] if len(parts) > 3 else "1"
            if typ not in ("1", "2"):
                raise InputError("spectrum", ref, f"Eurocode 8 TYPE 1 or 2, got {typ!r}")
            s = design.eurocode8(agr, parts[2] if len(parts) > 2 else "B", int(typ), parts[4] if len(parts) > 4 else "II")
        elif kind == "asce7":
            s = design.asce7(_number(parts, 1, "SDS", ref), _number(parts, 2, "SD1", ref), _number(parts, 3, "TL", ref))
        else:
            if len(parts) < 2 or not parts[1]:
                raise InputError("spectrum", ref, f"a file name after '{kind}:'")
            path = Path(base) / parts[1]
            if kind == "table":
                d = _number(parts, 2, "DAMPING", ref) if len(parts) > 2 else 0.05
                s = design.read_table(path, d, parts[3] if len(parts) > 3 else "g")
            else:
                from ..motion.readers import read_record

                rec = read_record(path, units=parts[2] if len(parts) > 2 else None).plausible()
                return site.from_record_gridded(rec.baseline_corrected(0), damping)  # as assess reads a record (baseline 0: the mean removed)
    except InputError as e:
        if e.field == "spectrum":
            raise
        raise InputError("spectrum", ref, f"a valid reference ({e})") from None
    return site.from_design(s, damping)
