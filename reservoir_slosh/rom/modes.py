r"""Natural sloshing modes of a cross-section: one entry point, three methods.

``natural_modes(section, method, n_modes)`` with ``method`` one of

* ``"exact"`` -- linear potential theory solved by finite elements
  (:mod:`reservoir_slosh.rom.fem`), any section;
* ``"table"`` -- the shipped dimensionless table of exact results for
  symmetric trapezoids (:mod:`reservoir_slosh.rom.table`), instant;
* ``"equivalent"`` -- the equivalent rectangular tank of Ono, Ogata &
  Scawthorn (2008) (:mod:`reservoir_slosh.rom.equivalent`).

Modal response to horizontal ground acceleration (derivation in
``docs/theory.md``): with free-surface mode shapes ``psi_n(x)``, the surface
elevation is ``eta = sum_n q_n(t) psi_n(x)`` and each modal coordinate obeys

.. math:: \ddot q_n + 2\zeta\omega_n\dot q_n + \omega_n^2 q_n = -\frac{\omega_n^2}{g}\Gamma_n a_g(t),
          \qquad \Gamma_n = \frac{\int_S x\,\psi_n\,dx}{\int_S \psi_n^2\,dx},

so the peak shoreline elevation of mode ``n`` is ``|Gamma_n psi_n(x_s)| Sa(T_n)/g``.
``F_n(x_s) = Gamma_n psi_n(x_s)`` [m] is the *wave-height factor*; for a rectangle
of width ``L`` it is ``4 L / pi^2`` for mode 1.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..geometry import Section
from ..limits import CostError
from ..units import G
from . import equivalent, table
from .types import ModalResult, Mode

__all__ = ["FORMULA_SEVERE_PCT", "FORMULA_WARNING_PCT", "MAX_MODES", "METHODS", "ModalResult", "Mode", "formula_warnings", "natural_modes"]

METHODS = ("exact", "table", "equivalent")
MAX_MODES = 20  # the most modes a section is solved for (config.fields.MAX_MODES, below it in the layers, says the same)
#: the equivalent-tank formula is flagged when its omega differs from exact by more than this [%]
FORMULA_WARNING_PCT = 2.0
FORMULA_SEVERE_PCT = 5.0  # beyond this the formula is outside its trustworthy region (docs/validation.md map)


def natural_modes(section: Section, method: str = "exact", n_modes: int = 3, g: float = G, **options) -> ModalResult:
    """First ``n_modes`` sloshing modes of ``section`` by ``method`` (see module docstring).

    ``options`` go to the method (``resolution`` and ``limits``, a :class:`~reservoir_slosh.limits.Limits`,
    for ``exact``; for ``equivalent``,
    ``reference=`` an exact :class:`ModalResult` to measure the formula against).
    """
    if method not in METHODS:
        raise InputError("method", method, "one of " + ", ".join(METHODS))
    n_modes = int(n_modes)
    if not (1 <= n_modes <= MAX_MODES):
        raise InputError("modes", n_modes, f"an integer in [1, {MAX_MODES}]")
    Lp, h = section.equivalent_tank()
    n = np.arange(1, n_modes + 1)
    w_eq = tuple(float(w) for w in equivalent.omega(Lp, h, n, g))
    info: dict = {}
    if method == "equivalent":
        F = equivalent.wave_height_factor(Lp, n)
        modes = tuple(
            Mode(
                int(k),
                w_eq[k - 1],
                "antisymmetric" if k % 2 else "symmetric",
                float(F[k - 1]) if k % 2 else 0.0,
                float(-F[k - 1]) if k % 2 else 0.0,
                float(F[k - 1]) if k % 2 else 0.0,
            )
            for k in n
        )
        ref = options.pop("reference", None)
        if ref is not None:  # an exact result the caller already has
            info["reference"] = ref.method
            ref = ref.modes
        else:
            try:  # the instant exact reference where it applies
                ref, _ = table.modes(section, min(n_modes, table.N_MODES), g)
                info["reference"] = "table"
            except InputError:
                try:
                    ref, _ = _exact_modes(section, n_modes, g, **options)
                    info["reference"] = "exact"
                except CostError as e:  # the formula stands alone; its error is unknown
                    ref, info["reference"] = (), f"none ({e})"
        err = tuple(100.0 * (w_eq[m.number - 1] / m.omega_rad_s - 1.0) for m in ref)
        err = err + (float("nan"),) * (n_modes - len(err))
        return ModalResult(method, section, modes, w_eq, err, formula_warnings(err) if ref else (), info)
    if method == "exact":
        modes, info = _exact_modes(section, n_modes, g, **options)
    else:
        modes, info = table.modes(section, n_modes, g)
    err = tuple(100.0 * (we / m.omega_rad_s - 1.0) for we, m in zip(w_eq, modes))
    return ModalResult(method, section, modes, w_eq, err, formula_warnings(err), info)


def formula_warnings(err: tuple[float, ...]) -> tuple[str, ...]:
    """The warning for the equivalent-tank formula's error ``err[0]`` in omega_1 [%] (none within its trusted range)."""
    if abs(err[0]) > FORMULA_SEVERE_PCT:
        return (
            f"equivalent-tank formula (Ono et al. 2008) is off by {err[0]:+.1f} % in omega_1 for this section "
            f"(> {FORMULA_SEVERE_PCT:g} %: outside the region where the formula can be trusted, see the map in docs/validation.md); use the exact modes",
        )
    if abs(err[0]) > FORMULA_WARNING_PCT:
        return (
            f"equivalent-tank formula (Ono et al. 2008) is off by {err[0]:+.1f} % in omega_1 for this section "
            f"(> {FORMULA_WARNING_PCT:g} %); use the exact modes",
        )
    return ()


def _exact_modes(section: Section, n_modes: int, g: float, resolution: int | None = None, limits=None):
    from .fem import DEFAULT_RESOLUTION, solve_surface_modes  # scipy.sparse and Triangle: only the exact method loads them

    r = DEFAULT_RESOLUTION if resolution is None else int(resolution)
    sm = solve_surface_modes(section, n_modes, r, limits)
    x = sm.x
    M = sm.weights
    symmetric_section = section.is_symmetric
    xc = 0.5 * (section.x_left + section.x_right)
    modes = []
    for k in range(len(sm.lam)):
        psi = sm.shape[k]
        gamma = float(psi @ M @ x) / float(psi @ M @ psi)
        sym = "none"
        if symmetric_section:
            mirrored = np.interp(2 * xc - x, x, psi)
            sym = "antisymmetric" if np.abs(psi + mirrored).max() < np.abs(psi - mirrored).max() else "symmetric"
            if sym == "symmetric":
                gamma = 0.0  # exactly zero by symmetry; removes round-off
        modes.append(
            Mode(
                k + 1,
                float(math.sqrt(g * sm.lam[k])),
                sym,
                gamma,
                gamma * float(psi[0]),
                gamma * float(psi[-1]),
                x.copy(),
                psi.copy(),
            )
        )
    info = {"resolution": r, "elements": sm.n_elements, "nodes": sm.n_nodes}
    if sm.n_nodes == sm.x.size:  # every node on the surface: the 1D long-wave model (rom.longwave)
        info["model"] = "long-wave limit (surface width > 2000 depths; error (k h)^2 / 6 in omega)"
    if sm.bed_points_meshed < sm.bed_points:
        info.update(bed_points=sm.bed_points, bed_points_meshed=sm.bed_points_meshed, bed_tolerance_m=sm.bed_deviation_m)
    return tuple(modes), info
