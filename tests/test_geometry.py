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
