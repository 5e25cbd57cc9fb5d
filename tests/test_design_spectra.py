"""Design spectra: code values at known points, continuity, damping corrections, long-period rule."""

import numpy as np
import pytest

from reservoir_slosh.errors import InputError
from reservoir_slosh.motion import design
from reservoir_slosh.units import G


def test_eurocode8_plateau_and_branches():
    s = design.eurocode8(0.3, "C", 1, "II")  # EN 1998-1 Table 3.2: S 1.15, TB 0.2, TC 0.6, TD 2.0
    ag = 0.3 * G
    v = s.sa([0.0001, 0.4, 1.2, 3.0], 0.05).sa_m_s2
    assert v[1] == pytest.approx(ag * 1.15 * 2.5)
    assert v[2] == pytest.approx(ag * 1.15 * 2.5 * 0.6 / 1.2)
    assert v[3] == pytest.approx(ag * 1.15 * 2.5 * 0.6 * 2.0 / 9.0)
    assert v[0] == pytest.approx(ag * 1.15, rel=1e-3)
    # damping correction eta = sqrt(10 / 5.5) at 0.5 %
    assert s.sa([0.4], 0.005).sa_m_s2[0] == pytest.approx(ag * 1.15 * 2.5 * np.sqrt(10 / 5.5))
    # importance and type 2
    s2 = design.eurocode8(0.3, "C", 2, "III")
    assert s2.sa([0.2], 0.05).sa_m_s2[0] == pytest.approx(1.2 * 0.3 * G * 1.5 * 2.5)


def test_eurocode8_long_period_rule_flags():
    s = design.eurocode8(0.2, "B")
    v = s.sa([3.0, 4.0, 8.0], 0.005)
    assert list(v.extrapolated) == [False, False, True]
    # constant displacement beyond 4 s: Sa T^2 constant (the T_D branch continued)
    assert v.sa_m_s2[2] * 64 == pytest.approx(v.sa_m_s2[1] * 16)


def test_asce7_branches_and_sloshing_factor():
    s = design.asce7(1.0, 0.6, 8.0)
    v = s.sa([1e-12, 0.12, 0.3, 2.0, 16.0], 0.05).sa_m_s2 / G
    np.testing.assert_allclose(v, [0.4, 1.0, 1.0, 0.3, 0.6 * 8 / 256])
    assert s.sa([16.0], 0.005).sa_m_s2[0] / G == pytest.approx(1.5 * 0.6 * 8 / 256)  # ASCE 7-16 eq. 15.7-11
    assert not s.sa([100.0], 0.005).extrapolated[0]


@pytest.mark.parametrize("level", ["1", "2-I", "2-II"])
@pytest.mark.parametrize("ground", ["I", "II", "III"])
def test_jra_continuity_at_branch_points(level, ground):
    """The coefficients are consistent: every branch meets the next (JRA 2002 Part V, 4.2 and 6.4)."""
    s = design.jra(level, ground)
    c1, p1, lo, T1, plat, T2, num, p3 = design.JRA[(level, ground)]
    eps = 1e-9
    v = s.sa([T1 - eps if T1 > 0 else 1e-6, T1 + eps if T1 > 0 else 1e-6, T2 - eps, T2 + eps], 0.05).sa_m_s2
    assert v[0] == pytest.approx(v[1], rel=2e-3)
    assert v[2] == pytest.approx(v[3], rel=2e-3)
    assert v[1] / 0.01 == pytest.approx(plat, rel=2e-3)


def test_jra_values_and_corrections():
    s = design.jra("2-I", "II", "A")
    assert s.sa([1.0], 0.05).sa_m_s2[0] == pytest.approx(8.50)  # 850 gal plateau
    assert s.sa([2.0], 0.05).sa_m_s2[0] == pytest.approx(13.60 / 2.0)  # 1360 / T gal
    assert design.jra_damping_factor(0.005) == pytest.approx(1.75)
    assert design.jra("1", "II", "C").sa([0.5], 0.05).sa_m_s2[0] == pytest.approx(0.7 * 2.50)
    v = s.sa([3.0, 6.0], 0.005)
    assert v.extrapolated.tolist() == [False, True]
    assert v.sa_m_s2[1] == pytest.approx(v.sa_m_s2[0] / 4)
    with pytest.raises(InputError, match="level"):
        design.jra("3", "II")
    with pytest.raises(InputError, match="ground"):
        design.jra("1", "IV")


def test_user_table(tmp_path):
    f = tmp_path / "spec.csv"
    f.write_text("T,Sa\n0.1,0.5\n1.0,1.0\n10.0,0.1\n")
    s = design.read_table(f, damping=0.05, units="g")
    v = s.sa([1.0, np.sqrt(10.0), 20.0], 0.05)
    assert v.sa_m_s2[0] == pytest.approx(G)
    assert v.sa_m_s2[1] == pytest.approx(np.sqrt(0.1) * G)  # log-log interpolation
    assert v.extrapolated.tolist() == [False, False, True]
    assert v.sa_m_s2[2] == pytest.approx(0.1 * G / 4)
    with pytest.raises(InputError):
        design.from_table([1.0, 0.5], [1.0, 2.0])
