"""Violent and nonlinear flow against published experiments (issue 16, item 4).

Each function runs the engine on an experiment's own geometry and forcing and returns the
computed series beside the measured one, with the comparison numbers (JSON-ready):

- :func:`lobovsky`: dam break of Lobovsky et al. (2014), the pressure on the downstream wall at
  three sensors (impact time, the quasi-static level, the second peak);
- :func:`faltinsen`: the surge-forced rectangular tank of Faltinsen et al. (2000), Fig. 7, the
  elevation 0.05 m from the wall over 7.7 forcing periods (amplitude and phase per period);
- :func:`bouscasse`: shallow-water sloshing with bores (h / L = 0.03, the regime of tameike) of
  Bouscasse et al. (2013), Series 5 (the bore height and arrival per period).

The surge fronts of Martin & Moyce (1952) and Koshizuka & Oka (1996) are series of
:func:`reservoir_slosh.validation.cases.martin_moyce` (the same 2:1 column). The data files and
their provenance: ``reservoir_slosh/validation/data/README.md``.
"""

from __future__ import annotations

import math
import time
from importlib.resources import files

import numpy as np

from ..geometry import Section
from ..motion.synthetic import started_cosine_acceleration
from ..rom.modes import natural_modes
from ..rom.response import modal_elevation
from ..sph import solver
from ..sph import kernels as K
from ..sph.scene import build_particles
from .cases import G, dam_break, displace_fluid


def experimental_data(name: str) -> np.ndarray:
    """The (n, 2) table of ``reservoir_slosh/validation/data/<name>.txt`` (``#`` lines are its provenance)."""
    return np.loadtxt(str(files("reservoir_slosh.validation") / "data" / f"{name}.txt"), comments="#")


# Lobovsky et al. (2014): H = 300 mm column, 600 mm long, tank 1610 mm; sensors on the downstream wall [m above the bed]
LOBOVSKY = {"H_m": 0.3, "column_m": 0.6, "tank_m": 1.61, "sensors": {"sensor1": 0.003, "sensor3": 0.030, "sensor4": 0.080}}
IMPACT_LEVEL = 0.15  # P = p / (rho g H) that marks the front's arrival at a sensor
QUASI_STATIC = (3.5, 5.5)  # T window between the impact and the return of the reflected wave (the data's plateau)
SECOND_PEAK = (5.5, 6.6)  # T window of the second pressure peak (the overturning reflected wave falling back)


def _first_crossing(T, P, level: float) -> float:
    """The first T at which P rises through ``level`` (linear interpolation); nan if never."""
    return next((tc for tc, d in _crossings(T, np.asarray(P) - level) if d > 0), math.nan)


def _window(T, P, lo: float, hi: float) -> np.ndarray:
    T, P = np.asarray(T), np.asarray(P)
    return P[(T >= lo) & (T <= hi)]


def lobovsky(ppd: int = 40, T_end: float = 7.0, c0_factor: float = 15.0, settings=None) -> dict:
    """Lobovsky et al. (2014) dam break in 2D (their tank is 150 mm wide; the flow is quasi-2D)
    with ``ppd`` particles over the column height; for each sensor: the impact time (P first
    above :data:`IMPACT_LEVEL`), the mean P over :data:`QUASI_STATIC` and the time and height of
    the second peak, computed and measured. The speed of sound is ``c0_factor`` x sqrt(2 g H):
    the default 10 lets the plunging jet of the reflected wave (T = 5.9) compress the water by
    more than the blow-up limit at 20 particles per height. An impact at speed v compresses a
    weakly-compressible fluid by v / c0 (the acoustic pressure rho c0 v): about 9 % for the front
    (2 sqrt(g H)) at 15 sqrt(2 g H), so the blow-up limit is raised to 20 % for this case."""
    c = LOBOVSKY
    H = c["H_m"]
    settings = settings or solver.Settings(alpha=0.02, block_steps=10, c0=c0_factor * math.sqrt(2 * G * H), max_density_variation=0.2)
    names = list(c["sensors"])
    d = dam_break(H, c["column_m"] / H, ppd, T_end=T_end, tank_factor=c["tank_m"] / H, crest_factor=1.5,
                  sensors_z=tuple(c["sensors"].values()), settings=settings)  # fmt: skip
    T = np.array(d["T"])
    rows = {}
    for name, P in zip(names, d["P"]):
        exp = experimental_data(f"Lobovsky2014_H300_{name}")
        row = {"z_m": c["sensors"][name]}
        for tag, (tt, pp) in (("sph", (T, np.array(P))), ("exp", (exp[:, 0], exp[:, 1]))):
            qs = _window(tt, pp, *QUASI_STATIC)
            w = (tt >= SECOND_PEAK[0]) & (tt <= SECOND_PEAK[1])
            k = int(np.argmax(np.where(w, pp, -np.inf)))
            row[tag] = {"impact_T": _first_crossing(tt, pp, IMPACT_LEVEL), "quasi_static_P": float(qs.mean()) if qs.size else math.nan,
                        "second_peak_T": float(tt[k]), "second_peak_P": float(pp[k])}  # fmt: skip
        row["impact_T_error"] = row["sph"]["impact_T"] - row["exp"]["impact_T"]
        row["quasi_static_error_pct"] = 100 * (row["sph"]["quasi_static_P"] / row["exp"]["quasi_static_P"] - 1)
        row["second_peak_T_error"] = row["sph"]["second_peak_T"] - row["exp"]["second_peak_T"]
        rows[name] = row
    return {"particles_per_height": ppd, "spacing_m": H / ppd, "T": d["T"], "P": dict(zip(names, d["P"])), "sensors": rows,
            "wall_time_s": d["wall_time_s"]}  # fmt: skip


def _surface_probe(P, x_probe: float, wall_distance: float) -> float:
    """Water column height [m] at ``x_probe`` with the 1D kernel's support kept inside the wall's
    distance (a column probe whose support reaches a wall is truncated by it and under-reads)."""
    hw = min(2.0 * P.dx, 0.5 * wall_distance)
    return float(K.column_height(P.x, P.z, P.rho, P.m, P.is_wall, np.array([x_probe]), hw)[0])


def forced_tank(L: float, h: float, crest: float, excitation, duration: float, ppd: int, probe_from_left: float,
                settings=None, u0: float = 0.0, seed: int | None = None) -> dict:  # fmt: skip
    """A rectangular tank ``L`` x ``h`` [m] (walls ``crest`` above still water) under
    ``excitation``; the elevation [m] ``probe_from_left`` from the left wall after every block.
    ``u0`` [m/s]: the water's initial velocity relative to the tank. ``seed``: an ensemble member
    (:func:`cases.displace_fluid`; ``None``: the lattice as built)."""
    sec = Section.trapezoid(L, h, 0.0)
    dx = h / ppd
    t0 = time.perf_counter()
    P = build_particles(sec, dx, crest=crest)
    P.u[~P.is_wall] = u0
    displace_fluid(P, seed)
    xp = sec.x_left + probe_from_left
    out = []

    def prog(t, d, step, w):
        out.append((t, _surface_probe(P, xp, probe_from_left) - h))

    r = solver.run(P, settings or solver.Settings(), excitation, duration, depth=h, progress=prog)
    a = np.array(out)
    return {"t_s": a[:, 0], "eta_m": a[:, 1], "particles": r.particles, "steps": r.steps, "dt_s": r.dt, "c0_m_s": r.c0,
            "wall": r.wall, "flags": r.flags, "wall_time_s": time.perf_counter() - t0, "spacing_m": dx}  # fmt: skip


def _extrema(t, eta, threshold: float) -> list[tuple[int, int]]:
    """Indices and signs (+1 crest, -1 trough) of the local extrema of a measured series whose
    magnitude exceeds ``threshold`` [m] (digitised points: a point above / below both neighbours)."""
    eta = np.asarray(eta)
    out = []
    for i in range(1, eta.size - 1):
        if eta[i] >= eta[i - 1] and eta[i] > eta[i + 1] and eta[i] > threshold:
            out.append((i, 1))
        elif eta[i] <= eta[i - 1] and eta[i] < eta[i + 1] and eta[i] < -threshold:
            out.append((i, -1))
    return out


def _crossings(t, eta) -> list[tuple[float, int]]:
    """Times (linear interpolation) and directions (+1 up, -1 down) where ``eta`` crosses zero."""
    t, eta = np.asarray(t), np.asarray(eta)
    up = eta >= 0.0  # a sample exactly at zero counts as above: one crossing, not two
    k = np.flatnonzero(up[1:] != up[:-1])
    return [(float(t[i] - eta[i] * (t[i + 1] - t[i]) / (eta[i + 1] - eta[i])), 1 if up[i + 1] else -1) for i in k]


def cycle_peak_ratios(t, y, ref_t, ref_y, period: float, cycles) -> list[float]:
    """Each cycle's peak of the series ``y(t)`` over the reference's peak ``ref_y(ref_t)`` in the
    same cycle (cycle ``c``: ``c period <= t < (c + 1) period`` [s]), for the cycles ``cycles``
    (indices from 0): a forced build-up against linear theory, cycle by cycle."""
    t, y, ref_t, ref_y = (np.asarray(a, float) for a in (t, y, ref_t, ref_y))
    out = []
    for c in cycles:
        sel = (t >= c * period) & (t < (c + 1) * period)
        ref = (ref_t >= c * period) & (ref_t < (c + 1) * period)
        out.append(float(y[sel].max() / ref_y[ref].max()))
    return out


def compare_extrema(t_exp, eta_exp, t_sph, eta_sph, period: float, threshold: float) -> list[dict]:
    """Each measured crest and trough beside the computed extremum of the same sign within a
    quarter ``period`` of it (the heights [m]), and each zero crossing of the measurement beside
    the computed crossing of the same direction nearest to it (the time lag as a phase [deg of
    ``period``], +: the computation is late; crossings are steep where extrema are flat)."""
    t_sph, eta_sph = np.asarray(t_sph), np.asarray(eta_sph)
    rows = []
    t_exp = np.asarray(t_exp)
    for i, sign in _extrema(t_exp, eta_exp, threshold):
        te = float(t_exp[i])
        if min(te - t_exp[0], t_exp[-1] - te) < 0.1 * period:
            continue  # an extremum at the record's end may not be one
        w = np.abs(t_sph - te) <= 0.25 * period
        if not w.any():
            continue
        j = np.flatnonzero(w)[np.argmax(sign * eta_sph[w])]
        rows.append({"kind": "crest" if sign > 0 else "trough", "t_exp": te, "eta_exp_m": float(eta_exp[i]), "t_sph": float(t_sph[j]),
                     "eta_sph_m": float(eta_sph[j]), "error_m": float(eta_sph[j] - eta_exp[i])})  # fmt: skip
    computed = _crossings(t_sph, eta_sph)
    for te, d in _crossings(t_exp, eta_exp):
        # only crossings between extrema above the threshold (a wiggle about zero has no phase)
        near = np.asarray(t_exp)[np.abs(np.asarray(t_exp) - te) <= 0.25 * period]
        amp = np.abs(np.interp(near, t_exp, eta_exp)).max() if near.size else 0.0
        cand = [tc for tc, dc in computed if dc == d and abs(tc - te) <= 0.25 * period]
        if amp <= threshold or not cand:
            continue
        tc = min(cand, key=lambda x: abs(x - te))
        rows.append({"kind": "up-crossing" if d > 0 else "down-crossing", "t_exp": te, "t_sph": tc, "phase_error_deg": 360.0 * (tc - te) / period})
    return sorted(rows, key=lambda r: r["t_exp"])


def _rms_difference(t_exp, eta_exp, t, eta, n: int) -> float:
    """rms of (computed - measured) [m] on ``n`` points over the measured record."""
    grid = np.linspace(t_exp[0], t_exp[-1], n)
    return float(np.sqrt(np.mean((np.interp(grid, t, eta) - np.interp(grid, t_exp, eta_exp)) ** 2)))


def _summary(rows: list[dict], scale: float) -> dict:
    """Mean and largest |height error| of the extrema (in % of ``scale``, the largest measured
    |eta|) and the mean, mean |.| and largest |.| phase error of the zero crossings [deg]."""
    e = np.array([abs(r["error_m"]) for r in rows if "error_m" in r]) / scale
    ph = np.array([r["phase_error_deg"] for r in rows if "phase_error_deg" in r])
    out = {"extrema": int(e.size), "crossings": int(ph.size)}
    if e.size:
        out.update(mean_abs_error_pct_of_max=float(100 * e.mean()), max_abs_error_pct_of_max=float(100 * e.max()))
    if ph.size:
        out.update(mean_phase_deg=float(ph.mean()), mean_abs_phase_deg=float(np.abs(ph).mean()), max_abs_phase_deg=float(np.abs(ph).max()))
    return out


# Faltinsen et al. (2000), Fig. 7
LINEAR_MODES = 14  # the first 14 modes of the rectangle (7 antisymmetric: those surge excites)
FALTINSEN = {"L_m": 1.73, "h_m": 0.6, "tank_height_m": 1.15, "A_m": 0.032, "T_s": 1.3, "probe_m": 0.05, "duration_s": 9.9}


def faltinsen_motion(amplitude_m: float | None = None, duration_s: float | None = None, start_up: dict | None = None) -> solver.Excitation:
    """Faltinsen's tank motion ``x = A cos(2 pi t / T)`` from rest, sampled at T / 400, at the
    experiment's amplitude and duration unless given; ``start_up``: the keywords of
    :func:`motion.synthetic.started_cosine_acceleration` (``ramp_s``, ``period_change``,
    ``settle_s``), a start-up the paper does not give (``None``: the nominal motion)."""
    c = FALTINSEN
    A, duration, dt = c["A_m"] if amplitude_m is None else amplitude_m, duration_s or c["duration_s"], c["T_s"] / 400
    if not start_up:
        return solver.Excitation.harmonic(A, c["T_s"], duration, dt=dt, phase_rad=0.5 * math.pi)
    _, ag = started_cosine_acceleration(A, c["T_s"], duration + 0.5 * dt, dt, **start_up)
    return solver.Excitation(ag, np.zeros_like(ag), dt)


def faltinsen_linear(amplitude_m: float | None = None, duration_s: float | None = None, start_up: dict | None = None):
    """Linear potential theory under Faltinsen's motion (Tier 1's modes and modal coordinates,
    undamped): (t [s], the elevation 0.05 m from the left wall [m]), at the experiment's amplitude
    and duration unless given, and the excitation it used (:func:`faltinsen_motion`)."""
    c = FALTINSEN
    ex = faltinsen_motion(amplitude_m, duration_s, start_up)
    sec = Section.trapezoid(c["L_m"], c["h_m"], 0.0)
    eta = modal_elevation(natural_modes(sec, "exact", LINEAR_MODES), ex.ag, ex.dt, [sec.x_left + c["probe_m"]], damping=0.0)[:, 0]
    return np.arange(ex.ag.size) * ex.dt, eta, ex


def faltinsen(ppd: int = 30, settings=None, seed: int | None = None, start_up: dict | None = None) -> dict:
    """Faltinsen et al. (2000) Fig. 7: the tank surges as ``A cos(2 pi t / T)`` from rest (T below
    the first natural period, 1.67 s: the forced and the free response beat); the elevation 0.05
    m from the left wall against the measurement: each measured crest and trough (height) and zero
    crossing (phase) beside ours and beside linear theory under the same motion, and an rms over
    the record. ``seed``: an ensemble member (``forced_tank``); ``start_up``: the motion's
    (:func:`faltinsen_motion`)."""
    c = FALTINSEN
    T = c["T_s"]
    t_lin, eta_lin, ex = faltinsen_linear(start_up=start_up)
    r = forced_tank(c["L_m"], c["h_m"], c["tank_height_m"] - c["h_m"], ex, c["duration_s"], ppd, c["probe_m"], settings, seed=seed)
    exp = experimental_data("Faltinsen2000_fig7_h0.6_T1.3")
    scale = float(np.abs(exp[:, 1]).max())
    rows = compare_extrema(exp[:, 0], exp[:, 1], r["t_s"], r["eta_m"], T, 0.25 * scale)
    lin_rows = compare_extrema(exp[:, 0], exp[:, 1], t_lin, eta_lin, T, 0.25 * scale)
    rms = _rms_difference(exp[:, 0], exp[:, 1], r["t_s"], r["eta_m"], 2000)
    rms_lin = _rms_difference(exp[:, 0], exp[:, 1], t_lin, eta_lin, 2000)
    return {**{k: v for k, v in r.items() if k not in ("t_s", "eta_m")}, "t_s": r["t_s"].tolist(), "eta_m": r["eta_m"].tolist(),
            "extrema": rows, "summary": _summary(rows, scale), "rms_error_m": rms, "rms_error_pct_of_max": 100 * rms / scale,
            "linear_t_s": t_lin[:: 4].tolist(), "linear_eta_m": eta_lin[:: 4].tolist(), "linear_extrema": lin_rows, "linear_summary": _summary(lin_rows, scale),
            "linear_rms_error_pct_of_max": 100 * rms_lin / scale,
            "max_abs_exp_m": scale, "particles_per_depth": ppd}  # fmt: skip


# Bouscasse et al. (2013), Series 5
BOUSCASSE = {"L_m": 1.0, "h_m": 0.03, "tank_height_m": 0.5, "A_m": 0.07, "omega_ratio": 1.231, "probe_m": 0.05, "periods": 11}


def bouscasse(ppd: int = 10, impulsive_start: bool = True, c0: float = 13.0, max_density_variation: float = 0.15, settings=None,
              seed: int | None = None) -> dict:  # fmt: skip
    """Bouscasse et al. (2013) Series 5: the 1 m tank with 0.03 m of water swayed as ``A sin(w t)``,
    A = 0.07 m, w = 1.231 x the linear first-mode frequency; a bore runs to and fro. The
    elevation 0.05 m from the left wall over the measured window t/T = 8.5-11 against the data:
    each bore's crest (height) and arrival (its up-crossing, phase), and an rms over the window. ``impulsive_start``: the tank
    starts at its velocity A w with the water at rest (PySPH's set-up of this case); else the
    water starts moving with the tank. ``c0`` [m/s]: 10 x the bore's flow speed (about 1.3 m/s).
    The bore's impact on the wall compresses the water by about v / c0 (10 %) for an instant: the
    blow-up limit on compression is ``max_density_variation`` (the 5 % default stops the run at
    the first impact). The walls are 0.5 m high (PySPH's set-up: 0.2 m; at 10 per depth the bore's
    jet up the wall passed over that). ``settings``: the engine's (None: its defaults with ``c0`` and
    ``max_density_variation``; given, they carry their own); ``seed``: an ensemble member
    (:func:`forced_tank`)."""
    c = BOUSCASSE
    L, h = c["L_m"], c["h_m"]
    k = math.pi / L
    w = c["omega_ratio"] * math.sqrt(G * k * math.tanh(k * h))
    T = 2 * math.pi / w
    dur = c["periods"] * T
    ex = solver.Excitation.harmonic(c["A_m"], T, dur, dt=T / 400)
    st = settings or solver.Settings(c0=c0, max_density_variation=max_density_variation)
    r = forced_tank(L, h, c["tank_height_m"] - h, ex, dur, ppd, c["probe_m"], st, u0=-c["A_m"] * w if impulsive_start else 0.0, seed=seed)
    exp = experimental_data("Bouscasse2013_series5_fig19")  # t / T, eta [m]
    tau = np.asarray(r["t_s"]) / T
    scale = float(exp[:, 1].max())
    rows = [row for row in compare_extrema(exp[:, 0], exp[:, 1], tau, r["eta_m"], 1.0, 0.7 * scale) if row["kind"] in ("crest", "up-crossing")]
    return {**{k: v for k, v in r.items() if k not in ("t_s", "eta_m")}, "t_over_T": tau.tolist(), "eta_m": r["eta_m"].tolist(),
            "period_s": T, "omega_rad_s": w, "impulsive_start": impulsive_start, "extrema": rows, "summary": _summary(rows, scale),
            "rms_error_m": _rms_difference(exp[:, 0], exp[:, 1], tau, r["eta_m"], 1000), "max_exp_m": scale, "particles_per_depth": ppd}  # fmt: skip
