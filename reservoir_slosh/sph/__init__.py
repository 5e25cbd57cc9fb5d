"""Tier 2's engine: 2D weakly-compressible SPH of a reservoir cross-section (docs/sph.md).

Modules: :mod:`.settings` (the numerical settings, numba-free, and the time step),
:mod:`.kernels` (all numba code: smoothing kernels, cell lists, the bed as an exact wall and its
segment index, fluid and wall equations, the integrator step; one module because numba's cache
does not notice changes in helpers imported from other modules), :mod:`.scene` (particles from a
:class:`~reservoir_slosh.geometry.Section`, packing), :mod:`.solver` (the Python time loop,
sinks, stability checks, checkpoints), :mod:`.state` (a saved state's arrays and the check a
checkpoint passes before the engine gets it, numba-free), :mod:`.threads` (how many threads a run uses, by
measurement), :mod:`.interrupt` (Ctrl-C deferred out of compiled code), :mod:`.identify`
(frequency and damping from a free-surface signal).
"""
