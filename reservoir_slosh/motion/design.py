r"""Design response spectra and the long-period rule.

Every spectrum is a :class:`DesignSpectrum`: ``sa(T, damping)`` gives the
pseudo-spectral acceleration [m/s^2] at periods ``T`` [s] for the damping ratio
``damping`` (the code's own damping correction is applied). Beyond a spectrum's
last defined period ``t_max`` the **long-period rule** holds: constant spectral
displacement, ``Sa(T) = Sa(t_max) (t_max / T)^2``; results say when it was used.

Built-in spectra (parameters chosen by the user):

* ``eurocode8`` -- EN 1998-1:2004 §3.2.2.2, eqs. (3.2)-(3.5), Type 1 and Type 2,
  ground types A-E (Tables 3.2, 3.3), ``a_g = gamma_I a_gR``, damping correction
  ``eta = sqrt(10 / (5 + xi[%])) >= 0.55`` (eq. 3.6). Defined to 4 s (§3.2.2.1(2));
  the ``T_D`` branch (``1/T^2``) is already constant displacement, so the rule
  continues it.
* ``asce7`` -- ASCE/SEI 7-16 §11.4.6 (Fig. 11.4-1) with ``S_DS``, ``S_D1`` and the
  long-period transition ``T_L``; for sloshing at 0.5 % damping ASCE 7-16
  §15.7.6.1 scales by 1.5 (eqs. 15.7-10, 15.7-11). Other damping ratios use the
  coefficient ``B`` of Table 18.7-1 (``Sa / B`` relative to 5 %). Defined for all T.
* ``jra`` -- Japan Road Association, *Specifications for Highway Bridges, Part V
  Seismic Design* (2002 edition; same spectra in the 2012 edition), Level 1
  (§4.2, Table 4.2.1 standard acceleration response spectrum ``S_0``) and Level 2
  Type I (plate-boundary) and Type II (inland) (§6.4, Tables 6.4.2 and 6.4.3),
  ground types I-III, zone factor ``c_Z`` (A 1.0, B 0.85, C 0.7, §4.4) and damping
  correction ``c_D = 1.5 / (40 h + 1) + 0.5`` (§4.2). The coefficients were checked
  for continuity at every branch point (``tests/test_design_spectra.py``); the
  spectra are used to ``T = 3 s`` here, then the long-period rule.
* ``table`` -- a user table of (period [s], Sa) at a stated damping and units;
  log-log interpolation; other damping ratios are converted with the Eurocode 8
  ``eta`` ratio (stated as a warning).
"""

from __future__ import annotations

import math
import unicodedata
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, InputErrors
from ..textio import read_pairs
from ..units import GAL, G, acceleration_factor
from .record import MAX_PGA_G


@dataclass(frozen=True)
class SpectrumValue:
    """Sa [m/s^2] at the requested periods, and whether the long-period rule was used."""

    period_s: np.ndarray
    sa_m_s2: np.ndarray
    extrapolated: np.ndarray  # bool per period


@dataclass(frozen=True)
class DesignSpectrum:
    """A design spectrum (see module docstring).

    ``name`` describes it; ``params`` echoes the user's choice; ``t_max`` [s] is the
    last period where the code defines it (``inf`` for ASCE 7); ``plateau_s`` the
    period band of peak Sa (for the resonance check).
    """

    name: str
    params: dict
    t_max: float
    plateau_s: tuple[float, float]
    _fn: object = field(repr=False, default=None)
    damping_rule: str = ""  # the code's damping correction, as a formula a checker can evaluate
    _correction: object = field(repr=False, default=None)  # damping ratio -> factor on the code's 5 % (or the table's) spectrum

    def damping_correction(self, damping: float) -> float:
        """The factor the code's damping correction applies at ``damping`` (ratio of critical)."""
        return float(self._correction(damping)) if self._correction is not None else 1.0

    @property
    def long_period_rule(self) -> str:
        """Beyond its last period: the rule this tool applies (constant spectral displacement)."""
        if math.isinf(self.t_max):
            return "none needed: the code defines Sa at every period"
        return f"Sa(T) = Sa({self.t_max:g} s) x ({self.t_max:g} s / T)^2 for T > {self.t_max:g} s (constant spectral displacement)"

    def sa(self, periods, damping: float = 0.005) -> SpectrumValue:
        T = np.atleast_1d(np.asarray(periods, dtype=float))
        if np.any(~(T > 0)):
            raise InputError("period", T[~(T > 0)][0], "> 0 s")
        if not (0.0 < damping < 0.5):
            raise InputError("damping", damping, "in (0, 0.5) (ratio of critical)")
        ext = T > self.t_max
        Tc = np.minimum(T, self.t_max)
        sa = np.asarray(self._fn(Tc, damping), dtype=float)
        sa = np.where(ext, sa * (self.t_max / T) ** 2, sa)
        return SpectrumValue(T, sa, ext)

    def describe(self) -> dict:
        return {"name": self.name, **self.params, "t_max_s": self.t_max, "plateau_s": list(self.plateau_s)}


# ---------------------------------------------------------------------- Eurocode 8
EC8_GROUND = {
    1: {"A": (1.0, 0.15, 0.4, 2.0), "B": (1.2, 0.15, 0.5, 2.0), "C": (1.15, 0.20, 0.6, 2.0), "D": (1.35, 0.20, 0.8, 2.0), "E": (1.4, 0.15, 0.5, 2.0)},
    2: {"A": (1.0, 0.05, 0.25, 1.2), "B": (1.35, 0.05, 0.25, 1.2), "C": (1.5, 0.10, 0.25, 1.2), "D": (1.8, 0.10, 0.30, 1.2), "E": (1.6, 0.05, 0.25, 1.2)},
}
EC8_IMPORTANCE = {"I": 0.8, "II": 1.0, "III": 1.2, "IV": 1.4}


def ec8_eta(damping: float) -> float:
    """EN 1998-1 eq. (3.6): damping correction ``sqrt(10 / (5 + xi)) >= 0.55``, xi in %."""
    return max(math.sqrt(10.0 / (5.0 + 100.0 * damping)), 0.55)


def eurocode8(agR_g: float, ground: str = "B", type: int = 1, importance: str = "II") -> DesignSpectrum:
    """EN 1998-1 horizontal elastic spectrum; ``agR_g`` reference PGA on rock [g]."""
    if type not in (1, 2):
        raise InputError("spectrum.type", type, "1 or 2")
    g_ = ground_type("eurocode8", ground)
    if g_ not in EC8_GROUND[type]:
        raise InputError("spectrum.ground", ground, "one of A, B, C, D, E")
    imp = _plain(importance).replace(" ", "")
    if imp not in EC8_IMPORTANCE:
        raise InputError("spectrum.importance", importance, "one of I, II, III, IV")
    if not (0 < agR_g < 2):
        raise InputError("spectrum.agR_g", agR_g, "in (0, 2) g")
    S, TB, TC, TD = EC8_GROUND[type][g_]
    ag = EC8_IMPORTANCE[imp] * agR_g * G

    def fn(T, damping):
        eta = ec8_eta(damping)
        return np.select(
            [T <= TB, T <= TC, T <= TD],
            [ag * S * (1 + T / TB * (eta * 2.5 - 1)), ag * S * eta * 2.5 + 0 * T, ag * S * eta * 2.5 * TC / T],
            ag * S * eta * 2.5 * TC * TD / T**2,
        )

    params = {"agR_g": agR_g, "ground": g_, "type": type, "importance": imp, "S": S, "TB_s": TB, "TC_s": TC, "TD_s": TD}
    return DesignSpectrum(f"Eurocode 8 Type {type}, ground {g_}", params, 4.0, (TB, TC), fn,
                          "eta = sqrt(10 / (5 + xi)) >= 0.55, xi in % (EN 1998-1 eq. 3.6)", ec8_eta)


# ---------------------------------------------------------------------- ASCE 7
ASCE7_B = ((0.02, 0.8), (0.05, 1.0), (0.10, 1.2), (0.20, 1.5), (0.30, 1.8), (0.40, 2.1), (0.50, 2.4))


def asce7_damping_factor(damping: float) -> float:
    """Factor on the 5 % spectrum: 1.5 at 0.5 % (ASCE 7-16 §15.7.6.1), else 1/B (Table 18.7-1)."""
    if abs(damping - 0.005) < 1e-12:
        return 1.5
    if damping < 0.02:
        raise InputError("damping", damping, "0.005 (ASCE 7 sloshing) or >= 0.02 for the asce7 spectrum")
    d, B = zip(*ASCE7_B)
    return 1.0 / float(np.interp(damping, d, B))


def asce7(SDS_g: float, SD1_g: float, TL_s: float) -> DesignSpectrum:
    """ASCE 7-16 design spectrum (§11.4.6) from ``S_DS``, ``S_D1`` [g] and ``T_L`` [s]."""
    for name, v, lo, hi in (("SDS_g", SDS_g, 0, 5), ("SD1_g", SD1_g, 0, 5), ("TL_s", TL_s, 1, 100)):
        if not (lo < v <= hi):
            raise InputError(f"spectrum.{name}", v, f"in ({lo}, {hi}]")
    T0, TS = 0.2 * SD1_g / SDS_g, SD1_g / SDS_g

    def fn(T, damping):
        f = asce7_damping_factor(damping)
        sa = np.select(
            [T < T0, T <= TS, T <= TL_s],
            [SDS_g * (0.4 + 0.6 * T / T0), SDS_g + 0 * T, SD1_g / T],
            SD1_g * TL_s / T**2,
        )
        return f * sa * G

    params = {"SDS_g": SDS_g, "SD1_g": SD1_g, "TL_s": TL_s, "T0_s": T0, "TS_s": TS}
    return DesignSpectrum("ASCE 7-16", params, math.inf, (T0, TS), fn,
                          "1.5 at 0.5 % (ASCE 7-16 15.7.6.1), else 1 / B (Table 18.7-1)", asce7_damping_factor)


# ---------------------------------------------------------------------- JRA
# (branch-1 coefficient, exponent, lower bound, T1, plateau, T2, numerator, exponent) in gal
JRA = {
    ("1", "I"): (431.0, 1 / 3, 160.0, 0.1, 200.0, 1.1, 220.0, 1.0),
    ("1", "II"): (427.0, 1 / 3, 200.0, 0.2, 250.0, 1.3, 325.0, 1.0),
    ("1", "III"): (430.0, 1 / 3, 240.0, 0.34, 300.0, 1.5, 450.0, 1.0),
    ("2-I", "I"): (None, 0.0, 700.0, 0.0, 700.0, 1.4, 980.0, 1.0),
    ("2-I", "II"): (1505.0, 1 / 3, 700.0, 0.18, 850.0, 1.6, 1360.0, 1.0),
    ("2-I", "III"): (1511.0, 1 / 3, 700.0, 0.29, 1000.0, 2.0, 2000.0, 1.0),
    ("2-II", "I"): (4463.0, 2 / 3, 0.0, 0.3, 2000.0, 0.7, 1104.0, 5 / 3),
    ("2-II", "II"): (3224.0, 2 / 3, 0.0, 0.4, 1750.0, 1.2, 2371.0, 5 / 3),
    ("2-II", "III"): (2381.0, 2 / 3, 0.0, 0.5, 1500.0, 1.5, 2948.0, 5 / 3),
}
JRA_ZONE = {"A": 1.0, "B": 0.85, "C": 0.7}
JRA_T_MAX = 3.0


def jra_damping_factor(damping: float) -> float:
    """JRA damping correction ``c_D = 1.5 / (40 h + 1) + 0.5`` (1.75 at h = 0.005)."""
    return 1.5 / (40.0 * damping + 1.0) + 0.5


def _plain(text) -> str:
    """``text`` in capitals with its full-width and Roman-numeral characters as ASCII (NFKC: ``Ⅱ`` is
    ``II``, ``２`` is ``2``), as a Japanese document writes a JRA level or ground type."""
    return unicodedata.normalize("NFKC", str(text)).upper()


def ground_type(kind: str, ground) -> str:
    """A ground type as the spectrum of ``kind`` (``jra``, ``eurocode8``) names it: capitals,
    full-width and Roman-numeral characters as ASCII, and JRA's 1/2/3 as I/II/III (checked by the
    caller against the kind's types)."""
    g = _plain(ground).replace(" ", "")
    return {"1": "I", "2": "II", "3": "III"}.get(g, g) if kind == "jra" else g


def jra_level(level) -> str | None:
    """The JRA level ``"1"``, ``"2-I"`` or ``"2-II"`` written in any usual way (``2-1``, ``L1``,
    ``Type 2-II``), or None."""
    lv = _plain(level).replace("TYPE", "").replace("LEVEL", "").replace(" ", "")
    return {"1": "1", "L1": "1", "2-I": "2-I", "2I": "2-I", "2-1": "2-I", "L2-I": "2-I", "2-II": "2-II", "2II": "2-II", "2-2": "2-II",
            "L2-II": "2-II"}.get(lv)  # fmt: skip


def jra(level: str = "2-I", ground: str = "II", zone: str = "A") -> DesignSpectrum:
    """JRA standard acceleration response spectrum; ``level`` ``"1"``, ``"2-I"`` or ``"2-II"``."""
    lv = jra_level(level)
    gr = ground_type("jra", ground)
    zn = _plain(zone).replace(" ", "")
    errs = []
    if lv is None:
        errs.append(InputError("spectrum.level", level, "1, 2-I or 2-II"))
    if gr not in ("I", "II", "III"):
        errs.append(InputError("spectrum.ground", ground, "I, II or III"))
    if zn not in JRA_ZONE:
        errs.append(InputError("spectrum.zone", zone, "A, B or C"))
    if errs:
        raise errs[0] if len(errs) == 1 else InputErrors(errs)
    c1, p1, lo, T1, plat, T2, num, p3 = JRA[(lv, gr)]
    cz = JRA_ZONE[zn]

    def fn(T, damping):
        rise = plat + 0 * T if c1 is None else np.maximum(c1 * T**p1, lo) if lo > 0 else c1 * T**p1
        s = np.select([T < T1, T <= T2], [rise, plat + 0 * T], num / T**p3)
        return cz * jra_damping_factor(damping) * s * GAL

    params = {"level": lv, "ground": gr, "zone": zn, "cz": cz}
    name = {"1": "JRA Level 1", "2-I": "JRA Level 2 Type I", "2-II": "JRA Level 2 Type II"}[lv] + f", ground {gr}"
    return DesignSpectrum(name, params, JRA_T_MAX, (T1, T2), fn, "c_D = 1.5 / (40 h + 1) + 0.5 (JRA)", jra_damping_factor)


# ---------------------------------------------------------------------- user table
#: the largest spectral acceleration a user's table may hold [g]: spectra rarely exceed three times the peak
#: ground acceleration, and a record's is bounded at ``MAX_PGA_G``; beyond it the units are the likely mistake
MAX_SA_G = 3.0 * MAX_PGA_G


def from_table(periods, sa, damping: float = 0.05, units: str = "g", source: str = "table") -> DesignSpectrum:
    """User spectrum: ``periods`` [s] ascending, ``sa`` in ``units`` at ``damping``."""
    T = np.asarray(periods, float)
    given = np.asarray(sa, float)
    S = given * acceleration_factor(units, "spectrum.units")
    if T.ndim != 1 or T.size < 2 or T.size != S.size:
        raise InputError("spectrum.table", f"{T.size} periods, {S.size} values", "at least 2 (period, Sa) pairs")
    if np.any(~(T > 0)) or np.any(np.diff(T) <= 0):
        raise InputError("spectrum.table.period", T.tolist()[:6], "positive and strictly increasing periods [s]")
    if np.any(~(S > 0)):
        raise InputError("spectrum.table.sa", given.tolist()[:6], f"positive Sa values [{units}]")
    if not S.max() <= MAX_SA_G * G:
        raise InputError("spectrum.table.sa", f"{given.max():.4g} {units}" + ("" if units == "g" else f" ({S.max() / G:.3g} g)"), f"at most {MAX_SA_G:g} g (three times the "
                         f"{MAX_PGA_G:g} g bound of a record's peak ground acceleration): check the table's units")  # fmt: skip
    if not (0 < damping < 0.5):
        raise InputError("spectrum.damping", damping, "in (0, 0.5)")
    d0 = damping
    lT, lS = np.log(T), np.log(S)

    def fn(Tq, d):
        v = np.exp(np.interp(np.log(np.maximum(Tq, T[0])), lT, lS))
        v = np.where(Tq < T[0], S[0], v)
        return v * ec8_eta(d) / ec8_eta(d0)

    i = int(np.argmax(S))
    band = (float(T[max(i - 1, 0)]), float(T[min(i + 1, T.size - 1)]))
    params = {"source": source, "damping_of_table": d0, "points": int(T.size)}
    return DesignSpectrum(f"user table ({source})", params, float(T[-1]), band, fn,
                          f"eta(xi) / eta({100 * d0:g} %), eta = sqrt(10 / (5 + xi)) >= 0.55 (EN 1998-1 eq. 3.6)",
                          lambda d: ec8_eta(d) / ec8_eta(d0))


def read_table(path, damping: float = 0.05, units: str = "g") -> DesignSpectrum:
    """Spectrum table file: two columns period [s], Sa [units]; ``#`` comments, optional header."""
    T, S = read_pairs(path, "spectrum table", "period [s], Sa")
    return from_table(T, S, damping, units, source=str(path))

