import os
import tempfile

# an xdist worker shares the cores with the others: one BLAS thread each (set before numpy loads), or the
# workers' BLAS thread pools oversubscribe the machine (the FE tests ran 2-3x slower beside each other)
if os.environ.get("PYTEST_XDIST_WORKER"):
    for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_v, "1")

import pytest  # noqa: E402

# hypothesis' storage (example database, caches) goes to a temporary folder, not the working tree
os.environ.setdefault("HYPOTHESIS_STORAGE_DIRECTORY", os.path.join(tempfile.gettempdir(), "reservoir-slosh-hypothesis"))

# Tests must never write outside tmp_path; keep matplotlib's cache there too.
os.environ.setdefault("MPLBACKEND", "Agg")

G = 9.81


@pytest.fixture(scope="session")
def g():
    return G


@pytest.fixture(scope="session")
def martin_moyce_run():
    """2:1 column (a = 0.05 m wide, 2a high) in a 16 a tank, 40 particles over the height, alpha
    0.02, to T = t sqrt(2 g / a) = 9.5 (the end of the published data); returns (T, Z = front / a)
    and the two data series: Martin & Moyce (1952) Fig. 3, digitised in pypr/pysph (tests/data,
    BSD-3, LICENSE_pysph.txt). Shared by tests/test_sph.py and the friction test of test_walls.py
    (its inviscid run)."""
    import math
    from pathlib import Path

    import numpy as np

    from reservoir_slosh.geometry import Section
    from reservoir_slosh.sph import solver
    from reservoir_slosh.sph.scene import build_particles

    a = 0.05
    dx = 2 * a / 40
    L = 16 * a
    P = build_particles(Section.trapezoid(L, 2 * a, 0.0), dx, crest=0.05, fluid_x_max=-L / 2 + a)
    Ts = math.sqrt(2 * 9.81 / a)
    fronts = []

    def prog(t, d, step, w):
        f = ~P.is_wall
        fronts.append((t * Ts, (P.x[f].max() + 0.5 * dx + L / 2) / a))

    solver.run(P, solver.Settings(alpha=0.02, block_steps=10), solver.Excitation.none(), 9.5 / Ts, depth=2 * a, progress=prog)
    data = {n: np.loadtxt(Path(__file__).parent / "data" / f"MartinMoyce1952_surge_front_{n}.txt") for n in ("a1.125in", "a2.25in")}
    return np.array(fronts), data


@pytest.fixture(scope="session")
def check_print():
    """A check of a folder's ``report.pdf`` (``--pdf``, render/pdf.py) as a reviewer's print: listed
    in the folder's marker, every page A4 (595.3 x 841.9 pt, read by pypdf from the file) and
    numbered "page k of n" in its own text, ``pages`` pages where given; returns the page count.
    Skipped, saying why, where WeasyPrint cannot load the system's Pango."""
    import json
    import re
    from pathlib import Path

    import pypdf

    from reservoir_slosh.errors import InputError
    from reservoir_slosh.render import pdf as P

    try:
        P.require()
    except InputError as e:
        pytest.skip(str(e))

    def check(folder, pages=None) -> int:
        folder = Path(folder)
        assert "report.pdf" in json.loads((folder / ".reservoir-slosh.json").read_text())["written"]
        reader = pypdf.PdfReader(folder / "report.pdf")
        n = len(reader.pages)
        assert n >= 2 and (pages is None or n in pages), n
        for k, page in enumerate(reader.pages, 1):
            assert (round(float(page.mediabox.width), 1), round(float(page.mediabox.height), 1)) == (595.3, 841.9), k
            assert re.search(rf"page {k} of {n}\b", page.extract_text()), (k, page.extract_text()[-200:])
        return n

    return check

# hypothesis keeps no example database in the working tree (tests write only under tmp_path)
from hypothesis import settings as _hyp_settings

_hyp_settings.register_profile("no-db", database=None)
_hyp_settings.load_profile("no-db")


def pytest_report_header(config):
    """The seed of the fuzz tests' random batch (tests/test_cli_fuzz.py), to repeat a failure."""
    import importlib.util

    if importlib.util.find_spec("hypothesis") is None:
        return None
    seed = os.environ.get("RESERVOIR_SLOSH_FUZZ_SEED")
    if not seed:
        seed = str(int.from_bytes(os.urandom(4), "little"))
        os.environ["RESERVOIR_SLOSH_FUZZ_SEED"] = seed
    return f"fuzz seed: {seed} (RESERVOIR_SLOSH_FUZZ_SEED={seed} repeats the random batch of tests/test_cli_fuzz.py)"


def pytest_configure(config):
    """Compile the SPH engine and the shallow-water kernels once, before any test runs (each in its own process, at once:
    reservoir_slosh.sph.warmup, reservoir_slosh.swe.warmup): the tests, the workers of pytest-xdist and the processes the
    tests start (a screen's pool, Dask workers, the CLI) then load it from numba's cache instead
    of each compiling it, several at the same time. A warm cache makes this a second or two."""
    import subprocess
    import sys

    if hasattr(config, "workerinput"):  # an xdist worker: the controller has done it
        return
    procs = [subprocess.Popen([sys.executable, "-m", m, *a], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for m, a in (("reservoir_slosh.sph.warmup", ["all"]), ("reservoir_slosh.swe.warmup", []))]  # fmt: skip
    for p in procs:
        _, err = p.communicate()
        if p.returncode != 0:
            raise RuntimeError(f"the engine failed to compile ({' '.join(p.args[2:])}):\n{err[-3000:]}")


#: the longest tests (a minute or more on the 2-core machine): scheduled first, so that under
#: pytest-xdist they run beside the many short ones instead of after them
FIRST = ("test_shallow_water_bores_arrive_with_bouscasse", "test_table_5_sloping_tanks_against_the_exact_modes",
         "test_a_killed_screen_whose_record_changed_reruns_every_pond_with_the_new_record", "test_table_4_tanks_free_decay_and_sine_sweep",
         "test_stress_the_24_per_depth_run_that_leaked_now_completes")  # fmt: skip


def pytest_collection_modifyitems(config, items):
    items.sort(key=lambda it: it.originalname not in FIRST)  # stable: the rest keep their order

