"""SQLite results store: one row per pond and tier, written as each unit of work finishes.

Columns are the screening results (``RESULT_COLUMNS``), the Tier 2 results (``TIER2_COLUMNS``,
empty on Tier 1 rows), ``config_hash`` (the row's input key, ``batch.keys``: for Tier 1 the
validated row, its spectrum file's content and the settings; for Tier 2 the pond's whole
assessment config and its record's content) and ``tool_version``. A Tier 1 chunk is one
transaction and so is each Tier 2 pond, so a crash or Ctrl-C loses at most the work in flight;
``--resume`` skips every pond and tier whose stored key matches.

Table ``results`` holds the current answer of each pond and tier; a row replaced by a row of
other inputs, or retired because its inputs are no longer the pond's (:meth:`Store.retire`), is
moved to table ``history`` with the time it was superseded: nothing is lost, and nothing stale
is ever read as an answer.
"""

from __future__ import annotations

import datetime as _dt
import sqlite3
from pathlib import Path

import numpy as np

from ..provenance import tool_id
from .screen import RESULT_COLUMNS

#: the Tier 2 part of a pond's row (tier = 2)
TIER2_COLUMNS = ("tier2_verdict", "tier2_utilisation", "runup_max_m", "overflow_m3_per_m", "overflow_m3", "tier2_wall_time_s",
                 "tier2_estimate_s", "tier_discrepancy", "runup_uncertainty_m", "tier2_verdict_stable", "tier2_resolutions", "swe_runup_m",
                 "swe_verdict", "tier2_model", "tier2_suite")  # fmt: skip
TEXT_COLUMNS = {"id", "name", "verdict", "spectrum", "tier2", "warnings", "tier2_verdict", "tier_discrepancy", "tier2_verdict_stable", "tier2_resolutions",
                "swe_verdict", "tier2_model", "tier2_suite"}  # fmt: skip
INT_COLUMNS = {"tier"}
ALL_COLUMNS = RESULT_COLUMNS + TIER2_COLUMNS
#: every column of a stored row, in one order for both tables
ROW_COLUMNS = ALL_COLUMNS + ("row_index", "config_hash", "tool_version")


class Store:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.db = sqlite3.connect(self.path)
        cols = ", ".join(f"{c} {_sql_type(c)}" for c in ALL_COLUMNS)
        self.db.execute(
            f"CREATE TABLE IF NOT EXISTS results ({cols}, row_index INTEGER, config_hash TEXT, tool_version TEXT, "
            "PRIMARY KEY (id, tier))"
        )
        self.db.execute(f"CREATE TABLE IF NOT EXISTS history ({cols}, row_index INTEGER, config_hash TEXT, tool_version TEXT, superseded_utc TEXT)")
        for table in ("results", "history"):
            have = {r[1] for r in self.db.execute(f"PRAGMA table_info({table})")}
            for c in ALL_COLUMNS:  # a store written before the Tier 2 columns existed
                if c not in have:
                    self.db.execute(f"ALTER TABLE {table} ADD COLUMN {c} {_sql_type(c)}")
        self.db.commit()

    def _to_history(self, pairs, tier: int) -> None:
        """Inside a transaction: copy the rows ``(id, new key)`` of ``tier`` whose stored key differs
        from the new one into ``history`` (the row itself is then replaced or deleted by the caller)."""
        cols = ", ".join(ROW_COLUMNS)
        now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
        self.db.executemany(f"INSERT INTO history ({cols}, superseded_utc) SELECT {cols}, ? FROM results "
                            "WHERE id = ? AND tier = ? AND config_hash IS NOT ?", ((now, i, tier, h) for i, h in pairs))  # fmt: skip

    def done(self, tier: int = 1) -> dict[str, str]:
        """``{pond id: config hash}`` of finished ponds."""
        return dict(self.db.execute("SELECT id, config_hash FROM results WHERE tier = ?", (tier,)))

    def write(self, res: dict, row_index, hashes) -> None:
        """Insert or replace one chunk of results in a single transaction."""
        n = len(res["id"])
        cols = list(RESULT_COLUMNS) + ["row_index", "config_hash", "tool_version"]
        data = [pylist(res[c]) for c in RESULT_COLUMNS]
        data += [np.asarray(row_index).astype(int).tolist(), list(hashes), [tool_id()] * n]
        q = f"INSERT OR REPLACE INTO results ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})"
        with self.db:  # one transaction per chunk
            self._to_history(zip(res["id"], hashes), 1)
            self.db.executemany(q, zip(*data))

    def rows(self, tier: int = 1) -> list[tuple]:
        return list(self.db.execute(f"SELECT {', '.join(RESULT_COLUMNS)} FROM results WHERE tier = ? ORDER BY row_index", (tier,)))

    def write_tier2(self, pond_id: str, name: str, row_index: int, config_hash: str, values: dict, status: str, error: str = "") -> None:
        """One pond's Tier 2 row (``values``: ``TIER2_COLUMNS``), in its own transaction."""
        cols = ["id", "name", "tier", "verdict", "tier2", "warnings", *TIER2_COLUMNS, "row_index", "config_hash", "tool_version"]
        data = [pond_id, name, 2, values.get("tier2_verdict"), status, error, *[values.get(c) for c in TIER2_COLUMNS], int(row_index),
                config_hash, tool_id()]  # fmt: skip
        with self.db:
            self._to_history([(pond_id, config_hash)], 2)
            self.db.execute(f"INSERT OR REPLACE INTO results ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})", data)

    def retire(self, ids, tier: int) -> None:
        """Move the rows of ``tier`` of these ponds to ``history`` (their inputs are no longer the ponds'), in one transaction."""
        ids = list(ids)
        with self.db:
            self._to_history(((i, None) for i in ids), tier)  # every stored key differs from None
            self.db.executemany("DELETE FROM results WHERE id = ? AND tier = ?", ((i, tier) for i in ids))

    def history(self, tier: int | None = None) -> list[dict]:
        """The superseded rows (oldest first), as ``{column: value}``."""
        q = f"SELECT {', '.join(ROW_COLUMNS)}, superseded_utc FROM history" + ("" if tier is None else " WHERE tier = ?") + " ORDER BY rowid"
        return [dict(zip(ROW_COLUMNS + ("superseded_utc",), r)) for r in self.db.execute(q, () if tier is None else (tier,))]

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
    """Column to a list of Python scalars: NaN (no value) as None (SQL NULL); an infinite value
    (the utilisation of a pond with no freeboard) stays infinite (SQLite stores it as REAL)."""
    if isinstance(v, np.ndarray):
        if v.dtype.kind == "f":
            return [None if x != x else float(x) for x in v.tolist()]
        return v.tolist()
    return list(v)
