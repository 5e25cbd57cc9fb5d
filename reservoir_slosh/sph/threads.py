"""How many threads an SPH run uses, decided by measurement (``docs/sph.md``, "Threads").

The compiled step (``kernels.advance``) gives the same result bit for bit on one thread or
several (tested), so the choice is only about speed. Threads pay for large scenes on an idle machine and lose when another process competes
for the cores (every parallel pass waits for its slowest thread) or when the scene is small
(the passes' fork-join costs more than the work). So:

* ``threads = 1``: one thread; ``threads = N > 1``: ``N`` threads, always;
* ``threads = "auto"`` (the default): start on one thread below :data:`SERIAL_BELOW` particles
  and on all cores above, then measure: every :data:`TRIAL_EVERY_S` seconds of wall time one
  block runs on the other setting, and the run keeps whichever took less time per step (by
  more than :data:`HYSTERESIS`). A run thus follows the machine's load as it changes.

The setting comes from the run's settings (``tier2.threads`` or a scene's ``settings.threads``),
which the caller resolves (the CLI: ``--threads``, then ``RESERVOIR_SLOSH_THREADS`` where the
config says ``auto``); the engine never reads the environment. A batch of Tier 2 runs
(``screen``, Dask) runs each pond on one thread.
"""

from __future__ import annotations

import time

from ..config import parse_threads

#: below this many particles a run starts serial (the crossover measured on 2 cores, docs/sph.md)
SERIAL_BELOW = 4000
#: wall seconds between trials of the other variant
TRIAL_EVERY_S = 3.0
#: the other variant must be this much faster per step to take over
HYSTERESIS = 0.10


def cores() -> int:
    import numba  # lazy: the settings must not load numba

    return int(numba.config.NUMBA_NUM_THREADS)


class Policy:
    """Chooses the variant of each block of a run (see module docstring)."""

    def __init__(self, setting, n_particles: int):
        setting = parse_threads(setting)
        self.setting = setting
        avail = cores()
        if setting == "auto":
            self.threads = avail
            self.adaptive = avail > 1
            self.parallel = avail > 1 and n_particles >= SERIAL_BELOW
        else:
            self.threads = min(int(setting), avail)
            self.adaptive = False
            self.parallel = self.threads > 1
        self.per_step = {True: None, False: None}  # seconds per step of each variant, last measured
        self._warm = {True: False, False: False}  # a variant's first block loads its code: not timed
        self._last_trial = time.perf_counter()
        self._trial = False  # running the other variant to time it
        self.switches = 0

    def variant(self) -> bool:
        """True: all the policy's threads for the next block; False: one thread."""
        if self.adaptive and not self._trial and time.perf_counter() - self._last_trial > TRIAL_EVERY_S:
            self._trial = True
        return self.parallel != self._trial

    def record(self, parallel: bool, seconds: float, steps: int) -> None:
        """The wall time of the block just run on ``parallel`` (``steps`` steps)."""
        if not self._warm[parallel]:
            self._warm[parallel] = True  # its first block paid for loading the compiled code
            return
        if steps > 0:
            self.per_step[parallel] = seconds / steps
        if self._trial and parallel != self.parallel:
            self._trial = False
            self._last_trial = time.perf_counter()
            mine = self.per_step[self.parallel]
            if mine is None or self.per_step[parallel] < (1.0 - HYSTERESIS) * mine:
                self.parallel = parallel
                self.switches += 1

    def describe(self) -> dict:
        return {"setting": self.setting, "threads": self.threads if self.parallel else 1, "adaptive": self.adaptive, "switches": self.switches}


def set_numba_threads(n: int) -> None:
    """Threads for the next compiled call (numba keeps the setting per calling thread)."""
    import numba

    if numba.get_num_threads() != n:
        numba.set_num_threads(n)
