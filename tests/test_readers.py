"""Ground-motion readers and processing on real records (tests/data/README.md gives provenance)."""

import math
from pathlib import Path

import numpy as np
import pytest

from reservoir_slosh.errors import InputError
from reservoir_slosh.motion.readers import detect_format, read_record
from reservoir_slosh.motion.record import Record
from reservoir_slosh.units import G

DATA = Path(__file__).parent / "data"

# header PGA [gal] of each K-NET/KiK-net file; AT2 PGA [g] from the PEER flatfile (shared/data/README.md)
KNET_PGA_GAL = {
    "AOM0170806140843.NS": 20.557,
    "AOM0170806140843.EW": 16.452,
    "AOM0170806140843.UD": 6.922,
    "AICH040010061330.NS2": 5.605,
    "AICH040010061330.EW2": 3.896,
    "AICH040010061330.UD2": 1.488,
}
AT2_PGA_G = {"RSN1106_KOBE_KJM000.AT2": 0.8342, "RSN1106_KOBE_KJM090.AT2": 0.6297}


@pytest.mark.parametrize("name, pga_gal", KNET_PGA_GAL.items())
def test_knet_header_pga_reproduced(name, pga_gal):
    r = read_record(DATA / name)
    assert r.metadata["format"] == "knet"
    # the header's Max. Acc. is given to 3 decimals in gal
    assert r.pga / 0.01 == pytest.approx(pga_gal, abs=0.0015)
    assert r.metadata["header_pga_m_s2"] == pytest.approx(pga_gal * 0.01)
    assert r.component in ("NS", "EW", "UD")


@pytest.mark.parametrize("name, pga_g", AT2_PGA_G.items())
def test_at2_pga(name, pga_g):
    r = read_record(DATA / name)
    assert r.n == 7500 and r.dt == pytest.approx(0.02)
    assert r.pga / G == pytest.approx(pga_g, abs=5e-5)


def test_units_given_for_a_file_that_states_its_own():
    """A K-NET or AT2 file's header gives its units: the same units given again read the same
    record; other units, or units that do not exist, are refused with the reason (before, any
    --units was ignored there without a word, "parsec" included)."""
    at2, knet = DATA / "RSN1106_KOBE_KJM000.AT2", DATA / "AOM0170806140843.NS"
    assert read_record(at2, units="g").pga == read_record(at2).pga
    assert read_record(knet, units="gal").pga == read_record(knet).pga
    with pytest.raises(InputError, match="a PEER AT2 file states its own units"):
        read_record(at2, units="gal")
    with pytest.raises(InputError, match="a K-NET file states its own units"):
        read_record(knet, units="m/s2")
    with pytest.raises(InputError, match="must be one of"):
        read_record(at2, units="parsec")


def test_columns_with_time_column():
    r = read_record(DATA / "elcentro1940_NS_g.dat", units="g")
    assert r.dt == pytest.approx(0.02, rel=1e-9)
    assert r.pga / G == pytest.approx(0.3487, abs=5e-4)
    assert detect_format((DATA / "elcentro1940_NS_g.dat").read_text()) == "columns"


def test_columns_dt_and_units(tmp_path):
    f = tmp_path / "a.csv"
    f.write_text("acc_gal\n0\n10\n-20\n5\n")
    r = read_record(f, units="gal", dt=0.01)
    assert r.pga == pytest.approx(0.2)
    assert r.dt == 0.01


@pytest.mark.parametrize(
    "content, kwargs, needle",
    [
        ("0 0.1\n0.01 abc\n", dict(units="g"), "line 2"),
        ("0 0.1\n0.01 nan\n0.02 0.1\n", dict(units="g"), "line 2"),
        ("0 0.1\n0.01 0.2\n", dict(), "units"),
        ("0 0.1\n0.01 0.2\n", dict(units="furlongs"), "units"),
        ("0 0.1\n0.01 0.2 0.3\n", dict(units="g"), "columns"),
        ("0.1\n0.2\n0.3\n", dict(units="g"), "dt"),
        ("0 0.1\n0.02 0.2\n0.01 0.2\n", dict(units="g", time_column=0), "line 3"),
        ("0 0.1\n0.01 1e308\n0.02 0.2\n", dict(units="g", time_column=0), "record.acc[1]"),  # finite in g, beyond the float range in m/s2
    ],
)
@pytest.mark.filterwarnings("error")  # an input error, not a numpy warning on the way to it
def test_malformed_columns(tmp_path, content, kwargs, needle):
    f = tmp_path / "bad.txt"
    f.write_text(content)
    with pytest.raises(InputError) as e:
        read_record(f, **kwargs)
    assert needle in str(e.value) and str(f) in str(e.value)


def test_truncated_knet(tmp_path):
    lines = (DATA / "AOM0170806140843.NS").read_text().splitlines()
    f = tmp_path / "trunc.NS"
    f.write_text("\n".join(lines[:500]))
    with pytest.raises(InputError, match="truncated"):
        read_record(f)
    bad = tmp_path / "bad.NS"
    bad.write_text("\n".join(lines[:30] + ["  12 x4 5"] + lines[31:]))
    with pytest.raises(InputError, match="line 31"):
        read_record(bad)


def test_at2_npts_mismatch(tmp_path):
    lines = (DATA / "RSN1106_KOBE_KJM000.AT2").read_text().splitlines()
    f = tmp_path / "short.AT2"
    f.write_text("\n".join(lines[:-10]))
    with pytest.raises(InputError, match="NPTS"):
        read_record(f)


def _sine(T=2.0, dt=0.01, dur=60.0, amp=1.0):
    t = np.arange(0, dur, dt)
    return Record(dt, amp * np.sin(2 * np.pi * t / T))


def test_processing_steps():
    r = _sine()
    assert r.scaled_to_pga(3.0).pga == pytest.approx(3.0)
    shifted = Record(r.dt, r.acc + 0.5 + 0.01 * r.time)
    assert abs(shifted.baseline_corrected(1).acc.mean()) < 1e-12
    # zero-phase band-pass leaves a mid-band sine unchanged (amplitude and phase) away from the ends
    bp = r.bandpassed(0.05, 5.0)
    mid = slice(1000, 5000)
    np.testing.assert_allclose(bp.acc[mid], r.acc[mid], atol=0.01)
    # resampling keeps the waveform
    rs = r.resampled(0.02)
    assert rs.dt == 0.02 and rs.pga == pytest.approx(1.0, abs=0.01)
    assert len(rs.history) == 1


def test_projection_onto_azimuth():
    ns = read_record(DATA / "AOM0170806140843.NS")
    ew = read_record(DATA / "AOM0170806140843.EW")
    np.testing.assert_allclose(ns.projected(ew, 0.0).acc, ns.acc[: min(ns.n, ew.n)])
    np.testing.assert_allclose(ns.projected(ew, 90.0).acc, ew.acc[: min(ns.n, ew.n)], atol=1e-15)
    p45 = ns.projected(ew, 45.0).acc
    np.testing.assert_allclose(p45, (ns.acc + ew.acc) / math.sqrt(2.0))
    with pytest.raises(InputError):
        ns.projected(ew.resampled(0.02), 30.0)


@pytest.mark.parametrize(("units", "factor"), [("UNITS OF G", 9.81), ("UNITS OF CM/SEC/SEC", 0.01), ("UNITS OF CM/S/S", 0.01), ("IN CM/S2", 0.01),
                                               ("UNITS OF M/S/S", 1.0), ("UNITS OF M/SEC**2", 1.0), ("UNITS OF GAL", 0.01)])  # fmt: skip
def test_an_at2_header_s_units_are_read_as_it_states_them(tmp_path, units, factor):
    """An AT2 header's units: before, anything but g, cm/s or gal was read as g (a file in m/s/s
    came in 9.81 times too strong); a title holding " IN " is not a statement of units."""
    lines = (DATA / "RSN1106_KOBE_KJM000.AT2").read_text().splitlines()
    lines[1] = "Kobe Japan, recorded IN KOBE, 1/16/1995, KJMA, 0"
    lines[2] = lines[2].replace("UNITS OF G", units)
    (tmp_path / "r.AT2").write_text("\n".join(lines) + "\n")
    g = read_record(DATA / "RSN1106_KOBE_KJM000.AT2")
    r = read_record(tmp_path / "r.AT2")
    assert r.pga == pytest.approx(g.pga / 9.81 * factor, rel=1e-12)


def test_an_at2_header_s_unknown_units_are_refused(tmp_path):
    lines = (DATA / "RSN1106_KOBE_KJM000.AT2").read_text().splitlines()
    lines[2] = lines[2].replace("UNITS OF G", "UNITS OF FURLONGS")
    (tmp_path / "r.AT2").write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match=r"r.AT2: units: must be an AT2 header's units of G, CM/S/S \(gal\) or M/S/S, got 'FURLONGS'"):
        read_record(tmp_path / "r.AT2")


def test_a_peer_velocity_or_displacement_file_is_refused_as_no_acceleration(tmp_path):
    """PEER's .VT2 and .DT2 files share the AT2 layout. Their header's units (CM/S, CM) were
    refused as unknown units; a header naming the series but no units ("VELOCITY TIME SERIES") was
    read as an acceleration in g. Now the kind of series is read first."""
    lines = (DATA / "RSN1106_KOBE_KJM000.AT2").read_text().splitlines()
    for head, ext in (("VELOCITY TIME SERIES IN UNITS OF CM/S", "VT2"), ("DISPLACEMENT TIME SERIES IN UNITS OF CM", "DT2"),
                      ("VELOCITY TIME SERIES", "VT2")):  # fmt: skip
        lines[2] = head
        (tmp_path / "r.AT2").write_text("\n".join(lines) + "\n")
        with pytest.raises(InputError, match=rf"r.AT2: header: must be an ACCELERATION TIME SERIES \(this is PEER's \w+ file, .{ext}: give the record's .AT2\)"):
            read_record(tmp_path / "r.AT2")


def test_a_taper_brings_both_ends_to_rest_and_leaves_the_middle():
    """``taper_s`` (docs/tier1.md, "Record processing"): a half-cosine over 0.5 s at each end."""
    r = read_record(DATA / "RSN1106_KOBE_KJM000.AT2").windowed(2.0, 12.0)
    t = r.tapered(0.5)
    k = int(round(0.5 / r.dt))
    assert t.acc[0] == 0.0 and t.acc[-1] == 0.0 and abs(r.acc[-1]) > 1.0  # the cut window ended at 1.46 m/s2
    assert np.array_equal(t.acc[k:-k], r.acc[k:-k])
    assert np.all(np.abs(t.acc[:k]) <= np.abs(r.acc[:k])) and np.all(np.abs(t.acc[-k:]) <= np.abs(r.acc[-k:]))
    assert r.tapered(0.0) is r


def _columns(path, t, a):
    path.write_text("".join(f"{x:.6f} {y:.6e}\n" for x, y in zip(t, a)))
    return path


def test_an_uneven_time_axis_is_refused_even_with_dt_given(tmp_path):
    """A two-column file whose times jump half a step at 5 s, repeat one time, or fall at random
    was refused "dt: must be given (no time column detected)"; given dt as that asked, the reader
    took the accelerations as evenly sampled and ignored the times: a spectrum of a record sampled
    as it was not. Now each is refused at its line, with or without dt, saying to resample. A time
    axis rounded to its printed digits (300 Hz to 3 decimals) is an even one: read at the dt given,
    and a dt it contradicts is refused."""
    t = np.arange(0.0, 20.0, 0.01)
    a = 0.1 * np.sin(2 * np.pi * t)
    jump, dup = t.copy(), t.copy()
    jump[500:] += 0.005
    dup[100] = dup[99]
    rand = np.cumsum(np.random.default_rng(1).uniform(0.005, 0.015, t.size))  # steps 0.005-0.015 s
    for name, times, needle in (("jump", jump, "line 501: must be the record's uniform time step"), ("dup", dup, "line 101: must be a time after"),
                                ("rand", rand, "resample an uneven one first")):  # fmt: skip
        f = _columns(tmp_path / f"{name}.txt", times, a)
        for kw in ({}, {"dt": 0.01}):
            with pytest.raises(InputError) as e:
                read_record(f, units="g", **kw)
            assert needle in str(e.value), (name, kw, str(e.value))
    t300 = np.arange(0.0, 20.0, 1 / 300)
    f = tmp_path / "r300.txt"
    f.write_text("".join(f"{x:.3f} {0.1 * math.sin(2 * math.pi * x):.6e}\n" for x in t300))
    with pytest.raises(InputError, match="rounded to its printed digits"):
        read_record(f, units="g")
    with pytest.raises(InputError, match="the step of the file's time axis"):
        read_record(f, units="g", dt=0.01)
    r = read_record(f, units="g", dt=1 / 300)
    assert r.dt == pytest.approx(1 / 300) and r.acc.size == t300.size
    even = read_record(_columns(tmp_path / "even.txt", t, a), units="g", dt=0.01)  # an even time axis with dt: as before
    assert even.dt == 0.01 and even.pga == pytest.approx(0.1 * G, rel=1e-6)


def test_a_dt_the_files_time_axis_contradicts_is_refused(tmp_path):
    """The SCT record's time column steps 0.02 s; given dt 0.01 the reader took dt and ignored the
    column: the record at twice its speed, every period of its spectrum halved. Now refused naming
    the file's step; a dt equal to it, and a first column of sample numbers, read as before."""
    sct = Path(__file__).resolve().parent.parent / "configs" / "records" / "mexico1985_SCT_t_NS_EW_V_g.txt"
    with pytest.raises(InputError, match=r"column 0: 0\.02 s"):
        read_record(sct, units="g", dt=0.01)
    assert read_record(sct, units="g", dt=0.02).dt == read_record(sct, units="g").dt == 0.02
    f = tmp_path / "numbered.txt"
    f.write_text("".join(f"{k} {0.1 * math.sin(0.3 * k):.6e}\n" for k in range(1, 200)))
    assert read_record(f, units="g", dt=0.01).dt == 0.01
