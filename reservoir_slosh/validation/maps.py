"""Where each method fails, and what accuracy each second buys.

* :func:`equivalent_error_map`: the equivalent-tank formula's omega_1 error over (theta, L/h),
  from the shipped exact table (``rom.table``: R = omega_exact / omega'), so the map costs
  milliseconds (``tests/test_validation.py`` checks it against the exact solver);
* :func:`stability_map`: SPH runs of a rectangle (free decay, 10 per depth, 1 s) over the
  CFL number, the speed of sound (as a multiple of ``sqrt(2 g h)``) and the artificial
  viscosity: stable or the blow-up cause, with the density variation;
* :func:`nonlinearity_map`: SPH vs linear peak wall elevation as the forcing grows (rectangle,
  0.9 T_1 forcing), i.e. where the linear Tier 1 height stops being safe;
* :func:`speed_accuracy`: wall time and omega_1 error of every method on the same tanks.

The thresholds found here are the warnings the tool gives (``rom.modes.FORMULA_WARNING_PCT`` and
``FORMULA_SEVERE_PCT``, ``sph.settings.CFL_STABLE_MAX``, ``COMPRESSION_WARN`` and
``ALPHA_DAMPING_WARN``), each tested.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import SolverError
from ..geometry import Section, trapezoid_surface_width
from ..rom import equivalent, table
from ..rom.modes import natural_modes
from ..rom.response import modal_time_history
from ..sph import solver
from ..sph.scene import build_particles
from . import cases as C

def equivalent_error_map(thetas=None, l_over_h=None) -> dict:
    """Formula error [%] of omega_1 (equivalent tank vs exact) on a (theta, L/h) grid."""
    thetas = np.linspace(0.0, 80.0, 81) if thetas is None else np.asarray(thetas, float)
    l_over_h = np.logspace(-2, 2, 81) if l_over_h is None else np.asarray(l_over_h, float)
    TH, LH = np.meshgrid(thetas, l_over_h, indexing="ij")
    h = 1.0
    L = LH * h
    t0 = time.perf_counter()
    w_exact, _ = table.lookup(L.ravel(), np.full(L.size, h), TH.ravel(), 1)
    W = trapezoid_surface_width(L.ravel(), h, TH.ravel())
    err = (100.0 * (equivalent.omega(W, h, 1) / w_exact - 1.0)).reshape(TH.shape)
    return {"theta_deg": thetas.tolist(), "L_over_h": l_over_h.tolist(), "error_pct": err.tolist(), "wall_time_s": time.perf_counter() - t0}


def _rect_run(settings, duration=1.0, ppd=10):
    sec = Section.trapezoid(1.0, 0.5, 0.0)
    m1 = natural_modes(sec, "exact", 1).modes[0]
    P = build_particles(sec, 0.5 / ppd, crest=0.3, eta0=lambda x: 0.02 * np.interp(x, m1.surface_x_m, m1.surface_shape))
    return solver.run(P, settings, solver.Excitation.none(), duration, depth=0.5)


def stability_map(cfls=(0.1, 0.25, 0.4, 0.6, 1.0, 2.0), c0_factors=(2.0, 5.0, 10.0), alphas=(0.0, 0.01, 0.1, 0.5), duration=1.0) -> dict:
    """Stable / blow-up over the CFL number, c0 / sqrt(2 g h) and alpha (one factor at a time)."""
    base_c0 = math.sqrt(2 * 9.81 * 0.5)
    out = {"cfl": [], "c0_factor": [], "alpha": []}

    def one(**kw):
        t0 = time.perf_counter()
        try:
            r = _rect_run(solver.Settings(**kw), duration)
            return {"stable": True, "max_density_variation": r.max_density_variation, "flags": r.flags, "wall_time_s": time.perf_counter() - t0}
        except SolverError as e:
            return {"stable": False, "cause": str(e), "wall_time_s": time.perf_counter() - t0}

    for c in cfls:
        out["cfl"].append(dict(value=c, **one(cfl=c)))
    for f in c0_factors:
        out["c0_factor"].append(dict(value=f, **one(c0=f * base_c0)))
    for a in alphas:
        out["alpha"].append(dict(value=a, **one(alpha=a)))
    return out


def nonlinearity_map(amplitudes_m=(0.001, 0.004, 0.01, 0.02), ppd: int = 12, ratio: float = 0.9, periods: int = 6) -> dict:
    """SPH vs linear peak wall run-up (rectangle 1 x 0.5 m) under table motion at ``ratio x T_1``;
    the linear history inviscid, as the fluid the engine models (its run has ``alpha = 0.01`` of
    artificial viscosity, its own dissipation)."""
    sec = Section.trapezoid(1.0, 0.5, 0.0)
    modal = natural_modes(sec, "exact", 3)
    T1 = 2 * math.pi / modal.omega_rad_s[0]
    T = ratio * T1
    rows = []
    for A in amplitudes_m:
        ex = solver.Excitation.harmonic(A, T, periods * T, dt=T / 200)
        lin = modal_time_history(modal, ex.ag, ex.dt, 0.0)
        t0 = time.perf_counter()
        _, ru = C.runup_run(sec, ppd, ex, periods * T, solver.Settings(alpha=0.01))
        h_lin = float(lin.eta_right_m.max())  # crest: rise above still water, like the run-up
        h_sph = float(np.nanmax(ru))
        rows.append({"amplitude_m": A, "linear_peak_m": h_lin, "sph_peak_m": h_sph, "H_over_h_linear": h_lin / 0.5, "ratio": h_sph / h_lin,
                     "wall_time_s": time.perf_counter() - t0})  # fmt: skip
    return {"forcing_period_over_T1": ratio, "particles_per_depth": ppd, "rows": rows}


def row(method: str, family: str, resolution: str | None, case: str, wall_time_s, **values) -> dict:
    """A speed-accuracy row: ``method`` its label in the tables, ``family`` the method (one line of
    a chart over its ``resolution`` labels), ``case`` what was computed (a chart draws one case),
    the wall time [s] and ``values`` (the error, and what else was measured)."""
    return {"method": method, "family": family, "resolution": resolution, "case": case, "wall_time_s": wall_time_s, **values}


def _time_domain(family: str, resolution: str, wall_time_s, error_pct, case: str = "free decay", **values) -> dict:
    """A time-domain method's omega_1 row, labelled "family, case, resolution"."""
    return row(f"{family}, {case}, {resolution}", family, resolution, case, wall_time_s, omega_error_pct=error_pct, **values)


def speed_accuracy(sph_ppds=(6, 10, 16), section=None, swe_cells=(100, 200, 400), sph: bool = True, sweep: bool = True) -> dict:
    """Wall time and omega_1 error [%] vs the converged exact solution for every method (the
    shallow-water model at ``swe_cells``; SPH unless ``sph`` is false), on a 40-degree tank L = 1 m,
    h = 0.5 m (where the formula errs) unless ``section`` is given. Every SPH and shallow-water
    row is a free decay from the first mode's surface (:func:`cases.free_decay`), the chart's one
    case; with ``sweep`` a sine sweep at 10 per depth is added (another case: the table only)."""
    sec = section or Section.trapezoid(1.0, 0.5, 40.0)
    ref = natural_modes(sec, "exact", 1, resolution=10).omega_rad_s[0]
    rows = []

    def timed(fn, n=1):
        t0 = time.perf_counter()
        for _ in range(n):
            v = fn()
        return v, (time.perf_counter() - t0) / n

    def err(omega):
        return 100 * (omega / ref - 1)

    r, t = timed(lambda: natural_modes(sec, "equivalent", 1), 200)
    rows.append(row("equivalent tank", "equivalent tank", None, "modes", t, omega_error_pct=err(r.omega_rad_s[0])))
    r, t = timed(lambda: natural_modes(sec, "table", 1), 50)
    rows.append(row("table", "table", None, "modes", t, omega_error_pct=err(r.omega_rad_s[0])))
    for res in (2, 3, 5):
        r, t = timed(lambda: natural_modes(sec, "exact", 1, resolution=res), 5)
        rows.append(row(f"exact FE (resolution {res})", "exact FE", f"resolution {res}", "modes", t, omega_error_pct=err(r.omega_rad_s[0])))
    for ppd in sph_ppds if sph else ():
        try:
            fd = C.free_decay(sec, ppd, periods=4)
        except SolverError as e:  # reported as a failure in the table and the gaps, never hidden
            rows.append(_time_domain("SPH default", f"{ppd}/depth", None, None, failed=str(e)))
            continue
        rows.append(_time_domain("SPH default", f"{ppd}/depth", fd["wall_time_s"], err(fd["omega_rad_s"]), damping_ratio=fd["damping_ratio"]))
    if sph:
        fd = C.free_decay(sec, 10, periods=4, settings=solver.paper_settings())
        rows.append(_time_domain("SPH paper scheme", "10/depth", fd["wall_time_s"], err(fd["omega_rad_s"]), damping_ratio=fd["damping_ratio"]))
    if sph and sweep:
        sw = C.sine_sweep(sec, 10)
        rows.append(_time_domain("SPH default", "10/depth", sw["wall_time_s"], err(sw["omega_rad_s"]), case="sine sweep (7 x 10 periods)"))
    for cells in swe_cells:  # no dispersion: its error is the long-wave excess at this tank's kh_1 (docs/swe.md)
        fd = C.swe_free_decay(sec, cells, periods=4)
        rows.append(_time_domain("shallow water", f"{cells} cells", fd["wall_time_s"], err(fd["omega_rad_s"]), damping_ratio=fd["damping_ratio"]))
    return {"section": sec.describe(), "omega_reference_rad_s": ref, "rows": rows}


def long_wave_speed_accuracy(swe_cells=(50, 100, 200, 400)) -> dict:
    """:func:`speed_accuracy` without SPH on a long-wave section, the example tameike's (80 x 4 m at
    the surface, 1:2.5 banks; kh_1 = 0.156), where the shallow-water model is inside its validity
    rule: the formulas, the exact FE at its resolutions and the shallow-water model's grids."""
    sec = Section.trapezoid(60.0, 4.0, "1:2.5", freeboard=1.0)
    return speed_accuracy((), sec, swe_cells, sph=False)


def wave_height_speed_accuracy(ppds=(6, 10, 16), ref_ppd: int = 24, periods: int = 3) -> dict:
    """Peak wall run-up (contact line) of the rectangle 1 x 0.5 m under 2 cm table motion at 1.6 T_1:
    the linear modal history (inviscid, as the engine) and SPH at ``ppds``, each against the SPH
    run at ``ref_ppd``."""
    sec = Section.trapezoid(1.0, 0.5, 0.0)
    modal = natural_modes(sec, "exact", 3)
    T = 1.6 * 2 * math.pi / modal.omega_rad_s[0]
    ex = solver.Excitation.harmonic(0.02, T, periods * T, dt=T / 400)
    peaks = {}
    times = {}
    for ppd in tuple(ppds) + (ref_ppd,):
        t0 = time.perf_counter()
        _, ru = C.runup_run(sec, ppd, ex, periods * T)
        times[ppd] = time.perf_counter() - t0
        peaks[ppd] = float(np.nanmax(ru))
    t0 = time.perf_counter()
    for _ in range(20):
        lin = modal_time_history(modal, ex.ag, ex.dt, 0.0)
    t_lin = (time.perf_counter() - t0) / 20
    ref = peaks[ref_ppd]
    peak_lin = float(lin.eta_right_m.max())
    rows = [row("linear modal history (inviscid)", "linear modal history (inviscid)", None, "harmonic forcing", t_lin, peak_m=peak_lin,
                error_pct=100 * (peak_lin / ref - 1))]  # fmt: skip
    for ppd in ppds:
        rows.append(row(f"SPH default, {ppd}/depth", "SPH default", f"{ppd}/depth", "harmonic forcing", times[ppd], peak_m=peaks[ppd],
                        error_pct=100 * (peaks[ppd] / ref - 1)))  # fmt: skip
    return {"reference": f"SPH default, {ref_ppd}/depth", "reference_peak_m": ref, "reference_wall_time_s": times[ref_ppd], "rows": rows}
