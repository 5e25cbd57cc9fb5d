import os

import pytest

# Tests must never write outside tmp_path; keep matplotlib's cache there too.
os.environ.setdefault("MPLBACKEND", "Agg")

G = 9.81


@pytest.fixture(scope="session")
def g():
    return G
