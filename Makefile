# hormodular: `make` installs everything ([all] extras and the dev tools, at the
# versions of uv.lock) and regenerates every artifact; `make test` checks the lock,
# runs lint, a clean rebuild into a temporary folder, and the test suite.
# `make lock` refreshes uv.lock after pyproject.toml's dependencies change.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: all system venv build test lint lint-imports typecheck format check-size check-lock lock clean

all: system venv build

system:
	bash scripts/install-system-deps.sh

# uv installs the locked versions (all extras, dev tools included) into the venv;
# --inexact keeps the venv's own pip for ad-hoc installs.
$(STAMP): pyproject.toml uv.lock
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	test -x $(BIN)/uv || $(BIN)/python -m pip install -q 'uv>=0.5'
	UV_PROJECT_ENVIRONMENT=$(VENV) $(BIN)/uv sync -q --frozen --all-extras --inexact
	touch $(STAMP)

venv: $(STAMP)

build: venv
	$(BIN)/hormodular build --out build

lint: venv lint-imports
	$(BIN)/python -m ruff check .
	$(BIN)/python -m ruff format --check .
	$(BIN)/python scripts/typecheck.py

# mypy alone (strict for the core; see [tool.mypy] in pyproject.toml); cached in .mypy_cache
typecheck: venv
	$(BIN)/python scripts/typecheck.py

# The import contracts of pyproject.toml ([tool.importlinter]).
lint-imports: venv
	$(BIN)/python scripts/lint_imports.py

# uv.lock must match pyproject.toml (refresh it with `make lock`).
check-lock: venv
	$(BIN)/uv lock --check --offline || { echo "uv.lock is out of date with pyproject.toml: run make lock" >&2; exit 1; }

lock: venv
	$(BIN)/uv lock

format: venv
	$(BIN)/python -m ruff format .
	$(BIN)/python -m ruff check --fix .

check-size:
	bash scripts/check-repo-size.sh

test: system venv check-lock lint check-size
	set -e; out=$$(mktemp -d); \
	$(BIN)/hormodular build --out $$out; \
	HORMODULAR_BUILD_DIR=$$out $(BIN)/python -m pytest -q; \
	rm -rf $$out

clean:
	rm -rf build
