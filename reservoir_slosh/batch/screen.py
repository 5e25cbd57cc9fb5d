"""Vectorised Tier 1 screening of many ponds at once.

Natural modes come from the shipped table (:mod:`reservoir_slosh.rom.table`,
exact to < 0.1 %) for symmetric trapezoids within its range, and from the exact
FE solver row by row otherwise. Modes 1-3 are combined by SRSS at each
shoreline (mode 2 of a symmetric section is not excited), and the larger
shoreline height is checked against the freeboard.
Spectra are evaluated as arrays: design spectra directly, a record's spectrum
once on a 240-period log grid (0.05-500 s) and interpolated log-log (error
< 0.5 % between grid points for smooth spectra).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..geometry import Section, trapezoid_surface_width
from ..rom import equivalent, table
from ..rom.modes import FORMULA_WARNING_PCT, natural_modes
from ..rom.response import STEEPNESS_LIMIT, URSELL_LIMIT, nonlinearity, utilisation, verdicts
from .inventory import Inventory

RESULT_COLUMNS = (
    "id", "name", "lat", "lon", "period_s", "period_equivalent_s", "formula_error_pct", "period_3_s",
    "psa_m_s2", "psa_3_m_s2", "wave_height_m", "freeboard_m", "utilisation", "margin_m", "verdict",
    "ursell", "height_over_depth", "spectrum", "tier", "tier2", "warnings",
)  # fmt: skip


@dataclass(frozen=True)
class Settings:
    damping: float = 0.005
    marginal: float = 0.8
    g: float = 9.81
    base: str = "."

    def key(self) -> str:
        return f"d={self.damping}|m={self.marginal}|g={self.g}"


@functools.lru_cache(maxsize=64)
def resolve_spectrum(ref: str, base: str, damping: float):
    """Array function ``sa(T) -> (Sa [m/s^2], extrapolated, t_max, band)`` for a reference string."""
    from ..motion import design

    parts = ref.strip().split(":")
    kind = parts[0].lower()
    try:
        if kind == "jra":
            s = design.jra(*(parts[1:4] if len(parts) > 1 else []))
        elif kind in ("ec8", "eurocode8"):
            agr = float(parts[1])
            ground = parts[2] if len(parts) > 2 else "B"
            typ = int(parts[3]) if len(parts) > 3 else 1
            imp = parts[4] if len(parts) > 4 else "II"
            s = design.eurocode8(agr, ground, typ, imp)
        elif kind == "asce7":
            s = design.asce7(float(parts[1]), float(parts[2]), float(parts[3]))
        elif kind == "table":
            d = float(parts[2]) if len(parts) > 2 else 0.05
            u = parts[3] if len(parts) > 3 else "g"
            s = design.read_table(Path(base) / parts[1], d, u)
        elif kind == "record":
            return _record_spectrum(str(Path(base) / parts[1]), parts[2] if len(parts) > 2 else None, damping)
        else:
            raise InputError("spectrum", ref, "jra:..., ec8:..., asce7:..., table:FILE or record:FILE")
    except (IndexError, ValueError):
        raise InputError("spectrum", ref, "a complete reference, e.g. jra:2-I:II:A, ec8:0.3:C:1:II, asce7:1.0:0.6:8") from None

    def fn(T):
        v = s.sa(T, damping)
        return v.sa_m_s2, v.extrapolated

    return fn, s.t_max, s.plateau_s


def _record_spectrum(path: str, units, damping):
    from ..motion.readers import read_record
    from ..motion.spectra import response_spectrum

    rec = read_record(path, units=units)
    grid = np.geomspace(0.05, 500.0, 240)
    rs = response_spectrum(rec, grid, damping)
    lT, lS = np.log(grid), np.log(np.maximum(rs.psa_m_s2, 1e-300))

    def fn(T):
        T = np.asarray(T, float)
        return np.exp(np.interp(np.log(T), lT, lS)), np.zeros(T.shape, bool)

    return fn, math.inf, rs.peak_band()


def screen(inv: Inventory, settings: Settings) -> dict:
    """Tier 1 for every row of ``inv``; returns a dict of column arrays (``RESULT_COLUMNS``)."""
    n = len(inv)
    g = settings.g
    L, h, tl, tr = inv.bottom_width, inv.depth, inv.theta_left, inv.theta_right
    W = trapezoid_surface_width(L, h, tl, tr)
    w = np.full((3, n), np.nan)  # omega of modes 1-3 [rad/s]
    Fl = np.zeros((3, n))  # shoreline wave-height factors [m], left and right
    Fr = np.zeros((3, n))
    notes = [[] for _ in range(n)]
    q = h / (h + L)
    ok = (tl == tr) & (tl <= table.THETA_MAX) & (q >= table.Q_MIN)
    if np.any(ok):
        for m in (1, 3):  # mode 2 of a symmetric section is symmetric: not excited
            w[m - 1, ok], F = table.lookup(L[ok], h[ok], tl[ok], m, g)
            Fl[m - 1, ok] = Fr[m - 1, ok] = F
    for k in np.flatnonzero(~ok):  # asymmetric or outside the table: exact FE, row by row
        r = natural_modes(Section.trapezoid(L[k], h[k], tl[k], tr[k]), "exact", 3, g)
        for j, md in enumerate(r.modes):
            w[j, k] = md.omega_rad_s
            Fl[j, k] = md.wave_height_factor_left_m
            Fr[j, k] = md.wave_height_factor_right_m
        notes[k].append("exact FE modes (asymmetric or outside the table)")
    T = 2 * np.pi / w
    T1, T3 = T[0], T[2]
    w_eq = equivalent.omega(W, h, 1, g)
    ferr = 100.0 * (w_eq / w[0] - 1.0)
    sa = np.zeros((3, n))
    ext = np.zeros(n, bool)
    refs = np.array(inv.spectrum, dtype=object)
    for ref in sorted(set(inv.spectrum)):
        sel = refs == ref
        fn, t_max, _ = resolve_spectrum(ref, settings.base, settings.damping)
        for j in range(3):
            sj = sel & np.isfinite(T[j])
            if np.any(sj):
                sa[j, sj], e = fn(T[j, sj])
                ext[sj] |= e & (np.abs(Fl[j, sj]) + np.abs(Fr[j, sj]) > 0)
    Hl = np.sqrt(np.sum((Fl * sa / g) ** 2, axis=0))
    Hr = np.sqrt(np.sum((Fr * sa / g) ** 2, axis=0))
    H = np.maximum(Hl, Hr)
    sa1, sa3 = sa[0], sa[2]
    fb = inv.freeboard
    ut = utilisation(Hl, Hr, fb, fb)[2]
    verdict = verdicts(ut, settings.marginal)
    nl = nonlinearity(H, h, W)
    steep, urs = nl.height_over_depth, nl.ursell
    big_err = np.abs(ferr) > FORMULA_WARNING_PCT
    warn = []
    for k in range(n):
        wk = notes[k]
        if big_err[k]:
            wk.append(f"equivalent-tank formula off by {ferr[k]:+.1f} %")
        if ext[k]:
            wk.append("long-period rule (constant Sd) used")
        if steep[k] > STEEPNESS_LIMIT:
            wk.append(f"H/h {steep[k]:.2f} > {STEEPNESS_LIMIT:g}")
        if urs[k] > URSELL_LIMIT:
            wk.append(f"Ursell {urs[k]:.0f} > {URSELL_LIMIT:g}")
        warn.append("; ".join(wk))
    return {
        "id": list(inv.id),
        "name": list(inv.name),
        "lat": inv.lat,
        "lon": inv.lon,
        "period_s": T1,
        "period_equivalent_s": 2 * np.pi / w_eq,
        "formula_error_pct": ferr,
        "period_3_s": T3,
        "psa_m_s2": sa1,
        "psa_3_m_s2": sa3,
        "wave_height_m": H,
        "freeboard_m": fb,
        "utilisation": ut,
        "margin_m": fb - H,
        "verdict": verdict.tolist(),
        "ursell": urs,
        "height_over_depth": steep,
        "spectrum": list(inv.spectrum),
        "tier": np.ones(n, int),
        "tier2": [""] * n,
        "warnings": warn,
    }
