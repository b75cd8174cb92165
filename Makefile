# armguard — the first target is help.
PY      ?= python3
VENV    := .venv
VPY     := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
ROBOTS  := planar2 arm3 puma560 ur5 panda

.PHONY: help setup derive test test-kernels test-fast bench demo reactions lint clean

help:  ## show this help
	@echo "armguard — sensorless collision detection (Slotine-Li adaptive control)"
	@echo
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-10s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	@# setuptools prints an InformationOnly notice for every editable install through its meta-path finder (the
	@# package-dir mapping of derive/, runtime/, ... into armguard.*); it is not a problem of this project
	PYTHONWARNINGS="ignore:::setuptools.command.editable_wheel" $(VPY) -m pip install -q -e '.[all]'
	@# bytecode once, as pip does for a regular install (an editable one skips it): a host with
	@# PYTHONDONTWRITEBYTECODE=1 otherwise compiles ~55 modules in every process (64-76 ms a run, measured)
	$(VPY) -m compileall -q armguard derive runtime sim generated > /dev/null
	@touch $(STAMP)

setup: $(STAMP)  ## create .venv and install armguard editable with every extra and dev tools

derive: $(STAMP)  ## regenerate generated/<robot>/ for every shipped robot (SymPy -> CasADi -> C)
	$(VPY) -m armguard.cli derive $(ROBOTS)

test: $(STAMP)  ## run the whole test suite (parallel over the cores; CI runs this), then test-kernels
	$(VPY) -m pytest -n auto
	@$(MAKE) --no-print-directory test-kernels

# The derive and model tests whose results pass through BLAS (QR, least squares, eigen-decompositions), run again
# under other OpenBLAS kernels and thread counts: the generated files must come out byte-identical under each
# (docs/derivation.md). OPENBLAS_CORETYPE is honoured by the DYNAMIC_ARCH OpenBLAS of the numpy wheel.
KERNELS      := Haswell SandyBridge Prescott
KERNEL_TESTS := tests/test_base_params.py tests/test_derive_output.py tests/test_consistency.py \
                tests/test_codegen.py::test_derive_is_reproducible tests/test_codegen.py::test_generated_is_fresh \
                tests/test_codegen.py::test_manifest_contents "tests/test_derive_dynamics.py::test_regressor_equals_dynamics[arm3]"

test-kernels: $(STAMP)  ## the derive/model tests under OpenBLAS Haswell, SandyBridge, Prescott x 1, 2 threads
	@t0=$$(date +%s); for k in $(KERNELS); do for t in 1 2; do \
	  echo "test-kernels: OPENBLAS_CORETYPE=$$k OPENBLAS_NUM_THREADS=$$t"; \
	  OPENBLAS_CORETYPE=$$k OPENBLAS_NUM_THREADS=$$t $(VPY) -m pytest -n 0 -q -p no:cacheprovider -m "not slow" \
	    $(KERNEL_TESTS) || exit 1; \
	done; done; echo "test-kernels: 6 runs passed in $$(( $$(date +%s) - t0 )) s"

test-fast: $(STAMP)  ## the quick subset for development (no long closed-loop runs)
	$(VPY) -m pytest -n auto -m "not slow"

bench: $(STAMP)  ## run the benchmarks into bench/results/ (ignored by git), then regenerate docs/results.md
	$(VPY) -m armguard.cli bench all --out bench/results
	$(VPY) -m armguard.cli bench report --out bench/results --page docs/results.md

demo: $(STAMP)  ## the paper-cup experiment on the default arm (arm3), written to runs/demo
	$(VPY) -m armguard.cli demo

reactions: $(STAMP)  ## contact force per reaction (clamp, impact; arm3, panda) and the cup against speed -> bench/results/
	$(VPY) -m armguard.runtime.experiments.reactions --out bench/results

lint: $(STAMP)  ## ruff, and the import layers (tests/importgraph.py: its counts, then import-linter's contracts)
	$(VPY) -m ruff check armguard derive runtime sim tests studies
	$(VPY) tests/importgraph.py lint

clean:  ## remove the venv and caches
	rm -rf $(VENV) .pytest_cache .ruff_cache
