"""Tier 1: the linear assessment of one reservoir (``docs/tier1.md``)."""
