"""A free oscillation with moving shorelines over a curved, surveyed bed, through the whole Tier 2
workflow (issue 22; ``benchmarks/curved_bed_oscillation.py`` sweeps the resolutions,
``tests/test_gauge.py`` runs the coarsest).

The bowl ``z = -h + h (x / b)^2`` (h = 0.4 m, b = 5 m: 10 m across at the still water, given as a
41-point survey, as a surveyed pond is) is shaken at its exact first-mode period T_1 for
``FORCED_PERIODS`` periods (table motion chosen so that Tier 1's linear shoreline peak is
``shoreline_m``), then oscillates freely for ``FREE_PERIODS`` periods. Over the free part:

* the oscillation: the surface's first-mode part (the stations 10 % in from each shore, their
  antisymmetric half) fitted with a damped cosine (``sph.identify``): its frequency against the
  exact first mode (linear potential theory, ``rom.modes``, the FE solver on the same survey) and
  its amplitude kept over the free periods, ``exp(-2 pi n zeta)``;
* the shorelines: each bank's sub-particle run-up (the gauge) crest in every free period, the
  excursion of the first (horizontally, in particle spacings) and the last crest over the first;
  the run-up's own fitted frequency (the shoreline is the wave's most nonlinear point).
"""

from __future__ import annotations

import json
import math
import tempfile
import time
from pathlib import Path

import numpy as np

DEPTH_M, HALF_WIDTH_M, FREEBOARD_M = 0.4, 5.0, 0.176
#: an asymmetric section of issue 22: a vertical wall facing a 1:2 bank (1 m bottom, 0.25 m deep)
WALL_AND_BANK = {"bottom_width": 1.0, "depth": 0.25, "slope": 0.0, "slope_right": "1:2", "freeboard": 0.15}
#: the sloping-bank tank of the gauge's checks against linear theory (banks 1:2 and 1:2.5, 1 m bottom, 0.25 m deep)
SLOPING_BANKS = {"bottom_width": 1.0, "depth": 0.25, "slope": "1:2", "slope_right": "1:2.5", "freeboard": 0.2}
FORCED_PERIODS, FREE_PERIODS = 2, 3


def _bowl(folder: Path) -> dict:
    x = np.linspace(-6.0, 6.0, 41)
    np.savetxt(folder / "bowl.csv", np.column_stack([x, -DEPTH_M + DEPTH_M * (x / HALF_WIDTH_M) ** 2]), delimiter=",", header="x,z", comments="")
    return {"profile": str(folder / "bowl.csv"), "water_level": 0.0, "freeboard": FREEBOARD_M}


def _config(folder: Path, reservoir: dict, amplitude_m: float, T1: float, ppd: int, forced_periods: float = FORCED_PERIODS,
            tail_s: float | None = None, tier2: dict | None = None):  # fmt: skip
    import yaml

    from .. import config as C
    from ..motion.synthetic import write_harmonic_record

    write_harmonic_record(folder / "r.txt", amplitude_m, T1, forced_periods * T1, 0.002)
    tail = FREE_PERIODS * T1 + 0.5 if tail_s is None else tail_s
    cfg = {"name": "bowl", "reservoir": reservoir, "analysis": {"modes": 3, "damping": 0.005},
           "tier2": {"resolution": "fixed", "particles_per_depth": ppd, "tail_s": tail, "threads": 1, **(tier2 or {})},
           "ground_motion": {"record": {"file": "r.txt", "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}}}  # fmt: skip
    (folder / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    return C.load(folder / "cfg.yaml")


def _shore_slope(section, side: str) -> float:
    """|dz/dx| of the bed where the still water meets it on ``side`` (``inf`` at a vertical wall)."""
    bed = section.bed
    x0 = section.x_left if side == "left" else section.x_right
    for (xa, za), (xb, zb) in zip(bed[:-1], bed[1:]):
        if min(za, zb) <= 0.0 <= max(za, zb) and min(xa, xb) - 1e-9 <= x0 <= max(xa, xb) + 1e-9:
            return math.inf if abs(xb - xa) < 1e-12 else abs((zb - za) / (xb - xa))
    return math.inf


def oscillation(ppd: int, shoreline_m: float, save: str | Path | None = None, reservoir: dict | None = None) -> dict:
    """The forced-then-free oscillation (module docstring) of the bowl, or of ``reservoir`` (a
    config's reservoir block: a trapezoid with its own banks, say), at ``ppd`` particles per depth,
    with Tier 1's linear shoreline peak ``shoreline_m`` [m]; ``save``: a folder for the probe rows
    (``bowl_<ppd>.npz``). The surface's first-mode part is the stations' elevations projected on
    the exact first mode's shape at the stations (for the bowl, half the difference of the outer
    two)."""
    from .. import api
    from ..rom.modes import natural_modes
    from ..sph.identify import fit_damped
    from ..tier2 import probes as PR

    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        res = _bowl(d) if reservoir is None else dict(reservoir)
        section = api.build_section(res)
        m1 = natural_modes(section, "exact", 1).modes[0]
        w1 = m1.omega_rad_s
        T1 = 2 * math.pi / w1
        cfg, base = _config(d, res, 1e-3, T1, ppd)
        lin = api.assess(cfg, base).time_history
        amp = 1e-3 * shoreline_m / max(np.abs(lin.eta_left_m).max(), np.abs(lin.eta_right_m).max())  # linear in the table motion
        cfg, base = _config(d, res, amp, T1, ppd)
        t0 = time.perf_counter()
        r = api.run_tier2(cfg, base, d / "run")
        wall = time.perf_counter() - t0
    t = r.rows[:, 0]
    free = (t >= (FORCED_PERIODS + 0.25) * T1) & (t <= (FORCED_PERIODS + FREE_PERIODS) * T1)
    xs = np.asarray(r.plan.stations_x_m, float)
    psi = np.interp(xs, m1.surface_x_m, m1.surface_shape)
    e = r.rows[:, PR.ETA_FIRST : PR.ETA_FIRST + xs.size]
    wn, zeta, a = fit_damped(t[free], e[free] @ psi / float(psi @ psi), w1)
    surface = {"omega_error_pct": 100 * (wn / w1 - 1), "damping_ratio": zeta, "amplitude_kept": math.exp(-2 * math.pi * FREE_PERIODS * zeta * wn / w1),
               "amplitude_m": abs(a)}  # fmt: skip
    banks = {}
    for side in ("left", "right"):
        y = r.rows[:, PR.col(f"runup_{side}_m")]
        crests = [float(y[(t >= s) & (t < s + T1)].max()) for s in (FORCED_PERIODS + np.arange(FREE_PERIODS)) * T1]
        slope = _shore_slope(section, side)
        banks[side] = {"crests_m": crests, "kept": crests[-1] / crests[0], "excursion_dx": crests[0] / slope / r.plan.spacing_m,
                       "omega_error_pct": 100 * (fit_damped(t[free], y[free], w1)[0] / w1 - 1)}  # fmt: skip
    if save is not None:
        np.savez(Path(save) / f"bowl_{ppd}.npz", t=t, rows=r.rows, w1=w1, T1=T1)
    return {"particles_per_depth": ppd, "spacing_m": r.plan.spacing_m, "wall_time_s": wall, "T1_s": T1, "table_amplitude_m": amp,
            "max_density_variation": r.max_density_variation, "surface": surface, "banks": banks}  # fmt: skip


def harmonic_run(ppd: int, periods: float, amplitude_m: float, reservoir: dict | None = None, tier2: dict | None = None):
    """The bowl (or ``reservoir``) through the Tier 2 workflow (packed, settled) shaken as ``A
    sin(w_1 t)`` (``amplitude_m`` [m], the exact first mode's frequency) for ``periods`` periods,
    at ``ppd`` per depth with the ``tier2`` fields given; returns (Tier 2's result, its wall
    time [s], T_1 [s], the gauge's edge on the settled still water per bank (left, right) [m]:
    the bed's elevation where the gauge reads, from the run's ``reference.json``).
    ``amplitude_m = 1e-9``: still water."""
    from .. import api
    from ..rom.modes import natural_modes

    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        res = _bowl(d) if reservoir is None else dict(reservoir)
        T1 = 2 * math.pi / natural_modes(api.build_section(res), "exact", 1).modes[0].omega_rad_s
        cfg, base = _config(d, res, amplitude_m, T1, ppd, forced_periods=periods, tail_s=0.0, tier2=tier2)
        t0 = time.perf_counter()
        r = api.run_tier2(cfg, base, d / "run")
        wall = time.perf_counter() - t0
        ref = json.loads((d / "run" / "reference.json").read_text(encoding="utf-8"))
        return r, wall, T1, tuple(float(e[0]) for e in ref["still_edges_m"])


def still_water(ppd: int, periods: float, reservoir: dict | None = None, tier2: dict | None = None) -> dict:
    """The bowl's (or ``reservoir``'s) still water through the Tier 2 workflow (packed, settled)
    for ``periods`` exact first-mode periods, at ``ppd`` per depth, with the ``tier2`` fields given
    (``{"delta": 0.0}``, say): the largest elevation [m] at the stations, and per bank the
    gauge's largest run-up and its value at the end [m] (each against the settled still state,
    as Tier 2 reports them), with the spacing [m] and the density variation. Issue 22 asks still
    water to move less than 5 % of a 1 cm wave."""
    from ..tier2 import probes as PR

    r, wall, T1, _ = harmonic_run(ppd, periods, 1e-9, reservoir, tier2)
    e = r.rows[:, PR.ETA_FIRST : PR.ETA_FIRST + len(r.plan.stations_x_m)]
    banks = {side: {"max_m": float(np.abs(r.rows[:, PR.col(f"runup_{side}_m")]).max()), "end_m": float(r.rows[-1, PR.col(f"runup_{side}_m")])}
             for side in ("left", "right")}  # fmt: skip
    return {"particles_per_depth": ppd, "spacing_m": r.plan.spacing_m, "periods": periods, "T1_s": T1, "wall_time_s": wall,
            "stations_max_m": float(np.abs(e).max()), "banks": banks, "max_density_variation": r.max_density_variation}  # fmt: skip


def gauge_against_linear(ppd: int, reservoir: dict | None = None, tier2: dict | None = None, amplitude_m: float = 0.002, periods: float = 5) -> dict:
    """The gauge against linear theory on a sloping-bank tank (``reservoir``, default
    :data:`SLOPING_BANKS`) shaken at omega_1 (table motion ``amplitude_m`` [m], ``periods``
    periods), at ``ppd`` per depth with the ``tier2`` fields given. The reference is the peak of
    the linear modal shoreline history of the fluid the engine models, inviscid (Tier 1's history
    at the config's ``analysis.damping`` damps the resonant build-up, which the inviscid SPH run
    does not model; docs/tier2.md, "The gauge against linear theory"). Per bank, as fractions of
    that peak (``-0.063``: 6.3 % low): the gauge's peak with the same run unforced taken out
    (``gauge``), the particle run-up's the same way (``particle``), the gauge's raw peak
    (``raw``), the gauge against Tier 1's damped history (``gauge_damped``); the gauge's own
    reading under a linear first-mode wave (``reading_point``: the exact first mode's elevation
    where the gauge reads, over its shoreline value, minus 1: the point of its line,
    ``GAUGE_OFFSET`` spacings from the bed, above the settled still water's edge, which lies
    ``still_edge_dx`` spacings below the shoreline, ``reading_in_dx`` in from it;
    ``reading_point_nominal`` the same where the line meets a level surface, ``GAUGE_OFFSET dx /
    sin(beta)`` in, where the fluid fraction is below the threshold); and the unforced run's gauge
    at the end in spacings (``drift_dx``, the still water's own drift)."""
    from ..tier2 import probes as PR
    from ..tier2.gauge import GAUGE_OFFSET
    from ..tier2.run import linear_history

    forced, _, _, edges = harmonic_run(ppd, periods, amplitude_m, reservoir or SLOPING_BANKS, tier2)
    still, _, _, _ = harmonic_run(ppd, periods, 1e-9, reservoir or SLOPING_BANKS, tier2)
    n = min(len(forced.rows), len(still.rows))
    t, dx = forced.rows[:n, 0], forced.plan.spacing_m
    inviscid = linear_history(forced.tier1, forced.plan, damping=0.0)
    m1 = forced.tier1.modal.modes[0]
    xs, shape = np.asarray(m1.surface_x_m, float), np.asarray(m1.surface_shape, float)
    out = {}
    for side in ("left", "right"):
        lin = np.interp(t, inviscid.time_s, getattr(inviscid, f"eta_{side}_m")).max()
        damped = np.interp(t, forced.linear.time_s, getattr(forced.linear, f"eta_{side}_m")).max()
        c, cp = PR.col(f"runup_{side}_m"), PR.col(f"runup_particle_{side}_m")
        gauge = (forced.rows[:n, c] - still.rows[:n, c]).max()
        slope = _shore_slope(forced.section, side)
        sin_beta = 1.0 if math.isinf(slope) else slope / math.hypot(1.0, slope)  # a vertical wall: 1
        # where the gauge reads: its point on the line above the bed at the still edge's elevation
        # (the fluid fraction falls to the threshold below the nominal point GAUGE_OFFSET dx / sin(beta) in)
        edge = edges[0 if side == "left" else 1]
        inward = (0.0 if math.isinf(slope) else abs(edge) / slope) + GAUGE_OFFSET * dx * sin_beta
        def shape_in(d: float) -> float:  # the first mode at ``d`` [m] in from this bank's shoreline, over its shoreline value
            return float(np.interp(xs[0] + d if side == "left" else xs[-1] - d, xs, shape) / (shape[0] if side == "left" else shape[-1]))

        at, at_nominal = shape_in(inward), shape_in(GAUGE_OFFSET * dx / sin_beta)
        out[side] = {"gauge": gauge / lin - 1, "particle": (forced.rows[:n, cp] - still.rows[:n, cp]).max() / lin - 1,
                     "raw": forced.rows[:n, c].max() / lin - 1, "gauge_damped": gauge / damped - 1, "reading_point": float(at) - 1,
                     "reading_in_dx": inward / dx, "still_edge_dx": edge / dx, "reading_point_nominal": float(at_nominal) - 1,
                     "drift_dx": still.rows[n - 1, c] / dx}  # fmt: skip
    return out
