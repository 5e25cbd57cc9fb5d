"""The validation cases of ``reservoir-slosh validate`` (the same functions the tests call).

Reference: Ono, Ogata & Scawthorn (2008), "Sloshing of water in reservoirs with sloping walls":
hydrostatic Cases 1-2, dam break (Table 2), rectangular tanks (Table 4), sloping tanks (Table 5).
Each function returns a JSON-ready dict with the numbers, the reference values and the wall time.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import SolverError
from ..geometry import Section
from ..rom.modes import natural_modes
from ..sph import solver
from ..sph.identify import fit_damped
from ..sph.scene import build_particles
from ..tier2 import probes as PR

G = 9.81

# Ono et al. (2008) Table 2: dam break of a 0.025 m square column; T = t sqrt(g / H0)
# (the convention of Monaghan 1994, "Simulating free surface flows with SPH", JCP 110, Fig. 3)
TABLE2 = {"T": (0.71, 1.39, 2.10), "SF_exp": (1.33, 2.25, 3.22), "HT_exp": (0.90, 0.76, 0.57)}
# Table 4: rectangular tanks (theory, the paper's SPH by sine sweep) [rad/s]
TABLE4 = [{"L": 0.06, "h": 0.03, "theory": 21.7, "paper_sph": 22.1}, {"L": 60.0, "h": 30.0, "theory": 0.686, "paper_sph": 0.659}]


def hydrostatic(case: int, settle_s: float = 1.0) -> dict:
    """Paper Cases 1-2: L = H = 0.06 m, h = 0.03 m, theta = 20 deg, at the paper's spacing
    (dx = 2 mm: 531 fluid particles in the paper, Case 1; 1 mm: 2,127, Case 2). Returns the
    pressure scatter against rho g (-z) after ``settle_s`` seconds and its error in % of rho g h
    (below the top two layers, as the paper's Fig. 2)."""
    sec = Section.trapezoid(0.06, 0.03, 20.0)
    n_paper = 531 if case == 1 else 2127
    dx = 0.002 if case == 1 else 0.001
    t0 = time.perf_counter()
    P = build_particles(sec, dx, crest=0.03, packed=True)
    solver.run(P, solver.Settings(alpha=0.02), solver.Excitation.none(), settle_s, depth=0.03)
    f = ~P.is_wall
    z, p = P.z[f], P.p[f]
    theory = 1000.0 * G * (-z)
    err = (p - theory) / (1000.0 * G * 0.03)
    deep = z < -2 * dx
    return {
        "case": case, "fluid_particles": int(f.sum()), "paper_particles": n_paper, "spacing_m": dx, "settle_s": settle_s,
        "max_error_pct_of_rho_g_h": float(100 * np.abs(err[deep]).max()), "mean_error_pct": float(100 * np.abs(err[deep]).mean()),
        "max_error_pct_all": float(100 * np.abs(err).max()), "wall_time_s": time.perf_counter() - t0,
        "scatter_depth_m": (-z).tolist(), "scatter_pressure_pa": p.tolist(),
    }  # fmt: skip


def wall_pressure(x, z, p, vol, points, h: float) -> np.ndarray:
    """Pressure [Pa] at ``points`` ((k, 2), on a wall face): the Shepard average of the fluid
    particles' pressures within the kernel support 2 h (Wendland C2 weights); 0 where no fluid
    is in reach (a dry sensor)."""
    out = np.zeros(len(points))
    for k, (xs, zs) in enumerate(points):
        q = np.hypot(x - xs, z - zs) / h
        near = q < 2.0
        if near.any():
            qq = q[near]
            w = (1.0 - 0.5 * qq) ** 4 * (2.0 * qq + 1.0) * vol[near]
            out[k] = float(np.sum(w * p[near]) / np.sum(w))
    return out


def dam_break(H0: float = 0.025, width_ratio: float = 1.0, ppd: int = 25, T_end: float = 2.2, tank_factor: float = 5.0,
              crest_factor: float = 0.5, sensors_z: tuple = (), settings=None) -> dict:  # fmt: skip
    """A column H0 high and ``width_ratio * H0`` wide against the left wall of a tank ``tank_factor
    H0`` long (walls ``crest_factor H0`` above the column); returns the surge front SF = x_front /
    H0 (from the left wall), the water height at the left wall HT = h / H0 and, for each height
    in ``sensors_z`` [m above the bed], the pressure on the right wall P = p / (rho g H0), against
    T = t sqrt(g / H0)."""
    a = width_ratio * H0
    L = tank_factor * H0
    dx = H0 / ppd
    sec = Section.trapezoid(L, H0, 0.0)
    x_wall = sec.x_left
    z_bed = float(sec.bed[:, 1].min())
    st = settings or solver.Settings(alpha=0.02, block_steps=10)
    t0 = time.perf_counter()
    P = build_particles(sec, dx, crest=crest_factor * H0, fluid_x_max=x_wall + a)
    Ts = math.sqrt(G / H0)
    pts = [(sec.x_right, z_bed + zs) for zs in sensors_z]
    rec, pr = [], []

    def prog(t, d, step, w):
        f = ~P.is_wall
        x, z = P.x[f], P.z[f]
        near = x < x_wall + 2 * dx
        ht = (z[near].max() + 0.5 * dx - z_bed) if near.any() else 0.0
        rec.append((t * Ts, (x.max() + 0.5 * dx - x_wall) / H0, ht / H0))
        if pts:
            pr.append(wall_pressure(x, z, P.p[f], P.m[f] / P.rho[f], pts, st.h_factor * dx) / (st.rho0 * G * H0))

    solver.run(P, st, solver.Excitation.none(), T_end / Ts, depth=H0, progress=prog)
    r = np.array(rec)
    out = {"H0_m": H0, "width_m": a, "particles_per_height": ppd, "T": r[:, 0].tolist(), "SF": r[:, 1].tolist(), "HT": r[:, 2].tolist(),
           "wall_time_s": time.perf_counter() - t0}  # fmt: skip
    if pts:
        out["sensors_z_m"] = list(sensors_z)
        out["P"] = np.array(pr).T.tolist()
    return out


def table2(ppd: int = 25) -> dict:
    """The paper's Table 2 (0.025 m square column) at its three times."""
    d = dam_break(0.025, 1.0, ppd)
    T = np.array(d["T"])
    sf = np.interp(TABLE2["T"], T, d["SF"])
    ht = np.interp(TABLE2["T"], T, d["HT"])
    return dict(d, table={"T": list(TABLE2["T"]), "SF": sf.tolist(), "SF_exp": list(TABLE2["SF_exp"]), "HT": ht.tolist(), "HT_exp": list(TABLE2["HT_exp"]),
                          "SF_error_pct": (100 * (sf / np.array(TABLE2["SF_exp"]) - 1)).tolist(),
                          "HT_error_pct": (100 * (ht / np.array(TABLE2["HT_exp"]) - 1)).tolist()})  # fmt: skip


def martin_moyce(data: dict, ppd: int = 40) -> dict:
    """The 2:1 column (a = 0.05 m wide, 2a high) vs Martin & Moyce (1952): Z = z/a against
    T = t sqrt(2 g / a). ``data`` maps a name to an (n, 2) array of (T, Z)."""
    a = 0.05
    # dam_break reports T' = t sqrt(g / H0) with H0 = 2a and SF' = x / H0, so T = 2 T' and Z = 2 SF'
    d = dam_break(2 * a, 0.5, ppd, T_end=1.6, tank_factor=4.0)
    T = 2.0 * np.array(d["T"])
    Z = 2.0 * np.array(d["SF"])
    out = {"particles_per_height": ppd, "wall_time_s": d["wall_time_s"], "T": T.tolist(), "Z": Z.tolist(), "series": {}}
    for name, mm in data.items():
        mm = mm[mm[:, 0] <= min(3.0, T.max())]
        z = np.interp(mm[:, 0], T, Z)
        out["series"][name] = {"T": mm[:, 0].tolist(), "Z_exp": mm[:, 1].tolist(), "Z": z.tolist(), "error_pct": (100 * (z / mm[:, 1] - 1)).tolist()}
    return out


#: an ensemble member's initial displacement, in particle spacings (:func:`displace_fluid`)
SEED_DISPLACEMENT = 1e-9


def displace_fluid(P, seed: int | None) -> None:
    """An ensemble member: each fluid particle's initial position moved by a random
    :data:`SEED_DISPLACEMENT` x dx in x and z, from ``seed`` (a perturbation far below anything
    physical, which a chaotic particle flow amplifies as it amplifies round-off: the spread over
    members is what another CPU's or compiler's round-off can draw). ``None``: unchanged."""
    if seed is None:
        return
    fl = ~P.is_wall
    rng = np.random.default_rng(seed)
    P.x[fl] += SEED_DISPLACEMENT * P.dx * rng.uniform(-1.0, 1.0, int(fl.sum()))
    P.z[fl] += SEED_DISPLACEMENT * P.dx * rng.uniform(-1.0, 1.0, int(fl.sum()))


def free_decay_start(section: Section, ppd: int, amplitude_frac: float = 0.02, seed: int | None = None):
    """The start of :func:`free_decay`: the section's first exact mode, its particles at rest under
    that mode's surface (amplitude ``amplitude_frac`` x the depth; ``seed``: an ensemble member,
    :func:`displace_fluid`) and the 41 probe abscissae [m] over the middle 70 % of the surface (a
    peer code is run from the same particles: benchmarks/speed_accuracy_peer.py)."""
    m1 = natural_modes(section, "exact", 1).modes[0]
    A = amplitude_frac * section.depth
    P = build_particles(section, section.depth / ppd, crest=0.6 * section.depth, eta0=lambda x: A * np.interp(x, m1.surface_x_m, m1.surface_shape))
    displace_fluid(P, seed)
    xs = np.linspace(section.x_left + 0.15 * section.surface_width, section.x_right - 0.15 * section.surface_width, 41)
    return m1, P, xs


def modal_amplitude(m1, xs, eta):
    """The first mode's amplitude history: the surface elevations ``eta`` [m] (samples x probes at
    ``xs``) projected on the mode's shape."""
    psi = np.interp(xs, m1.surface_x_m, m1.surface_shape)
    return np.trapezoid(np.asarray(eta) * psi[None, :], xs, axis=1)


def free_decay(section: Section, ppd: int, periods: float = 5, amplitude_frac: float = 0.02, settings=None, seed: int | None = None) -> dict:
    """omega_1 and damping by free decay from the exact first-mode surface (amplitude a fraction of
    h; ``seed``: an ensemble member, :func:`displace_fluid`)."""
    dx = section.depth / ppd
    t0 = time.perf_counter()
    m1, P, xs = free_decay_start(section, ppd, amplitude_frac, seed)
    zb = np.interp(xs, section.bed[:, 0], section.bed[:, 1])
    r = solver.run(P, settings or solver.Settings(), solver.Excitation.none(), periods * 2 * math.pi / m1.omega_rad_s, probe_x=xs, depth=section.depth)
    wn, zeta, _ = fit_damped(r.time_s, modal_amplitude(m1, xs, r.probes + zb[None, :]), m1.omega_rad_s)
    return {"omega_rad_s": wn, "damping_ratio": zeta, "omega_exact_rad_s": m1.omega_rad_s, "error_pct": 100 * (wn / m1.omega_rad_s - 1),
            "particles": r.particles, "steps": r.steps, "wall_time_s": time.perf_counter() - t0, "wall": r.wall, "spacing_m": dx}  # fmt: skip


def swe_free_decay(section: Section, cells: int, periods: float = 5, amplitude_frac: float = 0.02) -> dict:
    """omega_1 and damping of the shallow-water model (``swe.model``, ``cells`` between the bank
    tops) by free decay from the exact first-mode surface, identified as :func:`free_decay`
    identifies SPH's (the surface projected on the mode's shape). The wall time excludes the
    kernel's first compile or cache load (one short run before)."""
    from ..swe import model as SM

    m1 = natural_modes(section, "exact", 1).modes[0]
    T1 = 2 * math.pi / m1.omega_rad_s
    A = amplitude_frac * section.depth
    xs = np.linspace(section.x_left + 0.15 * section.surface_width, section.x_right - 0.15 * section.surface_width, 41)
    grid = SM.Grid.for_section(section, cells)
    h0 = np.where(grid.z < 0, np.maximum(A * np.interp(grid.x, m1.surface_x_m, m1.surface_shape) - grid.z, 0.0), 0.0)
    SM.run(grid, np.zeros(2), 1.0, 0.01 * T1, 0.01 * T1, h0=h0)  # the kernel loaded
    t0 = time.perf_counter()
    r = SM.run(grid, np.zeros(2), 1.0, periods * T1, T1 / 100, stations_x=tuple(xs), h0=h0)
    wall = time.perf_counter() - t0
    wn, zeta, _ = fit_damped(r.time_s, modal_amplitude(m1, xs, r.eta_m), m1.omega_rad_s)
    return {"omega_rad_s": wn, "damping_ratio": zeta, "omega_exact_rad_s": m1.omega_rad_s, "error_pct": 100 * (wn / m1.omega_rad_s - 1),
            "cells": cells, "steps": r.steps, "wall_time_s": wall}  # fmt: skip


def runup_run(sec, ppd: int, ex, duration: float, settings=None):
    """SPH run of ``sec`` under ``ex``; returns (time, right-wall run-up) measured by the Tier 2
    contact-line probe (a column probe next to a wall is truncated by it and under-reads)."""
    dx = sec.depth / ppd
    P = build_particles(sec, dx, crest=0.5 * sec.depth)
    geom = PR.ProbeGeometry.for_section(sec, dx, (0.5 * sec.depth, 0.5 * sec.depth), P)
    out = []

    def prog(t, d, step, w):
        out.append((t, PR.measure(P.x, P.z, P.rho, P.m, P.p, P.is_wall, geom).runup_right_m))

    solver.run(P, settings or solver.Settings(), ex, duration, depth=sec.depth, progress=prog)
    a = np.array(out)
    return a[:, 0], a[:, 1]


def sine_sweep(section: Section, ppd: int, ratios=(0.9, 0.95, 0.98, 1.0, 1.02, 1.05, 1.1), periods: int = 10, amplitude_frac: float = 0.003,
               settings=None) -> dict:  # fmt: skip
    """The paper's identification: harmonic table motion at frequencies ``ratios x omega_exact``,
    ``periods`` periods each, peak run-up on the right bank (the Tier 2 contact-line probe);
    omega_1 is the peak of a parabola through the three largest responses (log amplitude)."""
    m1 = natural_modes(section, "exact", 1).modes[0]
    w0 = m1.omega_rad_s
    A = amplitude_frac * section.depth
    t0 = time.perf_counter()
    peaks = []
    for rr in ratios:
        T = 2 * math.pi / (rr * w0)
        ex = solver.Excitation.harmonic(A, T, periods * T, dt=T / 200)
        _, ru = runup_run(section, ppd, ex, periods * T, settings)
        peaks.append(float(np.nanmax(np.abs(ru))))
    pk = np.array(peaks)
    k = int(np.clip(np.argmax(pk), 1, len(pk) - 2))
    x3 = np.array(ratios[k - 1 : k + 2]) * w0
    c = np.polyfit(x3, np.log(pk[k - 1 : k + 2]), 2)
    w_id = float(-c[1] / (2 * c[0])) if c[0] < 0 else float(x3[1])
    return {"omega_rad_s": w_id, "omega_exact_rad_s": w0, "error_pct": 100 * (w_id / w0 - 1), "frequencies_rad_s": (np.array(ratios) * w0).tolist(),
            "peak_elevation_m": peaks, "wall_time_s": time.perf_counter() - t0}  # fmt: skip


def table4(ppd: int = 10, sweep: bool = True, scheme: str = "default", settings=None) -> list[dict]:
    """Table 4's rectangular tanks by free decay (and sine sweep); ``settings`` for the
    default scheme (None: the engine's defaults; the paper scheme takes the paper's)."""
    st = solver.paper_settings() if scheme == "paper" else settings
    out = []
    for row in TABLE4:
        sec = Section.trapezoid(row["L"], row["h"], 0.0)
        d = {"L_m": row["L"], "h_m": row["h"], "theory_paper": row["theory"], "paper_sph": row["paper_sph"], "scheme": scheme,
             "free_decay": free_decay(sec, ppd, amplitude_frac=0.02, settings=st)}  # fmt: skip
        if sweep:
            d["sine_sweep"] = sine_sweep(sec, ppd, settings=st)
        out.append(d)
    return out


def table5(ppd: int = 8, thetas=(0, 10, 20, 30, 40, 50, 60), depths=(10.0, 20.0, 30.0), settings=None,
           seed: int | None = None) -> list[dict]:  # fmt: skip
    """Table 5's sloping tanks (L = 60 m): equivalent tank, exact, our SPH (free decay with
    ``settings``, None: the engine's defaults; ``seed``: an ensemble member, :func:`displace_fluid`),
    the paper's SPH."""
    paper = PAPER_TABLE5
    out = []
    for th in thetas:
        for h, w_paper in zip(depths, paper[th]):
            sec = Section.trapezoid(60.0, h, float(th))
            r = natural_modes(sec, "exact", 1)
            try:
                fd = free_decay(sec, ppd, periods=4, settings=settings, seed=seed)
            except SolverError as e:  # reported in the table as a failure, never hidden
                fd = {"omega_rad_s": None, "error_pct": None, "wall_time_s": None, "failed": str(e)}
            out.append({"theta_deg": th, "h_m": h, "omega_equivalent": r.equivalent_omega_rad_s[0], "omega_exact": r.omega_rad_s[0],
                        "omega_sph": fd["omega_rad_s"], "omega_paper_sph": w_paper, "sph_error_pct": fd["error_pct"], "failed": fd.get("failed"),
                        "equivalent_error_pct": 100 * (r.equivalent_omega_rad_s[0] / r.omega_rad_s[0] - 1),
                        "paper_sph_error_pct": 100 * (w_paper / r.omega_rad_s[0] - 1), "wall_time_s": fd["wall_time_s"]})  # fmt: skip
    return out


PAPER_TABLE5 = {  # theta: (h = 10, 20, 30 m), Ono et al. (2008) Table 5 [rad/s]; also used by docs/scripts/table5.py
    0: (0.520, 0.620, 0.659),
    10: (0.500, 0.570, 0.593),
    20: (0.469, 0.530, 0.530),
    30: (0.439, 0.470, 0.467),
    40: (0.400, 0.421, 0.414),
    50: (0.363, 0.370, 0.351),
    60: (0.316, 0.310, 0.288),
}
