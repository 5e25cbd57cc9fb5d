"""Scaling a record suite to a target spectrum around the first sloshing period (docs/tier1.md,
"Record suites"; issue 24).

``method: amplitude``: each record ``k`` is multiplied by the factor that fits its response
spectrum to the target over the period range in the least-squares sense of the logarithms,
``f_k = exp(mean_T ln(S_target(T) / S_k(T)))`` on :data:`N_PERIODS` log-spaced periods; then the
whole suite by ``F = max(1, max_T 0.9 S_target(T) / mean_k f_k S_k(T))`` so that the suite's mean
spectrum is nowhere below 90 % of the target over the range (the condition EN 1998-1 3.2.3.1.2(4)
and ASCE 7-16 16.2.3 put on a suite's mean, as quoted in issue 24; the clause numbers are not
checked against the codes' text here). The spectra are pseudo-spectral accelerations at the
scaling damping (by default the sloshing damping; a design spectrum with its code's damping
correction there). The default range is 0.2 T_1 to 2 T_1 (ASCE 7-10: to 1.5 T_1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .spectra import response_spectrum

#: periods on which a record's spectrum is fitted to the target (log-spaced over the range)
N_PERIODS = 24
#: the suite's mean spectrum is kept at least this fraction of the target over the range
MEAN_FLOOR = 0.9
#: the default range [x T_1] by suite rule
RANGE_T1 = {"asce7-10": (0.2, 1.5)}
DEFAULT_RANGE_T1 = (0.2, 2.0)


@dataclass(frozen=True)
class SuiteScaling:
    """The scale factors of a suite (module docstring): per record ``fit`` (f_k) and ``factors``
    (F f_k, what is applied), the suite's ``suite_factor`` (F), the range and damping, and the
    smallest ratio of the scaled suite's mean spectrum to the target over the range."""

    target: str
    periods_s: tuple[float, float]
    damping: float
    fit: tuple[float, ...]
    suite_factor: float
    factors: tuple[float, ...]
    mean_over_target_min: float
    pga_m_s2: tuple[float, ...] = ()  # each record's PGA once scaled (its scale_to_pga in a resolved config)

    def to_json(self) -> dict:
        return {"method": "amplitude", "target": self.target, "periods_s": list(self.periods_s), "damping": self.damping, "fit_factors": list(self.fit),
                "suite_factor": self.suite_factor, "factors": list(self.factors), "mean_over_target_min": self.mean_over_target_min,
                "pga_m_s2": list(self.pga_m_s2)}  # fmt: skip


def default_range(period_1_s: float, rule: str) -> tuple[float, float]:
    lo, hi = RANGE_T1.get(rule, DEFAULT_RANGE_T1)
    return lo * period_1_s, hi * period_1_s


def scale_to_target(records, target, periods_s: tuple[float, float], damping: float) -> SuiteScaling:
    """The :class:`SuiteScaling` of ``records`` (processed :class:`~.record.Record` objects, unscaled)
    against ``target`` (a :class:`~.site.SpectralDemand` at ``damping``) over ``periods_s``."""
    T = np.geomspace(periods_s[0], periods_s[1], N_PERIODS)
    tgt = target.psa(T)[0]
    S = np.array([response_spectrum(r, T, damping).psa_m_s2 for r in records])
    fit = np.exp(np.mean(np.log(tgt[None, :] / np.maximum(S, 1e-300)), axis=1))
    mean = np.mean(fit[:, None] * S, axis=0)
    F = max(1.0, float(np.max(MEAN_FLOOR * tgt / mean)))
    factors = F * fit
    ratio = float(np.min(np.mean(factors[:, None] * S, axis=0) / tgt))
    return SuiteScaling(target.name, (float(periods_s[0]), float(periods_s[1])), float(damping), tuple(map(float, fit)), F,
                        tuple(map(float, factors)), ratio, tuple(float(f * r.pga) for f, r in zip(factors, records)))  # fmt: skip
