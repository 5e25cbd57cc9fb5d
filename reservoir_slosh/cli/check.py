"""``reservoir-slosh check`` and ``schema``: validate a config without running; print the schema."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import console, handle_errors


@handle_errors
def check(config_file: Path = typer.Argument(..., metavar="CONFIG", help="Assessment config (YAML).")):
    """Validate a config (every problem reported at once) without running it."""
    from .. import api, config

    cfg, base = config.load(config_file)
    api.build_section(cfg["reservoir"], base)
    gm = cfg["ground_motion"]
    if gm["spectrum"] is not None:
        api.build_spectrum(gm["spectrum"], base)
    else:
        api.load_record(gm["record"], base, cfg["reservoir"]["azimuth_deg"])
    console().print(f"ok: {config_file} is valid", style="green")


def schema():
    """Print the config schema (Markdown: field, unit, range, default, meaning)."""
    from ..config import schema_markdown

    typer.echo("| field | unit | valid | default | meaning |\n|---|---|---|---|---|")
    typer.echo(schema_markdown())
