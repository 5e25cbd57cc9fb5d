"""Batch screening of reservoir inventories (Tier 1 for every row, Tier 2 where it matters)."""
