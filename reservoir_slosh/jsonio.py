"""JSON of result objects: numpy-aware, objects by their ``to_json()`` (or ``to_dict()``). JSON has
no infinity: an infinite value (the utilisation of a pond with no freeboard) is written as the
string ``"inf"`` (``"-inf"``), what it is, and NaN (no value) as ``null``. A leaf module: the
run-folder writers of every layer use it."""

from __future__ import annotations

import json
import math

import numpy as np


def _clean(o):
    if isinstance(o, dict):
        return {str(k): _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    if isinstance(o, np.ndarray):
        return _clean(o.tolist())
    if isinstance(o, (np.floating,)):
        o = float(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.bool_,)):
        return bool(o)
    if isinstance(o, float) and not math.isfinite(o):
        return None if math.isnan(o) else ("inf" if o > 0 else "-inf")
    if hasattr(o, "to_json"):
        return _clean(o.to_json())
    if hasattr(o, "to_dict"):
        return _clean(o.to_dict())
    return o


def to_jsonable(obj):
    """Plain JSON-compatible structure from result objects, dicts and numpy values."""
    return _clean(obj)


def dumps(obj, indent: int | None = 2, ascii_only: bool = False) -> str:
    """JSON text of ``obj`` (:func:`to_jsonable`); non-ASCII characters as they are, or as ``\\u``
    escapes with ``ascii_only`` (for a stream that cannot encode them)."""
    return json.dumps(to_jsonable(obj), indent=indent, ensure_ascii=ascii_only)
