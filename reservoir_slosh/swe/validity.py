"""Where the shallow-water answer may stand in for SPH: the validity rule of docs/swe.md.

The rule is read off the map of shallow-water against SPH run-up (docs/swe.md, "Against SPH";
``benchmarks/swe_vs_sph.py``). On the cells inside it the shallow-water answer
(:mod:`reservoir_slosh.swe.hybrid`) was between 0.90 and 1.47 times the SPH run-up on the higher
bank, and between 0.85 and 1.59 times it bank by bank; outside it
the model failed on the unsafe side (a vertical-walled rectangle under resonance, 0.54 x SPH) or
had nothing of its own to add (a first mode beyond the long-wave limit, where the answer is
Tier 1's linear history). The rule holds where

* the first sloshing mode is a long wave: ``kh_1 <= pi / 10`` (``hybrid.CUTOFF_KH``; h / W up to
  about 0.1 for banks of 1:1-1:3), so that its resonance and steepening are in the nonlinear part;
* neither bank is steeper than 1:1 at the shoreline (theta >= 45 deg from the vertical): at a
  steep bank or a wall the water climbs by vertical acceleration, which the shallow-water
  equations neglect;
* the basin is open (a lid is a pressure boundary the model does not have);
* a vertical record, if any, never accelerates the ground downwards faster than g: the
  equations' pressure is hydrostatic in ``g + a_v``, which has no meaning while the water is
  thrown off the bed.

Within the rule the shallow-water run-up on each bank is taken to be between ``LOW_RATIO`` and
``HIGH_RATIO`` times SPH's: the map's bank-by-bank 0.85 and 1.59 widened by a stated margin (0.05
below, 0.06 above), since the map has nine cells inside the rule, two forcings and SPH at 16
particles per depth (not converged on every cell: the 1.59 is 1.19 against SPH at 24). :func:`sph_band` turns a shallow-water run-up into the SPH run-up it
implies; ``tier2.model: auto`` (:mod:`reservoir_slosh.tier2.model_choice`) keeps the
shallow-water verdict only where that whole band gives one verdict.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .hybrid import CUTOFF_KH, kh_from_omega

MIN_THETA_DEG = 45.0  # the steepest bank inside the rule: 1:1 (theta from the vertical)
LOW_RATIO = 0.80  # shallow water / SPH run-up on a bank, lowest inside the rule: the map's 0.85 less 0.05
HIGH_RATIO = 1.65  # highest: the map's 1.59 plus 0.06
MAPPED = "9 cells inside the rule (trapezoids 4 m deep, h/W 0.03-0.10, banks 1:1 and 1:2.5; SCT 1985 at 0.4 g and resonant sway), SPH at 16 per depth"


@dataclass(frozen=True)
class Validity:
    """Whether the rule (module docstring) holds for a section: ``holds``, the conditions that
    fail (``outside``, plain sentences; empty when it holds) and the values it was judged on."""

    holds: bool
    outside: tuple[str, ...]
    first_mode_kh: float
    shore_theta_deg: dict  # {"left", "right"} [deg from the vertical]
    lid: bool

    def to_json(self) -> dict:
        return {"holds": self.holds, "outside": list(self.outside), "first_mode_kh": self.first_mode_kh, "long_wave_kh": CUTOFF_KH,
                "shore_theta_deg": dict(self.shore_theta_deg), "min_theta_deg": MIN_THETA_DEG, "lid": self.lid,
                "ratio_band_swe_to_sph": [LOW_RATIO, HIGH_RATIO], "mapped": MAPPED}  # fmt: skip


def long_first_mode(omega_1_rad_s, depth_m, g: float = 9.81):
    """Condition 1 (scalars or arrays): ``kh_1 <= pi/10``, which by the dispersion relation is
    ``omega_1^2 h / g <= (pi/10) tanh(pi/10)``."""
    import numpy as np

    return np.asarray(omega_1_rad_s, float) ** 2 * np.asarray(depth_m, float) / g <= CUTOFF_KH * math.tanh(CUTOFF_KH) * (1 + 1e-9)


def gentle_bank(theta_deg):
    """Condition 2 for one bank (scalars or arrays): no steeper than 1:1 (``theta >= MIN_THETA_DEG``)."""
    import numpy as np

    return np.asarray(theta_deg, float) >= MIN_THETA_DEG - 1e-9


def one_verdict(utilisation_low, utilisation_high, marginal: float = 0.8):
    """Whether the two ends of a utilisation band give the same verdict (scalars or arrays)."""
    from ..rom.response import verdicts

    return verdicts(utilisation_low, marginal) == verdicts(utilisation_high, marginal)


def check(section, omega_1_rad_s: float, lid: bool = False, g: float = 9.81, vertical_min_m_s2: float | None = None) -> Validity:
    """The rule for a :class:`~reservoir_slosh.geometry.Section` whose first mode has the angular
    frequency ``omega_1_rad_s`` (Tier 1's exact one); ``lid``: the basin is covered;
    ``vertical_min_m_s2``: the vertical record's most negative acceleration [m/s^2] (None: no
    vertical record)."""
    kh1 = kh_from_omega(omega_1_rad_s, section.depth, g)
    theta = {s: float(section.shore_theta_deg(s)) for s in ("left", "right")}
    outside = []
    if not long_first_mode(omega_1_rad_s, section.depth, g):
        outside.append(f"the first mode is not a long wave (kh_1 = {kh1:.3f} > pi/10 = {CUTOFF_KH:.3f}): the shallow-water model lacks its dispersion")
    steep = [f"{s} {theta[s]:.0f} deg" for s in theta if not gentle_bank(theta[s])]
    if steep:
        outside.append(f"a bank steeper than 1:1 at the shoreline ({', '.join(steep)} from the vertical; the rule needs >= {MIN_THETA_DEG:.0f}): "
                       "the water climbs it by vertical acceleration, which the shallow-water equations neglect")  # fmt: skip
    if lid:
        outside.append("a covered basin (tier2 lid): the shallow-water model has no lid")
    if vertical_min_m_s2 is not None and g + vertical_min_m_s2 <= 0.0:
        outside.append(f"the vertical ground acceleration exceeds g downwards ({vertical_min_m_s2 / g:.2f} g): the model's pressure is "
                       "hydrostatic in g + a_v, which has no meaning while the water is thrown off the bed")  # fmt: skip
    return Validity(not outside, tuple(outside), float(kh1), theta, bool(lid))


def sph_band(runup_m: float, uncertainty_m: float) -> tuple[float, float]:
    """The SPH run-up [m] a shallow-water run-up ``runup_m`` +- ``uncertainty_m`` implies inside
    the rule: ``((R - u) / HIGH_RATIO, (R + u) / LOW_RATIO)``, never below zero."""
    return max(0.0, (runup_m - uncertainty_m) / HIGH_RATIO), (runup_m + uncertainty_m) / LOW_RATIO


def utilisation_band(runup_m: dict, uncertainty_m: float, freeboard_m: dict) -> tuple[float, float]:
    """The run-up utilisation (the larger side's) over the SPH band of each side (:func:`sph_band`)."""
    lo = hi = 0.0
    for s, fb in freeboard_m.items():
        a, b = sph_band(runup_m[s], uncertainty_m)
        lo, hi = max(lo, a / fb if fb > 0 else math.inf), max(hi, b / fb if fb > 0 else math.inf)
    return lo, hi


def inside_arrays(period_s, depth_m, theta_left_deg, theta_right_deg, g: float = 9.81):
    """The rule's section conditions (:func:`long_first_mode`, :func:`gentle_bank` on both sides)
    over arrays of ponds, for a screen's cost estimate before any run."""
    import numpy as np

    return long_first_mode(2 * np.pi / np.asarray(period_s, float), depth_m, g) & gentle_bank(theta_left_deg) & gentle_bank(theta_right_deg)


def clear_arrays(utilisation, marginal: float = 0.8):
    """Whether a shallow-water utilisation (arrays; a screen uses Tier 1's as its forecast) would
    give one verdict over the rule's ratio band (its numerical uncertainty left out)."""
    import numpy as np

    u = np.asarray(utilisation, float)
    return one_verdict(u / HIGH_RATIO, u / LOW_RATIO, marginal)
