"""How far Tier 1 and Tier 2 disagree, and why.

Frequencies: omega_1 of the equivalent tank (Ono et al. 2008, eqs. 18-20), of the exact
linear modes (Tier 1 ``exact``) and identified from the SPH free surface in the free-decay
tail. Wave heights (vertical rise at the shore): Tier 1's spectral estimate (modal peaks
combined), Tier 1's linear modal time history under the same record, and the SPH run-up.

The plain statement names what governs, in this order of evidence:

* **overtopping truncation**: water left over the crest, so the SPH run-up is capped at
  the crest and the linear height (which has no crest) is not comparable above it;
* **nonlinearity**: H/h > 0.1 or Ursell > 26 (Tier 1's own flags) with SPH run-up more than
  15 % above the linear time history (steepened, asymmetric crests run further up a slope);
* **Tier 1's damping**: the linear history damps the build-up at ``analysis.damping``, which
  the SPH run does not carry (it is inviscid; the shallow-water model damps its first mode as
  Tier 1 does, ``swe.hybrid``, so its comparison names no damping); where the undamped history
  is more than ``DAMPING_SHARE`` higher, the statement gives it, and an SPH excess over the
  damped history that the undamped one does not show is named as the damping, not as
  nonlinearity;
* **resonance build-up**: the first period lies in the record's peak band (or SPH and the
  linear history both grow over many cycles);
* **higher modes**: modes >= 2 contribute more than 30 % of the linear peak;
* otherwise the tiers agree to the stated ratio and Tier 1 alone would have sufficed.

A difference of the heights within Tier 2's numerical uncertainty (``tier2.uncertainty``) names
no cause: the statement says the tiers agree within it.

The Tier 2 height is SPH's, or the shallow-water answer's where that gives the verdict alone
(``tier2.model: swe``, or ``auto`` where it chose it); the statement names the model.

``governs`` is ``tier2`` when SPH is higher than linear by more than 15 % or water overtopped;
``tier1`` when they agree or SPH is lower (Tier 1 is then the conservative answer).

With the shallow-water model beside SPH (``tier2.model: both``, :func:`with_shallow_water`) a
third height joins the linear one and SPH's, and a second statement compares the two nonlinear
models: agreement within their combined numerical uncertainty or within 15 % (the verdict does not
hang on the model), otherwise the physics one has and the other lacks: the first mode beyond the
long-wave limit, steep banks (vertical accelerations the shallow-water equations neglect), bores
(breaking, which SPH dissipates and the shallow-water model carries as shocks), overtopping.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..swe.hybrid import CUTOFF_KH as LONG_WAVE_KH

AGREE = 0.15  # |SPH / linear - 1| below this: the tiers agree
DAMPING_SHARE = 0.05  # Tier 1's damping is named where the undamped linear peak is this much higher
HIGHER_MODES = 0.3  # a mode >= 2 above this fraction of mode 1's linear peak is named


@dataclass(frozen=True)
class Discrepancy:
    """How far the tiers disagree and why (see module docstring); frequencies [rad/s], heights [m]."""

    omega_equivalent_tank: float | None
    omega_exact_linear: float
    omega_sph: float | None
    height_tier1_spectral: float
    height_tier1_linear_history: float
    height_tier2_runup: float
    governs: str  # tier1 | tier2
    reasons: tuple[str, ...]
    statement: str
    uncertainty_m: float = 0.0  # Tier 2's run-up uncertainty the statement allowed for
    height_swe_runup: float | None = None  # the shallow-water model's run-up [m] (tier2.model: both)
    swe_uncertainty_m: float | None = None
    swe_statement: str = ""  # how the shallow-water model and SPH compare, and why
    model: str = "SPH"  # the model of height_tier2_runup: SPH, or "shallow water" (tier2.model swe, or auto where it chose it)
    height_tier1_linear_undamped: float | None = None  # the same linear history without damping [m] (None: Tier 1 has none)

    @property
    def height_ratio_tier2_to_linear(self) -> float | None:
        h = self.height_tier1_linear_history
        return self.height_tier2_runup / h if h > 0 else None

    def linear_height_text(self) -> str:
        """Tier 1's linear-history height [m] for a line or a table: ``0.483 (undamped 0.496)``."""
        u = self.height_tier1_linear_undamped
        return f"{self.height_tier1_linear_history:.3f}" + ("" if u is None else f" (undamped {u:.3f})")

    def short(self) -> str:
        """One line for a table (``screen``'s ``tier_discrepancy`` column)."""
        r = self.height_ratio_tier2_to_linear
        tag = "SPH" if self.model == "SPH" else "SW"
        return f"{self.governs} governs; {tag}/linear {r:.2f}" if r is not None else f"{self.governs} governs"

    def to_json(self) -> dict:
        we, wx, ws = self.omega_equivalent_tank, self.omega_exact_linear, self.omega_sph
        hl = self.height_tier1_linear_history
        sph = self.model == "SPH"
        heights = {"tier1_spectral": self.height_tier1_spectral, "tier1_linear_time_history": hl,
                   "tier1_linear_time_history_undamped": self.height_tier1_linear_undamped}
        if sph:
            heights |= {"sph_runup": self.height_tier2_runup, "sph_runup_uncertainty": self.uncertainty_m,
                        "shallow_water_runup": self.height_swe_runup, "shallow_water_runup_uncertainty": self.swe_uncertainty_m}
        else:  # the shallow-water answer alone is the Tier 2 height
            heights |= {"shallow_water_runup": self.height_tier2_runup, "shallow_water_runup_uncertainty": self.uncertainty_m}
        return {
            "omega_1_rad_s": {"equivalent_tank": we, "exact_linear": wx, "sph_identified": ws},
            "omega_ratio_sph_to_exact": (ws / wx) if ws else None,
            "omega_ratio_equivalent_to_exact": (we / wx) if we else None,
            "wave_height_m": heights,
            "tier2_model": self.model,
            ("height_ratio_sph_to_linear" if sph else "height_ratio_shallow_water_to_linear"): self.height_ratio_tier2_to_linear,
            "height_ratio_spectral_to_linear": self.height_tier1_spectral / hl if hl > 0 else None,
            "governs": self.governs,
            "short": self.short(),
            "reasons": list(self.reasons),
            "statement": self.statement,
            "shallow_water_statement": self.swe_statement or None,
        }


def tier_discrepancy(tier1, linear, runup_max_m: float, overflow_m3_per_m: float, n_events: int, omega_sph: float | None,
                     damping_sph: float | None, uncertainty_m: float = 0.0, model: str = "SPH",
                     linear_undamped_m: float | None = None) -> Discrepancy:  # fmt: skip
    """The discrepancy between a Tier 1 result (:class:`~reservoir_slosh.tier1.results.Tier1Result`),
    its linear modal history under the Tier 2 record (``linear``) and the SPH outcome: the peak
    run-up [m] and its numerical uncertainty [m] (``tier2.uncertainty``), the overflowed volume
    [m^3/m], the number of crest exceedance events and the identified first mode. A difference
    of the heights within the uncertainty is stated as such, with no physical cause named.
    ``model`` names the Tier 2 model in the statement (``SPH``, or ``shallow water`` for the
    shallow-water answer alone, which has no identified first mode). ``linear_undamped_m``: the
    peak [m] of the same linear history without damping (``tier2.run.linear_history(...,
    damping=0.0)``; None: not compared; SPH only, the shallow-water model being damped as Tier 1)."""
    w_exact = float(tier1.modal.omega_rad_s[0])
    w_eq = float(2 * np.pi / tier1.comparison.equivalent_period_1_s)
    pk = linear.peaks()
    h_lin = linear.rise_m()  # rise above still water, like the run-up
    h_spec = float(tier1.heights.max_m)
    h_sph = float(runup_max_m)
    ratio = h_sph / h_lin if h_lin > 0 else None
    h_free = linear_undamped_m if model == "SPH" else None  # the shallow-water model is damped as Tier 1 (swe.hybrid)
    zeta = float(tier1.settings.damping)
    damping_named = h_free is not None and h_lin > 0 and h_free > (1 + DAMPING_SHARE) * h_lin
    ratio_free = h_sph / h_free if damping_named else ratio  # against the undamped history where the damping matters (never above ratio)
    reasons = []
    nl = tier1.nonlinearity
    overflow = overflow_m3_per_m > 0 or n_events > 0
    if overflow:
        reasons.append(
            f"overtopping truncation: water reached the crest ({n_events} event(s), "
            f"{overflow_m3_per_m:.3g} m3/m left the basin); above the crest the linear height has no meaning"
        )
    if damping_named:
        reasons.append(
            f"Tier 1's damping: its linear history damps the build-up at {100 * zeta:.3g} % of critical (analysis.damping), which the "
            f"inviscid SPH run does not carry; undamped, linear theory gives {h_free:.3f} m (SPH/that {ratio_free:.2f})"
        )
    # an excess over the damped history that the undamped one does not show is the damping (named above), not nonlinearity
    excess = ratio_free is not None and ratio_free > 1 + AGREE
    if excess and bool(nl.any):
        reasons.append(
            f"nonlinearity: H/h = {nl.height_over_depth:.2f}, Ursell = {nl.ursell:.0f}; steep crests run {100 * (ratio_free - 1):.0f} % "
            "higher up the slope than " + ("undamped " if damping_named else "") + "linear theory"
        )
    elif excess:
        reasons.append(f"{model} run-up {100 * (ratio_free - 1):.0f} % above " + ("undamped " if damping_named else "")
                       + "linear although Tier 1's nonlinearity flags are not raised (run-up on the slope)")  # fmt: skip
    tr = getattr(tier1, "truncation", None)
    if tr is not None and tr.significant and len(tier1.modal.modes) < tr.check_modes:
        reasons.insert(0, f"modal truncation: the linear history has the {tr.modes} modes of analysis.modes, which leave out "
                          f"{100 * tr.increase:.0f} % of the height (Tier 1's check with {tr.check_modes}); set analysis.modes: auto")  # fmt: skip
    if tier1.modes and tier1.modes[0].in_peak_band:
        reasons.append("resonance build-up: the first sloshing period lies in the record's peak band")
    modal_peaks = np.asarray(pk["modal_left_m"]) + np.asarray(pk["modal_right_m"])
    if modal_peaks.size > 1 and modal_peaks[0] > 0 and modal_peaks[1:].max() > HIGHER_MODES * modal_peaks[0]:
        reasons.append(f"higher modes: mode {int(np.argmax(modal_peaks[1:])) + 2} reaches {100 * modal_peaks[1:].max() / modal_peaks[0]:.0f} % of mode 1")
    if ratio is not None and ratio < 1 - AGREE and not overflow:
        reasons.append(
            f"{model} run-up {100 * (1 - ratio):.0f} % below linear: the peak is built by short-period waves, which the linear model sums "
            "without nonlinear dispersion or breaking" + (" and which SPH damps at this particle spacing" if model == "SPH" else "")
            + (f" (first-mode damping identified {100 * damping_sph:.2f} % of critical)" if damping_sph else "")
            + "; the linear value is the conservative one" + (", a finer tier2.particles_per_depth tells how much is physical" if model == "SPH" else "")
        )
    amplified = overflow or (ratio is not None and ratio > 1 + AGREE)
    if not overflow and ratio is not None and abs(h_sph - h_lin) <= uncertainty_m:
        governs = "tier1"
        reasons = [r for r in reasons if r.startswith(("resonance", "higher modes", "Tier 1's damping"))]
        statement = (f"the tiers agree within Tier 2's numerical uncertainty: {model} run-up {h_sph:.3f} +- {uncertainty_m:.3f} m against "
                     f"{h_lin:.3f} m of the linear time history ({ratio:.2f} x); no physical cause is named for a difference inside it")  # fmt: skip
    elif ratio is not None and abs(ratio - 1) <= AGREE and not overflow:
        governs = "tier1"
        statement = f"the tiers agree: {model} run-up is {ratio:.2f} x the linear time history; Tier 1 alone suffices for this case"
    elif not amplified and ratio is not None:
        governs = "tier1"
        statement = f"Tier 1 is conservative here ({model} run-up {ratio:.2f} x the linear time history): " + "; ".join(reasons)
    else:
        governs = "tier2"
        statement = "Tier 2 governs: " + ("; ".join(reasons) if reasons else "the tiers differ by more than 15 %")
    return Discrepancy(w_eq, w_exact, omega_sph, h_spec, h_lin, h_sph, governs, tuple(reasons), statement, uncertainty_m, model=model,
                       height_tier1_linear_undamped=h_free)  # fmt: skip


STEEP_BANK_THETA_DEG = 45.0  # a bank steeper than this (theta from the vertical below it): vertical accelerations matter at the shore


def with_shallow_water(d: Discrepancy, swe, section) -> Discrepancy:
    """``d`` with the shallow-water model's run-up (a :class:`~reservoir_slosh.swe.hybrid.ShallowWaterResult`)
    as a third height and the statement comparing it with SPH's (module docstring)."""
    h_sph, h_swe = d.height_tier2_runup, swe.runup_m_max
    u = math.hypot(d.uncertainty_m, swe.uncertainty_m)
    r = h_swe / h_sph if h_sph > 0 else None
    head = f"shallow water {h_swe:.3f} +- {swe.uncertainty_m:.3f} m against SPH {h_sph:.3f} +- {d.uncertainty_m:.3f} m"
    if abs(h_swe - h_sph) <= u:
        text = f"{head}: the two nonlinear models agree within their combined numerical uncertainty; the verdict does not hang on the model"
    elif r is not None and abs(r - 1) <= AGREE:
        text = f"{head} ({r:.2f} x): the two nonlinear models agree within {100 * AGREE:.0f} %; the verdict does not hang on the model"
    else:
        why = []
        if swe.first_mode_kh > LONG_WAVE_KH:
            why.append(f"the first mode (kh = {swe.first_mode_kh:.2f}) is beyond the long-wave limit (kh = {LONG_WAVE_KH:.3g}), where the "
                       "shallow-water model lacks the dispersion that SPH has")  # fmt: skip
        steep = [s for s in ("left", "right") if section.shore_theta_deg(s) < STEEP_BANK_THETA_DEG]
        if steep:
            why.append(f"steep bank{'s' if len(steep) > 1 else ''} ({', '.join(steep)}): the vertical acceleration at the shore, which the "
                       "shallow-water equations neglect")  # fmt: skip
        if swe.exceedance_events > 0 or any(x.startswith("overtopping") for x in d.reasons):
            why.append("overtopping: above the crest the run-up is truncated differently, and the shallow-water overflow is the long waves' only")
        lw, ll = max(swe.long_wave_swe_peak_m.values()), max(swe.long_wave_linear_peak_m.values())
        if ll > 0 and lw > (1 + AGREE) * ll and r is not None and r > 1:
            why.append(f"bores: the long waves steepen ({lw / ll:.2f} x their linear height in the shallow-water run); SPH dissipates "
                       "breaking fronts, the shallow-water model carries them as shocks up the bank")  # fmt: skip
        if not why:
            why.append("no named cause (dispersion of the long waves or the short-long wave interaction the split leaves out)")
        side = "higher" if (r or 0) > 1 else "lower"
        text = f"{head} ({r:.2f} x, shallow water {side}): " + "; ".join(why)
    return dataclasses.replace(d, height_swe_runup=h_swe, swe_uncertainty_m=swe.uncertainty_m, swe_statement=text)
