"""The ``reservoir-slosh`` command."""

from __future__ import annotations

import typer

from .. import __version__
from .common import STATE

app = typer.Typer(
    name="reservoir-slosh",
    help="Earthquake sloshing assessment of reservoirs with sloping side walls.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help text is printed as written: "[m]" is a unit, not markup
)


def _version(value: bool):
    if value:
        typer.echo(f"reservoir-slosh {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    debug: bool = typer.Option(False, "--debug", help="Show tracebacks for errors."),
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Print the version."),
):
    """Earthquake sloshing assessment of reservoirs with sloping side walls."""
    STATE["debug"] = debug


def _register():
    from .assess import assess
    from .build_table import build_table
    from .check import check, schema
    from .frequency import frequency
    from .probe import probe
    from .screen import screen
    from .simulate import simulate
    from .spectrum import spectrum
    from .validate import validate

    app.command("assess")(assess)
    app.command("frequency")(frequency)
    app.command("spectrum")(spectrum)
    app.command("screen")(screen)
    app.command("simulate")(simulate)
    app.command("probe")(probe)
    app.command("check")(check)
    app.command("schema")(schema)
    app.command("build-table")(build_table)
    app.command("validate")(validate)


_register()

if __name__ == "__main__":  # pragma: no cover
    app()
