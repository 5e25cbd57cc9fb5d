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
    inputs_sha256: str | None = None  # the input key: the config and the content of every file it reads (config.keys)

    def to_json(self) -> dict:
        return {"tool_version": self.tool_version, "date_utc": self.date_utc, "config_sha256": self.config_sha256, "config_file": self.config_file,
                "inputs_sha256": self.inputs_sha256}  # fmt: skip


def config_hash(cfg: dict) -> str:
    """SHA-256 of the resolved configuration (keys sorted: the same inputs give the same hash)."""
    return hashlib.sha256(json.dumps(cfg, sort_keys=True, default=str, ensure_ascii=False).encode("utf-8")).hexdigest()


def provenance(cfg: dict | None = None, config_file=None, inputs_sha256: str | None = None) -> Provenance:
    """Provenance of a run now, of ``cfg`` (read from ``config_file``; ``inputs_sha256`` its input key)."""
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    return Provenance(__version__, now, None if cfg is None else config_hash(cfg), None if config_file is None else str(config_file), inputs_sha256)


_DIGESTS: dict = {}


def file_sha256(path) -> str:
    """SHA-256 (hex) of a file's content. Kept per process for a file whose identity, size and
    modification time are unchanged (a screen names one record for thousands of ponds)."""
    import os

    from .errors import InputError

    p = os.path.realpath(path)
    try:
        st = os.stat(p)
        stamp = (p, st.st_ino, st.st_size, st.st_mtime_ns)
        if stamp not in _DIGESTS:
            h = hashlib.sha256()
            with open(p, "rb") as f:
                for block in iter(lambda: f.read(1 << 20), b""):
                    h.update(block)
            _DIGESTS[stamp] = h.hexdigest()
    except OSError as e:
        raise InputError("file", str(path), f"a readable file ({e.strerror})") from None
    return _DIGESTS[stamp]


_TOOL_ID: list = []


def tool_id() -> str:
    """The tool as an input of every stored answer: its version and a digest of its source
    (``0.2.0+1a2b3c4d5e6f``): an answer computed by other code is never reused, even under the
    same version number (a developer's edit, an unreleased build)."""
    if not _TOOL_ID:
        from pathlib import Path

        h = hashlib.sha256()
        root = Path(__file__).resolve().parent
        for p in sorted(q for q in root.rglob("*") if q.is_file() and "__pycache__" not in q.parts and q.suffix in (".py", ".npz", ".json", ".csv")):
            h.update(str(p.relative_to(root)).encode())  # the code and the data it ships (the mode table)
            h.update(p.read_bytes())
        _TOOL_ID.append(f"{__version__}+{h.hexdigest()[:12]}")
    return _TOOL_ID[0]

