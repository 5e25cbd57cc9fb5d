"""The public API: the only place that combines the tiers.

Every function takes domain objects (or plain values), returns plain results
(dicts / dataclasses with unit-suffixed keys) and never prints.
"""

from __future__ import annotations

from .errors import InputError
from .geometry import Section
from .rom.modes import METHODS, ModalResult, natural_modes
from .units import G


def frequency(section: Section, method: str = "exact", n_modes: int = 3, g: float = G, **options) -> ModalResult | dict:
    """Natural sloshing modes of ``section``.

    ``method`` is ``exact``, ``table``, ``equivalent`` or ``all``. For ``all`` a
    dict keyed by method is returned (the table entry is omitted with a reason
    when the section is not a symmetric trapezoid).
    """
    if method == "all":
        out: dict = {}
        for m in METHODS:
            try:
                out[m] = natural_modes(section, m, n_modes, g, **(options if m == "exact" else {}))
            except InputError as e:
                if m == "table":
                    out[m] = {"method": "table", "skipped": str(e)}
                else:
                    raise
        return out
    if method not in METHODS:
        raise InputError("method", method, "one of exact, table, equivalent, all")
    return natural_modes(section, method, n_modes, g, **(options if method == "exact" else {}))
