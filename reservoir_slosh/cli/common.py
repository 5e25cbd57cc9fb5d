"""Shared CLI plumbing: error handling, consoles, exit codes."""

from __future__ import annotations

import functools
import sys
import traceback

import typer

from ..errors import InputError, InputErrors, ReservoirSloshError

EXIT_BAD_INPUT = 2
EXIT_EXCEEDS = 3
EXIT_FAILED = 4
EXIT_INTERRUPTED = 130

STATE = {"debug": False}


def console(stderr: bool = False):
    """A rich console that prints every string literally: no markup (``[s]`` in a unit or
    ``[/]`` in a pond's name stays as typed), no emoji codes, no highlighting. Styling is
    passed as ``style=``."""
    from rich.console import Console

    return Console(stderr=stderr, highlight=False, soft_wrap=True, markup=False, emoji=False)


def handle_errors(fn):
    """Turn project exceptions into one clear message and an exit code.

    Bad input exits with 2, other project errors with 4; the traceback is shown
    only with ``--debug``.
    """

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except (typer.Exit, typer.Abort, SystemExit):
            raise
        except (InputError, InputErrors) as e:
            _report(e, "error")
            raise typer.Exit(EXIT_BAD_INPUT) from None
        except ReservoirSloshError as e:
            _report(e, "failed")
            raise typer.Exit(EXIT_FAILED) from None
        except KeyboardInterrupt:
            console(stderr=True).print("interrupted (Ctrl-C): nothing half-written was kept", markup=False)
            raise typer.Exit(EXIT_INTERRUPTED) from None

    return wrapper


def _report(e: Exception, word: str) -> None:
    if STATE["debug"]:
        traceback.print_exception(e, file=sys.stderr)
    msg = str(e)
    lines = msg.splitlines() or [msg]
    err = console(stderr=True)
    for line in lines:
        err.print(f"{word}: {line}", style="bold red")
