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
* **resonance build-up**: the first period lies in the record's peak band (or SPH and the
  linear history both grow over many cycles);
* **higher modes**: modes >= 2 contribute more than 30 % of the linear peak;
* otherwise the tiers agree to the stated ratio and Tier 1 alone would have sufficed.

``governs`` is ``tier2`` when SPH is higher than linear by more than 15 % or water overtopped;
``tier1`` when they agree or SPH is lower (Tier 1 is then the conservative answer).
"""

from __future__ import annotations

import numpy as np

AGREE = 0.15  # |SPH / linear - 1| below this: the tiers agree


def tier_discrepancy(tier1: dict, linear, sph: dict, plan) -> dict:
    """The discrepancy block of a Tier 2 summary."""
    modal = tier1["_modal"]
    w_exact = float(modal.omega_rad_s[0])
    w_eq = float(w_exact / (1.0 + modal.formula_error_pct[0] / 100.0)) if modal.formula_error_pct is not None else None
    mc = tier1.get("method_comparison", {})
    if mc.get("equivalent_period_1_s"):
        w_eq = float(2 * np.pi / mc["equivalent_period_1_s"])
    w_sph = sph.get("omega_identified_rad_s")
    pk = linear.peaks()
    h_lin = float(max(linear.eta_left_m.max(), linear.eta_right_m.max()))  # rise above still water, like the run-up
    h_spec = float(tier1["wave_height_m"]["max"])
    h_sph = max(sph["runup_max_m"].values())
    ratio = h_sph / h_lin if h_lin > 0 else None
    reasons = []
    nl = tier1["nonlinearity"]
    overflow = sph["overflow_volume_m3_per_m"] > 0 or bool(sph["exceedance_events"])
    if overflow:
        reasons.append(
            f"overtopping truncation: water reached the crest ({len(sph['exceedance_events'])} event(s), "
            f"{sph['overflow_volume_m3_per_m']:.3g} m3/m left the basin); above the crest the linear height has no meaning"
        )
    if ratio is not None and ratio > 1 + AGREE and (nl["steep"] or nl["shallow_nonlinear"]):
        reasons.append(
            f"nonlinearity: H/h = {nl['height_over_depth']:.2f}, Ursell = {nl['ursell']:.0f}; steep crests run {100 * (ratio - 1):.0f} % "
            "higher up the slope than linear theory"
        )
    elif ratio is not None and ratio > 1 + AGREE:
        reasons.append(f"SPH run-up {100 * (ratio - 1):.0f} % above linear although Tier 1's nonlinearity flags are not raised (run-up on the slope)")
    mode1 = tier1["modes"][0] if tier1.get("modes") else {}
    if mode1.get("in_peak_band"):
        reasons.append("resonance build-up: the first sloshing period lies in the record's peak band")
    modal_peaks = np.asarray(pk["modal_left_m"]) + np.asarray(pk["modal_right_m"])
    if modal_peaks.size > 1 and modal_peaks[0] > 0 and modal_peaks[1:].max() > 0.3 * modal_peaks[0]:
        reasons.append(f"higher modes: mode {int(np.argmax(modal_peaks[1:])) + 2} reaches {100 * modal_peaks[1:].max() / modal_peaks[0]:.0f} % of mode 1")
    if ratio is not None and ratio < 1 - AGREE and not overflow:
        z = sph.get("damping_ratio_identified")
        reasons.append(
            f"SPH run-up {100 * (1 - ratio):.0f} % below linear: the peak is built by short-period waves, which the linear model sums "
            "without nonlinear dispersion or breaking and which SPH damps at this particle spacing"
            + (f" (first-mode damping identified {100 * z:.2f} % of critical)" if z else "")
            + "; the linear value is the conservative one, a finer tier2.particles_per_depth tells how much is physical"
        )
    amplified = overflow or (ratio is not None and ratio > 1 + AGREE)
    if ratio is not None and abs(ratio - 1) <= AGREE and not overflow:
        governs = "tier1"
        statement = f"the tiers agree: SPH run-up is {ratio:.2f} x the linear time history; Tier 1 alone suffices for this case"
    elif not amplified and ratio is not None:
        governs = "tier1"
        statement = f"Tier 1 is conservative here (SPH run-up {ratio:.2f} x the linear time history): " + "; ".join(reasons)
    else:
        governs = "tier2"
        statement = "Tier 2 governs: " + ("; ".join(reasons) if reasons else "the tiers differ by more than 15 %")
    return {
        "omega_1_rad_s": {"equivalent_tank": w_eq, "exact_linear": w_exact, "sph_identified": w_sph},
        "omega_ratio_sph_to_exact": (w_sph / w_exact) if w_sph else None,
        "omega_ratio_equivalent_to_exact": (w_eq / w_exact) if w_eq else None,
        "wave_height_m": {"tier1_spectral": h_spec, "tier1_linear_time_history": h_lin, "sph_runup": h_sph},
        "height_ratio_sph_to_linear": ratio,
        "height_ratio_spectral_to_linear": h_spec / h_lin if h_lin > 0 else None,
        "governs": governs,
        "reasons": reasons,
        "statement": statement,
    }
