# The two set-up commands of the README are `make run` and `make test`.
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip
STAMP := $(VENV)/.installed
PYTHON ?= python3
# openapi-python-client, the client generator the suite checks the OpenAPI document with, pins an httpx
# older than the project's: it gets a venv of its own.
GENERATORS := .venv-generators
GENERATORS_STAMP := $(GENERATORS)/.installed

.PHONY: install run lint test bench fuzz attack clean docs constraints api-types

# The browser app: npm ci when the lock file changes, a rebuild when its sources do.
APP := backend/safespeed/static/app/index.html
NODE_STAMP := frontend/node_modules/.package-lock.json
FRONTEND_SRC := $(shell find frontend/src -type f) frontend/index.html frontend/vite.config.ts frontend/tsconfig.json

install: $(STAMP) $(APP) $(GENERATORS_STAMP)

$(NODE_STAMP): frontend/package.json frontend/package-lock.json
	cd frontend && npm ci --no-audit --no-fund
	touch $@

$(APP): $(NODE_STAMP) $(FRONTEND_SRC)
	cd frontend && npm run build

# constraints.txt pins the versions the suite last passed with (regenerate with `make constraints`),
# so that a new upstream release cannot turn a fresh machine's CI red.
$(STAMP): pyproject.toml constraints.txt scripts/install-system-deps.sh
	bash scripts/install-system-deps.sh
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q -c constraints.txt -e '.[test]'
	touch $(STAMP)

$(GENERATORS_STAMP): scripts/generators-constraints.txt
	test -x $(GENERATORS)/bin/python || $(PYTHON) -m venv $(GENERATORS)
	$(GENERATORS)/bin/pip install -q -r scripts/generators-constraints.txt
	touch $(GENERATORS_STAMP)

constraints:
	$(PIP) freeze --exclude-editable | grep -v '^safespeed' > constraints.txt

run: install
	$(VENV)/bin/safespeed demo

# The habits, before the tests: the backend's lint, format and types (config in pyproject.toml), the
# browser app's lint (its types are checked by `npm run build`). The import contracts are a test
# (tests/architecture).
lint: install
	$(VENV)/bin/ruff check backend
	$(VENV)/bin/ruff format --check backend
	$(VENV)/bin/mypy
	cd frontend && npm run lint

test: lint
	$(PY) -m pytest

bench: install
	$(PY) scripts/bench.py

# The upload parsers fuzzed longer than the suite does (tests/fuzz/test_parsers.py), with fresh randomness.
FUZZ_EXAMPLES ?= 5000
fuzz: install
	SAFESPEED_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest tests/fuzz/test_parsers.py -p no:warnings

# The combined attack of tests/faults/test_hostile_tenant.py, timing-sensitive: on a quiet machine.
attack: install
	SAFESPEED_ATTACK=1 $(PY) -m pytest tests/faults/test_hostile_tenant.py

docs: install
	$(PY) scripts/make_method_docs.py

# The browser app's API types from the OpenAPI document; commit the result (a stale file fails `make test`).
api-types: install
	$(PY) scripts/api_types.py

clean:
	rm -rf $(VENV) $(GENERATORS) var build *.egg-info frontend/node_modules backend/safespeed/static/app
