"""``reservoir-slosh check`` and ``schema``: validate a config without running; print the schema."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import console, handle_errors


@handle_errors
def check(config_file: Path = typer.Argument(..., metavar="CONFIG", help="Assessment config or SPH scene (YAML).")):
    """Validate a config or scene in one pass (every problem with its path, the files it names, the
    cost guards of its limits) without running it."""
    from .. import api

    report = api.check(config_file)
    con = console()
    con.print(f"ok: {config_file} is a valid {'assessment config' if report.kind == 'assess' else 'SPH scene'}", style="green")
    for est in report.estimates:
        con.print(f"  {est.describe()}")


def schema():
    """Print the config schema (Markdown: field, unit, range, default, meaning)."""
    from ..config import schema_markdown

    typer.echo("| field | unit | valid | default | meaning |\n|---|---|---|---|---|")
    typer.echo(schema_markdown())
