"""Tier 1 assessment of one section under one site demand (``docs/tier1.md``), in named steps:

1. :func:`modes`: the natural modes by the chosen method and the equivalent tank's;
2. :func:`mode_responses`: PSa at each period, the modal wave heights and the resonance ratios;
3. :func:`freeboard_check`: combined shoreline heights against the freeboard, the verdict;
4. :func:`method_comparison`: the same check with the equivalent-tank periods;
5. :mod:`.checks`: nonlinearity, resonance and record-usability warnings, and whether Tier 2
   is called for;
6. the linear modal time history under a record (the free vibration after it included).
"""

from __future__ import annotations

import time

import numpy as np

from ..geometry import Section
from ..motion.site import SpectralDemand
from ..provenance import Provenance
from ..rom import response as resp
from ..rom.modes import ModalResult, natural_modes
from . import checks, truncation
from .codes import code_formulas
from .results import FreeboardCheck, MethodComparison, ModeResponse, Tier1Result, Tier1Settings

#: the first mode is "in the peak band" within these factors of the band's ends
PEAK_BAND_MARGIN = (0.8, 1.2)
#: free vibration after a record for the time history, in first-mode periods (``record.tail_s``)
TAIL_PERIODS = 3.0


def assess(section: Section, demand: SpectralDemand, settings: Tier1Settings = Tier1Settings(), name: str = "",
           pond_length_m: float | None = None, provenance: Provenance | None = None, computed_modes=None,
           check_modes: dict | None = None) -> Tier1Result:  # fmt: skip
    """Tier 1 of ``section`` under ``demand`` (see module docstring); ``computed_modes``: the
    section's :func:`modes` already computed, and ``check_modes`` the truncation check's
    (:func:`.truncation.measure`; a record suite computes both once)."""
    t0 = time.perf_counter()
    modal, equivalent, method, warnings = modes(section, settings) if computed_modes is None else computed_modes
    warnings = list(warnings)
    tail = None
    if demand.record is not None:
        tail = TAIL_PERIODS * modal.modes[0].period_s if settings.tail_s is None else settings.tail_s
    auto = settings.modes == "auto"  # the answer may take the check's modes; a count of the config is kept (one check step tells it)
    trunc = truncation.measure(section, modal, demand, settings, tail, check_modes, 2 if auto else 1) if method == "exact" else None
    if trunc is not None and trunc.significant:
        if auto:  # the answer takes the modes the check needed
            modal = trunc.check_modal
            equivalent = natural_modes(section, "equivalent", len(modal.modes), settings.g, reference=modal)
        warnings.append(trunc.warning(applied=auto))
    dominant = tuple(checks.dominant_periods(demand.record)) if demand.record is not None else ()
    responses = mode_responses(modal, demand, section, settings, dominant)
    heights = resp.spectral_wave_heights(modal, [m.psa_m_s2 for m in responses], settings.combination, settings.g)
    check = freeboard_check(section, heights, settings.marginal_utilisation)
    comparison = method_comparison(section, modal, equivalent, demand, settings, method, check.verdict, responses[0].psa_m_s2)
    nl = resp.nonlinearity(heights.max_m, section.depth, section.surface_width)
    warnings += checks.section_warnings(section)
    warnings += checks.long_period_rule(responses, demand)
    warnings += checks.nonlinearity_warnings(nl)
    th = None
    if demand.record is not None:
        warnings += checks.record_usability(demand.record, modal.modes[0].period_s)
        th = resp.modal_time_history(modal, demand.record.padded(tail).acc, demand.record.dt, settings.damping, settings.g)
    reasons = checks.tier2_reasons(check.verdict, nl, responses, demand.record is not None)
    if trunc is not None and trunc.significant and auto and not trunc.converged:
        reasons.append(f"modal truncation: the linear answer is not converged in its modes ({trunc.check_modes}, the limit)")
    mode1 = max(responses[0].wave_height_left_m, responses[0].wave_height_right_m)
    formulas = code_formulas(section, lambda T: float(demand.psa(np.array([T]))[0][0]), heights.max_m, mode1, settings.g)
    return Tier1Result(
        name=name, section=section, modal=modal, demand=demand, settings=settings, mode_method=method, modes=responses,
        heights=heights, check=check, comparison=comparison, nonlinearity=nl, dominant_periods_s=dominant,
        tier2_reasons=tuple(reasons), warnings=tuple(warnings), time_history=th, tail_s=tail, pond_length_m=pond_length_m,
        wall_time_s=time.perf_counter() - t0, provenance=provenance, code_formulas=formulas, truncation=trunc,
    )  # fmt: skip


def modes(section: Section, settings: Tier1Settings) -> tuple[ModalResult, ModalResult, str, list[str]]:
    """(modes by the chosen method, the equivalent tank's, the method used, warnings)."""
    warnings: list[str] = []
    method = settings.mode_method
    if method == "table" and not (section.kind == "trapezoid" and section.is_symmetric):
        warnings.append("mode_method table applies to symmetric trapezoids only; exact used")
        method = "exact"
    n_modes = settings.n_modes if method != "table" else min(settings.n_modes, 3)
    modal = natural_modes(section, method, n_modes, settings.g, **({} if method == "table" else {"limits": settings.limits}))
    warnings += list(modal.warnings)
    equivalent = natural_modes(section, "equivalent", n_modes, settings.g, reference=modal) if method != "equivalent" else modal
    return modal, equivalent, method, warnings


def mode_responses(modal: ModalResult, demand: SpectralDemand, section: Section, settings: Tier1Settings, dominant) -> tuple[ModeResponse, ...]:
    """PSa, wave heights, freeboard-equivalent PSa and resonance ratios of every mode."""
    periods = np.array(modal.period_s)
    psa, ext = demand.psa(periods)
    g = settings.g
    low, high = demand.peak_band_s
    out = []
    for k, m in enumerate(modal.modes):
        T = periods[k]
        out.append(ModeResponse(
            mode=m, psa_m_s2=float(psa[k]), long_period_rule=bool(ext[k]),
            wave_height_left_m=float(abs(m.wave_height_factor_left_m) * psa[k] / g),
            wave_height_right_m=float(abs(m.wave_height_factor_right_m) * psa[k] / g),
            freeboard_equivalent_psa_m_s2=freeboard_equivalent_psa(m, section, g),
            ratio_to_peak_band_low=float(T / low), ratio_to_peak_band_high=float(T / high),
            in_peak_band=bool(PEAK_BAND_MARGIN[0] * low <= T <= PEAK_BAND_MARGIN[1] * high),
            ratio_to_record_dominant=tuple(float(T / p) for p in dominant),
        ))  # fmt: skip
    return tuple(out)


def freeboard_equivalent_psa(mode, section: Section, g: float) -> float | None:
    """The PSa [m/s^2] at which ``mode`` alone brings the water to the crest at the first shore
    (``min over shores of f g / |F_n|``); ``None`` for a mode that horizontal motion does not excite."""
    vals = [f * g / abs(F) for f, F in ((section.freeboard_left, mode.wave_height_factor_left_m), (section.freeboard_right, mode.wave_height_factor_right_m)) if F != 0]
    return float(min(vals)) if vals else None


def freeboard_check(section: Section, heights: resp.ShorelineHeights, marginal: float) -> FreeboardCheck:
    """Utilisation (wave height / freeboard) per shoreline and the verdict."""
    fl, fr = section.freeboard_left, section.freeboard_right
    ul, ur, u = resp.utilisation(heights.left_m, heights.right_m, fl, fr)
    return FreeboardCheck(fl, fr, ul, ur, u, marginal, resp.verdict(u, marginal))


def method_comparison(section, modal, equivalent, demand, settings, method, verdict, psa_1: float) -> MethodComparison:
    """The freeboard check redone with the equivalent tank's periods and wave-height factors
    (``psa_1``: the demand at the exact first period [m/s^2])."""
    T_eq = np.array(equivalent.period_s)
    psa_eq, _ = demand.psa(T_eq)
    h_eq = resp.spectral_wave_heights(equivalent, psa_eq, settings.combination, settings.g)
    u_eq = resp.utilisation(h_eq.left_m, h_eq.right_m, section.freeboard_left, section.freeboard_right)[2]
    return MethodComparison(
        mode_method=method, period_1_s=float(modal.period_s[0]), equivalent_period_1_s=float(T_eq[0]),
        formula_error_omega_1_pct=float(modal.formula_error_pct[0]), psa_1_m_s2=float(psa_1), equivalent_psa_1_m_s2=float(psa_eq[0]),
        equivalent_wave_height_m=h_eq.max_m, equivalent_utilisation=u_eq,
        equivalent_verdict=resp.verdict(u_eq, settings.marginal_utilisation), verdict=verdict,
    )  # fmt: skip
