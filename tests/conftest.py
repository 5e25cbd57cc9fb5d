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
