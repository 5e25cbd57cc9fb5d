"""Reading surveyed bed profiles (CSV ``x, z`` in metres) into a :class:`Section`."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import InputError
from .geometry import Section


def read_profile(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Bed points from a CSV/whitespace file of ``x z`` pairs [m].

    Lines starting with ``#`` are comments; a first line that is not numeric is
    taken as a header. Errors name the file and line.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError("profile", str(p), "an existing file")
    xs, zs = [], []
    header_seen = False
    for lineno, raw in enumerate(p.read_text(encoding="utf-8-sig").splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = [s for s in line.replace(",", " ").replace(";", " ").split() if s]
        try:
            vals = [float(s) for s in parts]
        except ValueError:
            if not xs and not header_seen:
                header_seen = True
                continue
            raise InputError(f"line {lineno}", raw.strip(), "two numbers x, z [m]", source=str(p)) from None
        if len(vals) < 2:
            raise InputError(f"line {lineno}", raw.strip(), "two numbers x, z [m]", source=str(p))
        if not all(np.isfinite(vals[:2])):
            raise InputError(f"line {lineno}", raw.strip(), "finite numbers", source=str(p))
        xs.append(vals[0])
        zs.append(vals[1])
    if len(xs) < 3:
        raise InputError("profile", f"{len(xs)} points", "at least 3 points", source=str(p))
    return np.array(xs), np.array(zs)


def section_from_profile_file(path: str | Path, water_level: float, freeboard: float | None = None) -> Section:
    """Read a bed profile file and build the section for ``water_level`` [m]."""
    x, z = read_profile(path)
    return Section.from_profile(x, z, water_level, freeboard)
