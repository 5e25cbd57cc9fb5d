"""Reading surveyed bed profiles (CSV ``x, z`` in metres) into a :class:`Section`."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .geometry import Section
from .textio import read_pairs


def read_profile(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Bed points ``x, z`` [m] from a CSV/whitespace file of pairs (:func:`~reservoir_slosh.textio.read_pairs`)."""
    return read_pairs(path, "profile", "x, z [m]")


def section_from_profile_file(path: str | Path, water_level: float, freeboard: float | None = None) -> Section:
    """Read a bed profile file and build the section for ``water_level`` [m]."""
    x, z = read_profile(path)
    return Section.from_profile(x, z, water_level, freeboard)
