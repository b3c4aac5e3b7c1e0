# The two set-up commands of the README are `make run` and `make test`.
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip
STAMP := $(VENV)/.installed
PYTHON ?= python3

.PHONY: install run test bench clean docs

install: $(STAMP)

$(STAMP): pyproject.toml scripts/install-system-deps.sh
	bash scripts/install-system-deps.sh
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q -e '.[test]'
	touch $(STAMP)

run: install
	$(VENV)/bin/safespeed demo

test: install
	$(PY) -m pytest

bench: install
	$(PY) scripts/bench.py

docs: install
	$(PY) scripts/make_method_docs.py

clean:
	rm -rf $(VENV) var build *.egg-info
