"""Shared CLI plumbing: error handling, consoles, exit codes."""

from __future__ import annotations

import contextlib
import functools
import multiprocessing
import os
import signal
import sys
import threading
import traceback

import typer

from ..errors import InputError, InputErrors, ReservoirSloshError

EXIT_BAD_INPUT = 2
EXIT_EXCEEDS = 3
EXIT_FAILED = 4
EXIT_INTERRUPTED = 130
EXIT_INTERNAL = 1  # a defect of the tool (never expected; the fuzz test fails on it)

STATE = {"debug": False}
#: the thread setting of an SPH run where neither --threads nor the config says otherwise (docs/sph.md, "Threads")
THREADS_ENV = "RESERVOIR_SLOSH_THREADS"


def threads_setting(option, configured):
    """The thread setting of a run: ``--threads`` if given, else ``RESERVOIR_SLOSH_THREADS`` where
    the config says ``auto``, else the config's (the engine never reads the environment)."""
    import os

    from ..config import parse_threads

    if option is not None:
        return parse_threads(option, "--threads")
    if configured == "auto" and os.environ.get(THREADS_ENV):
        return parse_threads(os.environ[THREADS_ENV], THREADS_ENV)
    return configured


def check_environment() -> None:
    """The environment variables the tool's libraries read, checked before a command runs:
    ``NUMBA_NUM_THREADS`` (numba's thread count: 0 or a negative count ended a Tier 2 run in an
    internal error, text was reported by numba and then ignored); ``MPLBACKEND`` is set to Agg
    (the figures are files, ``render.plots``; a user's misspelt backend ended every figure in an
    internal error as matplotlib was first imported)."""
    import os

    from ..errors import InputError

    os.environ["MPLBACKEND"] = "Agg"

    v = os.environ.get("NUMBA_NUM_THREADS")
    if v is not None and not (v.strip().isdigit() and int(v) >= 1):
        raise InputError("NUMBA_NUM_THREADS", v, "a whole number of threads >= 1 (numba's own setting; unset it to use every core)")


def tolerant_output() -> None:
    """Standard output and error write what their encoding cannot as ``?`` instead of failing: a
    terminal or a pipe in ASCII or Latin-1 (``LANG=C`` on an old system, ``PYTHONIOENCODING``)
    ended a screen of a Japanese inventory in an internal error at its first pond's name."""
    import sys

    for stream in (sys.stdout, sys.stderr):
        try:
            stream.reconfigure(errors="replace")
        except (AttributeError, ValueError, OSError):  # a test's or a caller's replacement stream
            pass


def echo_json(obj) -> None:
    """``obj`` as JSON on standard output, its non-ASCII characters escaped (``\\u6c60``) where the
    stream's encoding cannot write them: valid JSON either way, never a ``?`` in a name."""
    import sys

    from ..jsonio import dumps

    text = dumps(obj)
    try:
        text.encode(getattr(sys.stdout, "encoding", None) or "utf-8")
    except (UnicodeEncodeError, LookupError):
        text = dumps(obj, ascii_only=True)
    typer.echo(text)


def model_setting(option: str | None, configured: str) -> str:
    """The Tier 2 model of a run: ``--model`` if given (checked), else the config's ``tier2.model``."""
    from ..errors import InputError
    from ..tier2.model_choice import MODELS

    if option is None:
        return configured
    if option not in MODELS:
        raise InputError("--model", option, " | ".join(MODELS))
    return option


def verdict_style(verdict: str) -> str:
    """The terminal colour of a verdict (PASS green, MARGINAL yellow, EXCEEDS red)."""
    return {"PASS": "green", "MARGINAL": "yellow", "EXCEEDS": "red"}.get(verdict, "white")


def console(stderr: bool = False):
    """A rich console that prints every string literally: no markup (``[s]`` in a unit or
    ``[/]`` in a pond's name stays as typed), no emoji codes, no highlighting. Styling is
    passed as ``style=``. On a terminal prose is wrapped at words to its width; into a file or a
    pipe every line is kept whole, for the programs that read it."""
    import sys

    from rich.console import Console

    stream = sys.stderr if stderr else sys.stdout
    try:
        wrap = bool(stream.isatty())
    except (AttributeError, ValueError):  # a closed or replaced stream
        wrap = False
    return Console(stderr=stderr, highlight=False, soft_wrap=not wrap, markup=False, emoji=False)


@contextlib.contextmanager
def terminate_as_interrupt():
    """SIGTERM (``kill``, ``timeout``, a batch scheduler's job end) handled as Ctrl-C while a
    command runs: the command's own interrupt path runs (a checkpoint kept for ``--resume``, the
    finished ponds kept in the store, nothing half-written), where the default SIGTERM ended the
    process on the spot and left its pool workers running as orphans (only the process signalled
    gets a SIGTERM; Ctrl-C reaches the whole process group). The workers this process started get
    the SIGINT they would have got from Ctrl-C (SIGTERM where SIGINT is ignored: ``nohup``, ``cmd &``
    in a script), and this process raises ``KeyboardInterrupt``; while an SPH kernel runs the engine
    defers it to the kernel's return (``sph.interrupt``). Main thread only; elsewhere a no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_term(signum, frame):
        ignored = signal.getsignal(signal.SIGINT) is signal.SIG_IGN
        for child in multiprocessing.active_children():
            try:
                os.kill(child.pid, signal.SIGTERM if ignored else signal.SIGINT)
            except OSError:  # already gone
                pass
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, on_term)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def handle_errors(fn):
    """Turn project exceptions into one clear message and an exit code.

    Bad input exits with 2, other project errors with 4; the traceback is shown
    only with ``--debug``.
    """

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            tolerant_output()
            check_environment()
            with terminate_as_interrupt():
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
        except OSError as e:  # the file system refused: a full disk, a permission, a path too long
            where = f"{e.filename}: " if getattr(e, "filename", None) else ""
            _report(e, "error", f"{where}{e.strerror or e}")
            raise typer.Exit(EXIT_BAD_INPUT) from None
        except MemoryError as e:
            _report(e, "failed", f"out of memory ({e}); the cost guards of 'limits' (docs/config.md) did not foresee this run")
            raise typer.Exit(EXIT_FAILED) from None
        except Exception as e:  # noqa: BLE001 -- a defect: one line for the user, the traceback with --debug
            _report(e, "failed", f"internal error ({type(e).__name__}: {str(e)[:300]}); please report it with the input "
                    "(--debug shows the traceback)")  # fmt: skip
            raise typer.Exit(EXIT_INTERNAL) from None

    return wrapper


def _report(e: Exception, word: str, msg: str | None = None) -> None:
    """Print ``msg`` (default: the exception's message) line by line after ``word``."""
    if STATE["debug"]:
        traceback.print_exception(e, file=sys.stderr)
    msg = str(e) if msg is None else msg
    lines = msg.splitlines() or [msg]
    err = console(stderr=True)
    for line in lines:
        err.print(f"{word}: {line}", style="bold red")


#: figure formats the renderers write (matplotlib's, by the file's suffix)
PLOT_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


def plot_path(path, option: str = "--plot"):
    """A figure file the user named: a known format by its suffix, in a folder that exists and
    is writable, not a folder itself, and where a file exists, a figure this tool wrote (its mark,
    ``render.plots.MARK``: a file of the user's, a photo of the same name, is never written over);
    InputError otherwise, before any work is done."""
    from ..render.plots import is_marked
    from ..runfolder import output_file

    p = output_file(path, option, PLOT_FORMATS, "a figure file")
    if p.exists() and not is_marked(p):
        raise InputError(option, str(p), "a new file or a figure this tool wrote (the file there holds something else: not overwritten)")
    return p


def pdf_printer(pdf: bool, out):
    """``--pdf``: None without it; else, checked before any work (an output folder given,
    WeasyPrint loadable), the callback that a writer hands each report's
    :class:`~reservoir_slosh.render.pdf.PrintLayout` to, which says what was printed (and any box
    past the text width)."""
    if not pdf:
        return None
    if out is None:
        raise InputError("--pdf", "without --out", "used with --out (report.pdf is written beside report.html)")
    from ..render import pdf as P

    P.require()
    from pathlib import Path

    con = console(stderr=True)

    def told(layout) -> None:  # the PDF may have been written in a staging folder: named where it is published
        if layout.error:
            con.print(f"warning: report.pdf was not written ({layout.error}); report.html is complete: print it from a browser "
                      "(docs/reports.md)", style="yellow", markup=False)  # fmt: skip
            return
        con.print(f"wrote {Path(out) / layout.pdf.name}: {layout.pages} A4 page{'' if layout.pages == 1 else 's'}", markup=False)
        for w in layout.wide:
            con.print(f"warning: the print of {layout.pdf.name} is clipped: {w}", style="yellow", markup=False)

    return told
