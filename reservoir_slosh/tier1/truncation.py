"""How much the modes left out change the answer (the modal truncation), measured.

Under a steady acceleration the modal sum of the wave-height factors at a shore is its abscissa
(``sum_n F_n(x_s) = x_s``, the surface's static tilt), and the first few modes hold nearly all of
it. The modes left out respond at short periods, though, where a record's spectrum (1-3 s for
most) can be many times its value at the sloshing periods, and on steep banks and walls their
share of the shoreline height is not small (``docs/tier1.md``, "Modal truncation", has the
measurements). A bound from the residual and the largest short-period ordinate warns nearly
everywhere, so the check is measured instead: the exact modes are solved again with
``CHECK_MODES`` (or twice the count asked for, at most 20), and the spectral height and the linear
history's peak with them are compared with the answer's. An increase over ``WARN_FRACTION`` makes
the answer take the check's modes (``analysis.modes: auto``; Tier 1 then says so), and the check
goes on (10 to 20 modes) while the last step still moves them by more than that; where 20 still
move them the answer is said not to be converged in its modes, with Tier 2 recommended.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..rom.modes import MAX_MODES

CHECK_MODES = 10  # the check solves at least this many modes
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
    converged: bool = True  # the check's last step (to check_modes) moved neither by more than WARN_FRACTION
    enough_modes: int | None = None  # the fewest modes the check found enough (None: not converged)
    check_modal: object = field(default=None, repr=False, compare=False)  # the check's last modes (a ModalResult), for Tier 2's linear comparisons

    @property
    def increase(self) -> float:
        """The larger relative increase of the spectral height or the history's peak with the check's modes (0 if neither grows)."""
        pairs = [(self.height_m, self.check_height_m), (self.history_peak_m, self.check_history_peak_m)]
        return max([0.0] + [(b - a) / a for a, b in pairs if a is not None and b is not None and a > 0])

    @property
    def significant(self) -> bool:
        return self.increase > WARN_FRACTION

    def warning(self, applied: bool = True) -> str | None:
        """The statement of a significant truncation; ``applied``: the answer took the check's modes
        (``analysis.modes: auto``), else it keeps the count the config asked for."""
        if not self.significant:
            return None
        hist = "" if self.history_peak_m is None else f", the linear history's peak {self.history_peak_m:.3f} -> {self.check_history_peak_m:.3f} m"
        if not applied:
            return (f"modal truncation: with {self.check_modes} modes instead of {self.modes} the spectral height goes {self.height_m:.3f} -> "
                    f"{self.check_height_m:.3f} m{hist} (+{100 * self.increase:.0f} %): the short-period modes matter here; the answer keeps "
                    f"the {self.modes} of analysis.modes: set auto (it takes {self.check_modes} or more)")  # fmt: skip
        used = f"the answer uses {self.check_modes} modes (analysis.modes: auto)"
        tail = (f"{self.enough_modes} were enough" if self.converged else
                f"{self.check_modes} (the limit) still move it by more than {100 * WARN_FRACTION:.0f} %: the linear answer is not "
                "converged in its modes here (short-period waves on steep walls); SPH (Tier 2) is the answer to trust")  # fmt: skip
        return (f"modal truncation: with {self.check_modes} modes instead of {self.modes} the spectral height goes {self.height_m:.3f} -> "
                f"{self.check_height_m:.3f} m{hist} (+{100 * self.increase:.0f} %): the short-period modes matter here; {tail}; {used}")  # fmt: skip

    def to_json(self) -> dict:
        return {"modes": self.modes, "check_modes": self.check_modes, "height_m": self.height_m, "check_height_m": self.check_height_m,
                "history_peak_m": self.history_peak_m, "check_history_peak_m": self.check_history_peak_m, "increase": self.increase,
                "significant": self.significant, "converged": self.converged, "enough_modes": self.enough_modes}  # fmt: skip


def check_modes(n_modes: int) -> int | None:
    """The check's mode count for an answer of ``n_modes`` (``None``: already at the limit)."""
    return None if n_modes >= MAX_MODES else min(max(2 * n_modes, CHECK_MODES), MAX_MODES)


def measure(section, modal, demand, settings, tail_s: float | None, solved: dict | None = None, steps: int = 2) -> ModalTruncation | None:
    """The truncation check (module docstring) of the exact modes ``modal`` of ``section`` under
    ``demand``: their combined spectral height and, under a record (followed by ``tail_s`` [s] of
    free motion), their linear history's peak against the check's modes'. ``None`` where there is
    nothing to check (already 20 modes). ``solved``: the section's modes already solved, by count
    (a record suite checks every record against the same modes); ``steps``: at most this many
    solves (1: only the first, for an answer that keeps its own count)."""
    from ..limits import CostError
    from ..rom import response as resp
    from ..rom.modes import natural_modes

    solved = {} if solved is None else solved

    def answer(m):
        h = float(resp.spectral_wave_heights(m, demand.psa(m.period_s)[0], settings.combination, settings.g).max_m)
        if rec is None:
            return h, None
        th = resp.modal_time_history(m, rec.acc, rec.dt, settings.damping, settings.g)
        return h, th.rise_m()

    def solve(n: int):
        if n not in solved:
            solved[n] = natural_modes(section, "exact", n, settings.g, limits=settings.limits)
        return (solved[n], *answer(solved[n]))

    rec = demand.record.padded(tail_s) if demand.record is not None else None
    n0 = len(modal.modes)
    h0, p0 = answer(modal)
    n, h, p = n0, h0, p0
    converged, enough, m2 = True, n0, None
    while (n2 := check_modes(n)) is not None and steps > 0:
        steps -= 1
        try:
            m_next, h2, p2 = solve(n2)
        except CostError:  # the finer solve is beyond the config's limits: the check stops where it is
            converged = False
            break
        m2 = m_next
        step = max([abs(h2 - h) / h if h > 0 else 0.0] + ([abs(p2 - p) / p] if p else []))
        converged = step <= WARN_FRACTION
        if converged:
            enough = n  # the step to n2 moved nothing: n modes were enough
        n, h, p = n2, h2, p2
        if converged:
            break
    return None if n == n0 else ModalTruncation(n0, n, h0, h, p0, p, converged, enough if converged else None, m2)
