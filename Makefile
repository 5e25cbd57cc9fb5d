# Two commands for a fresh clone: `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast venv bytecode clean bench table

# uv (from PyPI) installs the same packages about 5x faster than pip (measured in one run beside a
# busy process, both caches warm: 13.9 s against 70.4 s for a fresh venv, load 1.7-2.0); where uv
# cannot be installed or fails, pip does the install.
#
# The packages are installed with their bytecode compiled (uv: --compile-bytecode; pip does it by
# default), and the project's own modules are compiled before every demo and test run: where
# PYTHONDONTWRITEBYTECODE is set (it is on the shared machines) Python never writes a .pyc, so
# without them every process (each test worker, each pool or Dask worker, each CLI call a test
# makes) compiled numpy, scipy, matplotlib, numba and dask from source again: measured, one
# `assess --tier 2` of a small pond took 13.6 s without and 6.4 s with them (load 1.0-1.2).
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	($(BIN)/python -m pip install --quiet uv && $(BIN)/python -m uv pip install --quiet --compile-bytecode --python $(BIN)/python -e ".[test]") \
	  || ($(BIN)/python -m pip install --quiet --upgrade pip && $(BIN)/python -m pip install --quiet -e ".[test]")
	touch $(STAMP)

venv: $(STAMP)

bytecode: $(STAMP)
	$(BIN)/python -m compileall -q reservoir_slosh

demo: bytecode
	$(BIN)/reservoir-slosh assess configs/tameike_jra_level2.yaml

# the suite on every core (pytest-xdist; tests sharing an expensive fixture stay on one worker:
# xdist_group); tests/conftest.py compiles the SPH engine once before the workers start. The 15
# slowest tests are listed at the end (the 8-minute budget of README, "The two commands").
test: bytecode
	$(BIN)/python -m pytest -q -n auto --dist loadgroup --durations=15

test-fast: bytecode
	$(BIN)/python -m pytest -q -n auto --dist loadgroup -m "not slow"

bench: $(STAMP)
	$(BIN)/python benchmarks/modes_speed.py
	$(BIN)/python benchmarks/spectrum_speed.py
	$(BIN)/python benchmarks/screen_inventory.py
	$(BIN)/python benchmarks/sph_throughput.py
	$(BIN)/python benchmarks/tier2_tameike.py

table: $(STAMP)
	$(BIN)/reservoir-slosh build-table --out reservoir_slosh/data/trapezoid_table.npz

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
