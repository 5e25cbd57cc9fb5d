"""Where a result comes from: tool version, date and a hash of the resolved configuration."""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
from dataclasses import dataclass

from . import __version__


@dataclass(frozen=True)
class Provenance:
    """Shown in every report and JSON result, so a number can be traced to its inputs."""

    tool_version: str
    date_utc: str
    config_sha256: str | None = None
    config_file: str | None = None

    def to_json(self) -> dict:
        return {"tool_version": self.tool_version, "date_utc": self.date_utc, "config_sha256": self.config_sha256, "config_file": self.config_file}


def config_hash(cfg: dict) -> str:
    """SHA-256 of the resolved configuration (keys sorted: the same inputs give the same hash)."""
    return hashlib.sha256(json.dumps(cfg, sort_keys=True, default=str, ensure_ascii=False).encode("utf-8")).hexdigest()


def provenance(cfg: dict | None = None, config_file=None) -> Provenance:
    """Provenance of a run now, of ``cfg`` (read from ``config_file``)."""
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    return Provenance(__version__, now, None if cfg is None else config_hash(cfg), None if config_file is None else str(config_file))
