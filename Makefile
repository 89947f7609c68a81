# glshade: `make demo` installs the core package and renders the default scene into out/,
# `make test` installs the test extras too and runs the suite.
# Both create .venv/ (with PYTHON, default python3) and install glshade into it, non-editable,
# so the tests exercise the installed wheel (shaders as package data included).
PYTHON ?= python3
VENV ?= .venv
# the PNG encoder candidates and the end-to-end peers (pyrender, PyVista) of make bench live in
# a venv of their own: the peers pull in scipy and networkx, which trimesh then imports, and
# the test venv must not have them (tests/testing/test_pytest_extra.py)
PEERS_VENV ?= .venv-peers
VBIN := $(VENV)/bin
STAMP := $(VENV)/.glshade-installed
CORE_STAMP := $(VENV)/.glshade-core
SOURCES := pyproject.toml $(shell find glshade -name '*.py') $(wildcard glshade/compare/scenes/*) \
           $(wildcard glshade/view/assets/*) \
           $(wildcard shaders/*)
PYTEST_ARGS ?=
# pytest-xdist processes for `make test` (0: one process); 2 halves the suite's time on a
# 2-core machine (11 min -> 7 min measured), the GL tests' llvmpipe threads share the cores
PYTEST_JOBS ?= 2

.PHONY: demo test docs bench fuzz system clean

system:
	@sh scripts/setup-system.sh $(PYTHON)

$(STAMP): $(SOURCES)
	@sh scripts/setup-system.sh $(PYTHON)
	test -x $(VBIN)/python || $(PYTHON) -m venv $(VENV)
	$(VBIN)/python -m pip install --quiet --upgrade pip
	$(VBIN)/python -m pip install --quiet ".[test]"
	$(VBIN)/python -m pip install --quiet --no-deps --force-reinstall .
	touch $(STAMP)

# what rendering needs and no more: the core install, no browser, no test packages
$(CORE_STAMP): $(SOURCES)
	@sh scripts/setup-system.sh $(PYTHON) core
	test -x $(VBIN)/python || $(PYTHON) -m venv $(VENV)
	$(VBIN)/python -m pip install --quiet --upgrade pip
	$(VBIN)/python -m pip install --quiet .
	$(VBIN)/python -m pip install --quiet --no-deps --force-reinstall .
	touch $(CORE_STAMP)

demo: $(CORE_STAMP)
	@sh scripts/setup-system.sh $(PYTHON) core
	$(VBIN)/python -m glshade.compare.demo --out out
	@echo "glshade is in $(VENV)/: run $(VBIN)/glshade --help (or: . $(VENV)/bin/activate)"

# lint (ruff), types (mypy), the import walls (pyproject.toml [tool.importlinter],
# docs/architecture.md), then pytest; each is configured in pyproject.toml
test: system $(STAMP)
	$(VBIN)/ruff check glshade tests scripts docs/tutorials
	$(VBIN)/mypy
	$(VBIN)/lint-imports --no-cache
	GLSHADE_EXPECT_INSTALLED=1 $(VBIN)/pytest -n $(PYTEST_JOBS) --durations=15 $(PYTEST_ARGS)

# the documentation site (docs/README.md): the docs extra (mkdocs, Material, mkdocstrings) on
# top of the test venv, the tutorials' scripts for their figures, then mkdocs build --strict
# into build/site (a warning, broken link or anchor, or missing page fails it)
DOCS_STAMP := $(VENV)/.glshade-docs
$(DOCS_STAMP): $(STAMP)
	$(VBIN)/python -m pip install --quiet ".[docs]"
	$(VBIN)/python -m pip install --quiet --no-deps --force-reinstall .
	touch $(DOCS_STAMP)

docs: system $(DOCS_STAMP)
	rm -rf build/docs-figures
	$(VBIN)/python docs/tutorials/run.py --figures build/docs-figures/tutorials/figures
	NO_MKDOCS_2_WARNING=1 $(VBIN)/mkdocs build --strict --clean
	$(VBIN)/python scripts/docsite/check_site.py build/site
	@echo "the site is in build/site/: open build/site/index.html"

# the fuzzers of tests/fuzz/ (scene files, mesh files, manifests; the mesh and manifest fuzzers
# run twice as many) and the GL-vs-reference property test, FUZZ_EXAMPLES random examples each
# instead of make test's 60 and 40, never derandomised (the hypothesis profile "fuzz" of
# tests/conftest.py, even with CI=true).  Shrunk failures: tests/regressions/fuzz/last-failure-*.json
# and tests/regressions/last-failure.json
FUZZ_EXAMPLES ?= 400
fuzz: system $(STAMP)
	GLSHADE_EXPECT_INSTALLED=1 GLSHADE_HYPOTHESIS_PROFILE=fuzz GLSHADE_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) \
	GLSHADE_PROPERTY_EXAMPLES=$(FUZZ_EXAMPLES) $(VBIN)/pytest -s -p no:warnings tests/fuzz \
	tests/reference/test_property.py

# speed bench, the accuracy sweep (its plot and FLIP packages come with the
# test extra), both into docs/bench/; then the BRDF report into docs/brdf/arbitrary.md.
# The bench extra adds meshoptimizer (vertex-cache rows; compiled, so it may fail: then they
# are skipped and the report says so); the plugin's per-test cost goes to docs/bench/plugin.md;
# the PNG encoders to docs/bench/png.md; batch throughput, the CPU split per image, then glshade batch against
# hand-written moderngl + Pillow, pyrender and PyVista end to end, to docs/bench/batch.md
bench: system $(STAMP)
	mkdir -p docs/bench
	$(VBIN)/python -m pip install --quiet ".[bench]" || echo "bench: the bench extra (meshoptimizer) did not install; its rows are skipped"
	$(VBIN)/python -m glshade.bench -o docs/bench/speed.md
	$(VBIN)/python -m glshade.bench.plugin -o docs/bench/plugin.md
	$(VBIN)/python -m glshade.bench.accuracy --preset full --out docs/bench
	$(VBIN)/python -m glshade.bench.brdf_report --out docs/brdf
	$(VBIN)/python -m glshade.batch.bench --jobs 240 --only local1,local2 -o docs/bench/batch.md
	$(VBIN)/python -m glshade.bench.batch_split --jobs 60 -o docs/bench/batch.md
	test -x $(PEERS_VENV)/bin/python || $(PYTHON) -m venv $(PEERS_VENV)
	$(PEERS_VENV)/bin/python -m pip install --quiet . && $(PEERS_VENV)/bin/python -m pip install --quiet --no-deps --force-reinstall .
	$(PEERS_VENV)/bin/python -m pip install --quiet zlib-ng fpng imagecodecs opencv-python-headless qoi || echo "bench: some PNG encoder candidates did not install; their rows are skipped"
	$(PEERS_VENV)/bin/python -m glshade.bench.png -o docs/bench/png.md
	$(PEERS_VENV)/bin/python -m pip install --quiet pyrender pyvista || echo "bench: pyrender / pyvista did not install; their batch rows are skipped"
	$(PEERS_VENV)/bin/python -m glshade.bench.batch_peers -o docs/bench/batch.md

clean:
	rm -rf $(VENV) $(PEERS_VENV) out build dist
