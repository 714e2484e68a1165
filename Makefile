# Two entry points for a fresh machine (see README): `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Keep the compiled bytecode and pytest's rewritten test modules between runs (some machines set
# PYTHONDONTWRITEBYTECODE): a second `make test-fast` then skips about 8 s of compiling.
unexport PYTHONDONTWRITEBYTECODE

.PHONY: setup demo test test-fast lint bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	bash .ci/install-system-deps.sh
	$(BIN)/python -m pip install --quiet -e '.[test,backends]' \
		|| echo "setup: optional NLP backends (cyipopt, pyomo) not installed; they report unavailable"
	bash .ci/build-pynumero.sh $(BIN)/python
	touch $(STAMP)

setup: $(STAMP)

demo: setup
	$(BIN)/workbench demo

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports

test: lint
	$(BIN)/python -m pytest -q

# The suite without the tests that are slow or need a browser, PostgreSQL or the optional backends.
test-fast: lint
	$(BIN)/python -m pytest -q -m "not slow and not browser and not postgres and not backends"

bench: setup
	for script in benchmarks/bench_*.py; do $(BIN)/python $$script || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache
