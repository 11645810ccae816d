# Two commands on a fresh Debian/Ubuntu machine with Python 3.11 or 3.12 (README.md):
#   make run    set up .venv if needed, then start the node with config/default.yaml
#   make test   set up .venv if needed, reinstall the package, run every test under test/
#               (test/run.sh: the model tier also as plain Python, NUMBA_DISABLE_JIT=1;
#               the rest on WORKERS pytest-xdist workers, with the packaging tier beside)
#   make bench  set up .venv if needed, add MoorDyn and MoorPy to it, run
#               bench/compare_moordyn.py (bench/compare_moorpy.py runs by hand)
# Variables: PYTHON (interpreter for a new .venv), PARAMS (parameter file for `make run`),
# PYTEST_ARGS (one plain pytest run of test/ with these arguments instead of test/run.sh,
# then the plain-Python run; e.g. PYTEST_ARGS='-k flake8'), WORKERS (pytest-xdist workers
# of test/run.sh), PURE_PYTHON (0 skips the plain-Python run), BENCH_ARGS (options
# of bench/compare_moordyn.py, e.g. BENCH_ARGS='--cases paper_11 --repeats 1').

SHELL := /bin/bash
VENV := .venv
BIN := $(VENV)/bin
PYTHON ?=
PARAMS ?= config/default.yaml
PYTEST_ARGS ?=
BENCH_ARGS ?=
# MoorDyn (C++ core, PyPI wheels) is a benchmark dependency only, never a run-time one.
MOORDYN := moordyn>=2.7,<2.8
# MoorPy (quasi-static catenary solver, bench/compare_moorpy.py): a benchmark dependency only.
MOORPY := moorpy==1.3.0

# The ros-jazzy-* wheels from PyPI are used with these Python versions.
SUPPORTED_PYTHONS := 3.11 3.12
PYTHON_CANDIDATES := python3.11 python3.12 python3
VERSION_CHECK := import sys; sys.exit(sys.version_info[:2] not in ((3, 11), (3, 12)))

# The venv is self-contained: a sourced ROS 2 (apt) or a parent venv process must not leak
# its Python path or libraries into it (the rclpy wheels set both themselves at start-up).
unexport PYTHONPATH LD_LIBRARY_PATH AMENT_PREFIX_PATH _ROS_WHEELS_BOOTSTRAP_COMPLETE

# setuptools builds in the source tree; stale copies in build/lib would end up in the wheel.
SETUPTOOLS_LEFTOVERS := build/lib build/bdist.* buoy_mooring_ros.egg-info
# Always through a wheel (--use-pep517): without it a pip older than 23.1 (Debian 12's
# python3.11 venvs have 23.0.1) falls back to `setup.py install`, which follows setup.cfg's
# colcon setting and puts the console scripts in lib/buoy_mooring_ros/ only, not in bin/.
# The wheel is built without the model's kernels (BUOY_MOORING_ROS_COMPILE=0; setup.py
# compiles them into every other build): they are compiled after the install into numba's
# cache next to the installed modules (-P: the installed package, not the source tree in
# the working directory), where a reinstall keeps them while the model is unchanged, so
# that the first start of the node is as quick as the later ones.
INSTALL_WHEEL := rm -rf $(SETUPTOOLS_LEFTOVERS) \
	&& BUOY_MOORING_ROS_COMPILE=0 $(BIN)/python -m pip install --quiet --use-pep517 \
		--no-warn-script-location --no-deps --force-reinstall . \
	&& rm -rf $(SETUPTOOLS_LEFTOVERS)
WARM_UP_PARAMS := $(CURDIR)/config/default.yaml
INSTALL_PACKAGE := $(INSTALL_WHEEL) && $(BIN)/python -P -m buoy_mooring_ros.warm_up $(WARM_UP_PARAMS)

.PHONY: run test bench check-python clean

run: $(VENV)/.run-deps
	$(INSTALL_PACKAGE)
	$(BIN)/mooring_node --ros-args --params-file $(PARAMS)

# test/run.sh compiles the kernels (the warm-up of INSTALL_PACKAGE) beside the model tier
# as plain Python (numba's own switch runs the same code uncompiled, without the tests
# marked needs_jit), then runs the rest in parallel; its header says how. PURE_PYTHON=0
# skips the plain-Python run. The tiers are markers of setup.cfg that every test module
# sets (test/conftest.py).
PURE_PYTHON ?= 1
WORKERS ?= 2

test: $(VENV)/.test-deps
ifeq ($(strip $(PYTEST_ARGS)),)
	$(INSTALL_WHEEL)
	bash test/run.sh $(BIN) $(WORKERS) $(PURE_PYTHON) $(WARM_UP_PARAMS)
else
	$(INSTALL_PACKAGE)
	$(BIN)/pytest test/ --durations=15 $(PYTEST_ARGS)
	@if [ "$(PURE_PYTHON)" = 1 ]; then \
		echo "the model's tests as plain Python (NUMBA_DISABLE_JIT=1):"; \
		NUMBA_DISABLE_JIT=1 $(BIN)/pytest test/ -m 'model and not slow and not needs_jit' \
			-q -p no:cacheprovider; \
	fi
endif

# The benchmark runs from the source tree (bench/ puts the repository on sys.path).
bench: $(VENV)/.bench-deps
	$(BIN)/python bench/compare_moordyn.py --plot docs/bench_scaling.png $(BENCH_ARGS)

# Shell fragment: sets $$py to the first working candidate (or $$PYTHON), or fails naming
# the versions that work.
FIND_PYTHON := if [ -n "$(PYTHON)" ]; then candidates="$(PYTHON)"; \
	else candidates="$(PYTHON_CANDIDATES)"; fi; \
	py=; for c in $$candidates; do \
		if "$$c" -c '$(VERSION_CHECK)' 2>/dev/null; then py=$$c; break; fi; \
	done; \
	if [ -z "$$py" ]; then \
		echo "error: buoy_mooring_ros needs Python $(subst $() , or ,$(SUPPORTED_PYTHONS))" \
			"(the versions of the ros-jazzy-* wheels); none of: $$candidates. Install one" \
			"(Debian 12: python3.11 python3.11-venv; Ubuntu 24.04: python3.12 python3.12-venv)" \
			"or name it with PYTHON=/path/to/python3.12." >&2; \
		exit 1; \
	fi

check-python:
	@$(FIND_PYTHON); echo "$$py"

$(BIN)/python:
	@$(FIND_PYTHON); \
	echo "creating $(VENV) with $$py ($$("$$py" -c 'import sys; print(sys.version.split()[0])'))"; \
	"$$py" -m venv $(VENV) || { rm -rf $(VENV); \
		echo "error: '$$py -m venv' failed; on Debian/Ubuntu install $$(basename "$$py")-venv" >&2; \
		exit 1; }
	@touch $(VENV)/COLCON_IGNORE $(VENV)/AMENT_IGNORE

# Stamps: the dependency install is skipped while the requirement files are unchanged.
$(VENV)/.run-deps: requirements.txt | $(BIN)/python
	$(BIN)/python -m pip install --quiet -r requirements.txt
	@touch $@

$(VENV)/.test-deps: requirements.txt requirements-test.txt | $(BIN)/python
	$(BIN)/python -m pip install --quiet -r requirements-test.txt
	@touch $@ $(VENV)/.run-deps

$(VENV)/.bench-deps: $(VENV)/.run-deps
	$(BIN)/python -m pip install --quiet '$(MOORDYN)' '$(MOORPY)'
	@touch $@

clean:
	rm -rf $(VENV) $(SETUPTOOLS_LEFTOVERS)
