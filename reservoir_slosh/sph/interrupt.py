"""Ctrl-C that never lands inside compiled code.

A SIGINT that arrives while a numba kernel runs is turned by Python's default handler into a
``KeyboardInterrupt`` raised *inside* the dispatcher's return path, which numba reports as a
``SystemError`` ("returned a result with an exception set") and two tracebacks. While a kernel
runs, :func:`uninterrupted` installs a handler that only records the signal; the interrupt is
raised as a plain ``KeyboardInterrupt`` in Python code right after the kernel returns, where the
time loop can write its checkpoint.

A SIGINT the process was started to ignore (``cmd &`` in a script, ``nohup``: the shell sets it to
``SIG_IGN``) stays ignored: installing the recorder over it made a Ctrl-C count when it landed
inside a kernel and vanish when it landed between two (measured: 2 of 8 runs finished as if never
interrupted).
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager

_pending = False


def _record(signum, frame):  # noqa: ARG001 - signal handler signature
    global _pending
    _pending = True


@contextmanager
def uninterrupted():
    """Defer SIGINT for the duration of the block (main thread only; elsewhere a no-op), then
    raise ``KeyboardInterrupt`` if one arrived."""
    global _pending
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _pending = False
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:  # ignored by the process's environment: it stays ignored
        yield
        return
    try:
        previous = signal.signal(signal.SIGINT, _record)
    except ValueError:  # not the main interpreter / signals unavailable
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if _pending:
        _pending = False
        raise KeyboardInterrupt
