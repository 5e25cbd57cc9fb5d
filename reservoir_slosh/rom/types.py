"""The natural-mode result types shared by every method (``modes``, ``table``, ``fem``)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..geometry import Section


@dataclass(frozen=True)
class Mode:
    """One sloshing mode.

    Attributes
    ----------
    number: mode number, 1-based, ascending frequency.
    omega_rad_s: natural circular frequency [rad/s].
    symmetry: ``"antisymmetric"``, ``"symmetric"`` or ``"none"`` (asymmetric section).
    participation_m: ``Gamma_n`` [m], projection of ``x`` on the mode over the free surface.
    wave_height_factor_left_m, wave_height_factor_right_m: ``F_n`` at each shoreline [m]
        (signed; peak elevation = ``|F_n| Sa / g``).
    surface_x_m, surface_shape: free-surface mode shape (``max |shape| = 1``), or ``None``.
    """

    number: int
    omega_rad_s: float
    symmetry: str
    participation_m: float
    wave_height_factor_left_m: float
    wave_height_factor_right_m: float
    surface_x_m: np.ndarray | None = field(default=None, repr=False)
    surface_shape: np.ndarray | None = field(default=None, repr=False)

    @property
    def period_s(self) -> float:
        """Natural period [s]."""
        return 2.0 * math.pi / self.omega_rad_s

    def to_dict(self, shapes: bool = False) -> dict:
        d = {
            "number": self.number,
            "omega_rad_s": self.omega_rad_s,
            "period_s": self.period_s,
            "symmetry": self.symmetry,
            "participation_m": self.participation_m,
            "wave_height_factor_left_m": self.wave_height_factor_left_m,
            "wave_height_factor_right_m": self.wave_height_factor_right_m,
        }
        if shapes and self.surface_x_m is not None:
            d["surface_x_m"] = self.surface_x_m.tolist()
            d["surface_shape"] = self.surface_shape.tolist()
        return d


@dataclass(frozen=True)
class ModalResult:
    """Modes of one section by one method, with the equivalent-tank comparison.

    ``formula_error_pct[n]`` is ``100 (omega'_n / omega_n - 1)``: how wrong the
    equivalent-tank formula is for mode ``n`` relative to the exact linear
    answer (this result for ``exact`` and ``table``; for ``equivalent`` the
    table where it applies, else the exact solver: ``info["reference"]``).
    """

    method: str
    section: Section
    modes: tuple[Mode, ...]
    equivalent_omega_rad_s: tuple[float, ...]
    formula_error_pct: tuple[float, ...]
    warnings: tuple[str, ...] = ()
    info: dict = field(default_factory=dict)

    @property
    def omega_rad_s(self) -> list[float]:
        return [m.omega_rad_s for m in self.modes]

    @property
    def period_s(self) -> list[float]:
        return [m.period_s for m in self.modes]

    def to_dict(self, shapes: bool = False) -> dict:
        return {
            "method": self.method,
            "section": self.section.describe(),
            "omega_rad_s": self.omega_rad_s,
            "period_s": self.period_s,
            "equivalent_omega_rad_s": list(self.equivalent_omega_rad_s),
            "formula_error_pct": list(self.formula_error_pct),
            "modes": [m.to_dict(shapes) for m in self.modes],
            "warnings": list(self.warnings),
            "info": dict(self.info),
        }
