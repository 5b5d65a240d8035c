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

gallery: $(STAMP)
	$(PY) -m lightmodel.gallery

bench: $(STAMP)
	$(PY) -m lightmodel.bench shade

clean:
	rm -rf build
