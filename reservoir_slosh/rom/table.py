r"""The ``table`` method: instant exact modes of symmetric trapezoids.

A symmetric trapezoid is fixed, up to scale, by ``theta`` and ``L / h``. For
modes ``n = 1..3`` the table stores, on a grid of

* ``theta`` in [0, 80] deg (step ``THETA_STEP``), and
* ``t = sqrt(q)``, ``q = h / (h + L)`` in [``Q_MIN``, 1] (``q = 1`` is the V shape;
  ``Q_MIN`` corresponds to ``L / h = 1000``),

the ratio ``R_n = omega_n / omega'_n`` of the exact frequency to the equivalent
tank's (Ono et al. 2008), and the shoreline wave-height factor divided by the
surface width, ``F_n / W``. Both are smooth; ``R_n = 1`` and ``F_n / W = 4 / (n pi)^2``
(odd ``n``) at ``theta = 0``, the rectangle, exactly. Lookups interpolate with
bicubic splines (scipy ``RectBivariateSpline``); the interpolation error is
below 0.2 % in omega everywhere in the range (``tests/test_table.py``).

The table is generated from the ``exact`` solver by ``reservoir-slosh
build-table`` and shipped as ``reservoir_slosh/data/trapezoid_table.npz``.
Outside the range (``theta > 80`` deg or ``L / h > 1000``) the lookup raises
:class:`~reservoir_slosh.errors.InputError`; :func:`modes` then falls back to
the exact solver.
"""

from __future__ import annotations

import functools
import math
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..geometry import Section, trapezoid_surface_width
from ..units import G
from . import equivalent
from .types import Mode

THETA_MAX = 80.0
THETA_STEP = 2.5
L_OVER_H_MAX = 1000.0
Q_MIN = 1.0 / (1.0 + L_OVER_H_MAX)
N_T = 41
N_MODES = 3
TABLE_FILE = "trapezoid_table.npz"
#: the memory [GB] of a table worker process before its solve (the package's FE solver, numpy and scipy imported: its
#: resident set, 2026-12-25); ``check_build`` adds the costliest solve's estimate
WORKER_BASE_GB = 0.06
#: FE resolution used to build the table (finer than the exact method's default)
BUILD_RESOLUTION = 8


def grid() -> tuple[np.ndarray, np.ndarray]:
    """Table nodes: ``theta`` [deg] and ``t = sqrt(h / (h + L))``."""
    theta = np.arange(0.0, THETA_MAX + 1e-9, THETA_STEP)
    t = np.linspace(math.sqrt(Q_MIN), 1.0, N_T)
    return theta, t


def _quiet_worker() -> None:
    """A table worker's first act: Ctrl-C or SIGTERM ends it at once and without a traceback (the
    process that started it reports the interrupt, and the table is written whole or not at all)."""
    import os
    import signal

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: os._exit(130))


def _node_values(args):
    theta, t, resolution = args
    from .fem import solve_surface_modes  # only building the table needs the FE solver

    n = np.arange(1, N_MODES + 1)
    if theta == 0.0:  # the rectangle, exactly
        F = np.where(n % 2 == 1, 4.0 / (n * np.pi) ** 2, 0.0)
        return np.ones(N_MODES), F
    h = 1.0
    q = t * t
    L = h * (1.0 / q - 1.0)
    sec = Section.trapezoid(max(L, 0.0), h, theta)
    sm = solve_surface_modes(sec, N_MODES, resolution)
    W = sec.surface_width
    w = np.sqrt(G * sm.lam)
    R = w / equivalent.omega(W, h, n, G)
    F = np.empty(N_MODES)
    for k in range(N_MODES):
        psi = sm.shape[k]
        gamma = float(psi @ sm.weights @ sm.x) / float(psi @ sm.weights @ psi)
        F[k] = abs(gamma * psi[-1]) / W if k % 2 == 0 else 0.0
    return R, F


#: the arrays of a table file (what :func:`build` writes and the lookups read)
TABLE_KEYS = ("theta_deg", "t", "R", "F_over_W")


def check_build(path: str | Path, resolution: int, workers: int, limits=None) -> Path:
    """Everything :func:`build` needs, checked before any solve (:class:`InputError` naming the
    option): ``workers >= 1``; the FE resolution as the exact solver takes it, each node's solve
    within ``limits`` (the costliest node estimated, as each solve will be); ``path`` an ``.npz``
    file in a folder that exists and is writable, and, where it exists, a table (this tool's
    file: anything else is not overwritten)."""
    from ..limits import Limits, enforce, machine_memory_gb, most_processes
    from ..runfolder import output_file
    from .fem import estimate_cost

    if not isinstance(workers, int) or workers < 1:
        raise InputError("--workers", workers, "a whole number of processes >= 1")
    if not isinstance(resolution, int) or resolution < 2:
        raise InputError("--resolution", resolution, "an integer >= 2 (the exact solver's)")
    theta, t = grid()
    costliest = max((Section.trapezoid(max(1.0 / (b * b) - 1.0, 0.0), 1.0, float(a)) for a in theta[1:] for b in t),
                    key=lambda sec: estimate_cost(sec, N_MODES, resolution).time_s)  # fmt: skip
    est = estimate_cost(costliest, N_MODES, resolution)
    enforce(est, Limits() if limits is None else limits, "tier1")
    per = WORKER_BASE_GB + float(est.memory_gb)
    most = most_processes(per)
    if workers > 1 and most is not None and workers > most:
        raise InputError("--workers", workers, f"at most {most} on this machine: each worker process holds about {per:.2g} GB (its exact solve "
                         f"included; the machine has {machine_memory_gb():.3g} GB)")  # fmt: skip
    p = output_file(path, "--out", ("npz",))
    if p.exists():
        try:
            with np.load(p, allow_pickle=False) as d:
                ok = all(k in d.files for k in TABLE_KEYS)
        except Exception:  # noqa: BLE001 - any file that numpy cannot read as an archive is not a table
            ok = False
        if not ok:
            raise InputError("--out", str(p), "a new file or a table this tool wrote (the file there holds something else: not overwritten)")
    return p


def build(path: str | Path, resolution: int = BUILD_RESOLUTION, workers: int = 0, progress=None) -> Path:
    """Compute the table with the exact solver and save it as ``.npz`` at ``path``: checked first
    (:func:`check_build`), then :func:`build_checked`."""
    return build_checked(check_build(path, resolution, max(1, workers)), resolution, workers, progress)


def build_checked(path: Path, resolution: int, workers: int = 0, progress=None) -> Path:
    """:func:`build` for a ``path`` and options that :func:`check_build` has passed (the CLI checks
    them before its progress display): the solves, then the file, written atomically (a Ctrl-C
    leaves the file there as it was)."""
    from ..runfolder import atomic_writer

    theta, t = grid()
    jobs = [(float(a), float(b), resolution) for a in theta for b in t]
    if workers and workers > 1:
        from concurrent.futures import ProcessPoolExecutor
        from concurrent.futures.process import BrokenProcessPool

        from ..errors import SolverError

        out = []
        try:
            with ProcessPoolExecutor(min(workers, len(jobs)), initializer=_quiet_worker) as ex:
                for k, r in enumerate(ex.map(_node_values, jobs, chunksize=8)):
                    out.append(r)
                    if progress:
                        progress(k + 1, len(jobs))
        except BrokenProcessPool:
            raise SolverError("a worker building the table ended abruptly (killed, or out of memory?); nothing was written") from None
    else:
        out = []
        for k, j in enumerate(jobs):
            out.append(_node_values(j))
            if progress:
                progress(k + 1, len(jobs))
    R = np.array([o[0] for o in out]).reshape(len(theta), len(t), N_MODES)
    F = np.array([o[1] for o in out]).reshape(len(theta), len(t), N_MODES)
    with atomic_writer(path, binary=True) as f:
        np.savez_compressed(f, theta_deg=theta, t=t, R=R, F_over_W=F, resolution=resolution, g=G)
    return path


@functools.lru_cache(maxsize=1)
def _splines():
    from scipy.interpolate import RectBivariateSpline

    with resources.files("reservoir_slosh.data").joinpath(TABLE_FILE).open("rb") as f:
        d = np.load(f)
        theta, t, R, F = d["theta_deg"], d["t"], d["R"], d["F_over_W"]
    sR = [RectBivariateSpline(theta, t, R[:, :, k], kx=3, ky=3, s=0) for k in range(N_MODES)]
    sF = [RectBivariateSpline(theta, t, F[:, :, k], kx=3, ky=3, s=0) for k in range(N_MODES)]
    return sR, sF


def lookup(bottom_width, depth, theta_deg, n: int = 1, g: float = G):
    """Vectorised exact ``omega_n`` [rad/s] and wave-height factor ``F_n`` [m].

    Parameters are arrays (broadcast) of ``L`` [m], ``h`` [m], theta [deg from
    vertical]; ``n`` in 1..3. Raises :class:`InputError` outside the table range.
    """
    if not (1 <= n <= N_MODES):
        raise InputError("modes", n, f"1..{N_MODES} for the table method")
    L, h, th = np.broadcast_arrays(
        np.asarray(bottom_width, float), np.asarray(depth, float), np.asarray(theta_deg, float)
    )
    q = h / (h + L)
    if np.any(th < 0) or np.any(th > THETA_MAX):
        bad = th[(th < 0) | (th > THETA_MAX)].flat[0]
        raise InputError("slope", float(bad), f"in [0, {THETA_MAX:g}] degrees for the table method (use exact)")
    if np.any(q < Q_MIN * (1 - 1e-12)):
        bad = (L / h)[q < Q_MIN].flat[0]
        raise InputError("bottom_width / depth", float(bad), f"<= {L_OVER_H_MAX:g} for the table method (use exact)")
    if np.any(~(h > 0)) or np.any(L < 0) or np.any((L == 0) & (th == 0)):
        raise InputError("section", "zero-width or non-positive depth", "L >= 0, h > 0 and L > 0 when theta = 0")
    t = np.sqrt(q)
    sR, sF = _splines()
    W = trapezoid_surface_width(L, h, th)
    R = sR[n - 1].ev(th.ravel(), t.ravel()).reshape(th.shape)
    F = sF[n - 1].ev(th.ravel(), t.ravel()).reshape(th.shape) * W
    return R * equivalent.omega(W, h, n, g), F


def modes(section: Section, n_modes: int, g: float = G):
    """Modes of a symmetric trapezoid from the table (see module docstring)."""
    if section.kind != "trapezoid" or not section.is_symmetric:
        raise InputError("method", "table", "used only for symmetric trapezoids (use exact for this section)")
    if n_modes > N_MODES:
        raise InputError("modes", n_modes, f"<= {N_MODES} for the table method (use exact for more)")
    out = []
    for n in range(1, n_modes + 1):
        w, F = lookup(section.bottom_width, section.depth, section.theta_left_deg, n, g)
        w, F = float(w), float(F)
        anti = n % 2 == 1
        gamma = F if anti else 0.0
        out.append(Mode(n, w, "antisymmetric" if anti else "symmetric", gamma, -F if anti else F, F if anti else 0.0))
    return tuple(out), {"table": TABLE_FILE}
