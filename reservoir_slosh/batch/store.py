"""SQLite results store: one row per pond and tier, written as each chunk finishes.

Columns are the screening results plus ``config_hash`` (hash of the pond's input
row and the run settings) and ``tool_version``. A chunk is one transaction, so a
crash or Ctrl-C loses at most the chunk in flight; ``--resume`` skips every pond
whose stored hash matches.
"""

from __future__ import annotations

import hashlib
import sqlite3
from pathlib import Path

import numpy as np

from .. import __version__
from .screen import RESULT_COLUMNS

TEXT_COLUMNS = {"id", "name", "verdict", "spectrum", "tier2", "warnings"}
INT_COLUMNS = {"tier"}


def row_hashes(raw_rows: list[str], settings_key: str) -> list[str]:
    """Per-pond config hash: the raw input row, the settings and the tool version."""
    salt = f"{settings_key}|{__version__}|".encode()
    return [hashlib.blake2b(salt + r.encode(), digest_size=12).hexdigest() for r in raw_rows]


class Store:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.db = sqlite3.connect(self.path)
        cols = ", ".join(f"{c} {'TEXT' if c in TEXT_COLUMNS else 'INTEGER' if c in INT_COLUMNS else 'REAL'}" for c in RESULT_COLUMNS)
        self.db.execute(
            f"CREATE TABLE IF NOT EXISTS results ({cols}, row_index INTEGER, config_hash TEXT, tool_version TEXT, "
            "PRIMARY KEY (id, tier))"
        )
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

    def close(self) -> None:
        self.db.close()


def pylist(v) -> list:
    """Column to a list of Python scalars, non-finite floats as None (SQL NULL)."""
    if isinstance(v, np.ndarray):
        if v.dtype.kind == "f":
            out = v.astype(object)
            out[~np.isfinite(v)] = None
            return [None if x is None else float(x) for x in out.tolist()]
        return v.tolist()
    return list(v)
