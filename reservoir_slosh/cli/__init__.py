"""Command-line interface: one small module per command (parse, call api, render, exit code)."""
