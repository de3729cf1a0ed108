# FeatherStar: the two set-up commands are `make demo` and `make test`.
# Both create .venv when it is missing and (re)install the project when pyproject.toml changed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.install-stamp
OUT    ?= out/demo

.PHONY: install demo test bench lint reference clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[test]"
	touch $(STAMP)

install: $(STAMP)

demo: install
	$(BIN)/featherstar demo --out $(OUT)

test: install
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

bench: install
	$(BIN)/python -m pytest -q benchmarks --benchmark-only

lint: install
	$(BIN)/ruff check .

reference: install
	$(BIN)/featherstar reference-stroke fit

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
