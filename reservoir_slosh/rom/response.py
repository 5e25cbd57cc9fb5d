r"""Tier 1 linear response: spectral wave heights, modal time histories, checks.

Wave height at a shoreline (docs/theory.md §4): mode ``n`` gives the peak
elevation ``|F_n(x_s)| Sa(T_n, zeta) / g``; modes combine by SRSS (default) or
ABS. The linear modal time history integrates each mode as an SDOF driven by
``a_g(t)`` with the exact piecewise-linear recursion
(:func:`reservoir_slosh.motion.spectra.sdof_response`):
``eta(x_s, t) = sum_n F_n(x_s) (omega_n^2 / g) u_n(t)``.

Nonlinearity indicators (Tier 1 is linear; these say when it stops being safe):

* wave steepness relative to depth ``H / h`` (``H`` the larger shoreline height):
  above 0.1 the trough-crest asymmetry and the shoreline run-up of a sloping bank
  grow beyond linear theory (Faltinsen & Timokha 2009, *Sloshing*, ch. 8, use
  amplitude/depth of order 0.1 as the limit of the linear and weakly nonlinear
  regimes for finite depth);
* Ursell number ``U = H lambda^2 / h^3`` with ``lambda = 2 W`` (first-mode
  wavelength): above about 26 (``32 pi^2 / 12``, the order of magnitude where
  cnoidal effects matter) shallow-water nonlinearity is significant;
* resonance: a mode within +/- 20 % of the spectrum's peak band, where a long,
  narrow-band record builds the wave up over many cycles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..motion.spectra import sdof_response
from ..units import G
from .modes import ModalResult

COMBINATIONS = ("srss", "abs")  #: modal combination rules (config ``analysis.combination``)
URSELL_LIMIT = 26.0
STEEPNESS_LIMIT = 0.1


def combine(values, method: str = "srss"):
    """Combine modal peaks by SRSS or ABS: ``(n_modes,)`` magnitudes give a float, ``(n_modes,
    n_ponds)`` an array (a screen combines many ponds at once, with the same rule)."""
    v = np.abs(np.asarray(values, float))
    if method == "srss":
        out = np.sqrt(np.sum(v * v, axis=0))
    elif method == "abs":
        out = np.sum(v, axis=0)
    else:
        raise InputError("analysis.combination", method, " or ".join(COMBINATIONS))
    return float(out) if np.ndim(out) == 0 else out


@dataclass(frozen=True)
class ShorelineHeights:
    """Peak linear wave heights [m] at each shoreline, with the modal contributions."""

    left_m: float
    right_m: float
    modal_left_m: tuple[float, ...]
    modal_right_m: tuple[float, ...]

    @property
    def max_m(self) -> float:
        return max(self.left_m, self.right_m)


def modal_heights(F_m, sa_m_s2, g: float = G):
    """Peak modal elevations ``|F_n| Sa(T_n) / g`` [m] at a shoreline (arrays: modes first)."""
    return np.abs(np.asarray(F_m, float)) * np.asarray(sa_m_s2, float) / g


def spectral_wave_heights(modes: ModalResult, sa_m_s2, combination: str = "srss", g: float = G) -> ShorelineHeights:
    """Peak shoreline heights from spectral accelerations ``sa_m_s2[n]`` at each mode's period."""
    hl = modal_heights([m.wave_height_factor_left_m for m in modes.modes], sa_m_s2, g)
    hr = modal_heights([m.wave_height_factor_right_m for m in modes.modes], sa_m_s2, g)
    return ShorelineHeights(combine(hl, combination), combine(hr, combination), tuple(hl), tuple(hr))


@dataclass(frozen=True)
class ModalTimeHistory:
    """Linear shoreline elevation time histories [m] (sum of modes) and per-mode terms."""

    time_s: np.ndarray
    eta_left_m: np.ndarray
    eta_right_m: np.ndarray
    modal_left_m: np.ndarray  # (n_modes, n_t)
    modal_right_m: np.ndarray

    def rise_m(self) -> float:
        """The highest rise above still water at either shoreline [m]: what a run-up is compared with."""
        return float(max(self.eta_left_m.max(), self.eta_right_m.max()))

    def peaks(self) -> dict:
        return {
            "left_m": float(np.abs(self.eta_left_m).max()),
            "right_m": float(np.abs(self.eta_right_m).max()),
            "modal_left_m": np.abs(self.modal_left_m).max(axis=1).tolist(),
            "modal_right_m": np.abs(self.modal_right_m).max(axis=1).tolist(),
        }


def modal_time_history(modes: ModalResult, acc: np.ndarray, dt: float, damping: float = 0.005, g: float = G) -> ModalTimeHistory:
    """Linear modal time history of shoreline elevation under ground acceleration ``acc`` [m/s^2].

    ``acc`` should already include any zero tail for the free vibration after
    the shaking (``Record.padded``).
    """
    n_t = len(acc)
    t = np.arange(n_t) * dt
    L = np.zeros((len(modes.modes), n_t))
    R = np.zeros_like(L)
    for k, (m, q) in enumerate(zip(modes.modes, _modal_coordinates(modes, acc, dt, damping, g))):
        L[k] = m.wave_height_factor_left_m * q
        R[k] = m.wave_height_factor_right_m * q
    return ModalTimeHistory(t, L.sum(axis=0), R.sum(axis=0), L, R)


def _modal_coordinates(modes: ModalResult, acc: np.ndarray, dt: float, damping: float, g: float) -> list[np.ndarray]:
    """Per mode, ``(omega_n^2 / g) u_n(t)``: the elevation per unit wave-height factor (zeros for a
    mode the horizontal motion does not excite)."""
    out = []
    for m in modes.modes:
        if m.wave_height_factor_left_m == 0 and m.wave_height_factor_right_m == 0:
            out.append(np.zeros(len(acc)))
            continue
        u, _ = sdof_response(acc, dt, m.omega_rad_s, damping)
        out.append((m.omega_rad_s**2 / g) * u)
    return out


def modal_elevation(modes: ModalResult, acc: np.ndarray, dt: float, x_m, damping: float = 0.005, g: float = G) -> np.ndarray:
    """Linear free-surface elevation [m], ``(n_t, len(x_m))``, at abscissae ``x_m`` of the free
    surface under ground acceleration ``acc`` [m/s^2] (the modal sum of :func:`modal_time_history`
    with each mode's shape in place of its shoreline value; the modes need their shapes)."""
    x_m = np.atleast_1d(np.asarray(x_m, float))
    eta = np.zeros((len(acc), x_m.size))
    for m, q in zip(modes.modes, _modal_coordinates(modes, acc, dt, damping, g)):
        if m.surface_x_m is None:
            raise InputError("modes", m.number, "modes with their surface shapes (natural_modes(..., 'exact'))")
        # F at a shoreline is the elevation there per unit q; the shape carries it along the surface
        left = m.surface_shape[0] != 0
        scale = m.wave_height_factor_left_m / m.surface_shape[0] if left else m.wave_height_factor_right_m / m.surface_shape[-1]
        eta += np.outer(q, scale * np.interp(x_m, m.surface_x_m, m.surface_shape))
    return eta


@dataclass(frozen=True)
class Nonlinearity:
    """Nonlinearity indicators (see module docstring): ``H / h`` and the Ursell number
    ``H (2 W)^2 / h^3``; scalars or arrays (a screen evaluates many ponds at once)."""

    height_over_depth: float | np.ndarray
    ursell: float | np.ndarray

    @property
    def steep(self):
        """``H / h`` above :data:`STEEPNESS_LIMIT`."""
        return self.height_over_depth > STEEPNESS_LIMIT

    @property
    def shallow_nonlinear(self):
        """Ursell number above :data:`URSELL_LIMIT`."""
        return self.ursell > URSELL_LIMIT

    @property
    def any(self):
        return self.steep | self.shallow_nonlinear

    def to_json(self) -> dict:
        return {
            "height_over_depth": float(self.height_over_depth),
            "height_over_depth_limit": STEEPNESS_LIMIT,
            "ursell": float(self.ursell),
            "ursell_limit": URSELL_LIMIT,
            "steep": bool(self.steep),
            "shallow_nonlinear": bool(self.shallow_nonlinear),
        }


def nonlinearity(height_m, depth_m, surface_width_m) -> Nonlinearity:
    """Nonlinearity indicators of a linear wave height ``H`` [m] in a section of depth ``h`` [m]
    and surface width ``W`` [m] (see module docstring); works on arrays."""
    return Nonlinearity(height_m / depth_m, height_m * (2.0 * surface_width_m) ** 2 / depth_m**3)


def verdicts(utilisation, marginal: float = 0.8) -> np.ndarray:
    """Vectorised verdict: ``PASS`` below ``marginal``, ``MARGINAL`` up to 1, ``EXCEEDS`` above 1
    (an infinite utilisation, a wave against zero freeboard, exceeds), ``UNKNOWN`` for NaN."""
    u = np.asarray(utilisation, dtype=float)
    return np.where(
        np.isnan(u), "UNKNOWN", np.where(u > 1.0, "EXCEEDS", np.where(u >= marginal, "MARGINAL", "PASS"))
    )


def verdict(utilisation: float, marginal: float = 0.8) -> str:
    """The verdict of one utilisation (see :func:`verdicts`)."""
    return str(verdicts(utilisation, marginal))


def utilisation(height_left_m: float, height_right_m: float, freeboard_left_m: float, freeboard_right_m: float):
    """Wave height over freeboard at each shoreline and the governing (larger) one;
    ``inf`` where the freeboard is zero. Works on scalars and arrays."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ul = np.where(np.asarray(freeboard_left_m) > 0, np.asarray(height_left_m) / freeboard_left_m, np.inf)
        ur = np.where(np.asarray(freeboard_right_m) > 0, np.asarray(height_right_m) / freeboard_right_m, np.inf)
    if ul.ndim == 0:
        return float(ul), float(ur), float(max(ul, ur))
    return ul, ur, np.maximum(ul, ur)
