"""Reading the user's text files, whatever they are: one clear error for anything that is not text.

Accepted: UTF-8 (with or without the BOM Excel writes), UTF-16 with a BOM (Excel's "Unicode
text"), and CP932 / Shift-JIS (Excel's default on Japanese Windows), tried in that order, or the
encoding the user names. A file with NUL bytes that is not UTF-16 is binary; a file larger than
``MAX_TEXT_BYTES`` is refused before it is read. Every failure is an
:class:`~reservoir_slosh.errors.InputError` naming the file, what was found and what is accepted.
"""

from __future__ import annotations

import codecs
from pathlib import Path

from .errors import InputError

ENCODINGS = ("utf-8", "utf-16", "cp932")
#: text files beyond this size are refused (a 150,000-row inventory is about 15 MB, a
#: 100-second record at 100 Hz about 0.2 MB)
MAX_TEXT_BYTES = 256 << 20


def read_text(path, what: str, encoding: str | None = None, fallback: str | None = None) -> str:
    """The text of ``path`` (see module docstring). ``what`` names the input in messages
    (``"inventory"``, ``"config"``). ``fallback`` (e.g. ``latin-1`` for numeric record files)
    decodes whatever the automatic detection rejects, binary files excepted."""
    p = Path(path)
    if not p.is_file():
        raise InputError(what, str(p), "an existing file" + (" (this is a folder)" if p.is_dir() else ""))
    try:
        size = p.stat().st_size
        if size > MAX_TEXT_BYTES:
            raise InputError(what, f"{size / 2**20:.0f} MiB", f"a text file of at most {MAX_TEXT_BYTES / 2**20:.0f} MiB", source=str(p))
        data = p.read_bytes()
    except OSError as e:
        raise InputError(what, str(p), f"a readable file ({e.strerror})") from None
    return decode(data, what, str(p), encoding, fallback)


def decode(data: bytes, what: str, source: str, encoding: str | None = None, fallback: str | None = None) -> str:
    """Decode ``data`` as :func:`read_text` does."""
    if encoding is not None:
        try:
            if not getattr(codecs.lookup(encoding), "_is_text_encoding", True):
                raise LookupError(encoding)  # rot13, base64, zlib: codecs, but not of text into bytes
        except LookupError:
            raise InputError("--encoding", encoding, "a text encoding such as " + ", ".join(ENCODINGS)) from None
        try:
            return _strip_bom(data.decode(encoding))
        except UnicodeDecodeError as e:
            raise InputError(what, f"bytes not valid in {encoding} at offset {e.start}", "text in the given --encoding", source=source) from None
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        try:
            return _strip_bom(data.decode("utf-16"))
        except UnicodeDecodeError:
            raise InputError(what, "a UTF-16 mark followed by invalid UTF-16", "a text file", source=source) from None
    if b"\x00" in data[:65536]:
        raise InputError(what, "binary data (NUL bytes)", "a text file (UTF-8, UTF-16 or Shift-JIS/CP932)", source=source)
    for enc in ("utf-8", "cp932"):
        try:
            return _strip_bom(data.decode(enc))
        except UnicodeDecodeError:
            continue
    if fallback:
        return data.decode(fallback)
    raise InputError(what, "bytes that are neither UTF-8 nor Shift-JIS/CP932", "text in UTF-8, UTF-16 or Shift-JIS (name another with --encoding)",
                     source=source)  # fmt: skip


def detected_encoding(path, encoding: str | None = None) -> str:
    """The encoding :func:`read_text` decodes ``path`` with (``encoding`` if given): ``utf-8``,
    ``utf-16`` or ``cp932`` (``utf-8`` for a file it cannot read: the reading says why)."""
    if encoding is not None:
        return encoding.lower()
    try:
        data = Path(path).read_bytes()[: 4 << 20]
    except OSError:
        return "utf-8"
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return "utf-16"
    try:
        data.decode("utf-8")
        return "utf-8"
    except UnicodeDecodeError as e:
        if e.start > len(data) - 4:  # a character cut by the 4 MiB prefix
            return "utf-8"
        return "cp932"


def _strip_bom(text: str) -> str:
    return text[1:] if text.startswith("\ufeff") else text


def read_pairs(path, what: str, meaning: str = "two numbers", encoding: str | None = None):
    """Pairs of numbers from a text file, one pair per line (CSV, semicolons or whitespace):
    ``#`` starts a comment; a first line that is not numeric is a header. Returns two arrays;
    at least 3 pairs. Errors name the file and the line. ``meaning`` says what a pair is."""
    import numpy as np

    p = Path(path)
    xs, zs = [], []
    header_seen = False
    for lineno, raw in enumerate(read_text(p, what, encoding).splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = [s for s in line.replace(",", " ").replace(";", " ").split() if s]
        try:
            vals = [float(s) for s in parts]
        except ValueError:
            if not xs and not header_seen:
                header_seen = True
                continue
            raise InputError(f"line {lineno}", raw.strip()[:80], meaning, source=str(p)) from None
        if len(vals) < 2:
            raise InputError(f"line {lineno}", raw.strip()[:80], meaning, source=str(p))
        if not all(np.isfinite(vals[:2])):
            raise InputError(f"line {lineno}", raw.strip()[:80], f"finite numbers ({meaning})", source=str(p))
        xs.append(vals[0])
        zs.append(vals[1])
    if len(xs) < 3:
        raise InputError(what, f"{len(xs)} points", f"at least 3 lines of {meaning}", source=str(p))
    return np.array(xs), np.array(zs)
