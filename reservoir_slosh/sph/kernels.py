r"""Numba kernels of the SPH engine (one module: see package docstring).

Scheme (``docs/sph.md``):

* kernel: Wendland C2 (Wendland 1995; 2D normalisation ``7 / (4 pi h^2)``),
  support ``2h``; or the cubic spline (Monaghan 1992, ``10 / (7 pi h^2)``);
* density by continuity with the delta-SPH diffusion term (Molteni & Colagrossi
  2009) using the dynamic density (Fourtakas et al. 2019: the hydrostatic part
  ``rho0 b . (x_j - x_i) / c0^2`` is removed before diffusing);
* Tait equation of state ``p = B ((rho/rho0)^7 - 1)``, ``B = rho0 c0^2 / 7``;
* momentum: symmetric pressure gradient, Monaghan artificial viscosity
  (``alpha``, fluid-fluid only: free-slip walls), body force ``b(t)`` in the tank
  frame ``(-a_g(t), -g - a_v(t))``;
* walls: dummy particles with pressure extrapolated from the fluid including the
  body force (Adami, Hu & Adams 2012, eq. 27), fixed in the tank frame;
* neighbours: a cell-list traversal builds each particle's Verlet list (pairs within
  ``2h + skin``), reused until a particle has moved ``skin / 2``; the density, wall and
  momentum passes loop over those lists;
* integrator: kick-drift-kick (velocity Verlet) in which the density is a
  position-like variable: ``v`` is kicked by half steps with the accelerations
  at full steps, ``x`` and ``rho`` drift over a full step with the half-step
  velocity. The acoustic pair (rho, v) is then integrated by leapfrog, which is
  non-dissipative and measured stable to CFL 1.0 (at 2.0 one run blew up, another reached 2.6 % density variation; the first-mode
  frequency and damping of a 20-per-depth rectangle are the same to 0.01 % at CFL
  0.25, 0.5 and 0.8). Kicking rho with v at the same time, as a one-pass scheme
  must, is Heun's method for that oscillator and grows: measured unstable at CFL 0.25.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

WENDLAND = 0
CUBIC = 1


@nb.njit(inline="always", cache=True, fastmath=True)
def _wendland_grad(r2, cw, inv2h):
    """Wendland C2 ``dW/dr / r`` from the squared distance; ``cw = -35 / (4 pi h^4)``, ``inv2h = 1 / (2h)``.

    ``dW/dr = a (-5 q / h) t^3`` with ``t = 1 - q/2``: divided by ``r = q h`` the ``r`` cancels; 0 beyond ``2h``."""
    t = max(1.0 - inv2h * math.sqrt(r2), 0.0)
    return cw * t * t * t


@nb.njit(inline="always", cache=True, fastmath=True)
def _dw(r, h, kind):
    """dW/dr / r  (so that grad W = _dw * r_vec) for the 2D kernel ``kind``."""
    if kind == WENDLAND:
        return _wendland_grad(r * r, -35.0 / (4.0 * math.pi * h * h * h * h), 0.5 / h)
    q = r / h
    a = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return a * (-3.0 * q + 2.25 * q * q) / (h * r + 1e-300)
    if q < 2.0:
        t = 2.0 - q
        return a * (-0.75 * t * t) / (h * r + 1e-300)
    return 0.0


@nb.njit(inline="always", cache=True, fastmath=True)
def _w(r, h, kind):
    q = r / h
    if kind == WENDLAND:
        if q >= 2.0:
            return 0.0
        t = 1.0 - 0.5 * q
        return 7.0 / (4.0 * math.pi * h * h) * t * t * t * t * (1.0 + 2.0 * q)
    a = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return a * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return a * 0.25 * t * t * t
    return 0.0


@nb.njit(cache=True)
def kernel_values(r, h, kind):
    """Vectorised W(r) and dW/dr (for tests)."""
    w = np.empty(r.size)
    d = np.empty(r.size)
    for i in range(r.size):
        w[i] = _w(r[i], h, kind)
        d[i] = _dw(r[i], h, kind) * r[i]
    return w, d


@nb.njit(cache=True)
def build_cells(x, z, x0, z0, cell, nx, nz):
    """Cell list: particles sorted by cell; returns (order, start, end) with start/end per cell."""
    n = x.size
    cid = np.empty(n, np.int64)
    for i in range(n):
        ix = int((x[i] - x0) / cell)
        iz = int((z[i] - z0) / cell)
        ix = min(max(ix, 0), nx - 1)
        iz = min(max(iz, 0), nz - 1)
        cid[i] = iz * nx + ix
    order = np.argsort(cid)
    start = np.full(nx * nz, -1, np.int64)
    end = np.full(nx * nz, -1, np.int64)
    for k in range(n):
        c = cid[order[k]]
        if start[c] < 0:
            start[c] = k
        end[c] = k + 1
    return order, start, end, cid


# Pair loops. Every particle loops over its full neighbour list (a pair is evaluated from
# both ends: storing it once and scattering the partner's share into thread-private buffers
# was measured slower, 2.2 against 2.1 ms for the density pass, because the scatter stops the
# compiler from vectorising the loop). The loops have no data-dependent branches (``max``/
# ``min`` and 0/1 factors instead of ``if``), one loop per kernel: a mispredicted branch per
# pair cost three times the arithmetic (measured with benchmarks/sph_throughput.py: 0.95 to
# 2.2 million particle-steps/s). Walls are at rest in the tank frame (zero velocity).


@nb.njit(parallel=True, cache=True)
def neighbour_list(x, z, order, start, end, cid, nx, nz, radius, nbr, nnb):
    """Neighbours within ``radius`` of every particle (itself excluded), in cell-traversal order.

    ``radius`` is the kernel support ``2h`` plus a Verlet skin; cells must be at least that wide.
    Fills ``nbr[i, :nnb[i]]`` and returns the largest count; a count of ``nbr.shape[1]`` or
    more means the capacity was too small (the caller enlarges it and calls again).
    Candidates are written unconditionally and the count advanced by the test (no branch),
    so the last column is scratch.
    """
    n = x.size
    cap = nbr.shape[1]
    h4 = radius * radius
    for i in nb.prange(n):
        c = cid[i]
        cx = c % nx
        cz = c // nx
        xi = x[i]
        zi = z[i]
        k = 0
        for dzc in range(-1, 2):
            jz = cz + dzc
            if jz < 0 or jz >= nz:
                continue
            for dxc in range(-1, 2):
                jx = cx + dxc
                if jx < 0 or jx >= nx:
                    continue
                cc = jz * nx + jx
                for kk in range(start[cc], end[cc]):  # empty cells have start = end = -1
                    j = order[kk]
                    rx = xi - x[j]
                    rz = zi - z[j]
                    nbr[i, min(k, cap - 1)] = j
                    k += (rx * rx + rz * rz < h4) and (j != i)
        nnb[i] = k
    return nnb.max() if n > 0 else 0


@nb.njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def wall_pressure(x, z, rho, p, is_wall, nbr, nnb, h, kind, bx, bz, rho0, B, gamma):
    """Adami et al. (2012) eq. 27: wall pressure from the fluid neighbours, with the body force:
    ``p_w = sum_f (p_f + rho_f b.(x_w - x_f)) W_wf / sum_f W_wf``.

    Not clipped: above the water line the extrapolated (negative) pressure is what holds the
    contact line; clipping it at 0 made the water creep 1 cm (0.33 dx) up a vertical wall in the
    resonance test (measured)."""
    n = x.size
    for i in nb.prange(n):
        if not is_wall[i]:
            continue
        sw = 0.0
        sp = 0.0
        xi = x[i]
        zi = z[i]
        for k in range(nnb[i]):
            j = nbr[i, k]
            rx = xi - x[j]
            rz = zi - z[j]
            w = _w(math.sqrt(rx * rx + rz * rz), h, kind) * (0.0 if is_wall[j] else 1.0)
            sw += w
            sp += (p[j] + rho[j] * (bx * rx + bz * rz)) * w
        pw = sp / sw if sw > 0.0 else 0.0
        p[i] = pw
        rho[i] = rho0 * (max(pw / B + 1.0, 1e-6)) ** (1.0 / gamma)


@nb.njit(inline="always", cache=True, fastmath=True)
def _continuity_pair(rx, rz, r2, g, j, ui, wi, ri, u, w, rho, m, is_wall, dcoef, hyd, bx, bz, eta2):
    """Pair term of the continuity equation with delta-SPH diffusion (``g = dW/dr / r``):
    ``m_j v_ij . grad W_ij - 2 delta h c0 (m_j / rho_j) psi_ij r^2 g / (r^2 + eta^2)`` with the
    dynamic density difference ``psi_ij = rho_j - rho_i + rho0 b.(x_i - x_j) / c0^2`` (the
    hydrostatic part removed, Fourtakas et al. 2019). A wall neighbour enters with its zero
    velocity and takes no part in the diffusion."""
    fl = 0.0 if is_wall[j] else 1.0
    rj = rho[j]
    mg = m[j] * g
    psi = (rj - ri) + hyd * (bx * rx + bz * rz)
    return mg * ((ui - fl * u[j]) * rx + (wi - fl * w[j]) * rz) - fl * dcoef * psi * mg * r2 / ((r2 + eta2) * rj)


@nb.njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def density_rate(x, z, u, w, rho, m, is_wall, nbr, nnb, h, kind, c0, rho0, delta, bx, bz, drho):
    """Continuity with delta-SPH diffusion of the dynamic density (fluid particles; walls get 0)."""
    n = x.size
    eta2 = 0.01 * h * h
    dcoef = delta * h * c0 * 2.0
    hyd = rho0 / (c0 * c0)
    cw = -35.0 / (4.0 * math.pi * h * h * h * h)
    inv2h = 0.5 / h
    for i in nb.prange(n):
        if is_wall[i]:
            drho[i] = 0.0
            continue
        xi = x[i]
        zi = z[i]
        ui = u[i]
        wi = w[i]
        ri = rho[i]
        dr = 0.0
        if kind == WENDLAND:  # one loop per kernel: a kernel test inside the pair loop cost 30 % (measured)
            for k in range(nnb[i]):
                j = nbr[i, k]
                rx = xi - x[j]
                rz = zi - z[j]
                r2 = rx * rx + rz * rz
                dr += _continuity_pair(rx, rz, r2, _wendland_grad(r2, cw, inv2h), j, ui, wi, ri, u, w, rho, m, is_wall, dcoef, hyd, bx, bz, eta2)
        else:
            for k in range(nnb[i]):
                j = nbr[i, k]
                rx = xi - x[j]
                rz = zi - z[j]
                r2 = rx * rx + rz * rz
                dr += _continuity_pair(rx, rz, r2, _dw(math.sqrt(r2), h, kind), j, ui, wi, ri, u, w, rho, m, is_wall, dcoef, hyd, bx, bz, eta2)
        drho[i] = dr


@nb.njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def summation_density(x, z, m, is_wall, nbr, nnb, h, kind, rho):
    """Classical summation density ``rho_i = sum_j m_j W_ij`` (fluid and wall neighbours, self included)."""
    n = x.size
    for i in nb.prange(n):
        if is_wall[i]:
            continue
        s = m[i] * _w(0.0, h, kind)
        for k in range(nnb[i]):
            j = nbr[i, k]
            rx = x[i] - x[j]
            rz = z[i] - z[j]
            s += m[j] * _w(math.sqrt(rx * rx + rz * rz), h, kind)
        rho[i] = s


@nb.njit(inline="always", cache=True, fastmath=True)
def _momentum_pair(rx, rz, r2, g, j, ui, wi, ri, pi_r2, u, w, rho, p, m, is_wall, h, c0, alpha, alpha_w, eta2, kc, inv_rc2):
    """``m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) dW/dr / r`` for one pair (``g = dW/dr / r``),
    minus the wall contact term (see :func:`accelerations`).

    A wall pushes but never pulls: for a fluid-wall pair the pressure term is clipped at 0
    (above the water line the extrapolated wall pressure is negative, and a net attraction
    sucked surface particles through 10-degree banks). The Monaghan viscosity ``Pi_ij`` acts
    on approaching pairs only (``min(v.r, 0)``), with ``alpha`` between fluid particles and
    ``alpha_w`` against walls."""
    rj = rho[j]
    wall = is_wall[j]
    fl = 0.0 if wall else 1.0
    coef = pi_r2 + p[j] / (rj * rj)
    coef = max(coef, 0.0) if wall else coef
    vr = min((ui - fl * u[j]) * rx + (wi - fl * w[j]) * rz, 0.0)
    a = alpha_w + fl * (alpha - alpha_w)
    coef -= a * c0 * h * vr / ((r2 + eta2) * 0.5 * (ri + rj))
    q = max(1.0 - r2 * inv_rc2, 0.0)
    return m[j] * coef * g - (1.0 - fl) * kc * q * q


@nb.njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def accelerations(x, z, u, w, rho, p, m, is_wall, nbr, nnb, h, kind, c0, alpha, alpha_w, contact_r, bx, bz, ax, az):
    """Pressure gradient, artificial viscosity (``alpha`` fluid-fluid, ``alpha_w`` fluid-wall),
    wall contact and body force.

    Wall contact (optional, ``Settings.contact_factor``; off by default): a fluid particle
    closer than ``contact_r`` [m] to a wall particle is pushed away with
    ``k_c r (1 - r^2 / r_c^2)^2``, ``k_c = 0.12 c0^2 / r_c^2`` (``contact_r`` = 0: none). With
    ``r_c = 0.55 dx`` it never acts on water at rest (packed particles sit at least 0.82 dx from
    the wall particles, the lattice at dx) and closes the first wall layer (a particle passing
    between two wall particles dx apart comes within 0.5 dx of both); its energy barrier
    ``k_c r_c^2 / 6 = 0.02 c0^2`` stops a particle at 0.2 c0 and its stiffness is stable to CFL
    1. It stopped a thin film at p = 0 creeping through the wall in the 80-per-height dam
    break, but it also touches the thin sheet that slides over a crest platform and cut the
    overflow volume of the Tier 2 overflow case by 40 % (measured): an unsafe error, so it is
    not on by default. (In the manner of Monaghan's 1994 boundary force.)"""
    n = x.size
    eta2 = 0.01 * h * h
    kc = 0.12 * c0 * c0 / (contact_r * contact_r) if contact_r > 0.0 else 0.0
    inv_rc2 = 1.0 / (contact_r * contact_r) if contact_r > 0.0 else 0.0
    cw = -35.0 / (4.0 * math.pi * h * h * h * h)
    inv2h = 0.5 / h
    for i in nb.prange(n):
        if is_wall[i]:
            ax[i] = 0.0
            az[i] = 0.0
            continue
        xi = x[i]
        zi = z[i]
        ui = u[i]
        wi = w[i]
        ri = rho[i]
        pi_r2 = p[i] / (ri * ri)
        fx = 0.0
        fz = 0.0
        if kind == WENDLAND:  # one loop per kernel (see density_rate)
            for k in range(nnb[i]):
                j = nbr[i, k]
                rx = xi - x[j]
                rz = zi - z[j]
                r2 = rx * rx + rz * rz
                c = _momentum_pair(rx, rz, r2, _wendland_grad(r2, cw, inv2h), j, ui, wi, ri, pi_r2, u, w, rho, p, m, is_wall, h, c0, alpha, alpha_w, eta2, kc, inv_rc2)
                fx -= c * rx
                fz -= c * rz
        else:
            for k in range(nnb[i]):
                j = nbr[i, k]
                rx = xi - x[j]
                rz = zi - z[j]
                r2 = rx * rx + rz * rz
                c = _momentum_pair(rx, rz, r2, _dw(math.sqrt(r2), h, kind), j, ui, wi, ri, pi_r2, u, w, rho, p, m, is_wall, h, c0, alpha, alpha_w, eta2, kc, inv_rc2)
                fx -= c * rx
                fz -= c * rz
        ax[i] = fx + bx
        az[i] = fz + bz


@nb.njit(parallel=True, cache=True, fastmath=True)
def eos(rho, rho0, B, gamma, p, is_wall, p_min):
    """Tait equation of state; pressures below ``p_min`` are clipped (``-inf``: no clipping)."""
    seven = gamma == 7.0
    for i in nb.prange(rho.size):
        if not is_wall[i]:
            r = rho[i] / rho0
            if seven:
                r2 = r * r
                rg = r2 * r2 * r2 * r  # r**7 by multiplication (pow was a tenth of the step)
            else:
                rg = r**gamma
            p[i] = max(B * (rg - 1.0), p_min)


@nb.njit(parallel=True, cache=True)
def kick(u, w, ax, az, is_wall, half_dt):
    for i in nb.prange(u.size):
        if not is_wall[i]:
            u[i] += half_dt * ax[i]
            w[i] += half_dt * az[i]


@nb.njit(parallel=True, cache=True)
def advance_density(rho, drho, is_wall, dt):
    for i in nb.prange(rho.size):
        if not is_wall[i]:
            rho[i] += dt * drho[i]


@nb.njit(parallel=True, cache=True)
def drift(x, z, u, w, is_wall, dt):
    for i in nb.prange(x.size):
        if not is_wall[i]:
            x[i] += dt * u[i]
            z[i] += dt * w[i]


@nb.njit(cache=True)
def column_height(x, z, rho, m, is_wall, xp, hw):
    """Water column height [m] at stations ``xp``: sum of particle areas weighted by a 1D Wendland C2 in x."""
    out = np.zeros(xp.size)
    a = 5.0 / (8.0 * hw)  # 1D Wendland C2 normalisation on support 2 hw
    for k in range(xp.size):
        s = 0.0
        for i in range(x.size):
            if is_wall[i]:
                continue
            q = abs(x[i] - xp[k]) / hw
            if q < 2.0:
                t = 1.0 - 0.5 * q
                s += a * t * t * t * (1.5 * q + 1.0) * m[i] / rho[i]
        out[k] = s
    return out


@nb.njit(cache=True)
def counting_cells(x, z, x0, z0, cell, nx, nz, order, start, end, cid, count):
    """O(N) cell list (counting sort); fills order/start/end/cid in place."""
    n = x.size
    ncell = nx * nz
    for c in range(ncell):
        count[c] = 0
    for i in range(n):
        ix = int((x[i] - x0) / cell)
        iz = int((z[i] - z0) / cell)
        ix = min(max(ix, 0), nx - 1)
        iz = min(max(iz, 0), nz - 1)
        c = iz * nx + ix
        cid[i] = c
        count[c] += 1
    acc = 0
    for c in range(ncell):
        start[c] = acc
        acc += count[c]
        end[c] = start[c]  # fill pointer
    for i in range(n):
        c = cid[i]
        order[end[c]] = i
        end[c] += 1
    for c in range(ncell):
        if count[c] == 0:
            start[c] = -1
            end[c] = -1


@nb.njit(cache=True)
def interp(tab, dt_tab, t):
    """Tabulated excitation at time ``t``: linear between samples, 0 after the table ends."""
    if tab.size == 0:
        return 0.0
    s = t / dt_tab
    k = int(s)
    if k >= tab.size - 1:
        return 0.0  # after the record: no ground motion
    f = s - k
    return (1.0 - f) * tab[k] + f * tab[k + 1]


@nb.njit(cache=True)
def neighbours(x, z, x0, z0, cell, nx, nz, radius, order, start, end, cid, count, nbr, nnb):
    """Cell list and neighbour lists within ``radius`` for the current positions; returns ``nbr`` (enlarged if needed)."""
    counting_cells(x, z, x0, z0, cell, nx, nz, order, start, end, cid, count)
    most = neighbour_list(x, z, order, start, end, cid, nx, nz, radius, nbr, nnb)
    if most >= nbr.shape[1]:  # the last column is the branch-free writer's scratch slot
        nbr = np.empty((x.size, most + 16), np.int32)
        neighbour_list(x, z, order, start, end, cid, nx, nz, radius, nbr, nnb)
    return nbr


@nb.njit(cache=True, fastmath=True)
def max_displacement2(x, z, xb, zb):
    """Largest squared displacement since the positions ``xb, zb`` of the last neighbour build."""
    v = 0.0
    for i in range(x.size):
        dx = x[i] - xb[i]
        dz = z[i] - zb[i]
        v = max(v, dx * dx + dz * dz)
    return v


@nb.njit(cache=True)
def advance(x, z, u, w, rho, p, m, is_wall, ax, az, drho, t, dt, n_steps, ag_tab, av_tab, dt_tab, g,
            x0, z0, cell, nx, nz, h, kind, c0, rho0, B, gamma, alpha, alpha_w, contact_r, delta, p_min, summation,
            order, start, end, cid, count, nbr, nnb, skin):
    """``n_steps`` kick-drift-kick steps in compiled code; returns the new time, the
    (possibly enlarged) neighbour-list array and the number of neighbour-list builds.

    On entry ``ax, az`` hold the accelerations at ``t``. ``summation`` selects the
    classical summation density (paper scheme) instead of continuity + delta-SPH.
    Neighbour lists (Verlet lists) hold every pair within ``2h + skin`` and are rebuilt
    when a particle has moved more than ``skin / 2`` since the last build (so no pair
    within ``2h`` can be missing), and on entry (the caller re-sorts between blocks).
    """
    xb = x.copy()
    zb = z.copy()
    builds = 0
    radius = 2.0 * h + skin
    lim2 = 0.25 * skin * skin
    for k in range(n_steps):
        kick(u, w, ax, az, is_wall, 0.5 * dt)
        drift(x, z, u, w, is_wall, dt)
        t_half = t + 0.5 * dt
        t = t + dt
        if k == 0 or skin <= 0.0 or max_displacement2(x, z, xb, zb) > lim2:
            nbr = neighbours(x, z, x0, z0, cell, nx, nz, radius, order, start, end, cid, count, nbr, nnb)
            xb[:] = x
            zb[:] = z
            builds += 1
        bx = -interp(ag_tab, dt_tab, t_half)
        bz = -g - interp(av_tab, dt_tab, t_half)
        if summation:
            summation_density(x, z, m, is_wall, nbr, nnb, h, kind, rho)
        else:
            density_rate(x, z, u, w, rho, m, is_wall, nbr, nnb, h, kind, c0, rho0, delta, bx, bz, drho)
            advance_density(rho, drho, is_wall, dt)
        bx = -interp(ag_tab, dt_tab, t)
        bz = -g - interp(av_tab, dt_tab, t)
        eos(rho, rho0, B, gamma, p, is_wall, p_min)
        wall_pressure(x, z, rho, p, is_wall, nbr, nnb, h, kind, bx, bz, rho0, B, gamma)
        accelerations(x, z, u, w, rho, p, m, is_wall, nbr, nnb, h, kind, c0, alpha, alpha_w, contact_r, bx, bz, ax, az)
        kick(u, w, ax, az, is_wall, 0.5 * dt)
    return t, nbr, builds
