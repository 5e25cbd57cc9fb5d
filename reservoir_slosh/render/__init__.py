"""Renderers: tables, JSON and plots of result objects (never imported by physics code)."""
