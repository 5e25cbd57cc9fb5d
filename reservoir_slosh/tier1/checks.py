"""What Tier 1 says about its own answer: long-period extrapolation, nonlinearity, whether the
record can carry the answer, resonance, and whether Tier 2 is called for (``docs/tier1.md``)."""

from __future__ import annotations

import math

import numpy as np

from ..rom.response import STEEPNESS_LIMIT, URSELL_LIMIT, Nonlinearity
from ..units import near_vertical_warning

#: fewer first-mode cycles of shaking than this: the record cannot show the resonant build-up
MIN_RECORD_CYCLES = 4.0
#: amplitude scale factors outside this range: the record's spectral shape may not represent the target motion
SCALE_FACTOR_RANGE = (0.25, 4.0)
#: a record that starts or ends at more than this fraction of its PGA is cut mid-motion: the jump
#: to rest is a step of ground acceleration the oscillator feels (docs/tier1.md, "Record processing")
ABRUPT_END_FRACTION = 0.10


def dominant_periods(record, n: int = 3, t_min: float = 0.05, t_max: float = 200.0) -> list[float]:
    """Periods [s] of the ``n`` largest peaks of the record's smoothed Fourier amplitude spectrum
    (a 0.02 Hz running mean; peaks closer than 15 % in period count once)."""
    a = record.acc
    nfft = 1 << int(math.ceil(math.log2(max(8 * a.size, 1024))))
    amp = np.abs(np.fft.rfft(a, nfft))
    f = np.fft.rfftfreq(nfft, record.dt)
    k = max(1, int(round(0.02 / (f[1] - f[0]))))
    sm = np.convolve(amp, np.ones(k) / k, mode="same")
    idx = np.flatnonzero((f >= 1.0 / t_max) & (f <= 1.0 / t_min))
    if idx.size < 3:
        return []
    s = sm[idx]
    peaks = idx[1:-1][(s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:])]
    peaks = peaks[np.argsort(sm[peaks])[::-1]]
    out: list[float] = []
    for p in peaks:
        T = 1.0 / f[p]
        if all(abs(T / q - 1) > 0.15 for q in out):
            out.append(float(T))
        if len(out) == n:
            break
    return out


def long_period_rule(responses, demand) -> list[str]:
    """A warning naming the excited modes whose PSa comes from the long-period rule (a mode that
    horizontal shaking does not excite, mode 2 of a symmetric section, adds nothing to the answer)."""
    return long_period_warnings([k + 1 for k, m in enumerate(responses) if m.long_period_rule and m.excited], demand.t_max_s)


def long_period_warnings(modes: list[int], t_max_s: float) -> list[str]:
    """The long-period warning for the mode numbers ``modes`` (none: no warning)."""
    if not modes:
        return []
    return [f"long-period rule used (constant spectral displacement beyond the spectrum's last period {t_max_s:g} s) for mode(s) "
            + ", ".join(map(str, modes))]  # fmt: skip


def section_warnings(section) -> list[str]:
    """A trapezoid's wall a few degrees from the vertical given as a number (a bank slope 1:2.5
    written as 2.5 reads as 2.5 degrees: :func:`~reservoir_slosh.units.near_vertical_warning`).
    An angle from a ``1:n`` slope is ``atan(n)``, never a number of three decimals, and is not warned.
    A surveyed profile given a freeboard above a bank's surveyed top: the answer takes a crest
    the survey does not show (:func:`crest_above_survey_warnings`)."""
    if section.kind != "trapezoid":
        return crest_above_survey_warnings(section)
    walls = (("left", section.theta_left_deg), ("right", section.theta_right_deg))
    if section.theta_left_deg == section.theta_right_deg:
        walls = (("left and right", section.theta_left_deg),)
    out = [near_vertical_warning(t, side) for side, t in walls if t == round(t, 3)]
    return [w for w in out if w]


#: a freeboard above a surveyed bank's top by more than this [m] (a survey's rounding) is warned
SURVEY_TOP_TOLERANCE_M = 0.01


def crest_above_survey_warnings(section) -> list[str]:
    """A profile's freeboard (``reservoir.freeboard``) above a bank's surveyed top, the end point
    of the profile (still water at z = 0): the verdict is against a crest that is not in the survey,
    and Tier 2 walls the bank up to it along its last surveyed segment."""
    banks = [(f"{side} bank's surveyed top", f"{fb:.3g}", f"{top:.3g}") for side, top, fb in (("left", float(section.bed[0, 1]), section.freeboard_left),
                                                                      ("right", float(section.bed[-1, 1]), section.freeboard_right))
             if fb == fb and fb > top + SURVEY_TOP_TOLERANCE_M]  # fmt: skip
    if len(banks) == 2 and banks[0][1:] == banks[1][1:]:
        banks = [("left and right banks' surveyed tops", *banks[0][1:])]
    return [f"the freeboard {fb} m is above the {what} ({top} m above the water level): the answer takes a crest the "
            f"survey does not show (Tier 2 extends the bank along its last surveyed segment up to it); give a survey that reaches the "
            f"crest, or leave freeboard out to take the survey's ends" for what, fb, top in banks]  # fmt: skip


def nonlinearity_warnings(nl: Nonlinearity) -> list[str]:
    out = []
    if nl.steep:
        out.append(f"wave height / depth = {nl.height_over_depth:.2f} > {STEEPNESS_LIMIT:g}: linear theory is unreliable")
    if nl.shallow_nonlinear:
        out.append(f"Ursell number {nl.ursell:.0f} > {URSELL_LIMIT:g}: shallow-water nonlinearity is significant")
    return out


def record_usability(record, period_1_s: float) -> list[str]:
    """Warnings when the (processed) record cannot carry the first-mode answer: shorter than the
    first period or only a few of its cycles, filtered above it, or scaled far from its own level."""
    out = []
    T1 = period_1_s
    dur = record.duration
    if dur < T1:
        out.append(f"the record ({dur:.3g} s) is shorter than the first sloshing period ({T1:.1f} s): "
                   "the response is governed by the free vibration after the shaking")  # fmt: skip
    elif dur < MIN_RECORD_CYCLES * T1:
        out.append(f"the first sloshing period ({T1:.1f} s) is {100 * T1 / dur:.0f} % of the record's length ({dur:.3g} s): fewer than "
                   f"{MIN_RECORD_CYCLES:g} cycles of shaking at resonance, so the build-up that a longer motion would give is not in the answer")  # fmt: skip
    if record.highpass_hz is not None and T1 > 1.0 / record.highpass_hz:
        out.append(f"the first sloshing period ({T1:.1f} s) is past the record's high-pass corner ({record.highpass_hz:g} Hz, "
                   f"{1.0 / record.highpass_hz:.1f} s): its content at that period was filtered out and PSa(T1) is underestimated; "
                   "use a record processed with a lower corner")  # fmt: skip
    filtered = record.ends_before_filter is not None
    for end, frac in zip(("starts", "ends"), record.end_fractions):
        if frac > ABRUPT_END_FRACTION:
            filt = ", and a high-pass filter on the cut record multiplies it" if record.highpass_hz is not None else ""
            at = "" if filtered else f" at {frac * record.pga:.3g} m/s2"
            out.append(f"the record {end}{at} ({100 * frac:.0f} % of its PGA{' before filtering' if filtered else ''}): cut mid-motion (window_s?), its jump "
                       f"from or to rest is a step of ground acceleration that adds to the long-period answer{filt} (docs/tier1.md, "
                       f"'Record processing', measures it); start and end the window where the record is quiet, or taper its ends (taper_s)")  # fmt: skip
    f = abs(record.scale_factor)
    lo, hi = SCALE_FACTOR_RANGE
    if f > 0 and not (lo <= f <= hi):
        out.append(f"the record is scaled by x{f:.3g}, outside the {lo:g}-{hi:g} range commonly allowed when scaling records: "
                   "its spectral shape may not represent the target ground motion")  # fmt: skip
    return out


def tier2_reasons(verdict: str, nl: Nonlinearity, responses, has_record: bool) -> list[str]:
    """Why Tier 2 is called for (empty: Tier 1 settles it)."""
    reasons = []
    near = verdict in ("MARGINAL", "EXCEEDS")
    if verdict == "EXCEEDS":
        reasons.append("linear wave exceeds the freeboard: Tier 2 gives the overflow volume")
    if near and bool(nl.any):
        reasons.append("nonlinear wave (H/h or Ursell number above its limit) near the freeboard")
    if near and has_record and responses and responses[0].in_peak_band:
        reasons.append("first mode resonant with the record: build-up over many cycles")
    return reasons
