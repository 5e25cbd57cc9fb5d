"""Inventory CSV: schema, column-name mapping (English and Japanese) and row-level validation.

One row per pond. Columns (case-insensitive; Japanese names in ``JAPANESE``):

=================  ======  ==========================================================
column             unit    meaning
=================  ======  ==========================================================
id                 --      unique pond identifier (required)
name               --      name (optional)
lat, lon           deg     location (optional; enables the map plot)
bottom_width       m       bed width L (or give surface_width)
surface_width      m       free-surface width W at still water
depth              m       still-water depth h (or water_level and bottom_level)
water_level        m       still-water elevation (any datum)
bottom_level       m       bed elevation (same datum)
slope              deg|1:n wall angle from vertical, or bank slope ``1:n`` (required)
slope_right        deg|1:n right bank, if different
freeboard          m       crest above still water (or crest_level with water_level)
crest_level        m       crest elevation (same datum as water_level)
length             m       pond length along the embankment (optional)
azimuth_deg        deg     section azimuth (optional, for record projection)
spectrum           --      site ground motion reference (else the ``--spectrum`` default):
                           ``jra:LEVEL:GROUND:ZONE`` (e.g. ``jra:2-I:II:A``),
                           ``ec8:AGR_G:GROUND:TYPE:IMPORTANCE`` (e.g. ``ec8:0.3:C:1:II``),
                           ``asce7:SDS:SD1:TL`` (e.g. ``asce7:1.0:0.6:8``),
                           ``table:FILE[:DAMPING[:UNITS]]``, ``record:FILE[:UNITS]``
                           (files relative to the inventory)
record             --      accelerogram file for Tier 2 (relative to the inventory; read
                           with the ``--record-config`` options), else ``--record``
=================  ======  ==========================================================

Encodings: UTF-8 (an Excel BOM is fine), UTF-16 and CP932/Shift-JIS are detected
(``textio``; ``--encoding`` names another). Columns the schema does not have are ignored
with a warning (real inventories carry many). Every bad row is reported (row number, column,
value, why) and left out; the good rows are screened.
"""

from __future__ import annotations

import csv
import io
import math
import re
import unicodedata
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..runfolder import atomic_writer
from ..textio import MAX_TEXT_BYTES, read_text
from ..geometry import LENGTH_RANGE_M, trapezoid_bottom_width, trapezoid_surface_width
from ..units import NEAR_VERTICAL_DEG, parse_slope

#: the longest value [characters] an inventory cell may hold (a name, an id, a file path); a longer one is
#: that row's error, not the file's
MAX_CELL_CHARS = 1000

COLUMNS = (
    "id", "name", "lat", "lon", "bottom_width", "surface_width", "depth", "water_level", "bottom_level",
    "slope", "slope_right", "freeboard", "crest_level", "length", "azimuth_deg", "spectrum", "record",
)  # fmt: skip

#: documented Japanese column names (ため池台帳 style) -> schema column
JAPANESE = {
    "番号": "id", "ため池番号": "id", "コード": "id",
    "名称": "name", "ため池名": "name",
    "緯度": "lat", "経度": "lon",
    "底幅": "bottom_width", "水面幅": "surface_width", "満水面幅": "surface_width",
    "水深": "depth", "満水位": "water_level", "常時満水位": "water_level", "底高": "bottom_level", "池底標高": "bottom_level",
    "法勾配": "slope", "上流法勾配": "slope", "右岸法勾配": "slope_right",
    "余裕高": "freeboard", "堤頂標高": "crest_level", "堤長": "length", "方位": "azimuth_deg", "スペクトル": "spectrum", "地震動": "record",
}  # fmt: skip


@dataclass
class Inventory:
    """Validated rows as column arrays (SI units; angles in degrees from vertical)."""

    path: Path
    row: np.ndarray  # 1-based data row number in the file (header = row 1 -> data start at 2)
    id: list
    name: list
    lat: np.ndarray
    lon: np.ndarray
    bottom_width: np.ndarray
    depth: np.ndarray
    theta_left: np.ndarray
    theta_right: np.ndarray
    freeboard: np.ndarray
    length: np.ndarray
    azimuth_deg: np.ndarray
    spectrum: list
    record: list  # the row's accelerogram file for Tier 2 ("" if none)

    def __len__(self) -> int:
        return len(self.id)

    def take(self, idx) -> "Inventory":
        idx = np.asarray(idx, dtype=int)
        pick = lambda v: [v[i] for i in idx] if isinstance(v, list) else v[idx]  # noqa: E731
        return Inventory(self.path, **{k: pick(getattr(self, k)) for k in self.__dataclass_fields__ if k != "path"})


@dataclass(frozen=True)
class RowError:
    row: int
    column: str
    value: str
    why: str
    id: str = ""  # the row's pond id as the file gives it ("" if it gives none)


def _canon(name: str) -> str:
    n = name.strip().lstrip("\ufeff")
    if n in JAPANESE:
        return JAPANESE[n]
    return n.lower().replace(" ", "_")


#: the unit a column's values are read in, where a header may name it: ``depth (m)``, ``水深（m）``,
#: ``freeboard_m``, ``azimuth [deg]``
_LENGTHS = ("bottom_width", "surface_width", "depth", "water_level", "bottom_level", "freeboard", "crest_level", "length")
UNITS = {**{c: ("m", "メートル") for c in _LENGTHS}, **{c: ("deg", "°", "度") for c in ("lat", "lon", "azimuth_deg", "slope", "slope_right")}}
_UNIT_SUFFIX = re.compile(r"^(.+?)\s*(?:[(\[]\s*([^)\]]*?)\s*[)\]]|_(m|deg))$")


def _column(header: str) -> tuple[str, str | None]:
    """The schema column a header names, and the problem with its unit (None if none): a header
    may carry the unit the column is read in (``depth (m)``, ``水深（m）``, ``freeboard_m``); any
    other unit (``depth (ft)``, ``水深(cm)``) is refused, never read as metres."""
    c = _canon(header)
    if c in COLUMNS:
        return c, None
    m = _UNIT_SUFFIX.match(unicodedata.normalize("NFKC", header).strip().lstrip("\ufeff"))
    if m is None:
        return c, None
    base, unit = _canon(m.group(1)), (m.group(2) or m.group(3) or "").strip()
    if base not in UNITS:
        return c, None
    if unit.lower() in UNITS[base]:
        return base, None
    if base in ("slope", "slope_right"):  # 法勾配(割): its bare numbers would be read as degrees
        return base, f"{header!r}: the screen reads {base} as degrees from the vertical, or as 1:n or n割m分 written in each cell; name it {base}"
    return base, f"{header!r}: the screen reads {base} in {UNITS[base][0]}; convert the column, or name it {base}"


def read_inventory(path: str | Path, default_spectrum: str | None = None, encoding: str | None = None) -> tuple[Inventory, list[RowError], list[str]]:
    """Read and validate an inventory CSV; returns the good rows, every row error and the
    warnings about the file (columns it does not use). Steps: :func:`read_table` (decoding,
    header), :func:`_Columns` (the raw column values), the numeric and slope columns, the
    derived geometry (:func:`_derive`), the spectrum references."""
    p = Path(path)
    header, rows = read_table(p, encoding)
    cols, warnings = _header(header, p)
    c = _Columns(cols, rows)
    errors, bad = c.errors, c.bad
    _unique_ids(c)
    lat = c.num("lat", check=lambda a: np.abs(a) <= 90, why="latitude in [-90, 90] deg")
    lon = c.num("lon", check=lambda a: np.abs(a) <= 180, why="longitude in [-180, 180] deg")
    dims = _dimensions(c)
    length = c.num("length", check=lambda a: (a > 0) & (a <= LENGTH_RANGE_M[1]), why=f"in (0, {LENGTH_RANGE_M[1]:g}] m (a physical reservoir)")
    az = c.num("azimuth_deg", check=lambda a: np.abs(a) <= 360, why="in [-360, 360] deg")
    thl = _slopes(c.text("slope"), "slope", errors, bad, True, warnings)
    thr = _slopes(c.text("slope_right"), "slope_right", errors, bad, False, warnings)
    thr = np.where(np.isnan(thr), thl, thr)
    L, h, fb = _derive(c, dims, thl, thr)
    spec = _spectra(c, default_spectrum)
    good = np.flatnonzero(~bad)
    n = c.n
    inv = Inventory(
        p, np.arange(2, n + 2), c.text("id"), c.text("name"), lat, lon, L, h, thl, thr, fb, length, np.nan_to_num(az), spec,
        c.text("record"),
    ).take(good)  # fmt: skip
    ids = c.text("id")
    errors = sorted((replace(e, id=ids[e.row - 2]) if 0 <= e.row - 2 < n else e for e in errors), key=lambda e: e.row)
    return inv, errors, warnings


def read_table(p: Path, encoding: str | None = None) -> tuple[list[str], list[list[str]]]:
    """The header and the data rows of an inventory CSV (any encoding of :mod:`~reservoir_slosh.textio`)."""
    text = read_text(p, "inventory", encoding)
    delimiter = _delimiter(text)
    limit = csv.field_size_limit(MAX_TEXT_BYTES)  # a cell longer than csv's 128 KiB default is its row's error (_Columns), not the file's
    try:
        rd = list(csv.reader(io.StringIO(text, newline=""), delimiter=delimiter))
    except csv.Error as e:
        raise InputError("inventory", f"malformed CSV ({e})", "a CSV file with a header row", source=str(p)) from None
    finally:
        csv.field_size_limit(limit)
    rd = [r for r in rd if any(x.strip() for x in r)]
    if delimiter != "," and rd:  # a spreadsheet that separates by ';' writes decimal commas: 4,0 and 1:2,5 are 4.0 and 1:2.5
        numeric = [k for k, c in enumerate(_column(h)[0] for h in rd[0]) if c in COLUMNS and c not in ("id", "name", "spectrum", "record")]
        for r in rd[1:]:
            for k in numeric:
                if k < len(r):
                    r[k] = _DECIMAL_COMMA.sub(r"\1.\2", r[k])
    if not rd:
        raise InputError("inventory", "an empty file", "a header row and data rows", source=str(p))
    if len(rd) == 1:
        raise InputError("inventory", "a header row only", "a header row and at least one data row (one pond per row)", source=str(p))
    return rd[0], rd[1:]


#: an id kept as its own folder name (batch.tier2.safe_name: any other is hashed)
_FOLDER_NAME = re.compile(r"[A-Za-z0-9._-]+")
#: a slope cell that is a plain number (degrees), not a 1:n or a 割 slope
_BARE_NUMBER = re.compile(r"[+]?[0-9]*\.?[0-9]+")
#: a number (or the n of a slope 1:n) written with a decimal comma, the whole cell
_DECIMAL_COMMA = re.compile(r"^(\s*(?:1\s*:\s*)?[+-]?[0-9]*),([0-9]+\s*)$")


def _delimiter(text: str) -> str:
    """The inventory's separator: a comma, or where the header line holds none, a semicolon or a
    tab (a spreadsheet in a locale whose decimal mark is the comma saves CSV with ';')."""
    end = text.find("\n")
    head = text if end < 0 else text[:end]  # the first line only (no copy of the rest of a large file)
    if "," in head:
        return ","
    return max((";", "\t"), key=head.count) if (";" in head or "\t" in head) else ","


def _header(header: list[str], p: Path) -> tuple[list[str], list[str]]:
    """Schema names of the header's columns; columns the schema does not have are ignored with a warning."""
    named = [_column(h) for h in header]
    units = [why for _, why in named if why]
    if units:
        raise InputError("inventory header", "; ".join(units), "columns in the units the screen reads (docs/screening.md)", source=str(p))
    cols = [c for c, _ in named]
    if "id" not in cols:
        raise InputError("inventory header", ", ".join(header[:8]), "a header with an 'id' column (docs/screening.md)", source=str(p))
    dup = sorted({c for c in cols if c in COLUMNS and cols.count(c) > 1})
    if dup:
        raise InputError("inventory header", ", ".join(dup), "each column once (these appear twice, possibly under English and Japanese names)", source=str(p))
    unknown = [h for h, c in zip(header, cols) if c not in COLUMNS]
    warnings = [f"{p.name}: column(s) not used by the screen, ignored: " + ", ".join(repr(u) for u in unknown)] if unknown else []
    return cols, warnings


class _Columns:
    """The raw text columns of an inventory and the row errors found while parsing them."""

    def __init__(self, cols: list[str], rows: list[list[str]]):
        self.idx = {c: i for i, c in enumerate(cols) if c in COLUMNS}
        self.rows = rows
        self.n = len(rows)
        self.width = len(cols)
        self.errors: list[RowError] = []
        self.bad = np.zeros(self.n, bool)
        uniform = all(len(r) == self.width for r in rows)
        self._columns = [list(c) for c in zip(*rows)] if (uniform and rows) else None
        for k, r in enumerate(rows):
            if len(r) != self.width:
                self.fail(k, "*", f"{len(r)} fields", f"expected {self.width} fields like the header")
            if sum(map(len, r)) <= MAX_CELL_CHARS:
                continue  # no cell of the row can be too long (the common case, one C-level sum per row)
            long = next((c for c, i in self.idx.items() if i < len(r) and len(r[i]) > MAX_CELL_CHARS), None)  # the columns the screen reads
            if long is not None and not self.bad[k]:
                self.fail(k, long, f"{len(r[self.idx[long]]):,} characters", f"a value of at most {MAX_CELL_CHARS:,} characters")

    def fail(self, k: int, column: str, value: str, why: str) -> None:
        self.errors.append(RowError(k + 2, column, value, why))
        self.bad[k] = True

    def text(self, name: str) -> list[str]:
        i = self.idx.get(name)
        if i is None:
            return [""] * self.n
        if self._columns is not None:
            return list(map(str.strip, self._columns[i]))
        return [r[i].strip() if i < len(r) else "" for r in self.rows]

    def num(self, name: str, required: bool = False, check=None, why: str = "") -> np.ndarray:
        """A numeric column (NaN where empty); a value that is not a finite number, or fails
        ``check``, is a row error."""
        raw = self.text(name)
        try:
            out = np.array(raw, dtype=float) if all(raw) else np.array([float(x) if x else np.nan for x in raw])
            for k in np.flatnonzero(~np.isfinite(out) & np.array([bool(x) for x in raw])):
                self.fail(k, name, raw[k], "a finite number")
        except ValueError:
            out = np.full(self.n, np.nan)
            for k, x in enumerate(raw):
                if not x:
                    continue
                try:
                    v = float(unicodedata.normalize("NFKC", x))  # ４．０, as a Japanese spreadsheet may write 4.0 (float takes ４０ itself)
                    if not math.isfinite(v):
                        raise ValueError
                    out[k] = v
                except ValueError:
                    self.fail(k, name, x, "a number")
        if required:
            for k in np.flatnonzero(np.isnan(out) & ~self.bad):
                if not raw[k]:
                    self.fail(k, name, "", "required")
        if check is not None:
            with np.errstate(invalid="ignore"):
                m = ~np.isnan(out) & ~check(out)
            for k in np.flatnonzero(m & ~self.bad):
                self.fail(k, name, raw[k], why)
        return out


def _unique_ids(c: _Columns) -> None:
    """Every id given once, and an id that is its own folder name (letters, digits, ``-_.``:
    ``batch.tier2.safe_name`` hashes any other) compared ignoring case: such ids differing only in
    case would share a pond's folder (tier2/<id>/, configs/<id>.yaml) on a case-insensitive file
    system (Windows, macOS), one pond's answer written over the other's."""
    seen: dict[str, int] = {}
    for k, v in enumerate(c.text("id")):
        if not v:
            c.fail(k, "id", "", "required")
        elif v in seen:
            c.fail(k, "id", v, f"unique (also on row {seen[v]})")
        else:
            seen[v] = k + 2
    if len({v.lower() for v in seen}) == len(seen):
        return  # no two ids differ only in case: the common case, one set and no pattern per id
    first: dict[str, tuple[int, str]] = {}
    for v, row in seen.items():  # in row order
        if _FOLDER_NAME.fullmatch(v):
            if v.lower() in first:
                was, other = first[v.lower()]
                c.fail(row - 2, "id", v, f"unique (also on row {was} as '{other}': ids differing only in case share a folder on Windows and macOS)")
            else:
                first[v.lower()] = (row, v)


def _dimensions(c: _Columns) -> dict:
    """The dimension columns as given [m] (NaN where empty)."""
    return {
        "L": c.num("bottom_width", check=lambda a: a >= 0, why=">= 0 m"),
        "W": c.num("surface_width", check=lambda a: a > 0, why="> 0 m"),
        "h": c.num("depth", check=lambda a: a > 0, why="> 0 m"),
        "wl": c.num("water_level"),
        "bl": c.num("bottom_level"),
        "fb": c.num("freeboard", check=lambda a: a >= 0, why=">= 0 m"),
        "cl": c.num("crest_level"),
    }


def _derive(c: _Columns, d: dict, thl, thr):
    """Bed width, depth and freeboard [m] of every row from whichever columns it gives, within the
    plausibility bounds of :data:`~reservoir_slosh.geometry.LENGTH_RANGE_M`."""
    lo, hi = LENGTH_RANGE_M
    rng = f"in [{lo:g}, {hi:g}] m (a physical reservoir section)"
    W = d["W"]
    h = np.where(np.isnan(d["h"]), d["wl"] - d["bl"], d["h"])
    fb = np.where(np.isnan(d["fb"]), d["cl"] - d["wl"], d["fb"])
    with np.errstate(invalid="ignore", over="ignore"):  # an absurd row overflows here and is refused by the checks below
        L = np.where(np.isnan(d["L"]), trapezoid_bottom_width(W, h, thl, thr), d["L"])
        width = trapezoid_surface_width(L, h, thl, thr)
        suspect = ~((h >= lo) & (h <= hi) & (L >= 0) & (width <= hi) & (fb >= 0) & (fb <= hi) & ((L > 0) | ((thl > 0) & (thr > 0))))
    for k in np.flatnonzero(suspect & ~c.bad):  # the rows that fail a check, in the order of the checks
        if not (h[k] > 0):
            c.fail(k, "depth", "" if np.isnan(h[k]) else f"{h[k]:g}", "> 0 m (give depth, or water_level and bottom_level)")
        elif not (lo <= h[k] <= hi):
            c.fail(k, "depth", f"{h[k]:g}", rng)
        elif np.isnan(L[k]):
            c.fail(k, "bottom_width", "", "required (or surface_width)")
        elif L[k] < 0:
            c.fail(k, "surface_width", f"{W[k]:g}", f">= {W[k] - L[k]:g} m (the banks alone at this depth and slope)")
        elif L[k] == 0 and (thl[k] == 0 or thr[k] == 0):
            c.fail(k, "bottom_width", "0", "> 0 m when a wall is vertical")
        elif not width[k] <= hi:
            c.fail(k, "surface_width" if np.isfinite(W[k]) else "bottom_width", f"{W[k] if np.isfinite(W[k]) else L[k]:g}", f"a section at most {hi:g} m wide")
        elif not (fb[k] >= 0):
            c.fail(k, "freeboard", "" if np.isnan(fb[k]) else f"{fb[k]:g}", ">= 0 m (give freeboard, or crest_level and water_level)")
        elif fb[k] > hi:
            c.fail(k, "freeboard", f"{fb[k]:g}", rng)
    _agreement(c, d, width)
    return L, h, fb


#: a row that gives a dimension twice (depth and the levels, freeboard and the crest level, both
#: widths) must agree to this fraction, or this many metres (a ledger's rounding)
AGREE_FRACTION, AGREE_M = 0.02, 0.05


def _agreement(c: _Columns, d: dict, width) -> None:
    """Rows that give a dimension twice and disagree are their rows' errors: the screen took one and
    ignored the other (a depth of 4 m beside levels 3 m apart, a freeboard of 1.0 m beside a crest
    1.5 m above the water), an answer for whichever section the column order chose. ``width``: the
    section's surface width as :func:`_derive` built it (from the bottom width where the row gives
    one, else the surface width itself). A config accepts exactly one of each (``reservoir``'s fields)."""
    pairs = (("depth", d["h"], d["wl"] - d["bl"], "water_level - bottom_level"),
             ("freeboard", d["fb"], d["cl"] - d["wl"], "crest_level - water_level"),
             ("surface_width", d["W"], width, "bottom_width + the banks at this depth and slope"))  # fmt: skip
    for name, given, other, what in pairs:
        with np.errstate(invalid="ignore"):
            off = np.abs(given - other) > np.maximum(AGREE_M, AGREE_FRACTION * np.abs(given))
        for k in np.flatnonzero(off & ~c.bad):
            c.fail(k, name, f"{given[k]:g}", f"equal to the row's {what} ({other[k]:g} m): give one of them, or both alike")


def _spectra(c: _Columns, default: str | None) -> list[str]:
    spec = c.text("spectrum")
    for k in range(c.n):
        if not spec[k]:
            if default:
                spec[k] = default
            elif not c.bad[k]:
                c.fail(k, "spectrum", "", "a spectrum reference (or pass --spectrum)")
    return spec


def _slopes(raw: list[str], name: str, errors, bad, required: bool, warnings: list[str]) -> np.ndarray:
    """The column's wall angles [deg from the vertical], each cell read by
    :func:`~reservoir_slosh.units.parse_slope` (degrees, ``1:n``, ``n割m分``; once per distinct
    text); a warning for the rows that give a bare number within
    :data:`~reservoir_slosh.units.NEAR_VERTICAL_DEG` of the vertical (a bank slope 1:2.5 written
    as 2.5, as a ledger's 法勾配 often is, reads as 2.5 degrees: a near-vertical wall)."""
    out = np.full(len(raw), np.nan)
    seen: dict[str, float | None] = {}
    bare: list[int] = []
    for k, s in enumerate(raw):
        if not s:
            if required and not bad[k]:
                errors.append(RowError(k + 2, name, "", "required (degrees from vertical or 1:n)"))
                bad[k] = True
            continue
        if s not in seen:
            try:
                seen[s] = parse_slope(s, name)
            except InputError:
                seen[s] = None
        v = seen[s]
        if v is None:
            errors.append(RowError(k + 2, name, s, "degrees from vertical in [0, 90), '1:n' or 'n割m分'"))
            bad[k] = True
            continue
        out[k] = v
        if 0.0 < v <= NEAR_VERTICAL_DEG and _BARE_NUMBER.fullmatch(s.strip()):
            bare.append(k + 2)
    if bare:
        shown = ", ".join(map(str, bare[:5])) + (f" and {len(bare) - 5} more" if len(bare) > 5 else "")
        warnings.append(f"{name}: {len(bare)} row(s) give a bare number of at most {NEAR_VERTICAL_DEG:g} (rows {shown}), read as degrees "
                        f"from the vertical (a near-vertical wall); a bank slope is written '1:n' or 'n割m分' (法勾配 2.5 is '1:2.5')")
    return out


def write_errors(errors: list[RowError], path: Path) -> None:
    with atomic_writer(Path(path)) as f:
        w = csv.writer(f)
        w.writerow(["row", "id", "column", "value", "why"])
        for e in errors:
            w.writerow([e.row, e.id, e.column, e.value, e.why])
