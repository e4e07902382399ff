# hormodular: `make` installs everything and regenerates every artifact;
# `make test` runs lint, a clean rebuild into a temporary folder, and the test suite.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: all system venv build test lint typecheck format check-size clean

all: system venv build

system:
	bash scripts/install-system-deps.sh

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip setuptools wheel
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)

build: venv
	$(BIN)/hormodular build --out build

lint: venv
	$(BIN)/python -m ruff check .
	$(BIN)/python -m ruff format --check .
	$(BIN)/python scripts/typecheck.py

# mypy alone (strict for the core; see [tool.mypy] in pyproject.toml); cached in .mypy_cache
typecheck: venv
	$(BIN)/python scripts/typecheck.py

format: venv
	$(BIN)/python -m ruff format .
	$(BIN)/python -m ruff check --fix .

check-size:
	bash scripts/check-repo-size.sh

test: system venv lint check-size
	set -e; out=$$(mktemp -d); \
	$(BIN)/hormodular build --out $$out; \
	HORMODULAR_BUILD_DIR=$$out $(BIN)/python -m pytest -q; \
	rm -rf $$out

clean:
	rm -rf build
