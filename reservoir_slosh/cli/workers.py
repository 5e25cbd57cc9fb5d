"""The environment of the Tier 2 worker processes a screen starts: one thread each (several share
the cores). :func:`one_thread` is the local pool's initializer; a worker imports it (and nothing
heavy with it) before it unpickles its first task, so numba and BLAS read these settings when the
task's modules load. Below the CLI nothing reads or writes the environment."""

import os


def one_thread() -> None:
    for name in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"
