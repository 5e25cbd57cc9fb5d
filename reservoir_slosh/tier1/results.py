"""The Tier 1 result: one typed object, its live parts as fields, and its JSON form.

The renderers, the Tier 2 plan and the tier discrepancy read these fields; ``to_json()`` is
what ``assess --json`` prints and ``tier1.json`` holds (``docs/tier1.md`` lists every key).
Spectral values are **pseudo**-spectral accelerations ``PSa = omega^2 Sd``, named ``psa_*``
(``motion.site``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..geometry import Section
from ..motion.site import SpectralDemand
from ..limits import Limits
from ..provenance import Provenance
from ..rom.modes import ModalResult, Mode
from ..rom.response import ModalTimeHistory, Nonlinearity, ShorelineHeights


AUTO_MODES = 3  # analysis.modes auto: the count Tier 1 starts from


@dataclass(frozen=True)
class Tier1Settings:
    """The ``analysis`` settings of an assessment (``docs/config.md``)."""

    modes: int | str = "auto"  # a count, or auto: AUTO_MODES raised by the modal truncation check where it matters
    damping: float = 0.005  # sloshing damping ratio (of critical)
    mode_method: str = "exact"
    combination: str = "srss"
    marginal_utilisation: float = 0.8
    g: float = 9.81  # [m/s^2]
    tail_s: float | None = None  # free vibration after a record [s] (None: 3 first-mode periods)
    limits: Limits = Limits()  # cost guard of the exact FE solve

    @property
    def n_modes(self) -> int:
        """The modes Tier 1 starts from (``auto``: ``AUTO_MODES``)."""
        return AUTO_MODES if self.modes == "auto" else int(self.modes)

    @staticmethod
    def from_config(analysis: dict, record_block: dict | None = None, limits: dict | None = None) -> "Tier1Settings":
        return Tier1Settings(
            analysis["modes"], analysis["damping"], analysis["mode_method"], analysis["combination"], analysis["marginal_utilisation"],
            analysis["g"], None if record_block is None else record_block.get("tail_s"), Limits.from_block(limits),
        )  # fmt: skip


@dataclass(frozen=True)
class ModeResponse:
    """One mode's Tier 1 numbers: the mode, its demand and its wave heights."""

    mode: Mode
    psa_m_s2: float  # pseudo-spectral acceleration at the mode's period
    long_period_rule: bool  # PSa from the long-period rule (past the spectrum's last period)
    wave_height_left_m: float
    wave_height_right_m: float
    freeboard_equivalent_psa_m_s2: float | None  # PSa at which this mode alone reaches the smaller freeboard
    ratio_to_peak_band_low: float  # T_n / lower end of the spectrum's peak band
    ratio_to_peak_band_high: float  # T_n / upper end
    in_peak_band: bool  # within 0.8 x low .. 1.2 x high
    ratio_to_record_dominant: tuple[float, ...]  # T_n / each dominant period of the record

    @property
    def excited(self) -> bool:
        """False for a symmetric mode of a symmetric section (not excited by horizontal motion)."""
        return self.mode.wave_height_factor_left_m != 0 or self.mode.wave_height_factor_right_m != 0

    def to_json(self, g: float) -> dict:
        d = self.mode.to_dict()
        d.update(
            psa_m_s2=self.psa_m_s2,
            psa_g=self.psa_m_s2 / g,
            long_period_rule=self.long_period_rule,
            wave_height_left_m=self.wave_height_left_m,
            wave_height_right_m=self.wave_height_right_m,
            freeboard_equivalent_psa_m_s2=self.freeboard_equivalent_psa_m_s2,
            ratio_to_peak_band_low=self.ratio_to_peak_band_low,
            ratio_to_peak_band_high=self.ratio_to_peak_band_high,
            in_peak_band=self.in_peak_band,
            ratio_to_record_dominant=list(self.ratio_to_record_dominant),
        )
        return d


@dataclass(frozen=True)
class FreeboardCheck:
    """Linear wave height against the freeboard at each shoreline, and the verdict."""

    freeboard_left_m: float
    freeboard_right_m: float
    utilisation_left: float
    utilisation_right: float
    utilisation: float  # the larger
    marginal_utilisation: float
    verdict: str  # PASS | MARGINAL | EXCEEDS


@dataclass(frozen=True)
class MethodComparison:
    """What the equivalent-tank formula (Ono et al. 2008) would have said instead."""

    mode_method: str
    period_1_s: float
    equivalent_period_1_s: float
    formula_error_omega_1_pct: float
    psa_1_m_s2: float
    equivalent_psa_1_m_s2: float
    equivalent_wave_height_m: float
    equivalent_utilisation: float
    equivalent_verdict: str
    verdict: str

    @property
    def psa_change_pct(self) -> float | None:
        return 100.0 * (self.equivalent_psa_1_m_s2 / self.psa_1_m_s2 - 1.0) if self.psa_1_m_s2 > 0 else None

    def to_json(self) -> dict:
        return {
            "mode_method": self.mode_method,
            "period_1_s": self.period_1_s,
            "equivalent_period_1_s": self.equivalent_period_1_s,
            "formula_error_omega_1_pct": self.formula_error_omega_1_pct,
            "psa_1_m_s2": self.psa_1_m_s2,
            "equivalent_psa_1_m_s2": self.equivalent_psa_1_m_s2,
            "psa_change_pct": self.psa_change_pct,
            "equivalent_wave_height_m": self.equivalent_wave_height_m,
            "equivalent_utilisation": self.equivalent_utilisation,
            "equivalent_verdict": self.equivalent_verdict,
            "verdict_changes": self.equivalent_verdict != self.verdict,
        }


REFERENCES = (
    "Ono, K., Ogata, M., Scawthorn, C. (2008). Sloshing of water in reservoirs with sloping walls (equivalent tank, eqs. 18-20).",
    "Nigam, N. C., Jennings, P. C. (1969). Calculation of response spectra from strong-motion earthquake records. BSSA 59(2).",
    "Lamb, H. (1932). Hydrodynamics, 6th ed., sec. 257-258 (rectangular and 45-degree V sections).",
)


@dataclass(frozen=True)
class Tier1Result:
    """A Tier 1 assessment (``docs/tier1.md``). ``section``, ``modal``, ``demand`` (with the
    processed record, if any) and ``time_history`` are the live objects Tier 2 and the
    renderers use."""

    name: str
    section: Section
    modal: ModalResult
    demand: SpectralDemand
    settings: Tier1Settings
    mode_method: str  # the method used (``table`` falls back to ``exact`` outside its range)
    modes: tuple[ModeResponse, ...]
    heights: ShorelineHeights
    check: FreeboardCheck
    comparison: MethodComparison
    nonlinearity: Nonlinearity
    dominant_periods_s: tuple[float, ...]
    tier2_reasons: tuple[str, ...]
    warnings: tuple[str, ...]
    time_history: ModalTimeHistory | None = None
    tail_s: float | None = None
    pond_length_m: float | None = None
    wall_time_s: float = 0.0
    provenance: Provenance | None = None
    references: tuple[str, ...] = field(default=REFERENCES)
    code_formulas: tuple = ()  # the codes' closed forms beside the exact height (tier1.codes.CodeFormula)
    truncation: object | None = None  # what the modes left out could carry (tier1.truncation.ModalTruncation)

    @property
    def verdict(self) -> str:
        return self.check.verdict

    @property
    def record(self):
        """The processed record (``None`` for a design spectrum)."""
        return self.demand.record

    @property
    def tier2_recommended(self) -> bool:
        return bool(self.tier2_reasons)

    @property
    def period_1_s(self) -> float:
        return self.modal.modes[0].period_s

    def to_json(self) -> dict:
        g = self.settings.g
        d = self.demand
        if d.kind == "spectrum":
            gm = {"kind": "spectrum", "spectrum": d.description}
        else:
            gm = {"kind": "record", "record": d.description, "spectrum_peak_period_s": d.peak_period_s}
        gm["spectral_quantity"] = "PSa = omega^2 Sd, the pseudo-spectral acceleration"
        c = self.check
        h = self.heights
        out = {
            "name": self.name,
            "tier": 1,
            "verdict": c.verdict,
            "section": self.section.describe(),
            "ground_motion": gm,
            "damping": self.settings.damping,
            "combination": self.settings.combination,
            "mode_method": self.mode_method,
            "modes": [m.to_json(g) for m in self.modes],
            "wave_height_m": {"left": h.left_m, "right": h.right_m, "max": h.max_m},
            "freeboard_m": {"left": c.freeboard_left_m, "right": c.freeboard_right_m},
            "utilisation": {"left": c.utilisation_left, "right": c.utilisation_right, "max": c.utilisation},
            "margin_m": {"left": c.freeboard_left_m - h.left_m, "right": c.freeboard_right_m - h.right_m},
            "marginal_utilisation": c.marginal_utilisation,
            "freeboard_equivalent_psa_m_s2": self.modes[0].freeboard_equivalent_psa_m_s2,
            "resonance": {
                "peak_band_s": list(d.peak_band_s),
                "record_dominant_periods_s": list(self.dominant_periods_s),
                "ratio_to_peak_band_high": [m.ratio_to_peak_band_high for m in self.modes],
            },
            "method_comparison": self.comparison.to_json(),
            "code_formulas": [c.to_json() for c in self.code_formulas],
            "modal_truncation": None if self.truncation is None else self.truncation.to_json(),
            "nonlinearity": self.nonlinearity.to_json(),
            "tier2_recommended": self.tier2_recommended,
            "tier2_reasons": list(self.tier2_reasons),
            "warnings": list(self.warnings),
            "references": list(self.references),
        }
        if self.time_history is not None:
            pk = self.time_history.peaks()
            out["time_history"] = {"tail_s": self.tail_s, "peak_left_m": pk["left_m"], "peak_right_m": pk["right_m"],
                                   "modal_peak_left_m": pk["modal_left_m"], "modal_peak_right_m": pk["modal_right_m"]}  # fmt: skip
        if self.pond_length_m:
            out["pond_length_m"] = self.pond_length_m
        out["wall_time_s"] = self.wall_time_s
        if self.provenance is not None:
            out["provenance"] = self.provenance.to_json()
        return out
