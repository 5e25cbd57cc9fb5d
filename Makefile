# Two commands for a fresh clone: `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast venv clean bench table

# uv (from PyPI) installs the same packages about 5x faster than pip (measured in one run beside a
# busy process, both caches warm: 13.9 s against 70.4 s for a fresh venv, load 1.7-2.0); where uv
# cannot be installed or fails, pip does the install.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	($(BIN)/python -m pip install --quiet uv && $(BIN)/python -m uv pip install --quiet --python $(BIN)/python -e ".[test]") \
	  || ($(BIN)/python -m pip install --quiet --upgrade pip && $(BIN)/python -m pip install --quiet -e ".[test]")
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(BIN)/reservoir-slosh assess configs/tameike_jra_level2.yaml

# the suite on every core (pytest-xdist; tests sharing an expensive fixture stay on one worker:
# xdist_group); tests/conftest.py compiles the SPH engine once before the workers start
test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadgroup

test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadgroup -m "not slow"

bench: $(STAMP)
	$(BIN)/python benchmarks/modes_speed.py
	$(BIN)/python benchmarks/spectrum_speed.py
	$(BIN)/python benchmarks/screen_inventory.py
	$(BIN)/python benchmarks/sph_throughput.py
	$(BIN)/python benchmarks/tier2_tameike.py

table: $(STAMP)
	$(BIN)/reservoir-slosh build-table

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
