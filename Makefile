# Two commands do all set-up on a fresh machine: `make test` and `make gallery`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.lightmodel-installed

.PHONY: test gallery bench install clean

# Re-install only when the project's metadata changed (or on a fresh machine).
$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(PY) -m pytest -q

# The trade-off page needs benchmark results: a quick run (a minute or two) when no
# fuller ones are there (`lightmodel bench` writes the full grid to build/bench/).
gallery: $(STAMP)
	test -f build/bench/results.csv || $(PY) -m lightmodel.bench_cli --quick --out build/bench
	$(PY) -m lightmodel.gallery

bench: $(STAMP)
	$(PY) -m lightmodel.bench shade
	$(PY) -m lightmodel.bench_render --quick
	$(PY) -m lightmodel.bench_cli --out build/bench

clean:
	rm -rf build
