"""Cross-sections: derived quantities, slope parsing, and clear errors for bad input."""

import math

import numpy as np
import pytest

from reservoir_slosh.errors import InputError
from reservoir_slosh.geometry import Section
from reservoir_slosh.profile_io import read_profile
from reservoir_slosh.units import parse_slope


def test_slope_forms():
    assert parse_slope(40) == 40.0
    assert parse_slope("40") == 40.0
    assert parse_slope("1:2.5") == pytest.approx(math.degrees(math.atan(2.5)))
    assert parse_slope(" 1 : 1.5 ") == pytest.approx(56.30993247402)
    for bad in (90, -1, "1:x", "steep", None, True):
        with pytest.raises(InputError):
            parse_slope(bad)


def test_symmetric_trapezoid_derived():
    s = Section.trapezoid(60.0, 10.0, 30.0, freeboard=1.0)
    W = 60 + 2 * 10 * math.tan(math.radians(30))
    assert s.surface_width == pytest.approx(W)
    assert s.x_left == pytest.approx(-W / 2) and s.x_right == pytest.approx(W / 2)
    assert s.depth == 10.0
    assert s.area == pytest.approx(0.5 * (60 + W) * 10)
    assert s.is_symmetric
    assert s.freeboard == 1.0
    # the bed continues up to the crest
    assert s.bed[0, 1] == pytest.approx(1.0) and s.bed[-1, 1] == pytest.approx(1.0)


def test_v_shape_and_asymmetric():
    v = Section.trapezoid(0.0, 2.0, 45.0)
    assert v.surface_width == pytest.approx(4.0)
    assert v.area == pytest.approx(4.0)
    a = Section.trapezoid(10.0, 3.0, 20.0, "1:2")
    assert not a.is_symmetric
    assert a.surface_width == pytest.approx(10 + 3 * (math.tan(math.radians(20)) + 2.0))


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(bottom_width=10, depth=0, slope=20), "depth"),
        (dict(bottom_width=10, depth=-3, slope=20), "depth"),
        (dict(bottom_width=-1, depth=3, slope=20), "bottom_width"),
        (dict(bottom_width=10, depth=3, slope=90), "slope"),
        (dict(bottom_width=10, depth=3, slope=-5), "slope"),
        (dict(bottom_width=0, depth=3, slope=0), "bottom_width"),
        (dict(bottom_width=10, depth=3, slope=20, freeboard=-1), "freeboard"),
        (dict(bottom_width=float("nan"), depth=3, slope=20), "bottom_width"),
    ],
)
def test_trapezoid_errors_name_field_value_range(kwargs, field):
    with pytest.raises(InputError) as e:
        Section.trapezoid(**kwargs)
    assert e.value.field == field
    assert "must be" in str(e.value) and "got" in str(e.value)


def test_polygon_equals_trapezoid_geometry():
    t = Section.trapezoid(20.0, 4.0, "1:2", freeboard=1.0)
    x, z = t.bed[:, 0], t.bed[:, 1] + 100.0  # any datum
    p = Section.from_profile(x, z, water_level=100.0)
    assert p.surface_width == pytest.approx(t.surface_width)
    assert p.area == pytest.approx(t.area)
    assert p.is_symmetric
    assert p.freeboard_left == pytest.approx(1.0)
    # reversed direction is accepted
    q = Section.from_profile(x[::-1], z[::-1], water_level=100.0)
    assert q.x_left == pytest.approx(t.x_left)


def test_polygon_errors():
    x = [0, 5, 10, 15, 20]
    with pytest.raises(InputError, match="one basin"):  # two basins
        Section.from_profile(x, [2, -1, 1, -1, 2], water_level=0.0)
    with pytest.raises(InputError, match="water level"):  # end below water
        Section.from_profile(x, [2, -1, -2, -1, -0.5], water_level=0.0)
    with pytest.raises(InputError, match="intersect"):  # self-intersecting
        Section.from_profile([0, 10, 2, 8, 12], [2, -2, -3, 1, 2], water_level=0.0)
    with pytest.raises(InputError, match="no water"):
        Section.from_profile(x, [2, 1, 0.5, 1, 2], water_level=0.0)
    with pytest.raises(InputError, match="at least 3"):
        Section.from_profile([0, 1], [1, 1], water_level=0.0)
    with pytest.raises(InputError, match="finite"):
        Section.from_profile([0, 1, np.nan], [1, -1, 1], water_level=0.0)
    # the trapezoid's plausibility ranges (geometry.LENGTH_RANGE_M) hold for a survey too: a 4e12 m deep
    # profile ended in "tail_s: must be in [0, 399940] s", a field the user never set
    with pytest.raises(InputError, match=r"profile: must be a depth in \[0.001, 100000\] m .*got 'a depth of 4e\+12 m"):
        Section.from_profile([-4e12, 0, 4e12], [1, -4e12, 1], water_level=0.0)
    with pytest.raises(InputError, match=r"profile: must be a depth in \[0.001, 100000\] m .*got 'a depth of 0.0001 m"):
        Section.from_profile([-1e-4, 0, 1e-4], [1e-4, -1e-4, 1e-4], water_level=0.0)
    with pytest.raises(InputError, match=r"profile: must be within 100000 m of each other in x and in z .*got 'points 8e\+06 m apart'"):
        Section.from_profile([-4e6, 0, 4e6], [1, -4, 1], water_level=0.0)
    with pytest.raises(InputError, match=r"must be a point distinct from the previous one, got \(0, -4\)"):  # plain numbers, not numpy's repr
        Section.from_profile([-40, 0, 0, 40], [1, -4, -4, 1], water_level=0.0)


def test_profile_reader(tmp_path):
    f = tmp_path / "bed.csv"
    f.write_text("x,z\n0,2\n10,-3\n20,-3\n30,2\n")
    x, z = read_profile(f)
    assert list(x) == [0, 10, 20, 30]
    bad = tmp_path / "bad.csv"
    bad.write_text("x,z\n0,2\n10,abc\n")
    with pytest.raises(InputError) as e:
        read_profile(bad)
    assert "line 3" in str(e.value) and str(bad) in str(e.value)


# ------------------------------------------------------------------ polylines of surveyed profiles (issue 21)
def _brute_force_crossing(pts, closed):
    """The O(n^2) oracle: every non-adjacent pair of segments, the textbook orientation test."""
    p = np.asarray(pts, float)
    q = np.roll(p, -1, axis=0) if closed else p[1:]
    p = p if closed else p[:-1]
    n = len(p)

    def orient(a, b, c):
        v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        return 0 if abs(v) < 1e-12 else (1 if v > 0 else -1)

    def on_seg(a, b, c):
        return min(a[0], b[0]) - 1e-12 <= c[0] <= max(a[0], b[0]) + 1e-12 and min(a[1], b[1]) - 1e-12 <= c[1] <= max(a[1], b[1]) + 1e-12

    for i in range(n):
        for j in range(i + 2, n):
            if closed and j - i == n - 1:
                continue
            a, b, c, d = p[i], q[i], p[j], q[j]
            o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
            if (o1 != o2 and o3 != o4) or (o1 == 0 and on_seg(a, b, c)) or (o2 == 0 and on_seg(a, b, d)) \
                    or (o3 == 0 and on_seg(c, d, a)) or (o4 == 0 and on_seg(c, d, b)):  # fmt: skip
                return i, j
    return None


@pytest.mark.parametrize("seed", range(40))
def test_crossing_check_agrees_with_the_brute_force_oracle(seed):
    """Random walks (some self-crossing, some not), open and closed, on a coarse integer grid so
    that touching and collinear cases occur: the sorted-sweep check finds the same first pair."""
    from reservoir_slosh.polyline import first_crossing

    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 30))
    steps = rng.integers(-3, 4, size=(n, 2)).astype(float)
    steps[:, 0] = np.abs(steps[:, 0]) + (seed % 3 == 0) * rng.integers(0, 2, n)  # some nearly x-monotone walks
    pts = np.cumsum(steps, axis=0)
    keep = np.concatenate([[True], np.any(np.diff(pts, axis=0) != 0, axis=1)])  # no zero-length segments
    pts = pts[keep]
    for closed in (False, True):
        assert first_crossing(pts, closed) == _brute_force_crossing(pts, closed), (seed, closed)


def test_a_spike_is_refused_with_its_point():
    """A profile that goes down to a point and straight back up the same line (a 180-degree turn)
    has no outward normal there: refused, naming the point."""
    x = [0, 5, 6, 5, 10, 15]
    z = [2, -1, -2, -1, -1.5, 2]
    with pytest.raises(InputError, match=r"profile\[2\].*turn back"):
        Section.from_profile(x, z, water_level=0.0)


def test_a_20000_point_survey_is_checked_without_an_n_squared_array():
    """A bowl surveyed at 20,000 points (5 mm apart, with survey noise): accepted; a copy with one
    pair of far-apart points swapped (long chords across the bowl) is refused."""
    from reservoir_slosh.polyline import first_crossing

    x = np.linspace(-50, 50, 20_000)
    z = 4 * (x / 45) ** 2 - 4 + 0.02 * np.sin(3.1 * x)
    s = Section.from_profile(x, z, water_level=0.0)
    assert s.depth == pytest.approx(4.0, abs=0.03)
    bad = np.column_stack([x, z])
    bad[[8_000, 12_000]] = bad[[12_000, 8_000]]
    assert first_crossing(bad) is not None
    with pytest.raises(InputError, match="intersect"):
        Section.from_profile(bad[:, 0], bad[:, 1], water_level=0.0)
