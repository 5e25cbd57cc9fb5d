"""The ground-motion record type and its processing.

A :class:`Record` is immutable; every processing step returns a new record and
appends a line to ``history`` so results can say exactly what was done.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InputError
from ..units import G

#: a record with its free-vibration tail holds at most this many samples (160 MB; 55 hours at 100 Hz)
MAX_PADDED_SAMPLES = 20_000_000
#: the largest peak ground acceleration [g] a record may have as read (before any scaling): the
#: strongest recorded ground motions reach about 4 g (KiK-net IWTH25, 2008 Iwate-Miyagi); beyond it
#: the likely cause is the record's units (a record in gal read as g is 981 times too strong)
MAX_PGA_G = 5.0
#: the lowest band-pass corner, as a fraction of the sampling rate: about ten times below it the
#: 4th-order Butterworth sections stop acting, and further down they cannot be set up (scipy's
#: "singular matrix"); docs/tier1.md, "Record processing"
MIN_CORNER_PER_SAMPLING_RATE = 1e-6


@dataclass(frozen=True, eq=False)
class Record:
    """Uniformly sampled ground acceleration.

    Attributes
    ----------
    dt: time step [s].
    acc: ``(n,)`` acceleration [m/s^2].
    component: ``"NS"``, ``"EW"``, ``"UD"``, an azimuth label, or ``"unknown"``.
    metadata: reader-specific facts (station, event, header PGA [m/s^2], ...).
    source: file name or description.
    history: processing steps applied, in order.
    scale_factor: product of every amplitude scaling applied (1 for the record as read).
    highpass_hz: the high-pass corner [Hz] of a band-pass applied to it (``None``: none);
        content at periods longer than ``1 / highpass_hz`` was filtered out.
    ends_before_filter: ``(start, end)`` accelerations over the PGA before a band-pass was applied
        (a zero-phase filter takes the ends to rest, but not the effect of a cut mid-motion);
        ``None``: not filtered.
    """

    dt: float
    acc: np.ndarray
    component: str = "unknown"
    metadata: dict = field(default_factory=dict)
    source: str = ""
    history: tuple[str, ...] = ()
    scale_factor: float = 1.0
    highpass_hz: float | None = None
    ends_before_filter: tuple[float, float] | None = None

    def __post_init__(self):
        a = np.asarray(self.acc, dtype=float)
        if a.ndim != 1 or a.size < 2:
            raise InputError("record.acc", f"{a.size} samples", "at least 2 samples", source=self.source or None)
        if not (math.isfinite(self.dt) and self.dt > 0):
            raise InputError("record.dt", self.dt, "> 0 s", source=self.source or None)
        if not np.all(np.isfinite(a)):
            k = int(np.flatnonzero(~np.isfinite(a))[0])
            raise InputError(f"record.acc[{k}]", float(a[k]), "a finite number", source=self.source or None)
        a.setflags(write=False)
        object.__setattr__(self, "acc", a)

    # ------------------------------------------------------------------ derived
    @property
    def n(self) -> int:
        return int(self.acc.size)

    @property
    def duration(self) -> float:
        """Record length [s] (``(n - 1) dt``)."""
        return (self.n - 1) * self.dt

    @property
    def time(self) -> np.ndarray:
        """``(n,)`` sample times [s]."""
        return np.arange(self.n) * self.dt

    @property
    def pga(self) -> float:
        """Peak ground acceleration [m/s^2]."""
        return float(np.abs(self.acc).max())

    @property
    def end_fractions(self) -> tuple[float, float]:
        """The record's first and last accelerations over its PGA, as they were before any band-pass
        (``ends_before_filter``: a zero-phase filter brings the ends to rest but keeps a cut's effect);
        (0, 0) for an all-zero record. Above a tenth, the record was cut mid-motion (tier1.checks)."""
        if self.ends_before_filter is not None:
            return self.ends_before_filter
        pga = self.pga
        return (abs(float(self.acc[0])) / pga, abs(float(self.acc[-1])) / pga) if pga > 0 else (0.0, 0.0)

    def _new(self, acc: np.ndarray, step: str, **kw) -> "Record":
        return replace(self, acc=np.asarray(acc, float), history=self.history + (step,), **kw)

    # ------------------------------------------------------------------ processing
    def baseline_corrected(self, order: int = 0) -> "Record":
        """Remove the mean (``order=0``) or a least-squares polynomial of ``order`` (1 = linear)."""
        if order not in (0, 1, 2):
            raise InputError("baseline", order, "0 (mean), 1 (linear) or 2 (quadratic)")
        t = self.time
        coef = np.polyfit(t, self.acc, order)
        return self._new(self.acc - np.polyval(coef, t), f"baseline order {order}")

    def bandpassed(self, f_low: float | None, f_high: float | None, order: int = 4) -> "Record":
        """Zero-phase Butterworth band-pass (scipy ``sosfiltfilt``) between ``f_low`` and ``f_high`` [Hz].

        Either corner may be ``None`` (high-pass or low-pass only). ``order`` is the
        filter order of each pass (the zero-phase response is squared).
        """
        from scipy.signal import butter, sosfiltfilt

        nyq = 0.5 / self.dt
        lowest = MIN_CORNER_PER_SAMPLING_RATE / self.dt
        if f_low is not None and not (lowest <= f_low < nyq):
            raise InputError("bandpass.f_low", f_low, f"in [{lowest:g}, {nyq:g}) Hz (below {MIN_CORNER_PER_SAMPLING_RATE:g} x the sampling rate a "
                             "Butterworth filter loses its precision, then cannot be set up: no corner of a real record is there)")  # fmt: skip
        if f_high is not None and not (0 < f_high < nyq):
            raise InputError("bandpass.f_high", f_high, f"in (0, {nyq:g}) Hz (below Nyquist)")
        if f_low is not None and f_high is not None and f_low >= f_high:
            raise InputError("bandpass", (f_low, f_high), "f_low < f_high")
        if f_low is None and f_high is None:
            return self
        fs = 1.0 / self.dt
        if f_low is not None and f_high is not None:
            sos = butter(order, [f_low, f_high], btype="bandpass", fs=fs, output="sos")
        elif f_low is not None:
            sos = butter(order, f_low, btype="highpass", fs=fs, output="sos")
        else:
            sos = butter(order, f_high, btype="lowpass", fs=fs, output="sos")
        pad = min(self.n - 1, int(3 * fs / (f_low or f_high)))
        hp = self.highpass_hz if f_low is None else max(f_low, self.highpass_hz or 0.0)
        return self._new(sosfiltfilt(sos, self.acc, padlen=pad), f"butterworth {f_low}-{f_high} Hz order {order}", highpass_hz=hp,
                         ends_before_filter=self.end_fractions)  # fmt: skip

    def scaled(self, factor: float) -> "Record":
        """Multiply the acceleration by ``factor``."""
        return self._new(self.acc * float(factor), f"scaled x{float(factor):.6g}", scale_factor=self.scale_factor * float(factor))

    def scaled_to_pga(self, pga: float) -> "Record":
        """Scale to a target peak ground acceleration ``pga`` [m/s^2]."""
        if not (pga > 0 and math.isfinite(pga)):
            raise InputError("scale_to_pga", pga, "> 0 m/s^2")
        if self.pga == 0:
            raise InputError("record", "all-zero acceleration", "a record with motion to scale")
        f = pga / self.pga
        return self._new(self.acc * f, f"scaled to PGA {pga:.6g} m/s2 (x{f:.4g})", scale_factor=self.scale_factor * f)

    def resampled(self, dt: float) -> "Record":
        """Resample to time step ``dt`` [s] (anti-aliased polyphase when decimating, linear otherwise)."""
        from fractions import Fraction

        from scipy.signal import resample_poly

        if not (dt > 0 and math.isfinite(dt)):
            raise InputError("dt", dt, "> 0 s")
        ratio = Fraction(self.dt / dt).limit_denominator(1000)
        if abs(float(ratio) - self.dt / dt) < 1e-9 * self.dt / dt and ratio.numerator <= 1000:
            acc = resample_poly(self.acc, ratio.numerator, ratio.denominator)
        else:
            t_new = np.arange(0.0, self.duration + 1e-12 * self.dt, dt)
            acc = np.interp(t_new, self.time, self.acc)
        return self._new(acc, f"resampled to dt {dt:g} s", dt=float(dt))

    def samples(self, dt: float, n: int) -> np.ndarray:
        """The acceleration [m/s^2] on another record's time grid: resampled to ``dt`` [s] where its
        own step differs, then cut or padded with zeros to ``n`` samples (a vertical component
        beside its horizontal one)."""
        r = self if math.isclose(self.dt, dt, rel_tol=1e-9) else self.resampled(dt)
        out = np.zeros(int(n))
        k = min(int(n), r.n)
        out[:k] = r.acc[:k]
        return out

    def plausible(self) -> "Record":
        """``self`` as read, if its peak ground acceleration is at most ``MAX_PGA_G`` (else an
        :class:`InputError` naming the file: its units are the likely mistake). A record scaled
        afterwards (``scale_to_pga``, a suite scaled to a target spectrum) is the user's choice and
        carries the scale factor's own warning."""
        if not self.pga <= MAX_PGA_G * G:
            raise InputError("PGA", f"{self.pga:.4g} m/s2 ({self.pga / G:.3g} g)", f"at most {MAX_PGA_G:g} g as read (the strongest ground motions "
                             "recorded reach about 4 g): check the record's units", source=self.source or None)  # fmt: skip
        return self

    def windowed(self, t_start: float, t_end: float) -> "Record":
        """Only the samples with ``t_start <= t <= t_end`` [s] (time restarts at 0). A window that
        reaches past either end of the record (by more than half a sample) is refused, not cut to
        the record: the motion used would not be the one asked for (a window of 25-850 s on a
        163 s record ran silently on 25-163 s, and the report said "window 25-850 s")."""
        i0 = max(0, int(math.floor(t_start / self.dt + 1e-9)))
        i1 = min(self.n, int(math.floor(t_end / self.dt + 1e-9)) + 1)
        outside = not (-0.5 * self.dt <= t_start and t_end <= self.duration + 0.5 * self.dt)
        if outside or i1 - i0 < 2:
            raise InputError("window_s", [t_start, t_end], f"a window inside the record (0-{self.duration:g} s) with at least 2 samples",
                             source=self.source or None)  # fmt: skip
        return self._new(self.acc[i0:i1].copy(), f"window {t_start:g}-{t_end:g} s", ends_before_filter=None)  # a new cut: its own ends count

    def tapered(self, seconds: float) -> "Record":
        """Bring both ends to rest over ``seconds`` [s] each with a half-cosine (Hann) taper: a
        window cut mid-motion then ends without a step of ground acceleration (docs/tier1.md,
        "Record processing"). ``0`` leaves the record as it is."""
        if not (math.isfinite(seconds) and 0 <= 2 * seconds <= self.duration):
            raise InputError("taper_s", seconds, f"in [0, {0.5 * self.duration:g}] s (half the record's {self.duration:g} s: a taper at each end)",
                             source=self.source or None)  # fmt: skip
        k = int(round(seconds / self.dt))
        if k == 0:
            return self
        ramp = 0.5 * (1.0 - np.cos(np.pi * np.arange(k) / k))  # 0 at the end sample, rising to 1
        w = np.ones(self.n)
        w[:k], w[self.n - k :] = ramp, ramp[::-1]
        return self._new(self.acc * w, f"cosine taper {seconds:g} s at each end")

    def padded(self, seconds: float) -> "Record":
        """Append ``seconds`` of zero acceleration (free vibration after the shaking); at most
        ``MAX_PADDED_SAMPLES`` samples in all (a longer tail is refused before it is allocated)."""
        k = seconds / self.dt
        if not (math.isfinite(k) and k >= 0 and self.n + k <= MAX_PADDED_SAMPLES):
            most = max(0.0, (MAX_PADDED_SAMPLES - self.n) * self.dt)
            raise InputError("tail_s", seconds, f"in [0, {most:.6g}] s at this record's time step ({self.dt:g} s: at most {MAX_PADDED_SAMPLES:,} samples in all)")
        k = int(math.ceil(k))
        return self._new(np.concatenate([self.acc, np.zeros(k)]), f"padded {seconds:g} s")

    def projected(self, other: "Record", azimuth_deg: float, self_azimuth_deg: float | None = None) -> "Record":
        """Component along azimuth ``azimuth_deg`` [deg clockwise from north] of two horizontals.

        ``self`` and ``other`` are orthogonal horizontal components; by default
        ``self`` is NS (azimuth 0) and ``other`` EW (azimuth 90). Records are
        truncated to the shorter length; time steps must match.
        """
        if not math.isclose(self.dt, other.dt, rel_tol=1e-9):
            raise InputError("components.dt", (self.dt, other.dt), "equal time steps (resample first)")
        a0 = 0.0 if self_azimuth_deg is None else float(self_azimuth_deg)
        n = min(self.n, other.n)
        th = math.radians(azimuth_deg - a0)
        acc = math.cos(th) * self.acc[:n] + math.sin(th) * other.acc[:n]
        return replace(
            self,
            acc=acc,
            component=f"az{azimuth_deg:g}",
            history=self.history + (f"projected onto azimuth {azimuth_deg:g} deg from {self.component}/{other.component}",),
        )

    def describe(self) -> dict:
        return {
            "source": self.source,
            "component": self.component,
            "dt_s": self.dt,
            "samples": self.n,
            "duration_s": self.duration,
            "pga_m_s2": self.pga,
            "scale_factor": self.scale_factor,
            "highpass_hz": self.highpass_hz,
            "history": list(self.history),
        }
