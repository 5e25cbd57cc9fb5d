"""The numerical uncertainty of a Tier 2 answer, and whether it could change the verdict.

One run (:func:`bank_peaks`): each bank's run-up peak is taken from the gauge's signal after a
running median over ``PEAK_FILTER`` of the shortest modelled period (a single-sample spike is not
the answer); the run's own uncertainty combines the signal's noise about that median (rms) and the
gauge's spread at the peak (how sharply the water's edge is defined, ``probes.py``).

Several resolutions (:func:`combine`), spacing ratio ``r`` between successive runs:

* two: the finer run's discretisation error is taken as ``|R_2 - R_1| / (r^p - 1)`` with the
  order ``p = ASSUMED_ORDER`` (docs/tier2.md: the order observed on the example pond);
* three or more: the observed order ``p = ln(|R_2 - R_1| / |R_3 - R_2|) / ln r`` of the last
  three, where the changes shrink with one sign (clamped to ``ORDER_RANGE``), Richardson's
  extrapolation beside the finest value and the error ``F_s |R_3 - R_2| / (r^p - 1)`` with
  ``F_s = 1.25`` (Roache's grid convergence index); otherwise (no monotone convergence) the
  largest of the last two changes;
* one: the prior ``RESOLUTION_PRIOR`` of the run-up (more than refining moved it on the ponds
  measured, docs/tier2.md).

Each is combined with the finest run's own uncertainty (root sum of squares). The verdict is
stable when the utilisation's band (run-up +- uncertainty, over the freeboard) holds no verdict
threshold (the marginal utilisation, 1) and, if water overflowed, the overflow was seen at two
resolutions; the volume has converged when its change between the last two is within
``tolerance`` of it, and its band is the finer run's value +- that change over ``r^p - 1``
(``p = ASSUMED_ORDER``, as the run-up's with two runs: the volume grows with resolution while
the freeboard is resolved by few particles, docs/tier2.md "Overflow: how fine").
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

PEAK_FILTER = 1.0 / 16.0  # running-median window / the shortest modelled period
ASSUMED_ORDER = 1.0  # the convergence order assumed with two resolutions
ORDER_RANGE = (0.5, 4.0)  # an observed order is clamped to this
SAFETY = 1.25  # Roache's factor of safety with an observed order
RESOLUTION_PRIOR = 0.25  # one resolution: the discretisation error taken as this fraction of the run-up (docs/tier2.md)
SIDES = ("left", "right")


def running_median(y: np.ndarray, n: int) -> np.ndarray:
    """Centred running median of ``n`` (odd, >= 1) samples; the ends take the window that fits; NaN ignored."""
    y = np.asarray(y, float)
    if n <= 1 or y.size < 3:
        return y.copy()
    half = n // 2
    pad = np.concatenate([np.full(half, np.nan), y, np.full(half, np.nan)])
    win = np.lib.stride_tricks.sliding_window_view(pad, 2 * half + 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # an all-NaN window (no water at the bank) is NaN
        return np.nanmedian(win, axis=1)


@dataclass(frozen=True)
class BankPeak:
    """One bank's run-up peak in one run [m above still water]."""

    peak_m: float  # the filtered signal's maximum: the answer
    time_s: float
    raw_peak_m: float  # the unfiltered maximum
    noise_m: float  # rms of the signal about its running median
    spread_m: float  # the gauge's spread at the peak
    particle_peak_m: float  # the particle run-up's maximum (diagnostic)

    @property
    def own_uncertainty_m(self) -> float:
        return math.hypot(self.noise_m, self.spread_m)

    def to_json(self) -> dict:
        return {"peak_m": self.peak_m, "time_s": self.time_s, "raw_peak_m": self.raw_peak_m, "noise_m": self.noise_m, "spread_m": self.spread_m,
                "own_uncertainty_m": self.own_uncertainty_m, "particle_peak_m": self.particle_peak_m}  # fmt: skip


def bank_peaks(t, runup: dict, spread: dict, particle: dict, shortest_period_s: float) -> dict:
    """Per side, the :class:`BankPeak` of the probe signals (arrays over ``t`` [s]); the median
    window is ``PEAK_FILTER`` of ``shortest_period_s`` (at least one sample)."""
    t = np.asarray(t, float)
    dt = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    n = max(1, int(round(PEAK_FILTER * shortest_period_s / dt)))
    n += 1 - n % 2
    out = {}
    for s in SIDES:
        y = np.asarray(runup[s], float)
        f = running_median(y, n)
        ok = np.isfinite(f)
        if not ok.any():
            out[s] = BankPeak(math.nan, math.nan, math.nan, math.nan, math.nan, math.nan)
            continue
        k = int(np.nanargmax(f))
        noise = float(np.sqrt(np.nanmean((y[ok] - f[ok]) ** 2)))
        pp = np.asarray(particle[s], float)
        out[s] = BankPeak(float(f[k]), float(t[k]), float(np.nanmax(y)), noise, float(np.asarray(spread[s], float)[k]),
                          float(np.nanmax(pp)) if np.isfinite(pp).any() else math.nan)  # fmt: skip
    return out


@dataclass(frozen=True)
class Level:
    """One resolution of a Tier 2 answer."""

    particles_per_depth: float
    spacing_m: float
    runup_m: dict  # per side, the filtered peak [m]
    own_uncertainty_m: dict  # per side [m]
    utilisation: float
    overflow_m3_per_m: float
    events: int
    verdict: str
    wall_time_s: float
    folder: str  # relative to the run folder ("." for the first)

    def to_json(self) -> dict:
        return dict(self.__dict__)


@dataclass(frozen=True)
class Uncertainty:
    """A Tier 2 answer's numerical uncertainty (module docstring): the governing bank's run-up and
    its uncertainty [m], the utilisation band, the overflow volume's band [m^3/m] (None: one
    resolution), and whether a finer run could change the verdict."""

    side: str
    runup_m: float
    uncertainty_m: float
    method: str
    observed_order: float | None
    richardson_m: float | None
    utilisation_band: tuple
    overflow_m3_per_m: float
    overflow_band_m3_per_m: tuple | None
    verdict_stable: bool
    reason: str
    levels: tuple
    volume_converged: bool | None = None  # None: no overflow

    @property
    def settled(self) -> bool:
        """Nothing a finer run would change: the verdict is stable and any overflow volume converged."""
        return self.verdict_stable and self.volume_converged is not False

    def to_json(self) -> dict:
        return {"side": self.side, "runup_max_m": self.runup_m, "uncertainty_m": self.uncertainty_m, "method": self.method,
                "observed_order": self.observed_order, "richardson_m": self.richardson_m, "utilisation_band": list(self.utilisation_band),
                "overflow_volume_m3_per_m": self.overflow_m3_per_m,
                "overflow_band_m3_per_m": None if self.overflow_band_m3_per_m is None else list(self.overflow_band_m3_per_m),
                "verdict_stable": self.verdict_stable, "volume_converged": self.volume_converged, "reason": self.reason, "levels": [lv.to_json() for lv in self.levels]}  # fmt: skip


def _resolution_error(values: list, r: list) -> tuple[float, str, float | None, float | None]:
    """(error [m], method, observed order, Richardson value) of the finest of ``values`` (coarse to
    fine) with spacing ratios ``r`` (``r[k]`` between runs k and k + 1)."""
    if len(values) == 1:
        return RESOLUTION_PRIOR * abs(values[0]), f"one resolution: {RESOLUTION_PRIOR:.0%} of the run-up for the resolution", None, None
    if len(values) == 2:
        err = abs(values[1] - values[0]) / (r[0] ** ASSUMED_ORDER - 1.0)
        return err, f"two resolutions, order {ASSUMED_ORDER:g} assumed", None, None
    v1, v2, v3 = values[-3:]
    d1, d2 = v2 - v1, v3 - v2
    ratio = r[-1]
    if d1 * d2 > 0 and abs(d2) < abs(d1):
        p = min(max(math.log(abs(d1) / abs(d2)) / math.log(ratio), ORDER_RANGE[0]), ORDER_RANGE[1])  # the policy refines by one factor
        rp = ratio**p - 1.0
        return SAFETY * abs(d2) / rp, f"{len(values)} resolutions, observed order {p:.2f}", p, v3 + d2 / rp
    return max(abs(d1), abs(d2)), f"{len(values)} resolutions, not converging monotonically: the larger of the last two changes", None, None


def combine(levels: list, freeboard: dict, marginal: float, tolerance: float) -> Uncertainty:
    """The :class:`Uncertainty` of the finest of ``levels`` (:class:`Level`, coarse to fine) for
    the freeboards [m] per side, the marginal utilisation and the overflow volume's tolerance."""
    fine = levels[-1]
    side = max(SIDES, key=lambda s: fine.runup_m[s] / freeboard[s] if freeboard[s] > 0 else math.inf)
    values = [lv.runup_m[side] for lv in levels]
    ratios = [levels[k + 1].particles_per_depth / levels[k].particles_per_depth for k in range(len(levels) - 1)]
    err, method, order, rich = _resolution_error(values, ratios)
    u = math.hypot(err, fine.own_uncertainty_m[side])
    fb = freeboard[side]
    band = ((fine.runup_m[side] - u) / fb, (fine.runup_m[side] + u) / fb) if fb > 0 else (math.inf, math.inf)
    vol = fine.overflow_m3_per_m
    vband = None
    dv = 0.0
    if len(levels) > 1:  # the finer run's error as the run-up's with two runs: the change over (r^p - 1), p assumed
        dv = abs(vol - levels[-2].overflow_m3_per_m)
        ev = dv / (ratios[-1] ** ASSUMED_ORDER - 1.0)
        vband = (max(0.0, vol - ev), vol + ev)
    inside = [c for c in (marginal, 1.0) if band[0] < c < band[1]]
    overflowed = fine.events > 0 or vol > 0
    converged = None
    if overflowed and len(levels) == 1:
        stable, reason = False, "water reached the crest at one resolution only: the overflow and its volume are not confirmed"
    elif overflowed and levels[-2].events == 0 and levels[-2].overflow_m3_per_m == 0:
        stable, reason = False, "water reached the crest at the finest resolution only"
    elif overflowed:
        stable = True
        converged = vol == 0 or dv <= tolerance * vol
        reason = "water reached the crest at two resolutions (EXCEEDS)"
        if vol > 0:
            reason += (f"; the overflow volume moved {100 * dv / vol:.0f} % between them "
                       f"({'within' if converged else 'more than'} the {100 * tolerance:.0f} % tolerance)")  # fmt: skip
    elif inside:
        stable, reason = False, f"the utilisation band {band[0]:.2f}-{band[1]:.2f} holds the threshold {inside[0]:g}"
    else:
        stable, reason = True, f"the utilisation band {band[0]:.2f}-{band[1]:.2f} holds no threshold"
    return Uncertainty(side, fine.runup_m[side], u, method, order, rich, band, vol, vband, stable, reason, tuple(levels), converged)
