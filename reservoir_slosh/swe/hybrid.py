"""The shallow-water answer of a section under a record: the long waves nonlinear, the short ones linear.

The nonlinear shallow-water equations have no dispersion: the short waves a record's 1-3 s
content makes at the banks (kh of 1-4 in a few metres of water) run up in full and a finer grid
resolves more of them, so the run-up of the whole record grows with the grid (docs/swe.md). Split
at the long-wave limit instead. With ``a = a_long + a_short`` (a zero-phase low-pass of the
record at the frequency where kh reaches ``cutoff_kh``, or, for a first mode inside that limit, at
``MODE1_FACTOR`` times its frequency if that is higher: a first mode near the limit would otherwise
have its resonance split between the two models and its steepening lost) and the shoreline
elevations ``eta``:

    eta(t) = eta_linear(t; a) + [eta_swe(t; a_long) - eta_linear(t; a_long)]

``eta_linear`` is Tier 1's linear modal history (the exact potential-flow modes, dispersive,
valid for small waves whatever their length) and ``eta_swe`` the shallow-water run-up
(``swe.model``), valid for long waves whatever their height. The bracket is the nonlinear
correction of the long-wave part (steepening, bores, the asymmetric run-up on the banks, the
crest's truncation); by linearity the rest is the linear response to the short-wave part. Small
waves make the bracket vanish (the answer is Tier 1's linear history), and a section whose first
mode is beyond the long-wave limit gets almost none of it: the shallow-water model then adds
nothing, and the rule of docs/swe.md says it is not the model to use.

Not modelled: the interaction of the short waves with the long ones (a short wave riding on a
long crest), the short waves' own nonlinearity, and the short waves' share of an overflow (the
overflow volume is the long-wave part's, counted at the bank tops by ``swe.model``). The vertical
ground acceleration enters the shallow-water run as a change of gravity; Tier 1's linear history
has none.

Numerical uncertainty: two grids, ``cells`` and twice as many; the answer is the finer grid's and
its uncertainty the difference of the two (order 1 assumed, the conservative reading).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

CUTOFF_KH = math.pi / 10  # the long-wave limit h / L = 1/20 (kh = 0.31): the shallow-water phase speed 1.6 % above the exact one
CELLS = 100  # the coarser grid's cells between the bank tops (the finer has twice as many; convergence: docs/swe.md)
CREST_PLATFORM_M = 3.0  # the crest platform's width when the section does not give one [m]
OUTPUT_INTERVAL_S = 0.05  # probe interval [s]
FILTER_ORDER = 4  # Butterworth order of the split (zero phase: the order is doubled)
PAD_PERIODS = 4.0  # zeros on each side of the record while it is split [cut-off periods]
MODE1_FACTOR = 1.5  # the cut-off is at least this many times the first mode's frequency (its resonance wholly in the nonlinear part)


def cutoff_frequency_hz(depth_m: float, cutoff_kh: float = CUTOFF_KH, g: float = 9.81) -> float:
    """The frequency [Hz] of a linear wave with ``kh = cutoff_kh`` in water ``depth_m`` deep."""
    k = cutoff_kh / depth_m
    return math.sqrt(g * k * math.tanh(cutoff_kh)) / (2 * math.pi)


def split(acc: np.ndarray, dt: float, f_cut_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """``(a_long, a_short)``: the zero-phase low-pass of ``acc`` [m/s^2] at ``f_cut_hz`` and the rest;
    they sum to ``acc`` exactly. The record is filtered between ``PAD_PERIODS`` cut-off periods of
    zeros on each side (the ground at rest before and after), not with the filter's default odd
    extension, whose few samples put a spurious long pulse at each end of a record that does not
    start at zero (it excites the first mode in both parts, which then cancel only in a linear model)."""
    from scipy.signal import butter, sosfiltfilt

    acc = np.asarray(acc, float)
    nyquist = 0.5 / dt
    if f_cut_hz >= 0.95 * nyquist:
        return acc.copy(), np.zeros(acc.size)
    sos = butter(FILTER_ORDER, f_cut_hz, btype="lowpass", fs=1.0 / dt, output="sos")
    pad = int(math.ceil(PAD_PERIODS / (f_cut_hz * dt)))
    long = sosfiltfilt(sos, np.concatenate([np.zeros(pad), acc, np.zeros(pad)]), padlen=0)[pad : pad + acc.size]
    return long, acc - long


@dataclass(frozen=True)
class Level:
    """One grid's answer: ``cells`` between the bank tops, its peak run-up per side [m], the
    long-wave part's overflow per side [m^3/m] and exceedance events, mass balance, wall time [s]."""

    cells: int
    dx_m: float
    runup_max_m: dict
    overflow_m3_per_m_by_side: dict
    exceedance_events: int
    mass_error: float
    steps: int
    wall_time_s: float

    def to_json(self) -> dict:
        return {"cells": self.cells, "dx_m": self.dx_m, "runup_max_m": dict(self.runup_max_m),
                "overflow_volume_m3_per_m_by_side": dict(self.overflow_m3_per_m_by_side), "exceedance_events": self.exceedance_events,
                "mass_error": self.mass_error, "steps": self.steps, "wall_time_s": self.wall_time_s}  # fmt: skip


@dataclass(frozen=True)
class ShallowWaterResult:
    """The shallow-water answer of a section (module docstring): the finer grid's run-up per side
    [m above still water] with its uncertainty [m], the long-wave overflow [m^3/m], the verdict
    against the freeboards, and the parts it is built from: the peak of Tier 1's linear history of
    the whole record and, for the long-wave part, of the shallow-water run and of the linear one.
    ``time_s`` and ``runup_m`` (n_t, 2: left, right) are the answer's shoreline histories,
    ``linear`` the linear history it is built on."""

    cutoff_kh: float
    cutoff_period_s: float
    first_mode_kh: float
    levels: tuple
    runup_max_m: dict
    uncertainty_m: float
    overflow_m3_per_m_by_side: dict
    exceedance_events: int
    utilisation: float
    verdict: str
    linear_peak_m: dict
    long_wave_swe_peak_m: dict
    long_wave_linear_peak_m: dict
    wall_time_s: float
    notes: tuple = ()
    time_s: np.ndarray = field(repr=False, default=None)
    runup_m: np.ndarray = field(repr=False, default=None)
    linear: object = field(repr=False, default=None)  # Tier 1's linear modal history of the whole record (rom.response.ModalTimeHistory)

    @property
    def runup_m_max(self) -> float:
        return float(max(self.runup_max_m.values()))

    @property
    def overflow_m3_per_m(self) -> float:
        return float(sum(self.overflow_m3_per_m_by_side.values()))

    def to_json(self) -> dict:
        return {
            "model": "shallow water (long waves) + linear modes (short waves)",
            "verdict": self.verdict,
            "runup_max_m": dict(self.runup_max_m),
            "runup_uncertainty_m": self.uncertainty_m,
            "utilisation": self.utilisation,
            "overflow_volume_m3_per_m": self.overflow_m3_per_m,
            "overflow_volume_m3_per_m_by_side": dict(self.overflow_m3_per_m_by_side),
            "exceedance_events": self.exceedance_events,
            "cutoff_kh": self.cutoff_kh,
            "cutoff_period_s": self.cutoff_period_s,
            "first_mode_kh": self.first_mode_kh,
            "parts_peak_m": {"linear_whole_record": dict(self.linear_peak_m), "shallow_water_long_waves": dict(self.long_wave_swe_peak_m),
                             "linear_long_waves": dict(self.long_wave_linear_peak_m)},  # fmt: skip
            "levels": [lv.to_json() for lv in self.levels],
            "wall_time_s": self.wall_time_s,
            "notes": list(self.notes),
        }


def _exceedance_events(t: np.ndarray, exceed: np.ndarray) -> int:
    """The number of separate intervals with the water above a crest (per side, summed)."""
    n = 0
    for s in range(exceed.shape[1]):
        above = exceed[:, s] > 0
        n += int(above[0]) + int(np.count_nonzero(above[1:] & ~above[:-1]))
    return n


def assess(section, modal, record, tail_s: float, damping: float = 0.005, g: float = 9.81, marginal: float = 0.8, vertical=None,
           cells: int = CELLS, cutoff_kh: float = CUTOFF_KH, crest_width_m: float | None = None) -> ShallowWaterResult:  # fmt: skip
    """The shallow-water answer (module docstring) of a :class:`~reservoir_slosh.geometry.Section`
    with its exact linear modes ``modal`` (Tier 1's) under a processed ``record`` (horizontal,
    along the section) followed by ``tail_s`` [s] of free motion; ``vertical`` an optional vertical
    record; ``marginal`` the MARGINAL utilisation; crest platforms of ``crest_width_m`` [m] on both
    sides (the overflow is counted at the bank tops)."""
    from ..rom.response import modal_time_history
    from ..rom.response import verdict as verdict_of
    from . import model as SM

    rec = record.padded(tail_s)
    acc, dt = np.asarray(rec.acc, float), float(rec.dt)
    duration = (len(acc) - 1) * dt
    w1 = float(modal.omega_rad_s[0])
    kh1 = kh_from_omega(w1, section.depth, g)  # the first mode's kh from its frequency and the depth
    f_cut = cutoff_frequency_hz(section.depth, cutoff_kh, g)
    if kh1 <= cutoff_kh:  # a long first mode: its resonance wholly in the nonlinear part
        f_cut = max(f_cut, MODE1_FACTOR * w1 / (2 * math.pi))
    a_long, _ = split(acc, dt, f_cut)
    lin = modal_time_history(modal, acc, dt, damping, g)
    lin_long = modal_time_history(modal, a_long, dt, damping, g)
    drag = 2.0 * damping * w1  # the first mode damped as Tier 1 damps it (higher modes less)
    av = None if vertical is None else vertical.samples(dt, len(acc))
    cw = CREST_PLATFORM_M if crest_width_m is None else float(crest_width_m)
    levels, answer = [], None
    for n in (cells, 2 * cells):
        grid = SM.Grid.for_section(section, n, platform=(cw, cw))
        run = SM.run(grid, a_long, dt, duration, OUTPUT_INTERVAL_S, vertical=av, g=g, linear_drag=drag)
        t = run.time_s
        correction = np.column_stack([np.interp(t, lin.time_s, lin.eta_left_m - lin_long.eta_left_m),
                                      np.interp(t, lin.time_s, lin.eta_right_m - lin_long.eta_right_m)])  # fmt: skip
        ru = run.runup_m + correction
        vol = run.overflow_m3_per_m[-1]
        levels.append(Level(n, grid.dx, {"left": float(ru[:, 0].max()), "right": float(ru[:, 1].max())},
                            {"left": float(max(vol[0], 0.0)), "right": float(max(vol[1], 0.0))}, _exceedance_events(t, run.exceedance_m),
                            run.mass_error, run.steps, run.wall_time_s))  # fmt: skip
        answer = (t, ru, run)
    coarse, fine = levels
    t, ru, run = answer
    unc = max(abs(fine.runup_max_m[s] - coarse.runup_max_m[s]) for s in ("left", "right"))
    fb = section.freeboard_m
    util = max(fine.runup_max_m[s] / fb[s] if fb[s] > 0 else math.inf for s in fb)
    # the answer's own shoreline above a crest counts as an exceedance (the short waves' part is not in the shallow-water run)
    above = sum(int(ru[:, k].max() >= fb[s]) for k, s in enumerate(("left", "right")))
    events = max(fine.exceedance_events, above)
    overflow = sum(fine.overflow_m3_per_m_by_side.values())
    verdict = "EXCEEDS" if (overflow > 0 or events) else verdict_of(util, marginal)
    kh_cut = kh_from_omega(2 * math.pi * f_cut, section.depth, g)
    notes = []
    if kh1 > cutoff_kh:
        excess = math.sqrt(kh1 / math.tanh(kh1)) - 1  # the shallow-water phase speed's excess at the first mode
        notes.append(f"the first mode (kh = {kh1:.2f}) is beyond the long-wave limit kh = {cutoff_kh:.3g}: the shallow-water model carries it "
                     f"{100 * excess:.1f} % too fast; SPH is the nonlinear model of this section")  # fmt: skip
    return ShallowWaterResult(
        cutoff_kh=kh_cut, cutoff_period_s=1.0 / f_cut, first_mode_kh=kh1, levels=tuple(levels), runup_max_m=dict(fine.runup_max_m),
        uncertainty_m=float(unc), overflow_m3_per_m_by_side=dict(fine.overflow_m3_per_m_by_side), exceedance_events=int(events), utilisation=util,
        verdict=verdict, linear_peak_m={"left": float(lin.eta_left_m.max()), "right": float(lin.eta_right_m.max())},
        long_wave_swe_peak_m={"left": float(run.runup_m[:, 0].max()), "right": float(run.runup_m[:, 1].max())},
        long_wave_linear_peak_m={"left": float(lin_long.eta_left_m.max()), "right": float(lin_long.eta_right_m.max())},
        wall_time_s=float(sum(lv.wall_time_s for lv in levels)), notes=tuple(notes), time_s=t, runup_m=ru, linear=lin,
    )  # fmt: skip


def kh_from_omega(omega: float, depth: float, g: float) -> float:
    """kh of a linear wave of angular frequency ``omega`` [rad/s] in water ``depth`` [m] deep
    (the dispersion relation omega^2 = g k tanh(kh), solved by Newton's method)."""
    y = omega**2 * depth / g  # = kh tanh(kh)
    kh = math.sqrt(y) if y < 1 else y
    for _ in range(50):
        f = kh * math.tanh(kh) - y
        d = math.tanh(kh) + kh / math.cosh(kh) ** 2
        step = f / d
        kh -= step
        if abs(step) < 1e-14 * max(1.0, kh):
            break
    return kh
