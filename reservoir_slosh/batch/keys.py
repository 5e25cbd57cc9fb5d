"""The keys of a screen's stored rows: a stored answer is used only for the inputs that made it.

* A pond's **Tier 1** key is the hash of the row as validated (the values the screen computes
  with, not the text of the file: a renamed column or a changed ``--spectrum`` default changes
  the values), the content of the file its spectrum reference reads (``table:`` or ``record:``),
  the screen's settings and the tool (version and code, ``provenance.tool_id``) (:func:`tier1_keys`).
* A pond's **Tier 2** key is the input key of its assessment config, the same key ``assess``
  keeps for a resume (:func:`reservoir_slosh.config.keys.key_of`: the config with the record
  block, and the record file's content).

``--resume`` recomputes every pond whose key changed; a stored row whose key is not the pond's
current one is never merged into the results (the store moves it to its history table).
"""

from __future__ import annotations

import hashlib
import json

import numpy as np

from ..config.keys import key_of
from ..provenance import tool_id
from . import references
from .inventory import Inventory

#: the inventory columns Tier 1 of a pond reads (with the spectrum reference's file content)
TIER1_INPUTS = ("id", "name", "lat", "lon", "bottom_width", "depth", "theta_left", "theta_right", "freeboard", "length", "azimuth_deg", "spectrum")


def tier1_keys(inv: Inventory, settings) -> list[str]:
    """One key per pond of ``inv`` (see module docstring)."""
    digests = {ref: references.content_digest(ref, settings.base) for ref in set(inv.spectrum)}
    salt = f"{settings.key()}|{tool_id()}|".encode()
    cols = [getattr(inv, c) for c in TIER1_INPUTS]
    out = []
    for k in range(len(inv)):
        vals = [_plain(c[k]) for c in cols]
        row = json.dumps(vals, ensure_ascii=False) + "|" + digests[inv.spectrum[k]]
        out.append(hashlib.blake2b(salt + row.encode("utf-8"), digest_size=16).hexdigest())
    return out


def tier2_key(cfg: dict, base) -> str:
    """The Tier 2 key of a pond's validated assessment config (its files relative to ``base``)."""
    return key_of(cfg, base).digest


def _plain(v):
    if isinstance(v, (np.floating, float)):
        return repr(float(v))  # exact, and NaN (an empty optional column) is written the same way every time
    if isinstance(v, np.integer):
        return int(v)
    return v
