"""Tier 2's engine: 2D weakly-compressible SPH of a reservoir cross-section (docs/sph.md).

Modules: :mod:`.kernels` (all numba code: smoothing kernels, cell lists, fluid
and wall equations, the integrator step; kept in one module because numba's
cache does not notice changes in helpers imported from other modules),
:mod:`.scene` (particles from a :class:`~reservoir_slosh.geometry.Section`),
:mod:`.solver` (the Python time loop, time step, stability checks, probes),
:mod:`.identify` (frequency and damping from a free-surface signal).
"""
