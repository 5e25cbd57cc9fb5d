import os
import tempfile

import pytest

# hypothesis' storage (example database, caches) goes to a temporary folder, not the working tree
os.environ.setdefault("HYPOTHESIS_STORAGE_DIRECTORY", os.path.join(tempfile.gettempdir(), "reservoir-slosh-hypothesis"))

# Tests must never write outside tmp_path; keep matplotlib's cache there too.
os.environ.setdefault("MPLBACKEND", "Agg")

G = 9.81


@pytest.fixture(scope="session")
def g():
    return G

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
