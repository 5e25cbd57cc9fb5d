"""How much the modes left out change the answer (the modal truncation), measured.

Under a steady acceleration the modal sum of the wave-height factors at a shore is its abscissa
(``sum_n F_n(x_s) = x_s``, the surface's static tilt), and the first few modes hold nearly all of
it (99.7 % on 1:2.5 banks, 97 % on 1:1, 94 % on 1:0.5 with 3 modes). The modes left out respond at
short periods, though, where a record's spectrum (1-3 s for most) can be many times its value at
the sloshing periods: on a 40 x 4 m pond with 1:1 banks under the SCT 1985 record at 0.4 g, 3
modes give a spectral height of 0.41 m and a linear history of 0.48 m, 10 modes 0.57 and 0.88 m
(``docs/tier1.md``, "Modal truncation"). A bound from the residual and the largest short-period
ordinate warns everywhere (it put 164 % on the example tameike, where 3 modes are within 6 %), so
the check is measured instead: the exact modes are solved again with ``CHECK_MODES`` (or twice
the count asked for, at most 20; a tenth of a second for 10), and the spectral height and the
linear history's peak with them are compared with the answer's. An increase over
``WARN_FRACTION`` is stated, with the count to use.
"""

from __future__ import annotations

from dataclasses import dataclass

CHECK_MODES = 10  # the check solves at least this many modes
MAX_MODES = 20  # natural_modes' limit
WARN_FRACTION = 0.10  # a height that grows by more than this with the check's modes: the truncation is stated


@dataclass(frozen=True)
class ModalTruncation:
    """The answer's modes and the check's, the spectral height [m] and the linear history's peak
    [m] (``None`` for a design spectrum) with each, and the larger relative increase."""

    modes: int
    check_modes: int
    height_m: float
    check_height_m: float
    history_peak_m: float | None
    check_history_peak_m: float | None

    @property
    def increase(self) -> float:
        """The larger relative increase of the spectral height or the history's peak with the check's modes (0 if neither grows)."""
        pairs = [(self.height_m, self.check_height_m), (self.history_peak_m, self.check_history_peak_m)]
        return max([0.0] + [(b - a) / a for a, b in pairs if a is not None and b is not None and a > 0])

    @property
    def significant(self) -> bool:
        return self.increase > WARN_FRACTION

    def warning(self) -> str | None:
        if not self.significant:
            return None
        hist = "" if self.history_peak_m is None else f", the linear history's peak {self.history_peak_m:.3f} -> {self.check_history_peak_m:.3f} m"
        return (f"modal truncation: with {self.check_modes} modes instead of {self.modes} the spectral height goes {self.height_m:.3f} -> "
                f"{self.check_height_m:.3f} m{hist} (+{100 * self.increase:.0f} %): the short-period modes matter here; set "
                f"analysis.modes: {self.check_modes}")  # fmt: skip

    def to_json(self) -> dict:
        return {"modes": self.modes, "check_modes": self.check_modes, "height_m": self.height_m, "check_height_m": self.check_height_m,
                "history_peak_m": self.history_peak_m, "check_history_peak_m": self.check_history_peak_m, "increase": self.increase,
                "significant": self.significant}  # fmt: skip


def check_modes(n_modes: int) -> int | None:
    """The check's mode count for an answer of ``n_modes`` (``None``: already at the limit)."""
    return None if n_modes >= MAX_MODES else min(max(2 * n_modes, CHECK_MODES), MAX_MODES)


def measure(section, modal, demand, settings, height_m: float, history, tail_s) -> ModalTruncation | None:
    """The truncation check (module docstring) of the exact modes ``modal`` of ``section`` under
    ``demand``, against the answer's combined spectral height ``height_m`` [m] and its linear
    history ``history`` (a ``ModalTimeHistory`` over the record plus ``tail_s`` [s], or ``None``);
    ``None`` where there is nothing to check (already 20 modes)."""
    from ..rom import response as resp
    from ..rom.modes import natural_modes

    n2 = check_modes(len(modal.modes))
    if n2 is None:
        return None
    m2 = natural_modes(section, "exact", n2, settings.g, limits=settings.limits)
    h2 = resp.spectral_wave_heights(m2, demand.psa(m2.period_s)[0], settings.combination, settings.g).max_m
    peak = peak2 = None
    if history is not None:
        rec = demand.record.padded(tail_s)
        th2 = resp.modal_time_history(m2, rec.acc, rec.dt, settings.damping, settings.g)
        peak = float(max(history.eta_left_m.max(), history.eta_right_m.max()))
        peak2 = float(max(th2.eta_left_m.max(), th2.eta_right_m.max()))
    return ModalTruncation(len(modal.modes), n2, float(height_m), float(h2), peak, peak2)
