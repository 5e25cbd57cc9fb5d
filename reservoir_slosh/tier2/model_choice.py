"""Which model gives the Tier 2 verdict (``tier2.model``): SPH, the shallow-water answer, or both.

* ``sph``: the SPH run alone.
* ``both``: the SPH run with the shallow-water answer beside it (a cross-check; SPH's verdict).
* ``swe``: the shallow-water answer alone (about a second), whatever the rule says; outside the
  validity rule the result carries a warning that the verdict is not defensible.
* ``auto``: the shallow-water answer first; its verdict stands where the validity rule
  (:mod:`reservoir_slosh.swe.validity`) holds *and* the SPH run-up that answer implies (its
  uncertainty and the rule's ratio band) gives one verdict; SPH runs otherwise (with the
  shallow-water answer beside it, as ``both``). The choice and its reasons are made before any
  SPH run and recorded with the result.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..rom.response import verdict as verdict_of
from ..swe import validity as V

#: the models in words (the terminal, the reports, the screen's figures)
MODEL_NAMES = {"sph": "SPH", "swe": "the shallow-water model"}

MODELS = ("auto", "sph", "swe", "both")


@dataclass(frozen=True)
class ModelChoice:
    """The model of a Tier 2 verdict: what the config asked (``requested``), what gives the
    verdict (``model``: ``sph`` | ``swe``; SPH runs where it does), whether the shallow-water
    answer is computed, why (plain sentences), the rule's judgement and the utilisation band the
    shallow-water answer implies for SPH (``None`` before it ran)."""

    requested: str
    model: str
    runs_swe: bool
    reasons: tuple[str, ...]
    validity: V.Validity | None = None
    sph_utilisation_band: tuple[float, float] | None = None

    @property
    def runs_sph(self) -> bool:
        """SPH runs exactly where it gives the verdict."""
        return self.model == "sph"

    def to_json(self) -> dict:
        return {"requested": self.requested, "model": self.model, "runs_sph": self.runs_sph, "runs_swe": self.runs_swe,
                "reasons": list(self.reasons), "validity": None if self.validity is None else self.validity.to_json(),
                "sph_utilisation_band": None if self.sph_utilisation_band is None else list(self.sph_utilisation_band)}  # fmt: skip

    def line(self) -> str:
        """One line for the terminal and the plan."""
        return f"Tier 2 model ({self.requested}): {MODEL_NAMES[self.model]}" + (f", {'; '.join(self.reasons)}" if self.reasons else "")


def requested(cfg: dict) -> str:
    """The model the validated config asks for."""
    return cfg["tier2"].get("model", "both")


def before(req: str, lid: bool) -> ModelChoice | None:
    """The choice where it needs no shallow-water answer (``sph``; ``both`` or ``auto`` of a covered
    basin), else ``None`` (the answer is computed first and :func:`after` decides)."""
    if req == "sph":
        return ModelChoice(req, "sph", False, ())
    if lid and req in ("both", "auto"):
        return ModelChoice(req, "sph", False, ("a covered basin (tier2 lid): the shallow-water model has no lid",))
    return None


def after(req: str, validity: V.Validity, swe, freeboard_m: dict, marginal: float) -> ModelChoice:
    """The choice of ``req`` (``both`` | ``swe`` | ``auto``) once the shallow-water answer ``swe``
    (:class:`~reservoir_slosh.swe.hybrid.ShallowWaterResult`) is known (module docstring)."""
    band = V.utilisation_band(swe.runup_max_m, swe.uncertainty_m, freeboard_m)
    if req == "both":
        return ModelChoice(req, "sph", True, ("with the shallow-water answer beside it as a cross-check",), validity, band)
    if req == "swe":
        why = ("tier2.model swe",) + tuple(f"outside the validity rule: {o}" for o in validity.outside)
        return ModelChoice(req, "swe", True, why, validity, band)
    if not validity.holds:
        return ModelChoice(req, "sph", True, tuple(f"outside the shallow-water model's validity: {o}" for o in validity.outside), validity, band)
    lo, hi = verdict_of(band[0], marginal), verdict_of(band[1], marginal)
    if V.one_verdict(*band, marginal):
        return ModelChoice(req, "swe", True, (f"inside the validity rule, and the SPH run-up the shallow-water answer implies "
                                                     f"(utilisation {band[0]:.2f}-{band[1]:.2f}) gives one verdict, {lo}",), validity, band)  # fmt: skip
    return ModelChoice(req, "sph", True, (f"inside the validity rule, but the SPH run-up the shallow-water answer implies (utilisation "
                                                f"{band[0]:.2f}-{band[1]:.2f}) spans {lo} to {hi}: SPH decides",), validity, band)  # fmt: skip
