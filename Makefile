# FeatherStar: the two set-up commands are `make demo` and `make test`.
# Both create .venv when it is missing and (re)install the project when pyproject.toml changed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.install-stamp
OUT    ?= out/demo

# Debian's ferret-datasets (NOAA/PMEL climatologies) feed the default environment.
FERRET := /usr/share/ferret-vis/data/etopo5.cdf
APT    := apt-get install -y -q --no-install-recommends ferret-datasets

.PHONY: install demo test bench lint reference reproduction pack-data clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[test,lagrangian]"
	touch $(STAMP)

$(FERRET):
	@command -v apt-get >/dev/null 2>&1 || { echo "Debian's ferret-datasets is missing and apt-get is not available: install the package ferret-datasets (NOAA/PMEL climatologies, /usr/share/ferret-vis/data)"; exit 1; }
	$(APT) >/dev/null 2>&1 || { apt-get update -q >/dev/null && $(APT); }

install: $(STAMP) $(FERRET)

demo: install
	$(BIN)/featherstar demo --out $(OUT)

# The suite runs on every core, one test file per worker (module fixtures are built once).
test: install
	$(BIN)/ruff check .
	$(BIN)/python -m mypy featherstar
	$(BIN)/python -m pytest -q -n auto --dist loadfile

bench: install
	$(BIN)/python -m pytest -q benchmarks --benchmark-only

lint: install
	$(BIN)/ruff check .

reference: install
	$(BIN)/featherstar reference-stroke fit

reproduction: install
	$(BIN)/featherstar reproduction --out docs/reproduction.md

# Remake the packaged observations (featherstar/data/observed) from the raw ones.
RAW ?= ../shared/data
pack-data: install
	$(BIN)/python -m featherstar.environment.packing $(RAW)

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
