# Every target that runs something first makes sure .venv is current; a second call with
# nothing changed costs one timestamp check.
PY := .venv/bin/python
export MUJOCO_GL ?= egl
export OMP_NUM_THREADS ?= 1

.PHONY: run test test-fast tui bench lint clean

.venv/.stamp: pyproject.toml
	test -x $(PY) || python3 -m venv .venv
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q torch==2.13.0
	$(PY) -m pip install -q -e '.[test]'
	touch $@

run: .venv/.stamp
	.venv/bin/hri run-all

test: .venv/.stamp
	.venv/bin/ruff check .
	.venv/bin/lint-imports
	$(PY) -m pytest -q -n auto --dist loadfile --durations=12

test-fast: .venv/.stamp
	$(PY) -m pytest -q -n auto --dist loadfile -m "not slow"

tui: .venv/.stamp
	.venv/bin/hri tui

# every benchmarks/*.py (not _common.py) into one JSON document, runs/bench.json
bench: .venv/.stamp
	mkdir -p runs
	$(PY) benchmarks/_common.py --out runs/bench.json $(filter-out benchmarks/_common.py,$(wildcard benchmarks/*.py))

lint: .venv/.stamp
	.venv/bin/ruff check .
	.venv/bin/lint-imports

clean:
	rm -rf .venv runs .pytest_cache
