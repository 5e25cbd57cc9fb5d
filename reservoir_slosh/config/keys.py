"""The input key of a run: everything its answer depends on, so that a stored, cached or
resumed answer is only ever used for the inputs that produced it.

A key holds the validated config without the fields that never change an answer (the schema
marks them ``keyed=False``: threads, checkpoint interval, extra outputs, the cost guards), the
SHA-256 of the content of every file the config names (fields marked ``file=True``: the record
and its second component, a vertical record, a spectrum table, a surveyed profile), the tool
(its version and a digest of its source: :func:`~reservoir_slosh.provenance.tool_id`), and any
inputs the caller adds (``extra``: a screen's settings, say). Its
:attr:`~InputKey.digest` is the SHA-256 of all of that; :meth:`~InputKey.changes` says in words
what differs between two keys (``reservoir.freeboard 1.0 -> 0.2``, ``the content of
ground_motion.record.file``), which is how a refused resume explains itself. A file is keyed by
its content, not by where it lives: the same bytes under another name or on another machine are
the same input.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

from ..provenance import file_sha256, tool_id
from .fields import F
from .schema import SCENE, SCHEMA

#: the file a run folder keeps its input key in
KEY_FILE = "inputs.json"


@dataclass(frozen=True)
class InputKey:
    """The inputs of one run (see module docstring); ``files`` maps a config path to
    ``{"path": the file as resolved, "sha256": its content's hash}``."""

    kind: str
    config: dict
    files: dict
    tool_version: str = field(default_factory=tool_id)  # the version and a digest of the source (provenance.tool_id)
    extra: dict = field(default_factory=dict)

    @property
    def digest(self) -> str:
        """SHA-256 (hex) of every input: the config with each file field's value replaced by the
        SHA-256 of the file's content, and the tool. Where a file lives (its name, its folder, the
        machine) is no input of the answer: a task that carries its files to a worker without the
        client's file system keys its run exactly as the client does."""
        return hashlib.sha256(_canonical(self._content()).encode("utf-8")).hexdigest()

    def _content(self) -> dict:
        cfg = json.loads(_canonical(self.config))
        for p, f in self.files.items():
            set_field(cfg, p, "sha256:" + f["sha256"])
        return {"kind": self.kind, "tool_version": self.tool_version, "config": cfg, "extra": self.extra}

    def to_json(self) -> dict:
        return {"kind": self.kind, "tool_version": self.tool_version, "config": self.config, "files": self.files, "extra": self.extra}

    @staticmethod
    def from_json(d: dict) -> "InputKey":
        return InputKey(str(d["kind"]), dict(d["config"]), dict(d["files"]), str(d["tool_version"]), dict(d.get("extra") or {}))

    def changes(self, before: "InputKey") -> list[str]:
        """What differs from ``before``, one phrase per input (empty: the same inputs)."""
        out = []
        if before.kind != self.kind:
            out.append(f"the kind of run ({before.kind} -> {self.kind})")
        if before.tool_version != self.tool_version:
            out.append(f"the tool (version and code {before.tool_version} -> {self.tool_version})")
        same_content = {p for p in set(before.files) & set(self.files) if before.files[p]["sha256"] == self.files[p]["sha256"]}
        for name, a, b in (("", before.config, self.config), ("extra.", before.extra, self.extra)):
            fa, fb = _flatten(a), _flatten(b)
            for p in sorted(set(fa) | set(fb)):
                if not name and p in same_content:
                    continue  # a file moved or renamed with the same content: the same input
                if fa.get(p, _MISSING) != fb.get(p, _MISSING):
                    out.append(f"{name}{p} {_show(fa.get(p, _MISSING))} -> {_show(fb.get(p, _MISSING))}")
        for p in sorted(set(before.files) | set(self.files)):
            a, b = before.files.get(p), self.files.get(p)
            if a is None or b is None:
                continue  # the file field itself changed: reported with the config above
            if a["sha256"] != b["sha256"]:
                out.append(f"the content of {p} ({b['path']})")
        return out


_MISSING = object()


def set_field(cfg: dict, path: str, value) -> None:
    """Set the field at a config path such as ``ground_motion.records[3].file`` (if present)."""
    node = cfg
    parts = path.replace("]", "").split(".")
    for i, part in enumerate(parts):
        name, _, idx = part.partition("[")
        last = i == len(parts) - 1
        if not isinstance(node, dict) or name not in node:
            return
        if idx:
            seq = node[name]
            if not isinstance(seq, list) or int(idx) >= len(seq):
                return
            if last:
                seq[int(idx)] = value
                return
            node = seq[int(idx)]
        elif last:
            node[name] = value
        else:
            node = node[name]


def _show(v) -> str:
    if v is _MISSING:
        return "(not set)"
    return json.dumps(v, ensure_ascii=False, default=str)


def _flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        p = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(_flatten(v, p + "."))
        else:
            out[p] = v
    return out


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, ensure_ascii=False, default=str, separators=(",", ":"))


def key_of(cfg: dict, base: str | Path | None, kind: str = "assess", extra: dict | None = None) -> InputKey:
    """The input key of the validated ``cfg`` (``kind``: ``assess`` for an assessment config,
    ``scene`` for an SPH scene), its files relative to ``base``."""
    schema = SCHEMA if kind == "assess" else SCENE
    files: dict = {}
    kept = _keyed(cfg, schema, "", Path(base or "."), files)
    return InputKey(kind, kept, files, tool_id(), dict(extra or {}))


def _keyed(block: dict, schema: dict, path: str, base: Path, files: dict) -> dict:
    out = {}
    for k, v in block.items():
        f: F | None = schema.get(k)
        p = f"{path}{k}"
        if f is not None and not f.keyed:
            continue
        if f is not None and f.kind == "map" and isinstance(v, dict):
            out[k] = _keyed(v, f.sub, p + ".", base, files)
            continue
        if f is not None and f.kind == "maplist" and isinstance(v, list):
            out[k] = [_keyed(item, f.sub, f"{p}[{i}].", base, files) for i, item in enumerate(v)]
            continue
        if f is not None and f.file and v is not None:
            fp = (base / str(v)).resolve()
            files[p] = {"path": str(fp), "sha256": file_sha256(fp)}
        out[k] = v
    return out


def read_key(folder: str | Path) -> InputKey | None:
    """The input key a run folder was written with (``None``: none, or unreadable)."""
    try:
        return InputKey.from_json(json.loads((Path(folder) / KEY_FILE).read_text(encoding="utf-8")))
    except (OSError, ValueError, KeyError, TypeError):
        return None
