"""Tier 1 over a record suite: each record assessed as a single record would be (the modes
computed once), and the suite's wave heights by the combination rule (``motion.suite``), per
shoreline: the mean or the largest of the records' heights, with their log dispersion; the
verdict from the combined heights against the freeboard as in Tier 1.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..motion import suite as S
from ..rom import response as resp
from .results import FreeboardCheck, Tier1Result


@dataclass(frozen=True)
class SuiteResult:
    """Tier 1 of a suite (module docstring): ``records`` the per-record results (``labels`` their
    files), the suite's heights [m] and dispersions per shoreline, the check and the verdict."""

    name: str
    rule: str
    statistic: str  # mean | max
    source: str
    labels: tuple[str, ...]
    records: tuple[Tier1Result, ...]
    height_left_m: float
    height_right_m: float
    dispersion_left: float
    dispersion_right: float
    check: FreeboardCheck
    wall_time_s: float = 0.0
    scaling: object = None  # the records' scaling to a target spectrum (motion.scaling.SuiteScaling), if any

    @property
    def verdict(self) -> str:
        return self.check.verdict

    @property
    def first(self) -> Tier1Result:
        """The first record's result (its section and modes are every record's)."""
        return self.records[0]

    def to_json(self) -> dict:
        c = self.check
        rows = []
        for lab, r in zip(self.labels, self.records):
            rec = r.record
            rows.append({"record": lab, "pga_m_s2": rec.pga, "duration_s": rec.duration, "psa_1_m_s2": r.modes[0].psa_m_s2,
                         "wave_height_m": {"left": r.heights.left_m, "right": r.heights.right_m}, "utilisation": r.check.utilisation,
                         "verdict": r.verdict})  # fmt: skip
        return {
            "name": self.name, "tier": 1, "kind": "suite", "verdict": c.verdict, "rule": self.rule, "statistic": self.statistic,
            "rule_source": self.source, "records": rows, "section": self.first.section.describe(),
            "periods_s": [m.mode.period_s for m in self.first.modes], "damping": self.first.settings.damping,
            "wave_height_m": {"left": self.height_left_m, "right": self.height_right_m, "max": max(self.height_left_m, self.height_right_m)},
            "dispersion_ln": {"left": self.dispersion_left, "right": self.dispersion_right},
            "freeboard_m": {"left": c.freeboard_left_m, "right": c.freeboard_right_m},
            "utilisation": {"left": c.utilisation_left, "right": c.utilisation_right, "max": c.utilisation},
            "marginal_utilisation": c.marginal_utilisation, "wall_time_s": self.wall_time_s,
            "scaling": None if self.scaling is None else self.scaling.to_json(),
        }  # fmt: skip


def combine(results, labels, rule: str, name: str = "", scaling=None) -> SuiteResult:
    """The :class:`SuiteResult` of per-record Tier 1 ``results`` by ``rule``."""
    t0 = time.perf_counter()
    hl = np.array([r.heights.left_m for r in results])
    hr = np.array([r.heights.right_m for r in results])
    left, how = S.combine(hl, rule)
    right, _ = S.combine(hr, rule)
    c0 = results[0].check
    ul, ur, u = resp.utilisation(left, right, c0.freeboard_left_m, c0.freeboard_right_m)
    check = FreeboardCheck(c0.freeboard_left_m, c0.freeboard_right_m, ul, ur, u, c0.marginal_utilisation, resp.verdict(u, c0.marginal_utilisation))
    return SuiteResult(name, rule, how, S.RULES[rule].source, tuple(labels), tuple(results), left, right, S.log_dispersion(hl),
                       S.log_dispersion(hr), check, sum(r.wall_time_s for r in results) + time.perf_counter() - t0, scaling)  # fmt: skip
