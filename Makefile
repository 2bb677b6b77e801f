# Two entry points for a fresh machine (see README): `make run` and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin

# The environment is installed by uv (from PyPI, into the venv): it downloads and unpacks in
# parallel and byte-compiles on every core (--compile-bytecode), so that no process pays the
# compilation at import (PYTHONDONTWRITEBYTECODE=1 environments never write it then). Where
# uv cannot be had, pip does the same, one file at a time, with compileall on every core after.
COMPILE = $(BIN)/python -m compileall -q -j 0 "$$($(BIN)/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')" >/dev/null || true
INSTALL = install() { { $(BIN)/pip install --quiet uv 2>/dev/null \
		&& $(BIN)/uv pip install --python $(BIN)/python --quiet --compile-bytecode -e "$$1"; } \
		|| { $(BIN)/pip install --quiet --no-compile -e "$$1" && $(COMPILE); }; }; install

$(BIN)/softridge: pyproject.toml
	$(PY) -m venv $(VENV)
	$(INSTALL) '.[dev]'
	touch $@

.PHONY: run test bench
run: $(BIN)/softridge
	$(BIN)/softridge ridge --s 1 --theta 120 --out out/ridge

# Everything CI checks: lint; the tests (every example executed as a notebook), on two
# pytest-xdist workers (a module, and the three modules sharing the executed examples, stay
# on one worker: tests/conftest.py); the documentation site, which shows those executed
# notebooks instead of running the examples again; then the site opened in headless
# Chromium (tests/test_docs.py). Chromium is installed (where it is missing) in the background
# while the environment is made and the tests run: only the last step needs it.
test:
	@$(MAKE) --no-print-directory browser & browser=$$!; \
		$(MAKE) --no-print-directory lint && $(BIN)/python -m pytest -q -n 2 --dist loadgroup --ignore=tests/test_docs.py; \
		status=$$?; wait $$browser; exit $$status
	$(MAKE) --no-print-directory docs
	$(BIN)/python -m pytest -q tests/test_docs.py

.PHONY: lint
lint: $(BIN)/softridge
	$(BIN)/ruff check .

# Debian's Chromium for the browser checks of tests/test_docs.py: installed where the machine
# allows it (root with apt-get, as on CI); elsewhere those checks are skipped.
.PHONY: browser
browser:
	@command -v chromium >/dev/null || { [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null \
		&& apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; } \
		|| echo "make: chromium not found and not installable here: tests/test_docs.py skips its browser checks"

bench: $(BIN)/softridge
	$(BIN)/python -c 'import nutils' 2>/dev/null || { $(INSTALL) '.[dev,peer]'; }  # the peer of bench_nutils
	$(BIN)/python benchmarks/bench_ridge.py
	$(BIN)/python benchmarks/bench_cold.py
	$(BIN)/python benchmarks/bench_nutils.py
	$(BIN)/python benchmarks/bench_linsolve.py
	$(BIN)/python benchmarks/bench_linear.py
	$(BIN)/python benchmarks/bench_beta.py
	$(BIN)/python benchmarks/bench_gradients.py
	$(BIN)/python benchmarks/bench_convergence.py
	$(BIN)/python benchmarks/bench_stability.py
	$(BIN)/python benchmarks/bench_sweep.py
	$(BIN)/python benchmarks/bench_tip.py
	$(BIN)/python benchmarks/bench_tip_coverage.py
	$(BIN)/python benchmarks/bench_figures.py
	$(BIN)/python benchmarks/summary.py

# The documentation site (docs/README.md): Sphinx + myst-nb, every example executed as a
# notebook in quick mode, warnings as errors; a fresh build each time, into docs/_build/html.
.PHONY: docs
docs: $(BIN)/softridge
	$(BIN)/python -c 'import sphinx, myst_nb, pydata_sphinx_theme, mathjax, ipykernel, jupytext' 2>/dev/null \
		|| { $(INSTALL) '.[docs]'; }
	$(BIN)/python -m sphinx -E -W --keep-going -b html docs docs/_build/html
