"""Vectorised Tier 1 screening of many ponds at once.

Natural modes come from the shipped table (:mod:`reservoir_slosh.rom.table`,
exact to < 0.1 %) for symmetric trapezoids within its range, and from the exact
FE solver row by row otherwise. Modes 1-3 are combined by SRSS at each
shoreline (mode 2 of a symmetric section is not excited), and the larger
shoreline height is checked against the freeboard, with the functions and the
warnings of ``assess`` (``tier1``, ``rom.response``) applied to arrays.
Spectra are evaluated as arrays: design spectra directly, a record's spectrum
once on a 240-period log grid (0.05-500 s) and interpolated log-log
(``references``, ``motion.site.from_record_gridded``). A row whose section cannot
be solved or whose reference cannot be read is reported, and the others are screened.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, SolverError
from ..geometry import Section, trapezoid_surface_width
from ..rom import equivalent, table
from ..limits import CostError
from ..rom.modes import formula_warnings, natural_modes
from ..rom.response import Nonlinearity, combine, modal_heights, nonlinearity, utilisation, verdicts
from ..tier1 import checks
from . import references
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


@dataclass
class Chunk:
    """Tier 1 results of a chunk of an inventory: ``columns`` (``RESULT_COLUMNS``, one entry per
    screened row) for the rows ``index`` (positions in the chunk's inventory); ``failed`` lists
    ``(position, column, value, why)`` of rows that could not be screened."""

    index: np.ndarray
    columns: dict
    failed: list = field(default_factory=list)


def _modes(inv: Inventory, g: float):
    """omega [rad/s] (3, n) and shoreline wave-height factors [m] of modes 1-3, from the table where it
    applies and the exact FE solver row by row elsewhere; returns (w, Fl, Fr, notes, failed)."""
    n = len(inv)
    L, h, tl, tr = inv.bottom_width, inv.depth, inv.theta_left, inv.theta_right
    w = np.full((3, n), np.nan)
    Fl = np.zeros((3, n))
    Fr = np.zeros((3, n))
    notes = [[] for _ in range(n)]
    failed = []
    q = h / (h + L)
    ok = (tl == tr) & (tl <= table.THETA_MAX) & (q >= table.Q_MIN)
    if np.any(ok):
        for m in (1, 3):  # mode 2 of a symmetric section is symmetric: not excited
            w[m - 1, ok], F = table.lookup(L[ok], h[ok], tl[ok], m, g)
            Fl[m - 1, ok] = Fr[m - 1, ok] = F
    for k in np.flatnonzero(~ok):  # asymmetric or outside the table: exact FE, row by row
        try:
            r = natural_modes(Section.trapezoid(L[k], h[k], tl[k], tr[k]), "exact", 3, g)
        except (InputError, SolverError) as e:  # one row's section never stops the others
            why = str(e) if isinstance(e, CostError) else getattr(e, "expected", str(e))
            failed.append((k, "section", f"L={L[k]:g} h={h[k]:g}", why))
            continue
        for j, md in enumerate(r.modes):
            w[j, k] = md.omega_rad_s
            Fl[j, k] = md.wave_height_factor_left_m
            Fr[j, k] = md.wave_height_factor_right_m
        notes[k].append("exact FE modes (asymmetric or outside the table)")
    return w, Fl, Fr, notes, failed


def screen(inv: Inventory, settings: Settings) -> Chunk:
    """Tier 1 for every row of ``inv`` (see module docstring); one task of a screen (picklable
    arguments; the only I/O is reading the spectrum files of references)."""
    n = len(inv)
    g = settings.g
    L, h, tl, tr = inv.bottom_width, inv.depth, inv.theta_left, inv.theta_right
    W = trapezoid_surface_width(L, h, tl, tr)
    w, Fl, Fr, notes, failed = _modes(inv, g)
    T = 2 * np.pi / w
    T1, T3 = T[0], T[2]
    w_eq = equivalent.omega(W, h, 1, g)
    ferr = 100.0 * (w_eq / w[0] - 1.0)
    sa = np.zeros((3, n))
    ext = np.zeros((3, n), bool)  # PSa of mode j from the long-period rule (an excited mode)
    t_max = np.full(n, np.nan)  # the last period of each row's spectrum [s]
    refs = np.array(inv.spectrum, dtype=object)
    records = {}  # reference -> its record, for the record's own warnings (tier1.checks.record_usability)
    for ref in sorted(set(inv.spectrum)):
        sel = refs == ref
        try:
            dem = references.demand(ref, settings.base, settings.damping)
        except InputError as e:  # the runner checks references first; a worker that cannot read a file reports it here
            failed += [(k, "spectrum", ref, e.expected) for k in np.flatnonzero(sel)]
            continue
        if dem.record is not None:
            records[ref] = dem.record
        t_max[sel] = dem.t_max_s
        for j in range(3):
            sj = sel & np.isfinite(T[j])
            if np.any(sj):
                sa[j, sj], e = dem.psa(T[j, sj])
                ext[j, sj] = e & (np.abs(Fl[j, sj]) + np.abs(Fr[j, sj]) > 0)
    # Tier 1's own functions, on arrays (tier1.assessment: the modal heights, their SRSS, the check, the warnings)
    Hl = combine(modal_heights(Fl, sa, g), "srss")
    Hr = combine(modal_heights(Fr, sa, g), "srss")
    H = np.maximum(Hl, Hr)
    sa1, sa3 = sa[0], sa[2]
    fb = inv.freeboard
    ut = utilisation(Hl, Hr, fb, fb)[2]
    verdict = verdicts(ut, settings.marginal)
    nl = nonlinearity(H, h, W)
    steep, urs = nl.height_over_depth, nl.ursell
    warn = []
    for k in range(n):
        wk = notes[k] + list(formula_warnings((float(ferr[k]),)))
        wk += checks.long_period_warnings([j + 1 for j in range(3) if ext[j, k]], float(t_max[k]))
        wk += checks.nonlinearity_warnings(Nonlinearity(float(steep[k]), float(urs[k])))
        if refs[k] in records and np.isfinite(T1[k]):
            wk += checks.record_usability(records[refs[k]], float(T1[k]))  # as assess: short, filtered, scaled or cut mid-motion
        warn.append("; ".join(wk))
    cols = {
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
    bad = {k for k, *_ in failed}
    keep = np.array([k for k in range(n) if k not in bad], dtype=int)
    if bad:
        cols = {c: [v[k] for k in keep] if isinstance(v, list) else np.asarray(v)[keep] for c, v in cols.items()}
    return Chunk(keep, cols, sorted(failed, key=lambda f: f[0]))
