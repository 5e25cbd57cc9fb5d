"""Project exceptions.

Library code raises :class:`InputError` for bad input; the message names the
quantity, the value received and the valid range, so the CLI can print it as
one line and exit with code 2.
"""

from __future__ import annotations

import math
import numbers


class ReservoirSloshError(Exception):
    """Base class of every error this package raises on purpose."""


class InputError(ReservoirSloshError, ValueError):
    """Invalid input: names the field, the value and what is allowed.

    Parameters
    ----------
    field:
        Dotted path of the offending quantity, e.g. ``"reservoir.depth"``.
    value:
        The value that was received (shown with ``repr``-like formatting).
    expected:
        The valid range or form, e.g. ``"> 0"`` or ``"in [0, 90) degrees"``.
    """

    def __init__(self, field: str, value: object, expected: str, *, source: str | None = None):
        self.field = field
        self.value = value
        self.expected = expected
        self.source = source
        where = f"{source}: " if source else ""
        super().__init__(f"{where}{field}: must be {expected}, got {_fmt(value)}")


class InputErrors(ReservoirSloshError, ValueError):
    """Several input errors reported at once (e.g. every problem of a config)."""

    def __init__(self, errors: list[InputError]):
        self.errors = list(errors)
        super().__init__("\n".join(str(e) for e in self.errors))


class SolverError(ReservoirSloshError, RuntimeError):
    """A numerical method failed; the message says why and what to try."""


def rooted(e: InputError, root: str) -> InputError:
    """``e`` with its field under the config path ``root``: ``spectrum.level`` from the spectrum
    builder becomes ``ground_motion.spectrum.level``. An error that names a file (``source``), or
    whose field already starts with ``root``, is returned as it is."""
    if e.source or e.field == root or e.field.startswith(root + "."):
        return e
    last = root.rsplit(".", 1)[-1]
    head, _, tail = e.field.partition(".")
    field = f"{root}.{tail}" if head == last and tail else root if head == last else f"{root}.{e.field}"
    out = InputError(field, e.value, e.expected)
    return out


def _fmt(value: object) -> str:
    """The value as the user would write it: numbers plain (``%g``, or 10 digits where ``%g`` would
    round it; numpy's scalars as Python's, not ``np.float64(0.0)``), text quoted, a list or tuple
    item by item."""
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        short = f"{v:g}"
        return short if float(short) == v or not math.isfinite(v) else f"{v:.10g}"  # 100000.006 is not "100000": next to a bound of 1e5
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, (list, tuple)):
        inner = ", ".join(_fmt(v) for v in value)
        return f"[{inner}]" if isinstance(value, list) else f"({inner}{',' if len(value) == 1 else ''})"
    return str(value)
