r"""The site's spectral demand for Tier 1: pseudo-spectral acceleration at any period.

Tier 1 needs one thing from the ground motion: the **pseudo-spectral acceleration**
``PSa(T) = omega^2 Sd(T)`` [m/s^2] at the sloshing periods, at the sloshing damping ratio.
(The wave height of mode ``n`` is ``|F_n| Sd omega_n^2 / g = |F_n| PSa / g``.) ``PSa`` is what
design codes tabulate and what a record's spectrum gives through ``Sd``; it is *not* the peak
absolute acceleration ``Sa`` of the oscillator, which differs from it at long periods (by
tens of percent past 100 s: ``reservoir-slosh spectrum`` prints both).

A :class:`SpectralDemand` comes either from a design spectrum (:func:`from_design`, with its
long-period rule) or from a record (:func:`from_record`: the exact Nigam-Jennings response at
the requested periods; :func:`from_record_gridded`: a log-log interpolation of a 240-period
grid, for screening thousands of ponds against one record).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .design import DesignSpectrum
from .record import Record
from .spectra import response_spectrum

#: screening grid of a record's spectrum [s] (log-log interpolation between its points)
SCREEN_GRID_S = np.geomspace(0.05, 500.0, 240)


@dataclass(frozen=True)
class SpectralDemand:
    """``PSa(T)`` [m/s^2] at ``damping`` from a design spectrum or a record.

    ``peak_band_s``: the period band of the spectrum's peak (a design spectrum's plateau; for a
    record the band around the PSa peak where ``PSa >= peak / sqrt(2)``); ``t_max_s``: the last
    period where the spectrum is defined (beyond it the long-period rule holds; ``inf`` for a
    record); ``record``: the processed record (``None`` for a design spectrum);
    ``peak_period_s``: the period of the PSa peak of a record (``None`` for a design spectrum);
    ``design``: the design spectrum itself (its damping correction and long-period rule);
    ``curve``: a record's spectrum as computed on its period grid, ``(periods [s], PSa [m/s^2])``
    (for drawing it without computing it again; the values at a mode's period come from :meth:`psa`).
    """

    name: str
    damping: float
    peak_band_s: tuple[float, float]
    t_max_s: float
    description: dict
    record: Record | None = None
    peak_period_s: float | None = None
    _psa: Callable = field(default=None, repr=False)
    design: DesignSpectrum | None = field(default=None, repr=False)  # the design spectrum (None for a record)
    curve: tuple | None = field(default=None, repr=False)  # a record's (periods, PSa) on its grid

    @property
    def kind(self) -> str:
        return "record" if self.record is not None else "spectrum"

    def psa(self, periods) -> tuple[np.ndarray, np.ndarray]:
        """``(PSa [m/s^2], extrapolated)`` at ``periods`` [s]; ``extrapolated`` marks periods
        past ``t_max_s`` (the long-period rule of a design spectrum)."""
        return self._psa(np.atleast_1d(np.asarray(periods, float)))


def from_design(spectrum: DesignSpectrum, damping: float) -> SpectralDemand:
    """Demand of a design spectrum at ``damping`` (the code's own damping correction)."""

    def psa(T):
        v = spectrum.sa(T, damping)
        return v.sa_m_s2, v.extrapolated

    return SpectralDemand(spectrum.name, damping, tuple(spectrum.plateau_s), spectrum.t_max, spectrum.describe(), None, None, psa, spectrum)


def from_record(record: Record, damping: float) -> SpectralDemand:
    """Demand of a record: the exact response spectrum at each requested period."""
    grid = response_spectrum(record, None, damping)

    def psa(T):
        return response_spectrum(record, T, damping).psa_m_s2, np.zeros(T.shape, bool)

    i = int(np.argmax(grid.psa_m_s2))
    return SpectralDemand(_record_name(record), damping, grid.peak_band(), math.inf, record.describe(), record, float(grid.period_s[i]), psa,
                          curve=(grid.period_s, grid.psa_m_s2))  # fmt: skip


def from_record_gridded(record: Record, damping: float) -> SpectralDemand:
    """Demand of a record interpolated log-log on :data:`SCREEN_GRID_S` (error below 0.5 % between
    grid points for smooth spectra), computed once: for screening many ponds."""
    rs = response_spectrum(record, SCREEN_GRID_S, damping)
    lT, lS = np.log(SCREEN_GRID_S), np.log(np.maximum(rs.psa_m_s2, 1e-300))

    def psa(T):
        return np.exp(np.interp(np.log(T), lT, lS)), np.zeros(T.shape, bool)

    i = int(np.argmax(rs.psa_m_s2))
    return SpectralDemand(_record_name(record), damping, rs.peak_band(), math.inf, record.describe(), record, float(SCREEN_GRID_S[i]), psa)


def _record_name(record: Record) -> str:
    from pathlib import Path

    return f"record {Path(record.source).name or record.source}" + (f" ({record.component})" if record.component not in ("", "unknown") else "")
