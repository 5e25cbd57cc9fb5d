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
=================  ======  ==========================================================

Excel-exported CSV with a UTF-8 BOM is read as is. Every bad row is reported
(row number, column, value, why) and left out; the good rows are screened.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..geometry import trapezoid_bottom_width

COLUMNS = (
    "id", "name", "lat", "lon", "bottom_width", "surface_width", "depth", "water_level", "bottom_level",
    "slope", "slope_right", "freeboard", "crest_level", "length", "azimuth_deg", "spectrum",
)  # fmt: skip

#: documented Japanese column names (ため池台帳 style) -> schema column
JAPANESE = {
    "番号": "id", "ため池番号": "id", "コード": "id",
    "名称": "name", "ため池名": "name",
    "緯度": "lat", "経度": "lon",
    "底幅": "bottom_width", "水面幅": "surface_width", "満水面幅": "surface_width",
    "水深": "depth", "満水位": "water_level", "常時満水位": "water_level", "底高": "bottom_level", "池底標高": "bottom_level",
    "法勾配": "slope", "上流法勾配": "slope", "右岸法勾配": "slope_right",
    "余裕高": "freeboard", "堤頂標高": "crest_level", "堤長": "length", "方位": "azimuth_deg", "スペクトル": "spectrum",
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
    raw: list  # raw row strings joined (for the config hash)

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


def _canon(name: str) -> str:
    n = name.strip().lstrip("\ufeff")
    if n in JAPANESE:
        return JAPANESE[n]
    return n.lower().replace(" ", "_")


def read_inventory(path: str | Path, default_spectrum: str | None = None) -> tuple[Inventory, list[RowError]]:
    """Read and validate an inventory CSV; returns the good rows and every row error."""
    p = Path(path)
    if not p.is_file():
        raise InputError("inventory", str(p), "an existing CSV file")
    with p.open(encoding="utf-8-sig", newline="") as f:
        rd = csv.reader(f)
        try:
            header = next(rd)
        except StopIteration:
            raise InputError("inventory", "empty file", "a header row and data rows", source=str(p)) from None
        cols = [_canon(h) for h in header]
        unknown = [h for h, c in zip(header, cols) if c not in COLUMNS]
        if unknown:
            raise InputError("inventory header", ", ".join(unknown), "known columns: " + ", ".join(COLUMNS), source=str(p))
        if "id" not in cols:
            raise InputError("inventory header", "no 'id' column", "an id column", source=str(p))
        rows = list(rd)
    idx = {c: i for i, c in enumerate(cols)}
    n = len(rows)
    width = len(cols)
    errors: list[RowError] = []
    bad = np.zeros(n, bool)

    uniform = all(len(r) == width for r in rows)
    columns = [list(c) for c in zip(*rows)] if (uniform and rows) else None

    def col(name):
        i = idx.get(name)
        if i is None:
            return [""] * n
        if columns is not None:
            return list(map(str.strip, columns[i]))
        return [r[i].strip() if i < len(r) else "" for r in rows]

    for k, r in enumerate(rows):
        if len(r) != width and any(x.strip() for x in r):
            errors.append(RowError(k + 2, "*", f"{len(r)} fields", f"expected {width} fields like the header"))
            bad[k] = True

    def num(name, required=False, check=None, why=""):
        raw = col(name)
        out = np.full(n, np.nan)
        try:
            arr = np.array(raw, dtype=float) if all(raw) else np.array([float(x) if x else np.nan for x in raw])
            fast = True
        except ValueError:
            fast = False
        if fast:
            out = arr
            badv = ~np.isfinite(out) & np.array([bool(x) for x in raw])
            for k in np.flatnonzero(badv):
                errors.append(RowError(k + 2, name, raw[k], "a finite number"))
                bad[k] = True
        else:
            for k, x in enumerate(raw):
                if not x:
                    continue
                try:
                    v = float(x)
                    if not math.isfinite(v):
                        raise ValueError
                    out[k] = v
                except ValueError:
                    errors.append(RowError(k + 2, name, x, "a number"))
                    bad[k] = True
        if required:
            for k in np.flatnonzero(np.isnan(out) & ~bad):
                if not raw[k]:
                    errors.append(RowError(k + 2, name, "", "required"))
                    bad[k] = True
        if check is not None:
            m = ~np.isnan(out) & ~check(out)
            for k in np.flatnonzero(m & ~bad):
                errors.append(RowError(k + 2, name, raw[k], why))
                bad[k] = True
        return out

    ids = col("id")
    seen: dict[str, int] = {}
    for k, v in enumerate(ids):
        if not v:
            errors.append(RowError(k + 2, "id", "", "required"))
            bad[k] = True
        elif v in seen:
            errors.append(RowError(k + 2, "id", v, f"unique (also on row {seen[v]})"))
            bad[k] = True
        else:
            seen[v] = k + 2
    lat = num("lat", check=lambda a: np.abs(a) <= 90, why="latitude in [-90, 90] deg")
    lon = num("lon", check=lambda a: np.abs(a) <= 180, why="longitude in [-180, 180] deg")
    L = num("bottom_width", check=lambda a: a >= 0, why=">= 0 m")
    W = num("surface_width", check=lambda a: a > 0, why="> 0 m")
    h = num("depth", check=lambda a: a > 0, why="> 0 m")
    wl = num("water_level")
    bl = num("bottom_level")
    fb = num("freeboard", check=lambda a: a >= 0, why=">= 0 m")
    cl = num("crest_level")
    length = num("length", check=lambda a: a > 0, why="> 0 m")
    az = num("azimuth_deg", check=lambda a: np.abs(a) <= 360, why="in [-360, 360] deg")
    thl = _slopes(col("slope"), "slope", errors, bad, required=True)
    sr = col("slope_right")
    thr = _slopes(sr, "slope_right", errors, bad, required=False)
    thr = np.where(np.isnan(thr), thl, thr)
    # depth from levels, freeboard from crest level
    h = np.where(np.isnan(h), wl - bl, h)
    fb = np.where(np.isnan(fb), cl - wl, fb)
    L = np.where(np.isnan(L), trapezoid_bottom_width(W, h, thl, thr), L)
    for k in range(n):
        if bad[k]:
            continue
        if not (h[k] > 0):
            errors.append(RowError(k + 2, "depth", "" if np.isnan(h[k]) else f"{h[k]:g}", "> 0 m (give depth, or water_level and bottom_level)"))
        elif np.isnan(L[k]):
            errors.append(RowError(k + 2, "bottom_width", "", "required (or surface_width)"))
        elif L[k] < 0:
            errors.append(RowError(k + 2, "surface_width", f"{W[k]:g}", f">= {W[k] - L[k]:g} m (the banks alone at this depth and slope)"))
        elif L[k] == 0 and (thl[k] == 0 or thr[k] == 0):
            errors.append(RowError(k + 2, "bottom_width", "0", "> 0 m when a wall is vertical"))
        elif not (fb[k] >= 0):
            errors.append(RowError(k + 2, "freeboard", "" if np.isnan(fb[k]) else f"{fb[k]:g}", ">= 0 m (give freeboard, or crest_level and water_level)"))
        else:
            continue
        bad[k] = True
    spec = col("spectrum")
    for k in range(n):
        if not spec[k]:
            if default_spectrum:
                spec[k] = default_spectrum
            elif not bad[k]:
                errors.append(RowError(k + 2, "spectrum", "", "a spectrum reference (or pass --spectrum)"))
                bad[k] = True
    good = np.flatnonzero(~bad)
    names = col("name")
    raw = [",".join(r) for r in rows]
    inv = Inventory(
        p, np.arange(2, n + 2), ids, names, lat, lon, L, h, thl, thr, fb, length, np.nan_to_num(az), spec, raw
    ).take(good)
    errors.sort(key=lambda e: e.row)
    return inv, errors


def _slopes(raw: list[str], name: str, errors, bad, required: bool) -> np.ndarray:
    """Vectorised slope parsing: degrees from vertical, or ``1:n``."""
    out = np.full(len(raw), np.nan)
    for k, s in enumerate(raw):
        if not s:
            if required and not bad[k]:
                errors.append(RowError(k + 2, name, "", "required (degrees from vertical or 1:n)"))
                bad[k] = True
            continue
        try:
            if ":" in s:
                a, b = s.split(":", 1)
                if float(a) != 1.0:
                    raise ValueError
                v = math.degrees(math.atan(float(b)))
            else:
                v = float(s)
            if not (0.0 <= v < 90.0):
                raise ValueError
            out[k] = v
        except ValueError:
            errors.append(RowError(k + 2, name, s, "degrees from vertical in [0, 90) or '1:n'"))
            bad[k] = True
    return out


def write_errors(errors: list[RowError], path: Path) -> None:
    from ..runfolder import atomic_writer

    with atomic_writer(Path(path)) as f:
        w = csv.writer(f)
        w.writerow(["row", "column", "value", "why"])
        for e in errors:
            w.writerow([e.row, e.column, e.value, e.why])
