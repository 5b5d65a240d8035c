# Two commands do all set-up on a fresh machine: `make test` and `make gallery`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.lightmodel-installed

.PHONY: test lint gallery bench install clean

# Re-install only when the project's metadata changed (or on a fresh machine).
$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

# The test files are spread over the cores (at most 4 workers; a file's tests stay in one worker, so
# its module fixtures are built once). `$(PY) -m pytest FILE` alone runs in one process.
PYTEST_WORKERS ?= auto
test: lint
	$(PY) -m pytest -q -n $(PYTEST_WORKERS) --maxprocesses 4 --dist loadfile

# ruff, mypy and the layers contract (import-linter: each layer imports only from those below it) must pass.
lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/mypy
	$(BIN)/lint-imports --no-cache

# The trade-off page needs benchmark results: a quick run (about 20 s on 2 idle cores) when no
# fuller ones are there (`make bench` writes the full grid to build/bench/).
gallery: $(STAMP)
	test -f build/bench/results.csv || $(BIN)/lightmodel bench --quick --out build/bench
	$(BIN)/lightmodel gallery --out build/gallery --bench build/bench

bench: $(STAMP)
	$(BIN)/lightmodel bench shade
	$(PY) -m lightmodel.tools.bench.framerate --quick
	$(BIN)/lightmodel bench --out build/bench

clean:
	rm -rf build
