# armguard — the first target is help.
PY      ?= python3
VENV    := .venv
VPY     := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
ROBOTS  := planar2 arm3 puma560 ur5 panda

.PHONY: help setup derive test test-fast bench demo reactions lint clean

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

test: $(STAMP)  ## run the whole test suite (parallel over the cores; CI runs this)
	$(VPY) -m pytest -n auto

test-fast: $(STAMP)  ## the quick subset for development (no long closed-loop runs)
	$(VPY) -m pytest -n auto -m "not slow"

bench: $(STAMP)  ## run the benchmarks, writing bench/*.json
	$(VPY) -m armguard.cli bench all --out bench

demo: $(STAMP)  ## the paper-cup experiment on the default arm (arm3), written to runs/demo
	$(VPY) -m armguard.cli demo

reactions: $(STAMP)  ## contact force per reaction (clamp, impact; arm3, panda) and the cup against speed -> bench/
	$(VPY) -m armguard.runtime.experiments.reactions --out bench

lint: $(STAMP)  ## ruff, and the import layers (tests/importgraph.py: its counts, then import-linter's contracts)
	$(VPY) -m ruff check armguard derive runtime sim tests
	$(VPY) tests/importgraph.py lint

clean:  ## remove the venv and caches
	rm -rf $(VENV) .pytest_cache .ruff_cache
