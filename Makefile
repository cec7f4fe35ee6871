# Two commands: `make run` (the paper's laminar case) and `make test`; `make demo` is the tutorial.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
CASE ?= cases/laminar-d010.toml
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1
export MKL_NUM_THREADS := 1

.PHONY: run demo test validate bench clean

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $@

run: $(VENV)/.installed
	$(BIN)/sphflume run $(CASE)

demo: $(VENV)/.installed
	$(BIN)/sphflume run cases/tutorial.toml --force

test: $(VENV)/.installed
	$(BIN)/python -m pytest -q

validate: $(VENV)/.installed
	$(BIN)/python -m pytest -q -m validation

bench: $(VENV)/.installed
	$(BIN)/python benchmarks/throughput.py

clean:
	rm -rf $(VENV) results
