"""SPH engine (issue 4, in progress): invariants, oracles, stability detection, and the open accuracy gaps.

The accuracy targets of issue 4 that the engine does not meet yet are written as
strict xfail tests with the measured numbers, so they flip to failures the day
they pass and the gap stays visible.
"""

import math

import numpy as np
import pytest

from reservoir_slosh.errors import SolverError
from reservoir_slosh.geometry import Section, distance_to_polyline
from reservoir_slosh.sph import kernels as K
from reservoir_slosh.sph import solver
from reservoir_slosh.sph.scene import build_particles


@pytest.mark.parametrize("kind", [K.WENDLAND, K.CUBIC])
def test_kernel_normalisation_and_gradient(kind):
    """sum_j W_ij dx^2 = 1 on a fine lattice (to 1e-3); the gradient sum vanishes by symmetry."""
    h = 1.0
    dx = h / 10
    g = np.arange(-25, 26) * dx
    X, Z = np.meshgrid(g, g)
    r = np.hypot(X, Z).ravel()
    w, dwdr = K.kernel_values(r, h, kind)
    assert (w * dx * dx).sum() == pytest.approx(1.0, abs=1e-3)
    assert np.all(dwdr <= 1e-12) and w[r >= 2 * h].max() == 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        gx = np.where(r > 0, dwdr * X.ravel() / r, 0.0)
    assert abs(gx.sum()) < 1e-9


def _state(x, z, nf, h, u=None, w=None, rho=None, p=None, m=None, cap=64, bed=None, lid=None, **params):
    """Kernel arrays and parameters for hand-made particle sets (fluid ``[0, nf)``, walls after;
    ``bed``: a (k, 2) polyline for the no-penetration constraint, with ``wall_gap`` in ``params``;
    ``lid``: ``(z, x0, x1)`` of a lid). Built by keyword, as the solver builds them."""
    n = x.size
    cell = 2 * h
    x0, z0 = x.min() - cell, z.min() - cell
    nx, nz = int((x.max() - x0) / cell) + 2, int((z.max() - z0) / cell) + 2
    zeros = np.zeros(n)
    bx = np.zeros(0) if bed is None else bed[:, 0].copy()
    bz = np.zeros(0) if bed is None else bed[:, 1].copy()
    reach = params.get("wall_gap", 0.0) + params.get("skin", 0.0) + h
    lo = np.min(np.concatenate([bed, np.column_stack([x, z])]), axis=0) - 2 * reach if bed is not None else (x0, z0)
    hi = np.max(np.concatenate([bed, np.column_stack([x, z])]), axis=0) + 2 * reach if bed is not None else (x0 + cell, z0 + cell)
    (seg_start, seg_list, col_start, col_list), g = K.bed_index(bx, bz, reach, lo[0], lo[1], hi[0], hi[1])
    a = K.Arrays(
        x=x, z=z, u=zeros.copy() if u is None else u, w=zeros.copy() if w is None else w, rho=np.full(n, 1000.0) if rho is None else rho,
        rho_next=np.empty(n), p=zeros.copy() if p is None else p, m=np.full(n, 0.1) if m is None else m, ax=np.zeros(n), az=np.zeros(n),
        xb=np.empty(n), zb=np.empty(n), nnb=np.zeros(n, np.int64), c_order=np.empty(n, np.int64), c_start=np.empty(nx * nz, np.int64),
        c_end=np.empty(nx * nz, np.int64), c_cid=np.empty(n, np.int64), c_count=np.empty(nx * nz, np.int64), bed_x=bx, bed_z=bz,
        seg_start=seg_start, seg_list=seg_list, col_start=col_start, col_list=col_list, near=np.zeros(n, np.uint8),
        full=np.ones(n),
    )  # fmt: skip
    kw = dict(h=h, kind=K.WENDLAND, c0=10.0, rho0=1000.0, B=1000.0 * 100 / 7, gamma=7.0, alpha=0.0, alpha_w=0.0, delta=0.0, delta_surface=True, p_min=-np.inf,
              wall_gap=0.0, g=0.0, dt=1e-4, skin=0.0, summation=False, x0=x0, z0=z0, cell=cell, nx=nx, nz=nz, nu=0.0, no_slip=False,
              max_neighbours=10_000, sg_x0=g[0], sg_z0=g[1], sg_cell=g[2], sg_nx=g[3], sg_nz=g[4],
              lid_z=K.FAR if lid is None else lid[0], lid_x0=0.0 if lid is None else lid[1], lid_x1=0.0 if lid is None else lid[2],
              sink_x0=-K.FAR, sink_x1=K.FAR)  # fmt: skip
    kw.update(params)
    return a, K.Params(**kw), np.empty((n, cap), np.int32)


def test_cell_list_matches_brute_force():
    """Continuity rates through the cell list equal an O(N^2) evaluation (oracle)."""
    rng = np.random.default_rng(3)
    n = 400
    x = rng.uniform(0, 1, n)
    z = rng.uniform(0, 0.5, n)
    u = rng.normal(size=n)
    w = rng.normal(size=n)
    rho = np.full(n, 1000.0)
    m = np.full(n, 1000.0 * 0.03**2)
    h = 0.05
    a, prm, nbr = _state(x, z, n, h, u=u, w=w, rho=rho, m=m)
    nbr, ok = K.neighbours(x, z, n, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz, 2 * h, a.c_order, a.c_start, a.c_end, a.c_cid, a.c_count, nbr, a.nnb, 10_000)
    assert ok and a.nnb.max() < nbr.shape[1]  # the last column is scratch
    K.density_step(a, nbr, n, prm, 1.0, 0.0, -9.81)
    drho = a.rho_next - rho
    rx = x[:, None] - x[None, :]
    rz = z[:, None] - z[None, :]
    r = np.hypot(rx, rz)
    _, d = K.kernel_values(r.ravel(), h, K.WENDLAND)
    d = d.reshape(r.shape)
    with np.errstate(invalid="ignore", divide="ignore"):
        gx = np.where(r > 0, d * rx / r, 0.0)
        gz = np.where(r > 0, d * rz / r, 0.0)
    ref = (m[None, :] * ((u[:, None] - u[None, :]) * gx + (w[:, None] - w[None, :]) * gz)).sum(axis=1)
    np.testing.assert_allclose(drho, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
    # a too-small neighbour capacity is enlarged, with the same lists
    nnb2 = np.empty(n, np.int64)
    small, ok = K.neighbours(x, z, n, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz, 2 * h, a.c_order, a.c_start, a.c_end, a.c_cid, a.c_count,
                             np.empty((n, 2), np.int32), nnb2, 10_000)  # fmt: skip
    assert ok and small.shape[1] > nnb2.max() > 2
    assert np.array_equal(nnb2, a.nnb)
    for i in range(n):
        assert set(small[i, : nnb2[i]]) == set(nbr[i, : a.nnb[i]])
    # a wall's list holds only fluid neighbours; a fluid particle's holds both
    nf = 300
    nbr3, _ = K.neighbours(x, z, nf, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz, 2 * h, a.c_order, a.c_start, a.c_end, a.c_cid, a.c_count,
                           np.empty((n, 64), np.int32), nnb2, 10_000)  # fmt: skip
    # the table never grows past its cap: a clump beyond it is reported, not allocated
    _, ok = K.neighbours(x, z, n, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz, 2 * h, a.c_order, a.c_start, a.c_end, a.c_cid, a.c_count,
                         np.empty((n, 2), np.int32), np.empty(n, np.int64), int(nnb2.max()))  # fmt: skip
    assert not ok
    for i in range(n):
        full = set(nbr[i, : a.nnb[i]])
        assert set(nbr3[i, : nnb2[i]]) == (full if i < nf else {j for j in full if j < nf})
    # the O(N) counting-sort cell list gives the same cells as the sorting one
    order, start, end, cid = K.build_cells(x, z, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz)
    o2, s2, e2, c2 = np.empty(n, np.int64), np.empty(prm.nx * prm.nz, np.int64), np.empty(prm.nx * prm.nz, np.int64), np.empty(n, np.int64)
    K.counting_cells(x, z, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz, o2, s2, e2, c2, np.empty(prm.nx * prm.nz, np.int64))
    assert np.array_equal(c2, cid)
    for c in range(prm.nx * prm.nz):
        a_ = set(order[start[c] : end[c]]) if start[c] >= 0 else set()
        b_ = set(o2[s2[c] : e2[c]]) if s2[c] >= 0 else set()
        assert a_ == b_


def test_diffusion_kept_from_the_free_surface_acts_only_between_complete_supports():
    """``delta_surface = False`` (kernels._support_pass): on a lattice of water (fluid) in a box of
    wall particles four layers thick, the particles within a kernel of the free surface are marked
    incomplete (first-moment determinant under SUPPORT_FULL) and those deeper complete, the walls
    completing the supports at the bottom and the sides; the density rates of an incomplete particle are those without
    diffusion, and of a complete one whose neighbours are all complete those with it, to round-off.
    Fails if the mask is ignored, applied one-sidedly, or classifies by the fluid alone."""
    dx, h = 0.01, 0.02
    gx, gz = np.meshgrid(np.arange(30) * dx, np.arange(-12, 0) * dx + 0.5 * dx)
    wx, wz = np.meshgrid(np.arange(-4, 34) * dx, np.arange(-16, -12) * dx + 0.5 * dx)  # the bottom
    sx, sz = np.meshgrid(np.r_[-4:0, 30:34] * dx, np.arange(-12, 0) * dx + 0.5 * dx)  # the side walls
    x = np.concatenate([gx.ravel(), wx.ravel(), sx.ravel()])
    z = np.concatenate([gz.ravel(), wz.ravel(), sz.ravel()])
    nf = gx.size
    rng = np.random.default_rng(5)
    rho = 1000.0 + rng.normal(0.0, 0.5, x.size)
    m = np.full(x.size, 1000.0 * dx * dx)
    rates = {}
    for delta, surface in ((0.0, True), (0.1, True), (0.1, False)):
        a, prm, nbr = _state(x, z, nf, h, rho=rho.copy(), m=m, delta=delta, delta_surface=surface)
        nbr, ok = K.neighbours(x, z, nf, prm.x0, prm.z0, prm.cell, prm.nx, prm.nz, 2 * h, a.c_order, a.c_start, a.c_end, a.c_cid, a.c_count,
                               nbr, a.nnb, 10_000)  # fmt: skip
        assert ok
        K.density_step(a, nbr, nf, prm, 1.0, 0.0, -9.81)
        rates[delta, surface] = a.rho_next[:nf] - rho[:nf]
        full = a.full[:nf].copy()
    below = -z[:nf]  # depth of each fluid particle under the lattice's top (0.5 dx under z = 0)
    assert np.all(full[below > 2 * h + dx] == 1.0)  # deeper than a kernel: complete, the bottom's too (the wall completes them)
    assert np.all(full[below < 0.6 * h] == 0.0)  # the top layers: cut by the free surface
    cut = full == 0.0
    inner = np.array([full[i] == 1.0 and all(full[j] == 1.0 for j in nbr[i, : a.nnb[i]] if j < nf) for i in range(nf)])
    assert cut.sum() > 30 and inner.sum() > 30
    assert np.allclose(rates[0.1, False][cut], rates[0.0, True][cut], rtol=0, atol=1e-9)
    assert np.allclose(rates[0.1, False][inner], rates[0.1, True][inner], rtol=0, atol=1e-9)
    assert np.abs(rates[0.1, True][cut] - rates[0.0, True][cut]).max() > 1e-3  # the diffusion acts there by default
    edge = (full == 1.0) & ~inner  # complete, beside incomplete ones: their pairs with those drop out, the others stay
    assert edge.sum() > 10
    assert np.all(np.abs(rates[0.1, False][edge] - rates[0.1, True][edge]) > 1e-6)
    assert np.all(np.abs(rates[0.1, False][edge] - rates[0.0, True][edge]) > 1e-6)


def test_scene_walls_have_no_gaps_and_fluid_fills_the_section():
    sec = Section.trapezoid(0.06, 0.03, 20.0)
    dx = 0.002
    P = build_particles(sec, dx, crest=0.03)
    fluid = ~P.is_wall
    # fluid area equals the section area to within one layer of particles along the bed
    area = float(P.vol[fluid].sum())
    assert area == pytest.approx(sec.area, rel=0.08)
    # every bed point has wall particles within dx (no gaps, corners included)
    from reservoir_slosh.geometry import distance_to_polyline

    bed = sec.bed
    s = np.linspace(0, 1, 400)
    pts = np.vstack([a + np.outer(s, b - a) for a, b in zip(bed[:-1], bed[1:])])
    wx, wz = P.x[P.is_wall], P.z[P.is_wall]
    dmin = np.sqrt((pts[:, 0][:, None] - wx[None, :]) ** 2 + (pts[:, 1][:, None] - wz[None, :]) ** 2).min(axis=1)
    assert dmin.max() < 0.75 * dx
    # no wall particle closer than dx/2 to another
    d = np.hypot(wx[:, None] - wx[None, :], wz[:, None] - wz[None, :]) + np.eye(wx.size)
    assert d.min() >= 0.5 * dx - 1e-12
    assert distance_to_polyline(P.x[fluid], P.z[fluid], bed).min() >= 0.5 * dx - 1e-12


def _still_tank(cfl=0.25, c0=0.0, duration=0.05):
    sec = Section.trapezoid(0.06, 0.03, 20.0)
    P = build_particles(sec, 0.003, crest=0.02)
    st = solver.Settings(alpha=0.02, cfl=cfl, c0=c0)
    return P, solver.run(P, st, solver.Excitation.none(), duration, depth=0.03)


def test_mass_is_conserved_exactly_and_still_water_stays_still():
    """Still water in the paper's Case 1-2 tank (raw lattice, 10 per depth, 0.1 s): the particle masses
    never change (mass is exact), the water's centre of mass stays put (it moves by 0.2 % of the depth,
    measured; bound 1 %) and no particle leaves the wet section (none farther than dx / 2 outside it)."""
    sec = Section.trapezoid(0.06, 0.03, 20.0)
    P = build_particles(sec, 0.003, crest=0.02)
    f0 = ~P.is_wall
    z0 = float(np.average(P.z[f0], weights=P.m[f0]))
    x0 = float(np.average(P.x[f0], weights=P.m[f0]))
    r = solver.run(P, solver.Settings(alpha=0.02), solver.Excitation.none(), 0.1, depth=0.03)
    fluid = ~P.is_wall
    B = 1000.0 * r.c0**2 / 7.0
    m_expected = 1000.0 * (1.0 + P.p0[fluid] / B) ** (1.0 / 7.0) * P.vol[fluid]  # set once at the start
    assert np.array_equal(P.m[fluid], m_expected)  # particle masses never change: mass is exact
    zc = float(np.average(P.z[fluid], weights=P.m[fluid]))
    xc = float(np.average(P.x[fluid], weights=P.m[fluid]))
    assert abs(zc - z0) < 0.01 * 0.03 and abs(xc - x0) < 0.01 * 0.03
    from reservoir_slosh.geometry import distance_to_polyline
    from reservoir_slosh.geometry import inside_polygon as _inside

    wet = sec.wet_polygon()
    outside = ~_inside(P.x[fluid], P.z[fluid], wet) & (P.z[fluid] < 0)
    assert not np.any(outside & (distance_to_polyline(P.x[fluid], P.z[fluid], sec.bed) > 0.5 * 0.003))
    # a run whose density varies by more than 1 % is flagged (and only then)
    assert (r.max_density_variation > 0.01) == any("density variation" in f for f in r.flags)


def test_still_water_stays_still_in_sloping_tank():
    """Paper Case 1-2 tank (L = 0.06, h = 0.03 m, 20 deg) at 10 per depth, 0.1 s: spurious speed
    below 5 % of sqrt(g h). Packed particles (scene.pack): measured 0.9 %; the raw lattice gives
    18 % (its staircase along the banks is off equilibrium)."""
    sec = Section.trapezoid(0.06, 0.03, 20.0)
    P = build_particles(sec, 0.003, crest=0.02, packed=True)
    solver.run(P, solver.Settings(alpha=0.02), solver.Excitation.none(), 0.1, depth=0.03)
    fluid = ~P.is_wall
    assert np.hypot(P.u[fluid], P.w[fluid]).max() < 0.05 * math.sqrt(9.81 * 0.03)


def test_blow_up_is_detected_time_step_above_cfl():
    with pytest.raises(SolverError, match="blow-up") as e:
        _still_tank(cfl=3.0, duration=0.05)
    assert "time step" in str(e.value) or "speed of sound" in str(e.value)


def test_blow_up_is_detected_speed_of_sound_too_low():
    with pytest.raises(SolverError, match="density varies|blow-up") as e:
        _still_tank(c0=0.3, duration=0.2)
    assert "t =" in str(e.value)


def test_hydrostatic_sloping_tank_within_2_percent():
    """Paper Case 1 geometry (Ono et al. 2008: L = 0.06 m, h = 0.03 m, theta = 20 deg, dx = 2 mm):
    pressure vs rho g (-z) within 2 % of rho g h at every particle below the top two layers,
    bottom corners included, after 1 s of settling (about 30 first-mode periods; the paper's
    code failed at the corners). Measured: max 1.10 %, mean 0.34 % (Case 2, dx = 1 mm, in
    docs/validation.md: max 1.77 %). Before the packed particles' volumes were made to fill
    the wet area, the lattice's 3 % area deficit made the gradient 2 % too steep: max 3.2 %."""
    sec = Section.trapezoid(0.06, 0.03, 20.0)
    dx = 0.002
    P = build_particles(sec, dx, crest=0.03, packed=True)
    assert P.n_fluid == 532  # the wet area / dx^2 (531.9; the paper had 531)
    solver.run(P, solver.Settings(alpha=0.02), solver.Excitation.none(), 1.0, depth=0.03)  # alpha 0.02: settling
    f = ~P.is_wall
    sel = P.z[f] < -2 * dx
    err = np.abs(P.p[f][sel] - 1000 * 9.81 * (-P.z[f][sel])) / (1000 * 9.81 * 0.03)
    assert err.max() < 0.02
    assert err.mean() < 0.005


def test_packed_particles_carry_the_mass_of_the_section():
    """Packed particles fill the wet polygon: their total volume is its area (to round-off) and
    their count is the area / dx^2 to within one particle, on every bank angle."""
    for theta in (0.0, 20.0, 45.0, 60.0):
        sec = Section.trapezoid(0.06, 0.03, theta)
        P = build_particles(sec, 0.002, crest=0.03, packed=True)
        f = ~P.is_wall
        assert P.vol[f].sum() == pytest.approx(sec.area, rel=1e-12)
        assert abs(P.n_fluid - sec.area / 0.002**2) <= 1.0


def test_packing_never_pushes_a_particle_through_the_bed():
    """The case that found it (benchmarks/verdict_matrix.py, pond M11: 7 m wide, 1 m deep, 1:1.5
    banks, crest 0.19 m with platforms, 47.4 per depth): the gap filling put a particle in the
    acute wedge at each shoreline, and packing pushed one of them into the embankment, through the
    wall layers, within 100 iterations (its run stopped at the first check, "a particle crossed the
    bed"). With the enclosure (sph.scene.Enclosure) no step crosses the bed; the first 150 of the
    1000 iterations are run here (the particle was behind the bed from iteration 100 on)."""
    from reservoir_slosh.geometry import inside_polygon
    from reservoir_slosh.sph import scene as S

    sec = Section.trapezoid(4.0, 1.0, math.degrees(math.atan(1.5)))
    dx = 1.0 / 47.368421052631575
    crest, platform = (0.19, 0.19), (3.0, 3.0)
    P = S.build_particles(sec, dx, crest=crest, platform=platform, threads=1)
    bed = S.crest_bed(sec, crest, platform, S.BED_TOLERANCE * dx)
    f = ~P.is_wall
    px, pz = S._fill_gaps(P.x[f], P.z[f], sec.wet_polygon(), bed, dx, int(round(sec.area / dx**2)) - int(f.sum()))
    water_side = np.vstack([bed, [[bed[-1, 0], 10.0], [bed[0, 0], 10.0]]])
    x, z = S.pack(px, pz, P.x[~f], P.z[~f], dx, 2.0, 3, iterations=150, threads=1, enclosure=S.Enclosure(bed, dx))
    assert inside_polygon(x, z, water_side).all()
    x, z = S.pack(px, pz, P.x[~f], P.z[~f], dx, 2.0, 3, iterations=150, threads=1)  # without it: the defect is still there to catch
    assert (~inside_polygon(x, z, water_side)).sum() == 1


def _free_decay(section, ppd, periods=6, amplitude=0.01, settings=None):
    """Free decay from the exact first-mode surface (validation.cases.free_decay, amplitude in m);
    returns (omega_sph, zeta_sph, omega_exact)."""
    from reservoir_slosh.validation.cases import free_decay

    r = free_decay(section, ppd, periods=periods, amplitude_frac=amplitude / section.depth, settings=settings)
    return r["omega_rad_s"], r["damping_ratio"], r["omega_exact_rad_s"]


@pytest.mark.xdist_group("martin_moyce")
def test_dam_break_front_speed_between_experiment_and_inviscid_limit(martin_moyce_run):
    """The surge front is not slowed numerically: its speed dZ/dT over T = 5-9 lies between the
    experiment's (Martin & Moyce a = 2.25 in: 1.70, slowed by bed friction) and the inviscid
    shallow-water limit 2 sqrt(g H) (dZ/dT = 2, Ritter 1892). Measured: 1.84 at 40 and 1.91 at 80
    particles over the height (the watertight bed; 1.90 and 1.94 before it)."""
    fr, data = martin_moyce_run
    late = (fr[:, 0] >= 5.0) & (fr[:, 0] <= 9.0)
    speed = np.polyfit(fr[late, 0], fr[late, 1], 1)[0]
    mm = data["a2.25in"]
    mm_late = (mm[:, 0] >= 5.0) & (mm[:, 0] <= 9.3)
    speed_exp = np.polyfit(mm[mm_late, 0], mm[mm_late, 1], 1)[0]
    assert speed_exp == pytest.approx(1.70, abs=0.01)
    assert speed_exp < speed < 2.0


@pytest.mark.xdist_group("martin_moyce")
def test_a_release_delay_explains_most_of_the_dam_break_lead(martin_moyce_run):
    """The gate hypothesis, tested as far as a fixed model allows: if the 1952 release was a delay
    (a gate lifted by hand), the computed front shifted later by one constant dT matches the data.
    The best single shift over the published range is dT = 0.29 (a = 2.25 in) and 0.34 (1.125 in),
    15 and 13 ms in the experiments' time, and leaves the a = 2.25 in series within 6 % (measured +-5.5 % at dT = 0.285, against +7 to
    +15 % unshifted) and the a = 1.125 in series within 10 % (9.2 % at 0.34, against +6 to +18 %):
    a delay accounts for most of the lead; what is left is the late speed (1.84 against 1.70),
    which friction moves (test_walls.py). Consistent with the gate, not a model of it."""
    fr, data = martin_moyce_run
    for name, limit in (("a2.25in", 6.0), ("a1.125in", 10.0)):
        mm = data[name]
        mm = mm[mm[:, 0] <= fr[-1, 0]]

        def worst(shift):
            return float(np.abs(np.interp(mm[:, 0] - shift, fr[:, 0], fr[:, 1], left=fr[0, 1]) / mm[:, 1] - 1).max() * 100)

        shifts = np.linspace(0.0, 1.0, 201)
        errs = np.array([worst(s) for s in shifts])
        best = shifts[np.argmin(errs)]
        assert 0.15 <= best <= 0.4
        assert errs.min() < limit < worst(0.0)


@pytest.mark.xfail(
    strict=True,
    reason="issue 4 target not met: over the published range (T <= 9.2) the front runs ahead of Martin & Moyce (1952) "
    "by +7 to +15 % (a = 2.25 in) and +6 to +18 % (a = 1.125 in) at 40 particles over the height; +9 to +18 % and "
    "+7 to +20 % at 80 (not closer with resolution; both complete with the watertight bed). The lead is a speed "
    "difference (dZ/dT 1.84-1.91 against 1.70). Tested (issue 16): water's laminar viscosity with a no-slip bed "
    "brings the late speed to 1.79 but the front still leads by +6 to +17 %: the lead is built before T = 5. Koshizuka & "
    "Oka (1996) show the same lead (-3 to +20 % at 40 per height), while the same engine's front reaches the far wall of "
    "Lobovsky et al. (2014), a modern experiment, within 1.3 % of the measured time (test_validation.py), and a release delay of 13-15 ms alone brings "
    "the 2.25 in series within 5.5 % (test_a_release_delay_explains_most_of_the_dam_break_lead): the older experiments' "
    "gate is the likely cause; it is not modelled",
)
@pytest.mark.xdist_group("martin_moyce")
def test_dam_break_front_vs_martin_moyce(martin_moyce_run):
    """2:1 column: front Z = z/a vs T = t sqrt(2 g / a) within 5 % of Martin & Moyce (1952) over the
    published range (issue 4)."""
    fr, data = martin_moyce_run
    for mm in data.values():
        mm = mm[mm[:, 0] <= fr[-1, 0]]
        Z = np.interp(mm[:, 0], fr[:, 0], fr[:, 1])
        assert np.all(np.abs(Z / mm[:, 1] - 1) < 0.05)


@pytest.mark.slow
def test_paper_scheme_runs_and_overdamps_as_the_literature_says():
    """The paper's formulation (Ono et al. 2008: summation density, cubic spline, alpha'_t = 0.49,
    alpha'_w = 3.4) on its Table 4 small tank (L = 0.06 m, h = 0.03 m; theory 21.7 rad/s):
    stable, and its artificial viscosity damps the sloshing by an order of magnitude more than
    the default scheme (measured at 15/depth: paper +9.1 %, damping 22 %; default +0.5 %, ~0 %)."""
    sec = Section.trapezoid(0.06, 0.03, 0.0)
    wp, zp, wex = _free_decay(sec, 10, periods=5, amplitude=0.0006, settings=solver.paper_settings())
    wd, zd, _ = _free_decay(sec, 10, periods=5, amplitude=0.0006)
    assert wex == pytest.approx(21.70, abs=0.01)
    assert zp > 0.05 and zp > 10 * zd
    assert abs(wd / wex - 1) < 0.02


def test_momentum_conserved_without_walls_or_gravity():
    """Pairwise forces are antisymmetric: a free blob with random velocities keeps its total momentum."""
    from reservoir_slosh.sph.scene import Particles

    rng = np.random.default_rng(5)
    dx = 0.01
    ix, iz = np.meshgrid(np.arange(20), np.arange(20))
    x = (ix.ravel() + 0.5) * dx + rng.normal(0, 0.05 * dx, ix.size)
    z = (iz.ravel() + 0.5) * dx + rng.normal(0, 0.05 * dx, ix.size)
    n = x.size
    P = Particles(x, z, rng.normal(0, 0.05, n), rng.normal(0, 0.05, n), np.full(n, 1000.0), np.zeros(n), np.full(n, 0.1), np.zeros(n, bool), dx, np.full(n, dx * dx), rng.uniform(0, 50, n))
    P.init_density(1000.0, 1000.0 * 5.0**2 / 7.0)  # what the run sets: masses fixed from here on
    px0, pz0 = float(np.sum(P.m * P.u)), float(np.sum(P.m * P.w))
    st = solver.Settings(g=0.0, c0=5.0, alpha=0.05)
    r = solver.run(P, st, solver.Excitation.none(), 200 * 0.25 * 2 * dx / 5.0, depth=0.2)
    assert r.energy_end_j_per_m < r.energy_start_j_per_m  # artificial viscosity dissipates; reported
    scale = float(np.sum(P.m * np.hypot(P.u, P.w)))
    assert abs(np.sum(P.m * P.u) - px0) < 1e-10 * scale
    assert abs(np.sum(P.m * P.w) - pz0) < 1e-10 * scale


def test_constant_ground_acceleration_tilts_the_surface():
    """Tank-frame body force: under a steady a_g the free surface of a rectangle tilts to slope -a_g/g
    (hydrostatics in the accelerating frame). a_g = 0.05 g ramped over 1 s, held, motion damped by alpha."""
    L, h = 1.0, 0.5
    dx = h / 10
    P = build_particles(Section.trapezoid(L, h, 0.0), dx, crest=0.3)
    dt_e = 0.01
    t = np.arange(0, 6.0, dt_e)
    ag = 0.05 * 9.81 * np.clip(t / 1.0, 0, 1)
    ex = solver.Excitation(ag, np.zeros_like(ag), dt_e)
    xs = np.array([-0.3, 0.3])
    r = solver.run(P, solver.Settings(alpha=0.3), ex, 5.5, probe_x=xs, depth=h)
    late = r.time_s > 4.0
    slope = np.mean((r.probes[late, 1] - r.probes[late, 0]) / (xs[1] - xs[0]))
    assert slope == pytest.approx(-0.05, abs=0.005)  # 10 % of the imposed slope


@pytest.mark.parametrize("theta", [45.0, 50.0])
def test_no_leak_at_the_toe_of_45_to_50_degree_banks(theta):
    """Regression: the wedge outside the toe (convex from the fluid side) had a one-particle hole at
    45-50 deg, through which particles leaked within 5-9 s of free decay (60 x 10 m, 6 per depth).
    Arcs of wall particles now close it; the run completes and stays within 2 % of exact."""
    from reservoir_slosh.validation.cases import free_decay

    r = free_decay(Section.trapezoid(60.0, 10.0, theta), 6, periods=4)
    assert abs(r["error_pct"]) < 2.0


@pytest.mark.skipif(__import__("numba").config.NUMBA_NUM_THREADS < 2, reason="needs 2 cores: on one, 'two threads' would be one")
def test_one_thread_and_two_agree_bit_for_bit():
    """The thread policy may change the number of threads at any block (sph.threads), so one
    thread and two must give the same state to the last bit: a sloshing tank with a crest sink
    (particles removed mid-run), 30 blocks each way, the second run forced onto 2 threads. (This
    also caught a numba bug that lost the writes of a parallel loop through a tuple's attributes:
    kernels.py.)"""
    import copy

    sec = Section.trapezoid(0.6, 0.3, 30.0, freeboard=0.02)
    P = build_particles(sec, 0.02, crest=0.02, eta0=lambda x: 0.03 * np.sin(np.pi * x / 1.0))
    ex = solver.Excitation.harmonic(0.02, 0.9, 2.0)
    out = []
    for threads in (1, 2):
        sim = solver.Simulation(copy.deepcopy(P), solver.Settings(alpha=0.02, threads=threads), ex, 0.3, sinks=(-0.55, 0.55))
        sim.run_steps(30 * sim.settings.block_steps)
        out.append(sim)
    a, b = out
    assert a.threads.parallel is False and b.threads.parallel and b.threads.threads == 2 and b.overflow_mass.sum() > 0
    assert a.P.n == b.P.n and a.overflow_mass.sum() == b.overflow_mass.sum()
    for k in ("x", "z", "u", "w", "rho", "p"):
        assert np.array_equal(getattr(a.P, k), getattr(b.P, k)), k


@pytest.mark.parametrize("theta, ppd", [(20.0, 15), (68.2, 16), (45.0, 24)])
def test_filling_the_staircase_gaps_makes_the_choices_of_the_rescanning_greedy(theta, ppd):
    """scene._fill_gaps (a lazy max-heap, O(n log n)) adds the same points, in the same order, as the
    greedy that rescans every candidate after each addition (the O(n x added) oracle below)."""
    from reservoir_slosh.geometry import inside_polygon as _inside
    from reservoir_slosh.sph.scene import _fill_gaps, _min_dist, crest_bed

    sec = Section.trapezoid(2.0, 0.5, theta)
    dx = 0.5 / ppd
    wet, bed = sec.wet_polygon(), crest_bed(sec, (0.2, 0.2))
    nx, nz = int(np.ceil((wet[:, 0].max() - wet[:, 0].min()) / dx)), int(np.ceil(0.5 / dx))
    ix, iz = np.meshgrid(np.arange(nx), np.arange(nz))
    px, pz = wet[:, 0].min() + (ix.ravel() + 0.5) * dx, -(iz.ravel() + 0.5) * dx
    keep = _inside(px, pz, wet) & (distance_to_polyline(px, pz, bed) >= 0.5 * dx * (1 - 1e-9))
    px, pz = px[keep], pz[keep]
    n_add = int(round(sec.area / dx**2)) - px.size
    sub = 0.25 * dx
    gx, gz = np.meshgrid(np.arange(wet[:, 0].min() + 0.5 * sub, wet[:, 0].max(), sub), np.arange(wet[:, 1].min() + 0.5 * sub, 0.0, sub))
    gx, gz = gx.ravel(), gz.ravel()
    ok = _inside(gx, gz, wet)
    gx, gz = gx[ok], gz[ok]
    room = np.minimum(_min_dist(gx, gz, px, pz), distance_to_polyline(gx, gz, bed) + 0.5 * dx)
    ref = []
    for _ in range(n_add):
        k = int(np.argmax(room))
        if room[k] <= 0.25 * dx:
            break
        ref.append((gx[k], gz[k]))
        room = np.minimum(room, np.hypot(gx - gx[k], gz - gz[k]))
    ax, az = _fill_gaps(px, pz, wet, bed, dx, n_add)
    assert n_add > 5 and len(ref) > 5
    assert np.array_equal(np.column_stack([ax[px.size :], az[px.size :]]), np.array(ref))


def test_a_vertical_record_that_throws_the_water_off_the_bed_is_flagged():
    """A vertical record accelerating the ground downwards faster than g (a record in the wrong
    units, or an extreme one) turns the tank frame's gravity upwards; the run went on with no word.
    Now the run's flags say for how long; a record within g says nothing."""
    P = build_particles(Section.trapezoid(0.2, 0.1, 30.0), 0.02, crest=0.05, threads=1)
    t = np.arange(0.0, 2.0, 0.01)
    dip = -1.5 * 9.81 * np.exp(-(((t - 1.0) / 0.05) ** 2))  # below -g for 2 x 0.05 sqrt(ln 1.5) = 0.064 s: 7 samples
    sim = solver.Simulation(P, solver.Settings(threads=1), solver.Excitation(np.zeros(t.size), dip, 0.01), 0.1)
    flags = [f for f in sim.flags() if "vertical" in f]
    assert len(flags) == 1 and flags[0].startswith("the vertical ground acceleration exceeds g downwards (-1.50 g) for 0.07 s in all"), flags
    sim.excitation = solver.Excitation(np.zeros(t.size), 0.9 * dip / 1.5, 0.01)
    assert not [f for f in sim.flags() if "vertical" in f]
