"""Compile the SPH engine into numba's cache ahead of use (``python -m reservoir_slosh.sph.warmup``).

The first SPH run on a machine compiles the engine (about a minute per scheme on the 2-core
machine; ``docs/sph.md``); every later process loads it from the cache in about a second. This
runs a tiny scene of each scheme (``default``, ``paper``, or ``all``: both, in two processes at
once), so that a test session or a batch of worker processes never pays the compilation more
than once, nor several processes at the same time.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

SCHEMES = ("default", "paper")
ENTRY = {"default": "advance_wendland", "paper": "advance_cubic"}  # the time loop of each scheme (sph.kernels)


def compiled(scheme: str = "default", source: Path | None = None) -> bool:
    """Is the time loop of ``scheme`` in numba's cache for the source as it is now? Read from the
    cache's index files (``kernels.<entry>-*.nbi`` beside the module, or under numba's
    ``CACHE_DIR``) as numba reads them, without loading numba's compiler: an index counts if it
    was written by this numba version for this source, the source's stamp in it being the one numba
    compares (the SHA-256 of the file's bytes since numba 0.68, its mtime and size before; both are
    accepted, so a file touched by a checkout but unchanged still counts where numba's does). True
    means a run will load the engine in about a second, False that it will compile it first (once
    per install or edit; the time is in docs/sph.md). ``source``: the module file to look for
    (default: this package's ``kernels.py``; tests)."""
    import hashlib
    import pickle

    import numba

    src = Path(source) if source is not None else Path(__file__).with_name("kernels.py")
    st = src.stat()
    stamps = (hashlib.sha256(src.read_bytes()).digest(), (st.st_mtime, st.st_size))
    where = [src.parent / "__pycache__"] + ([Path(numba.config.CACHE_DIR)] if numba.config.CACHE_DIR else [])
    pattern = f"{src.stem}.{ENTRY[scheme]}-*.nbi"
    for idx in (i for d in where if d.is_dir() for i in d.rglob(pattern)):
        try:
            with idx.open("rb") as f:
                if pickle.load(f) != numba.__version__:
                    continue
                stamp, _ = pickle.loads(f.read())
        except Exception:  # noqa: BLE001 - an unreadable or foreign index is not a cache numba would use
            continue
        if any(stamp == s for s in stamps):
            return True
    return False


def warm(scheme: str = "default") -> None:
    """Compile (or load) everything a run of ``scheme`` uses: packing, the neighbour lists, the
    segment index, the time loop, the probes."""
    import numpy as np

    from ..geometry import Section
    from . import kernels as K
    from .scene import build_particles
    from .settings import Settings, paper_settings
    from .solver import Excitation, Simulation

    sec = Section.trapezoid(0.2, 0.1, 30.0)
    P = build_particles(sec, 0.02, crest=0.05, packed=scheme == "default", threads=1)
    sim = Simulation(P, Settings(threads=1) if scheme == "default" else paper_settings(threads=1), Excitation.none(), 0.1)
    sim.run_steps(20)
    K.column_height(sim.P.x, sim.P.z, sim.P.rho, sim.P.m, sim.P.is_wall, np.array([0.0]), 0.04)
    # the kernels' entry points for checks and tests (each compiled once here, not in every process that calls them)
    kind = K.WENDLAND if scheme == "default" else K.CUBIC
    K.kernel_values(np.array([0.01]), 0.04, kind)
    K.density_step(sim.arrays(), sim.nbr, sim.nf, sim.params, 0.0, 0.0, -9.81)
    K.bed_distances_all(sim.P.x, sim.P.z, sim.bed_x, sim.bed_z)
    K.bed_distances_indexed(sim.P.x, sim.P.z, sim.arrays(), sim.params)
    K.excitation_at(np.zeros(3), 0.1, 0.05)


def warm_all() -> int:
    """Both schemes, each in its own process, at the same time; returns the worst exit code."""
    procs = [subprocess.Popen([sys.executable, "-m", "reservoir_slosh.sph.warmup", s]) for s in SCHEMES]
    return max(p.wait() for p in procs)


if __name__ == "__main__":  # pragma: no cover - run as a script
    arg = sys.argv[1] if len(sys.argv) > 1 else "all"
    if arg == "all":
        sys.exit(warm_all())
    if arg not in SCHEMES:
        sys.exit(f"usage: python -m reservoir_slosh.sph.warmup [all|{'|'.join(SCHEMES)}]")
    warm(arg)
