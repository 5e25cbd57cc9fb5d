"""Readers for ground-motion files, auto-detected from content.

Formats:

* ``knet`` -- NIED K-NET / KiK-net ASCII: 17 header lines, then integer counts;
  ``acc [gal] = (count - mean(count)) * A / B`` from ``Scale Factor A(gal)/B``.
  The header's ``Max. Acc. (gal)`` is reproduced (``tests/test_readers.py``).
* ``at2`` -- PEER NGA AT2: 4 header lines, ``NPTS = n, DT = dt SEC`` (NGA-West2) or
  ``n dt NPTS, DT`` (the pre-2010 NGA database), values in g.
* ``columns`` -- plain text/CSV columns: either a time column (``time_column``)
  or a time step (``dt``), the acceleration column(s) and the units (``g``,
  ``gal``, ``m/s2``).

Every error names the file and, where it applies, the line.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..units import GAL, G, acceleration_factor
from ..textio import read_text
from .record import Record

FORMATS = ("auto", "knet", "at2", "columns")
#: plausible time steps of an accelerogram [s] (100 kHz to 1 Hz sampling)
DT_RANGE_S = (1e-5, 1.0)
_KNET_COMPONENT = {"N-S": "NS", "E-W": "EW", "U-D": "UD", "1": "NS", "2": "EW", "3": "UD", "4": "NS", "5": "EW", "6": "UD"}


def detect_format(text: str) -> str:
    """``knet``, ``at2`` or ``columns`` from the first lines of a file."""
    head = text[:3000]
    if "Scale Factor" in head and "Sampling Freq" in head:
        return "knet"
    if re.search(r"NPTS\s*=", head, re.I) and re.search(r"DT\s*=", head, re.I):
        return "at2"
    if _AT2_OLD.search(head):
        return "at2"
    return "columns"


def read_record(
    path: str | Path,
    format: str = "auto",
    units: str | None = None,
    dt: float | None = None,
    time_column: int | None = None,
    column: int | None = None,
) -> Record:
    """Read one acceleration component from ``path`` (see module docstring).

    For ``columns``: ``column`` is the 0-based acceleration column (default: the
    last column, or column 1 with a time column 0); ``units`` is required.
    """
    p = Path(path)
    if format not in FORMATS:
        raise InputError("format", format, "one of " + ", ".join(FORMATS))
    try:  # a unit not known is refused whatever the format
        given = acceleration_factor(units) if units is not None else None
    except InputError as e:
        raise InputError(e.field, e.value, e.expected, source=str(p)) from None
    text = read_text(p, "record", fallback="latin-1")
    fmt = detect_format(text) if format == "auto" else format
    own = {"knet": ("gal", GAL, "K-NET"), "at2": ("g", G, "PEER AT2")}.get(fmt)
    if own is not None and given is not None and given != own[1]:  # the header's units are read; a different one given is a misunderstanding
        raise InputError("units", units, f"{own[0]} or not given: a {own[2]} file states its own units ({own[0]})", source=str(p))
    # a value beyond the float range once in m/s2 becomes inf (or nan), which Record refuses with its index: an input error, not a warning
    with np.errstate(over="ignore", invalid="ignore"):
        if fmt == "knet":
            rec = _read_knet(text, str(p))
        elif fmt == "at2":
            rec = _read_at2(text, str(p))
        else:
            rec = _read_columns(text, str(p), units, dt, time_column, column)
    lo, hi = DT_RANGE_S
    if not lo <= rec.dt <= hi:
        raise InputError("time step", rec.dt, f"in [{lo:g}, {hi:g}] s (an accelerogram's sampling)", source=str(p))
    if rec.pga == 0:
        raise InputError("acceleration", f"all {rec.n} samples are 0", "a record with motion (is it the right column or file?)", source=str(p))
    return rec


def _num(s: str, src: str, lineno: int, what: str) -> float:
    try:
        v = float(s)
    except ValueError:
        raise InputError(f"line {lineno}", s, f"a number ({what})", source=src) from None
    if not np.isfinite(v):
        raise InputError(f"line {lineno}", s, f"a finite number ({what})", source=src)
    return v


def _read_knet(text: str, src: str) -> Record:
    lines = text.splitlines()
    if len(lines) < 18:
        raise InputError("header", f"{len(lines)} lines", "17 K-NET header lines and data", source=src)
    hdr = {}
    for k, line in enumerate(lines[:17], start=1):
        key, val = line[:18].strip(), line[18:].strip()
        hdr[key] = (val, k)

    def field(name):
        if name not in hdr:
            raise InputError(f"header '{name}'", "missing", "present in a K-NET/KiK-net header", source=src)
        return hdr[name]

    fs_txt, ln = field("Sampling Freq(Hz)")
    fs = _num(fs_txt.lower().replace("hz", ""), src, ln, "sampling frequency [Hz]")
    if not fs > 0:
        raise InputError(f"line {ln}", fs_txt, "a sampling frequency > 0 Hz", source=src)
    if fs <= 0:
        raise InputError(f"line {ln}", fs_txt, "a sampling frequency > 0 Hz", source=src)
    sf_txt, ln = field("Scale Factor")
    m = re.match(r"\s*([0-9.eE+-]+)\s*\(gal\)\s*/\s*([0-9.eE+-]+)", sf_txt)
    if not m:
        raise InputError(f"line {ln}", sf_txt, "a scale factor 'A(gal)/B'", source=src)
    try:
        num, den = float(m.group(1)), float(m.group(2))
    except ValueError:
        raise InputError(f"line {ln}", sf_txt, "a scale factor 'A(gal)/B' of two numbers", source=src) from None
    if den == 0 or not (np.isfinite(num) and np.isfinite(den)):
        raise InputError(f"line {ln}", sf_txt, "a scale factor 'A(gal)/B' with finite A and B != 0", source=src)
    factor = num / den
    dur_txt, ln_d = field("Duration Time(s)")
    duration = _num(dur_txt, src, ln_d, "duration [s]")
    counts = []
    for k, line in enumerate(lines[17:], start=18):
        for tok in line.split():
            try:
                counts.append(int(tok))
            except ValueError:
                raise InputError(f"line {k}", tok, "an integer count", source=src) from None
    n_expect = int(round(duration * fs))
    if len(counts) < n_expect:
        raise InputError(
            "data", f"{len(counts)} samples", f"{n_expect} samples (Duration {duration:g} s x {fs:g} Hz): file truncated?", source=src
        )
    c = np.array(counts, dtype=float)
    acc_gal = (c - c.mean()) * factor
    comp_txt = hdr.get("Dir.", ("", 0))[0]
    meta = {"format": "knet", "scale_factor_gal_per_count": factor, "sampling_hz": fs}
    for key, name in (("Station Code", "station"), ("Origin Time", "origin_time"), ("Mag.", "magnitude")):
        if key in hdr:
            meta[name] = hdr[key][0]
    if "Max. Acc. (gal)" in hdr:
        meta["header_pga_m_s2"] = _num(hdr["Max. Acc. (gal)"][0], src, hdr["Max. Acc. (gal)"][1], "Max. Acc.") * GAL
    return Record(1.0 / fs, acc_gal * GAL, _KNET_COMPONENT.get(comp_txt, comp_txt or "unknown"), meta, src, ("K-NET counts - mean, x scale factor",))


#: the pre-2010 PEER NGA header line: ``  1999   0.0100    NPTS, DT``
_AT2_OLD = re.compile(r"^\s*([0-9]+)\s+([0-9.eE+-]+)\s+NPTS\s*,\s*DT\b", re.I | re.M)


def _read_at2(text: str, src: str) -> Record:
    lines = text.splitlines()
    hline = None
    for k, line in enumerate(lines[:10]):
        if re.search(r"NPTS\s*=", line, re.I) or _AT2_OLD.search(line):
            hline = k
            break
    if hline is None:
        raise InputError("header", "no NPTS line", "an AT2 header with 'NPTS = n, DT = dt SEC' (or the pre-2010 'n dt NPTS, DT')", source=src)
    m = re.search(r"NPTS\s*=\s*([0-9]+)\s*,?\s*DT\s*=\s*([0-9.eE+-]+)", lines[hline], re.I) or _AT2_OLD.search(lines[hline])
    if not m:
        raise InputError(f"line {hline + 1}", lines[hline].strip(), "'NPTS = n, DT = dt SEC'", source=src)
    try:
        npts, dt = int(m.group(1)), float(m.group(2))
    except ValueError:
        raise InputError(f"line {hline + 1}", lines[hline].strip(), "'NPTS = n, DT = dt SEC' with numbers", source=src) from None
    if not dt > 0:
        raise InputError(f"line {hline + 1}", dt, "DT > 0 s", source=src)
    kind = re.search(r"\b(VELOCITY|DISPLACEMENT)\s+TIME\s+SERIES\b", " ".join(lines[:hline]).upper())
    if kind:  # PEER's .VT2 / .DT2 share the AT2 layout: read as one, a velocity in cm/s without units came in as g
        ext = {"VELOCITY": "VT2", "DISPLACEMENT": "DT2"}[kind.group(1)]
        raise InputError("header", kind.group(0), f"an ACCELERATION TIME SERIES (this is PEER's {kind.group(1).lower()} file, .{ext}: give the record's .AT2)",
                         source=src)  # fmt: skip
    factor, unit = _at2_units(" ".join(lines[:hline]), src)
    vals = []
    for k, line in enumerate(lines[hline + 1 :], start=hline + 2):
        for tok in line.replace(",", " ").split():
            vals.append(_num(tok, src, k, "acceleration"))
    if len(vals) != npts:
        raise InputError("NPTS", npts, f"equal to the {len(vals)} values in the file (truncated or corrupt?)", source=src)
    title = lines[1].strip() if len(lines) > 1 else ""
    comp = title.split(",")[-1].strip() if "," in title else "unknown"
    return Record(dt, np.array(vals) * factor, comp, {"format": "at2", "title": title}, src, (f"AT2 values x {unit}",))


#: the units an AT2 header may state ("ACCELERATION TIME SERIES IN UNITS OF G"), spelled as
#: :func:`_at2_units` normalises them, and their factor to m/s^2
_AT2_UNITS = {"G": (G, "g"), "CM/S/S": (GAL, "gal"), "GAL": (GAL, "gal"), "M/S/S": (1.0, "m/s2")}


def _at2_units(header: str, src: str) -> tuple[float, str]:
    """The factor to m/s^2 and the name of the units an AT2 header states ("IN UNITS OF G", "IN
    CM/SEC/SEC", ...): g where it states none (PEER's files are in g). Units it states but this
    reader does not know are refused: before, anything but g or cm/s was read as g (a file in
    m/s/s came in 9.81 times too strong)."""
    head = header.upper()
    m = re.search(r"UNITS\s+OF\s+([A-Z/*^0-9.]+)", head) or re.search(r"\bIN\s+(G|GAL|CM/[A-Z/*^0-9.]+|M/[A-Z/*^0-9.]+)(?![A-Z])", head)
    if m is None:  # a title's own "IN" is no statement of units: only "UNITS OF x", or "IN" before a unit
        return G, "g"
    u = m.group(1).replace("SEC", "S").replace("**2", "2").replace("^2", "2").replace("/S2", "/S/S").rstrip(".")
    if u not in _AT2_UNITS:
        raise InputError("units", m.group(1), "an AT2 header's units of G, CM/S/S (gal) or M/S/S", source=src)
    return _AT2_UNITS[u]


def _read_columns(text, src, units, dt, time_column, column) -> Record:
    if units is None:
        raise InputError("units", None, "given for a plain column file: g, gal or m/s2", source=src)
    try:
        factor = acceleration_factor(units)
    except InputError as e:
        raise InputError(e.field, e.value, e.expected, source=src) from None
    rows = []
    first_line = None
    for k, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        toks = [t for t in re.split(r"[,\s;]+", line) if t]
        try:
            vals = [float(t) for t in toks]
        except ValueError:
            if not rows:
                continue  # header line
            bad = next(t for t in toks if not _is_float(t))
            raise InputError(f"line {k}", bad, "a number", source=src) from None
        if rows and len(vals) != len(rows[0][1]):
            raise InputError(f"line {k}", f"{len(vals)} columns", f"{len(rows[0][1])} columns like line {rows[0][0]}", source=src)
        nonfinite = [v for v in vals if not np.isfinite(v)]
        if nonfinite:
            raise InputError(f"line {k}", raw.strip(), "finite numbers (no NaN/inf)", source=src)
        rows.append((k, vals))
        first_line = first_line or k
    if len(rows) < 2:
        raise InputError("data", f"{len(rows)} rows", "at least 2 rows of numbers", source=src)
    data = np.array([r[1] for r in rows])
    ncol = data.shape[1]
    if time_column is None and ncol >= 2 and column != 0 and _first_column_is_uneven_time(data[:, 0], dt, src):
        time_column = 0  # an uneven time axis: refused below at its line, whether or not dt is given
    if time_column is None and dt is None:
        if ncol >= 2 and _looks_like_time(data[:, 0]):
            time_column = 0
        else:
            raise InputError("dt", None, "given (no time column detected)", source=src)
    if column is None:
        column = 1 if (time_column == 0 and ncol >= 2) else ncol - 1
    if not (0 <= column < ncol):
        raise InputError("column", column, f"in [0, {ncol - 1}]", source=src)
    if time_column is not None:
        if not (0 <= time_column < ncol) or time_column == column:
            raise InputError("time_column", time_column, f"in [0, {ncol - 1}] and not the acceleration column", source=src)
        t = data[:, time_column]
        steps = np.diff(t)
        if np.any(steps <= 0):
            k = rows[int(np.flatnonzero(steps <= 0)[0]) + 1][0]
            raise InputError(f"line {k}", float(t[np.flatnonzero(steps <= 0)[0] + 1]), "a time after the previous line's", source=src)
        dt_t = float(np.median(steps))
        if np.max(np.abs(steps - dt_t)) > 1e-3 * dt_t:
            j = int(np.argmax(np.abs(steps - dt_t)))
            raise InputError(f"line {rows[j + 1][0]}", f"a time step of {steps[j]:g} s", f"the record's uniform time step {dt_t:g} s "
                             "(the tool reads evenly sampled records: resample an uneven one first)", source=src)  # fmt: skip
        if dt is not None and abs(dt - dt_t) > 1e-6 * dt_t:
            raise InputError("dt", dt, f"equal to the file's time step {dt_t:g} s", source=src)
        dt = float(np.round(dt_t, 12))
    meta = {"format": "columns", "units": units, "column": column}
    return Record(float(dt), data[:, column] * factor, "unknown", meta, src, (f"columns x {units}",))


def _is_float(t: str) -> bool:
    try:
        float(t)
        return True
    except ValueError:
        return False


#: a first column within this many steps of an even time axis is one, rounded to its printed digits
#: (1/300 s printed to 3 decimals strays 0.15 steps); farther, it is an uneven record's time
ROUNDED_TIME_STEPS = 0.25


def _even_within_rounding(t: np.ndarray, step: float) -> bool:
    """``t`` lies within ``ROUNDED_TIME_STEPS`` of an even axis of ``step`` from its first time."""
    return bool(np.max(np.abs(t - t[0] - step * np.arange(t.size))) <= ROUNDED_TIME_STEPS * step)


def _first_column_is_uneven_time(t0: np.ndarray, dt: float | None, src: str) -> bool:
    """Whether a first column that is not the acceleration is an uneven time axis (to be refused
    at its line). It is one where it never decreases and increases on nearly every line (no
    acceleration does, over 10 or more samples) but strays from an even axis by more than its
    printed digits would (``ROUNDED_TIME_STEPS``). An even or rounded time axis is checked
    against a ``dt`` given beside it (refused if they differ; a column of sample numbers aside);
    a rounded one without dt asks for it."""
    if _looks_like_time(t0):
        if dt is not None:
            step = float(np.median(np.diff(t0)))
            counts = bool(np.all(t0 == np.round(t0))) and step == 1.0  # a column of sample numbers, not of times
            if not counts and abs(step - dt) > 1e-6 * step:
                raise InputError("dt", dt, f"the step of the file's time axis (column 0: {step:g} s); leave dt out to take it from the file", source=src)
        return False
    d = np.diff(t0)
    if not (t0.size >= 10 and np.all(d >= 0) and np.mean(d > 0) > 0.9):
        return False  # not a time axis at all
    step = float(t0[-1] - t0[0]) / (t0.size - 1)
    if not _even_within_rounding(t0, step):
        return True
    if dt is None:
        raise InputError("dt", None, f"given: column 0 is a time axis rounded to its printed digits (a step of about {step:.6g} s)", source=src)
    if not _even_within_rounding(t0, float(dt)):
        raise InputError("dt", dt, f"the step of the file's time axis (column 0, rounded to its printed digits: about {step:.6g} s)", source=src)
    return False


def _looks_like_time(c: np.ndarray) -> bool:
    d = np.diff(c)
    return bool(c.size > 2 and np.all(d > 0) and np.max(np.abs(d - d.mean())) < 1e-3 * abs(d.mean()))
