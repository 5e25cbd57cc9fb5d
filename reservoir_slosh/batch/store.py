"""SQLite results store: one row per pond and tier, written as each unit of work finishes.

Columns are the screening results (``RESULT_COLUMNS``), the Tier 2 results (``TIER2_COLUMNS``,
empty on Tier 1 rows), ``config_hash`` (the hash of the pond's input row and the run settings;
for a Tier 2 row, of the pond's whole assessment config) and ``tool_version``. A Tier 1 chunk
is one transaction and so is each Tier 2 pond, so a crash or Ctrl-C loses at most the work in
flight; ``--resume`` skips every pond and tier whose stored hash matches.
"""

from __future__ import annotations

import hashlib
import sqlite3
from pathlib import Path

import numpy as np

from .. import __version__
from .screen import RESULT_COLUMNS

#: the Tier 2 part of a pond's row (tier = 2)
TIER2_COLUMNS = ("tier2_verdict", "tier2_utilisation", "runup_max_m", "overflow_m3_per_m", "overflow_m3", "tier2_wall_time_s",
                 "tier2_estimate_s", "tier_discrepancy")  # fmt: skip
TEXT_COLUMNS = {"id", "name", "verdict", "spectrum", "tier2", "warnings", "tier2_verdict", "tier_discrepancy"}
INT_COLUMNS = {"tier"}
ALL_COLUMNS = RESULT_COLUMNS + TIER2_COLUMNS


def row_hashes(raw_rows: list[str], settings_key: str) -> list[str]:
    """Per-pond config hash: the raw input row, the settings and the tool version."""
    salt = f"{settings_key}|{__version__}|".encode()
    return [hashlib.blake2b(salt + r.encode(), digest_size=12).hexdigest() for r in raw_rows]


class Store:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.db = sqlite3.connect(self.path)
        cols = ", ".join(f"{c} {_sql_type(c)}" for c in ALL_COLUMNS)
        self.db.execute(
            f"CREATE TABLE IF NOT EXISTS results ({cols}, row_index INTEGER, config_hash TEXT, tool_version TEXT, "
            "PRIMARY KEY (id, tier))"
        )
        have = {r[1] for r in self.db.execute("PRAGMA table_info(results)")}
        for c in ALL_COLUMNS:  # a store written before the Tier 2 columns existed
            if c not in have:
                self.db.execute(f"ALTER TABLE results ADD COLUMN {c} {_sql_type(c)}")
        self.db.commit()

    def done(self, tier: int = 1) -> dict[str, str]:
        """``{pond id: config hash}`` of finished ponds."""
        return dict(self.db.execute("SELECT id, config_hash FROM results WHERE tier = ?", (tier,)))

    def write(self, res: dict, row_index, hashes) -> None:
        """Insert or replace one chunk of results in a single transaction."""
        n = len(res["id"])
        cols = list(RESULT_COLUMNS) + ["row_index", "config_hash", "tool_version"]
        data = [pylist(res[c]) for c in RESULT_COLUMNS]
        data += [np.asarray(row_index).astype(int).tolist(), list(hashes), [__version__] * n]
        q = f"INSERT OR REPLACE INTO results ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})"
        with self.db:  # one transaction per chunk
            self.db.executemany(q, zip(*data))

    def rows(self, tier: int = 1) -> list[tuple]:
        return list(self.db.execute(f"SELECT {', '.join(RESULT_COLUMNS)} FROM results WHERE tier = ? ORDER BY row_index", (tier,)))

    def write_tier2(self, pond_id: str, name: str, row_index: int, config_hash: str, values: dict, status: str, error: str = "") -> None:
        """One pond's Tier 2 row (``values``: ``TIER2_COLUMNS``), in its own transaction."""
        cols = ["id", "name", "tier", "verdict", "tier2", "warnings", *TIER2_COLUMNS, "row_index", "config_hash", "tool_version"]
        data = [pond_id, name, 2, values.get("tier2_verdict"), status, error, *[values.get(c) for c in TIER2_COLUMNS], int(row_index),
                config_hash, __version__]  # fmt: skip
        with self.db:
            self.db.execute(f"INSERT OR REPLACE INTO results ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})", data)

    def tier2_rows(self) -> dict[str, dict]:
        """``{pond id: {status, error, config_hash, TIER2_COLUMNS...}}`` of the stored Tier 2 rows."""
        q = f"SELECT id, tier2, warnings, config_hash, {', '.join(TIER2_COLUMNS)} FROM results WHERE tier = 2"
        out = {}
        for r in self.db.execute(q):
            out[r[0]] = {"status": r[1], "error": r[2], "config_hash": r[3], **dict(zip(TIER2_COLUMNS, r[4:]))}
        return out

    def close(self) -> None:
        self.db.close()


def _sql_type(c: str) -> str:
    return "TEXT" if c in TEXT_COLUMNS else "INTEGER" if c in INT_COLUMNS else "REAL"


def pylist(v) -> list:
    """Column to a list of Python scalars, non-finite floats as None (SQL NULL)."""
    if isinstance(v, np.ndarray):
        if v.dtype.kind == "f":
            out = v.astype(object)
            out[~np.isfinite(v)] = None
            return [None if x is None else float(x) for x in out.tolist()]
        return v.tolist()
    return list(v)
