"""The shipped table of exact modes: accuracy off the nodes, provenance, ranges, properties."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reservoir_slosh.errors import InputError
from reservoir_slosh.geometry import Section
from reservoir_slosh.rom import table
from reservoir_slosh.rom.modes import natural_modes


def _off_node_points():
    theta, t = table.grid()
    rng = np.random.default_rng(7)
    pts = []
    # cell centres spread over the range (the worst place for interpolation) and random points
    for i in range(0, len(theta) - 1, 6):
        for j in range(0, len(t) - 1, 8):
            th = 0.5 * (theta[i] + theta[i + 1])
            tt = 0.5 * (t[j] + t[j + 1])
            pts.append((th, 1 / tt**2 - 1))
    for _ in range(8):
        tt = rng.uniform(t[0], 1.0)
        pts.append((rng.uniform(0.2, 80.0), 1 / tt**2 - 1))
    pts.append((79.9, 0.0))
    pts.append((0.7, 999.0))
    return pts


@pytest.mark.parametrize("theta, LoverH", _off_node_points())
def test_table_matches_exact_off_nodes(theta, LoverH):
    """Interpolation error <= 0.2 % in omega (issue 2), modes 1-3, and <= 0.5 % in F_1."""
    s = Section.trapezoid(LoverH * 2.0, 2.0, theta)
    ex = natural_modes(s, "exact", 3, resolution=10)
    tb = natural_modes(s, "table", 3)
    np.testing.assert_allclose(tb.omega_rad_s, ex.omega_rad_s, rtol=2e-3)
    assert tb.modes[0].wave_height_factor_right_m == pytest.approx(ex.modes[0].wave_height_factor_right_m, rel=5e-3)
    assert [m.symmetry for m in ex.modes] == ["antisymmetric", "symmetric", "antisymmetric"]


def test_shipped_table_is_reproduced_by_solver():
    """A few nodes recomputed now equal the shipped values (table was built by this solver)."""
    with np.load(table.__file__.replace("rom/table.py", "data/trapezoid_table.npz")) as d:
        R, F = d["R"], d["F_over_W"]
        res = int(d["resolution"])
    theta, t = table.grid()
    for i, j in [(3, 5), (17, 20), (32, 40), (10, 0)]:
        r, f = table._node_values((float(theta[i]), float(t[j]), res))
        np.testing.assert_allclose(r, R[i, j], rtol=1e-9)
        np.testing.assert_allclose(f, F[i, j], rtol=1e-7, atol=1e-12)


def test_vectorised_and_ranges():
    L = np.array([0.0, 10.0, 100.0])
    w, F = table.lookup(L, 2.0, 30.0)
    assert w.shape == (3,) and F.shape == (3,)
    assert np.all(np.diff(w) < 0)
    with pytest.raises(InputError, match="slope"):
        table.lookup(10.0, 2.0, 85.0)
    with pytest.raises(InputError, match="bottom_width / depth"):
        table.lookup(5000.0, 2.0, 30.0)
    with pytest.raises(InputError, match="symmetric trapezoids"):
        natural_modes(Section.trapezoid(10, 2, 20, 40), "table", 1)


@settings(max_examples=200, deadline=None)
@given(
    L=st.floats(0.0, 500.0),
    h=st.floats(0.3, 40.0),
    th=st.floats(0.0, 79.0),
    dth=st.floats(0.5, 1.0),
    dL=st.floats(0.05, 0.5),
)
def test_property_omega_falls_with_slope_and_width(L, h, th, dth, dL):
    """At fixed h, omega_1 decreases as theta grows and as L grows (wider basin, longer period)."""
    if L < 1e-3 * h and th < 1.0:
        L = h  # a (near) zero-width slot is not a reservoir section
    if L / h > table.L_OVER_H_MAX / 1.6:
        L = h * table.L_OVER_H_MAX / 1.6
    w0, _ = table.lookup(L, h, th)
    w1, _ = table.lookup(L, h, th + dth)
    w2, _ = table.lookup(L * (1 + dL) + dL * h, h, th)
    assert w1 < w0
    assert w2 < w0


@settings(max_examples=8, deadline=None)
@given(L=st.floats(1.0, 50.0), h=st.floats(0.5, 10.0), th=st.floats(5.0, 70.0))
def test_property_exact_below_formula(L, h, th):
    """Exact omega_1 lies below the equivalent tank's for sloping walls (the formula overestimates,
    as the docs' error map shows), and approaches it for theta -> 0."""
    r = natural_modes(Section.trapezoid(L, h, th), "exact", 1, resolution=6)
    assert r.formula_error_pct[0] > 0


def test_build_table_refuses_bad_options_before_any_solve(tmp_path):
    """`build-table` checks its options before the first solve (each was found only when the
    pool broke or after the whole build): the worker count, the FE resolution, an --out that is not
    an .npz file in an existing folder; a file there that is not a table is never overwritten."""
    from typer.testing import CliRunner

    from reservoir_slosh.cli.main import app

    other = tmp_path / "notes.npz"
    other.write_text("the user's own file")
    cases = [(["--workers", "0"], "--workers: must be a whole number of processes >= 1"), (["--resolution", "1"], "--resolution: must be an integer >= 2"),
             (["--out", str(tmp_path / "t.csv")], "a file name ending in .npz"), (["--out", str(tmp_path / "no" / "t.npz")], "an existing folder"),
             (["--out", str(other)], "not overwritten")]  # fmt: skip
    for args, needle in cases:
        r = CliRunner().invoke(app, ["build-table", *(args if "--out" in args else [*args, "--out", str(tmp_path / "t.npz")])])
        assert r.exit_code == 2 and needle in r.output and "Traceback" not in r.output, (args, r.output)
    assert other.read_text() == "the user's own file" and not (tmp_path / "t.npz").exists() and not (tmp_path / "no").exists()
    # without --out it wrote over the table the tool ships (every later screen's modes) by default: now it asks for one
    shipped = Path(table.__file__).resolve().parent.parent / "data" / table.TABLE_FILE
    before = shipped.stat().st_mtime_ns
    r = CliRunner().invoke(app, ["build-table", "--resolution", "2", "--workers", "1"])
    assert r.exit_code == 2 and "Missing option '--out'" in r.output and shipped.stat().st_mtime_ns == before, r.output
