r"""Numba kernels of the shallow-water section model (``docs/swe.md``).

The 1D nonlinear shallow-water equations across the section, in the tank frame::

    h_t + (h u)_x = 0
    (h u)_t + (h u^2 + g' h^2 / 2)_x = -g' h z_x - a(t) h

with ``g' = g + a_v(t)`` (the vertical ground acceleration as a change of gravity) and ``a(t)``
the horizontal ground acceleration (the body force ``-a`` of the tank frame, as the SPH engine's
``b = (-a_g, -g - a_v)``).

Scheme: finite volumes on cells of width ``dx``; MUSCL reconstruction of the free surface
``eta = h + z``, the depth ``h`` and the velocity ``u`` with the minmod limiter, the bed at the
faces taken as ``eta - h`` so that a lake at rest reconstructs exactly; the hydrostatic
reconstruction of Audusse et al. (2004, SIAM J. Sci. Comput. 25) at each face (``z* = max``,
``h* = max(0, eta - z*)``) with the HLL flux, which keeps ``h >= 0`` and still water still (to
round-off) at wet/dry shorelines; the cell's own bed slope source from its reconstructed faces
(Audusse's second-order term); SSP Runge-Kutta 2 (Heun) in time with the time step from the
CFL number over the fastest wave ``|u| + sqrt(g' h)``. Velocities are ``hu / h`` above
``h_dry`` and zero below. The two ends are walls (reflecting) or free outfalls (water leaves,
none enters); the mass flux through two chosen faces (the crest edges) is integrated with the
same weights as the update, so the volume that left the basin balances its content to round-off.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

WALL = 0
OUTFALL = 1


class Params(NamedTuple):
    """Everything the kernels take besides the state (one struct, built by keyword)."""

    dx: float  # cell width [m]
    g: float  # gravity [m/s^2]
    cfl: float  # Courant number (<= 0.5 keeps h >= 0 with this scheme)
    h_dry: float  # below this depth [m] a cell's velocity is zero
    left: int  # WALL or OUTFALL
    right: int
    edge_left: int  # the face index (0..n) whose mass flux is the left overflow
    edge_right: int
    manning: float  # Manning's n [s/m^(1/3)] (0: frictionless)
    linear_drag: float  # c [1/s] of a linear drag -c q on the discharge (0: none; 2 zeta omega gives a mode of omega the damping ratio zeta)


@nb.njit(cache=True, inline="always")
def _minmod(a, b):
    if a * b <= 0.0:
        return 0.0
    return a if abs(a) < abs(b) else b


@nb.njit(cache=True, inline="always")
def _interp(tab, dt_tab, t):
    s = t / dt_tab
    k = int(math.floor(s))
    if k < 0:
        return tab[0] if tab.size else 0.0
    if k >= tab.size - 1:
        return tab[tab.size - 1] if tab.size else 0.0
    f = s - k
    return tab[k] * (1.0 - f) + tab[k + 1] * f


@nb.njit(cache=True, inline="always")
def _hll(hl, ul, hr, ur, g):
    """HLL flux (mass, momentum) between two states (depths >= 0)."""
    cl = math.sqrt(g * hl)
    cr = math.sqrt(g * hr)
    sl = min(ul - cl, ur - cr)
    sr = max(ul + cl, ur + cr)
    fl0 = hl * ul
    fl1 = hl * ul * ul + 0.5 * g * hl * hl
    fr0 = hr * ur
    fr1 = hr * ur * ur + 0.5 * g * hr * hr
    if sl >= 0.0:
        return fl0, fl1
    if sr <= 0.0:
        return fr0, fr1
    if sr - sl < 1e-300:
        return 0.0, 0.0
    inv = 1.0 / (sr - sl)
    return (sr * fl0 - sl * fr0 + sl * sr * (hr - hl)) * inv, (sr * fl1 - sl * fr1 + sl * sr * (hr * ur - hl * ul)) * inv


@nb.njit(cache=True)
def rates(h, q, z, prm, g, a_h, dh, dq, face_mass):
    """The right-hand side ``(dh, dq)`` of the semi-discrete equations for the state ``(h, q = hu)``
    over the bed ``z`` (cell centres), gravity ``g`` and horizontal acceleration ``a_h``; the
    mass flux through every face into ``face_mass`` (n + 1). Returns the fastest wave speed."""
    n = h.size
    dx = prm.dx
    # cell values and limited slopes of eta, h, u
    eta = np.empty(n)
    u = np.empty(n)
    for i in range(n):
        eta[i] = h[i] + z[i]
        u[i] = q[i] / h[i] if h[i] > prm.h_dry else 0.0
    se = np.zeros(n)
    sh = np.zeros(n)
    su = np.zeros(n)
    for i in range(1, n - 1):
        sh[i] = _minmod(h[i] - h[i - 1], h[i + 1] - h[i])
        se[i] = _minmod(eta[i] - eta[i - 1], eta[i + 1] - eta[i])
        if h[i - 1] > prm.h_dry and h[i] > prm.h_dry and h[i + 1] > prm.h_dry:
            su[i] = _minmod(u[i] - u[i - 1], u[i + 1] - u[i])
        # at a shoreline eta stays flat in the cell (first order there): still water reconstructs exactly
    # face states: left cell's east face (m) and right cell's west face (p)
    smax = 0.0
    for i in range(n):
        dh[i] = 0.0
        dq[i] = 0.0
    for f in range(n + 1):
        # the cell left of face f is f - 1, the cell right of it is f
        if f == 0:
            i = 0
            hr = h[i] - 0.5 * sh[i]
            er = eta[i] - 0.5 * se[i]
            ur = u[i] - 0.5 * su[i]
            zr = er - hr
            if prm.left == WALL:
                hl, ul, zl = hr, -ur, zr
            else:
                hl, ul, zl = hr, min(ur, 0.0), zr
        elif f == n:
            i = n - 1
            hl = h[i] + 0.5 * sh[i]
            el = eta[i] + 0.5 * se[i]
            ul = u[i] + 0.5 * su[i]
            zl = el - hl
            if prm.right == WALL:
                hr, ur, zr = hl, -ul, zl
            else:
                hr, ur, zr = hl, max(ul, 0.0), zl
        else:
            a = f - 1
            b = f
            hl = h[a] + 0.5 * sh[a]
            zl = eta[a] + 0.5 * se[a] - hl
            ul = u[a] + 0.5 * su[a]
            hr = h[b] - 0.5 * sh[b]
            zr = eta[b] - 0.5 * se[b] - hr
            ur = u[b] - 0.5 * su[b]
        if hl <= prm.h_dry:
            ul = 0.0
        if hr <= prm.h_dry:
            ur = 0.0
        zs = max(zl, zr)
        hls = max(0.0, hl + zl - zs)
        hrs = max(0.0, hr + zr - zs)
        f0, f1 = _hll(hls, ul, hrs, ur, g)
        face_mass[f] = f0
        c = max(abs(ul) + math.sqrt(g * hl), abs(ur) + math.sqrt(g * hr))
        if c > smax:
            smax = c
        # the hydrostatic reconstruction's pressure corrections, each side its own
        if f > 0:
            dh[f - 1] -= f0 / dx
            dq[f - 1] -= (f1 + 0.5 * g * (hl * hl - hls * hls)) / dx
        if f < n:
            dh[f] += f0 / dx
            dq[f] += (f1 + 0.5 * g * (hr * hr - hrs * hrs)) / dx
    # each cell's bed slope between its own faces (second order) and the body force
    for i in range(n):
        hw = h[i] - 0.5 * sh[i]
        he = h[i] + 0.5 * sh[i]
        zw = eta[i] - 0.5 * se[i] - hw
        ze = eta[i] + 0.5 * se[i] - he
        dq[i] -= g * 0.5 * (hw + he) * (ze - zw) / dx
        dq[i] -= a_h * h[i]
    return smax


@nb.njit(cache=True)
def advance(h, q, z, t, t_end, prm, ag_tab, av_tab, dt_tab, out_flux):
    """Advance ``(h, q)`` from ``t`` to ``t_end`` [s] (SSP-RK2 steps of the CFL time step, the last
    one shortened to land on ``t_end``). ``out_flux`` (2,) accumulates the volume [m^3/m] that
    crossed the two edge faces outward. Returns (t, steps)."""
    n = h.size
    dh = np.empty(n)
    dq = np.empty(n)
    dh1 = np.empty(n)
    dq1 = np.empty(n)
    fm = np.empty(n + 1)
    fm1 = np.empty(n + 1)
    h1 = np.empty(n)
    q1 = np.empty(n)
    steps = 0
    while t < t_end - 1e-12:
        g = prm.g + _interp(av_tab, dt_tab, t)
        a = _interp(ag_tab, dt_tab, t)
        smax = rates(h, q, z, prm, g, a, dh, dq, fm)
        dt = prm.cfl * prm.dx / max(smax, 1e-12)
        if t + dt > t_end:
            dt = t_end - t
        for i in range(n):
            h1[i] = max(h[i] + dt * dh[i], 0.0)
            q1[i] = q[i] + dt * dq[i] if h1[i] > prm.h_dry else 0.0
        g1 = prm.g + _interp(av_tab, dt_tab, t + dt)
        a1 = _interp(ag_tab, dt_tab, t + dt)
        rates(h1, q1, z, prm, g1, a1, dh1, dq1, fm1)
        for i in range(n):
            h[i] = max(0.5 * h[i] + 0.5 * (h1[i] + dt * dh1[i]), 0.0)
            q[i] = 0.5 * q[i] + 0.5 * (q1[i] + dt * dq1[i]) if h[i] > prm.h_dry else 0.0
        if prm.manning > 0.0:
            for i in range(n):
                if h[i] > prm.h_dry:  # implicit: q / (1 + dt g n^2 |u| / h^(4/3))
                    uu = abs(q[i] / h[i])
                    q[i] = q[i] / (1.0 + dt * g * prm.manning * prm.manning * uu / h[i] ** (4.0 / 3.0))
        if prm.linear_drag > 0.0:
            for i in range(n):  # implicit: q / (1 + dt c)
                q[i] = q[i] / (1.0 + dt * prm.linear_drag)
        out_flux[0] -= 0.5 * dt * (fm[prm.edge_left] + fm1[prm.edge_left])
        out_flux[1] += 0.5 * dt * (fm[prm.edge_right] + fm1[prm.edge_right])
        t += dt
        steps += 1
    return t, steps


@nb.njit(cache=True)
def shore_probes(h, z, lo, hi, k0, wet_h, crest_left, crest_right, out):
    """The shoreline probes of a state (``model.probes``, where they are documented) into ``out``:
    run-up left and right [m] (the last wet cell's surface walking out from the deepest cell
    ``k0``, a cell wet above ``wet_h`` [m]), crest exceedance left and right [m] (the run-up above
    the crest, or the depth on a crest platform's first cell if that is more), and the basin's
    depth sum over cells ``lo`` to ``hi - 1`` (times ``dx``: its volume per metre)."""
    n = h.size
    for s in range(2):
        step = -1 if s == 0 else 1
        end = lo if s == 0 else hi - 1
        k = k0
        while k != end and h[k + step] > wet_h:
            k += step
        out[s] = h[k] + z[k] if h[k] > wet_h else z[k]
    for s in range(2):
        crest = crest_left if s == 0 else crest_right
        pk = lo - 1 if s == 0 else hi
        e = out[s] - crest
        if 0 <= pk < n and (pk < lo or pk >= hi) and h[pk] > wet_h:
            e = max(e, h[pk])
        if not math.isfinite(e):
            e = -crest
        out[2 + s] = e
    total = 0.0
    for k in range(lo, hi):
        total += h[k]
    out[4] = total


@nb.njit(cache=True)
def advance_probed(h, q, z, t, t_ends, prm, ag_tab, av_tab, dt_tab, out_flux, lo, hi, k0, wet_h, crest_left, crest_right, times, shore, fluxes):
    """:func:`advance` from ``t`` to each of ``t_ends`` in turn, with after each the time, the
    shoreline probes (:func:`shore_probes`) and the accumulated edge fluxes into row ``k + 1`` of
    ``times``, ``shore`` (n + 1, 5) and ``fluxes`` (n + 1, 2): a whole run in one call (no
    stations). Returns the steps."""
    steps = 0
    for k in range(t_ends.size):
        t, s = advance(h, q, z, t, t_ends[k], prm, ag_tab, av_tab, dt_tab, out_flux)
        steps += s
        times[k + 1] = t
        shore_probes(h, z, lo, hi, k0, wet_h, crest_left, crest_right, shore[k + 1])
        fluxes[k + 1, 0] = out_flux[0]
        fluxes[k + 1, 1] = out_flux[1]
    return steps
