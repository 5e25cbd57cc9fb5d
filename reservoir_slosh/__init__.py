"""reservoir-slosh: earthquake sloshing assessment of reservoirs with sloping side walls."""

__version__ = "0.1.0"
