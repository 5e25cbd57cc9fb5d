"""What a Tier 2 run that failed leaves behind (``docs/tier2.md``, "When a run fails"): the
failure's description, where and when the engine stopped, and a concrete suggestion of the
settings to try next with their estimated cost.

An SPH run stops (``SolverError``) when the density varies by more than
``sph.settings.Settings.max_density_variation`` (compression: the speed of sound is too low for
the flow), when it falls by more than 30 % inside the water (tension: the time step is too long
for the motion), or when the particles clump beyond the neighbour table's cap. The suggestion
follows the cause: a speed of sound 1.5 times higher (the run's cost grows by as much, since the
time step is ``cfl h / c0``), or a CFL number halved (twice the cost).
"""

from __future__ import annotations

from dataclasses import dataclass, field


#: factor on the speed of sound suggested after a compression blow-up
C0_FACTOR = 1.5
#: factor on the CFL number suggested after a tension blow-up or a clump
CFL_FACTOR = 0.5


@dataclass(frozen=True)
class Failure:
    """A failed Tier 2 run: the engine's message, the simulated time and step it stopped at, the
    settings it ran with, and the suggestion (``settings``: the ``tier2`` fields to set;
    ``estimate_s``: the plan's wall-time estimate with them)."""

    message: str
    t_s: float | None
    step: int | None
    c0_m_s: float
    cfl: float
    spacing_m: float
    suggestion: str
    settings: dict = field(default_factory=dict)
    estimate_s: float | None = None

    def to_json(self) -> dict:
        return {"status": "failed", "message": self.message, "t_s": self.t_s, "step": self.step, "c0_m_s": self.c0_m_s, "cfl": self.cfl,
                "spacing_m": self.spacing_m, "suggestion": self.suggestion, "suggested_tier2_settings": dict(self.settings),
                "suggested_estimate_s": self.estimate_s}  # fmt: skip

    def log(self, files: list[str]) -> str:
        """The failure as the lines of ``log.txt`` (``files``: what the run left beside it)."""
        at = "while settling, before the record" if self.t_s is None else f"at t = {self.t_s:.4g} s of the record (step {self.step})"
        return "\n".join([
            "reservoir-slosh Tier 2: the run FAILED",
            f"stopped {at}: {self.message}",
            f"settings: spacing {self.spacing_m:.4g} m, speed of sound {self.c0_m_s:.4g} m/s, CFL {self.cfl:g}",
            f"suggestion: {self.suggestion}",
            "no verdict was reached; the folder holds " + ", ".join(files),
        ]) + "\n"  # fmt: skip


def describe(message: str, plan, sim=None) -> Failure:
    """The :class:`Failure` of a run of ``plan`` that stopped with ``message`` (``sim`` the engine,
    if it was built). After a compression blow-up the suggested speed of sound is the larger of
    1.5 x the run's and the plan's own rule (:func:`~reservoir_slosh.tier2.plan.sound_speed`, the
    value the stability map was measured with: docs/validation.md)."""
    from .plan import sound_speed

    c0, cfl = float(plan.c0_m_s), float(plan.settings["cfl"])
    if "raise the speed of sound" in message:
        depth = float(plan.spacing_m * plan.particles_per_depth)
        rule = float(sound_speed(depth, min(plan.crest_m), 9.81))
        new_c0 = max(C0_FACTOR * c0, rule)
        new = {"c0": round(new_c0, 3)}
        factor = new_c0 / c0
        what = f"tier2.c0: {new['c0']:g} (m/s; this run had {c0:.4g} m/s, the plan's rule gives {rule:.4g} m/s)"
    else:
        new = {"cfl": round(CFL_FACTOR * cfl, 4)}
        factor = 1.0 / CFL_FACTOR
        what = f"tier2.cfl: {new['cfl']:g} ({CFL_FACTOR:g} x the {cfl:g} of this run)"
    est = float(plan.wall_time_estimate_s) * factor
    suggestion = f"set {what}; the run then costs about {factor:.3g} x as much (estimate {est:.0f} s)"
    t = None if sim is None else float(sim.t)
    step = None if sim is None else int(sim.step)
    return Failure(message, t, step, c0, cfl, float(plan.spacing_m), suggestion, new, est)
