"""The saved state of an SPH run (``Simulation.save`` / ``restore``): its particle arrays and the
check a state passes before it is handed to the compiled engine. No numba here: a resume checks
a checkpoint before anything is built or compiled."""

from __future__ import annotations

import numpy as np

#: the particle arrays a state holds (``Particles`` attributes), each one value per particle
STATE_ARRAYS = ("x", "z", "u", "w", "rho", "p", "m", "is_wall", "vol", "id")


def check_state(d) -> None:
    """Raise ValueError unless ``d`` (a mapping of arrays) is a state ``Simulation.save`` can
    have written: the particle arrays of one length, every number finite (a run never saves a
    blown-up state), the fluid stored before the walls (the engine's layout, ``kernels``)."""
    n = {d[k].shape for k in STATE_ARRAYS if k in d} | {d[k].shape for k in ("ax", "az")}
    if len(n) != 1 or len(next(iter(n))) != 1:
        raise ValueError(f"the state's arrays differ in shape ({sorted(n)})")
    bad = [k for k in (*STATE_ARRAYS, "ax", "az", "overflow_mass", "scalars") if k in d and d[k].dtype.kind == "f" and not np.isfinite(d[k]).all()]
    if bad:
        raise ValueError(f"the state's {', '.join(bad)} hold numbers that are not finite")
    if "is_wall" in d and np.any(np.diff(d["is_wall"].astype(np.int8)) < 0):
        raise ValueError("the state's particles are not stored fluid first")
