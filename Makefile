# Two commands: `make run` (the paper's laminar case) and `make test`; `make demo` is the
# tutorial, `make paper` every run of the paper with its report.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
CASE ?= laminar-d010
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1
export MKL_NUM_THREADS := 1

.PHONY: run demo test test-slow validate bench paper clean

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -q -e '.[test,studies]'
	touch $@

run: $(VENV)/.installed
	$(BIN)/sphflume run $(CASE)

demo: $(VENV)/.installed
	$(BIN)/sphflume run tutorial --force

# the default suite on every core (pytest-xdist); the slow one: flume runs of 10 s or more
test: $(VENV)/.installed
	$(BIN)/python -m pytest -q -n auto

test-slow: $(VENV)/.installed
	$(BIN)/python -m pytest -q -n auto -m slow

validate: $(VENV)/.installed
	$(BIN)/python -m pytest -q -m validation

# the paper's runs, its convergence series and the report (hours: `sphflume check` says how long)
DEV := cases/laminar-d020-developed.toml
paper: $(VENV)/.installed
	$(BIN)/sphflume study sweep --table cases/paper.csv --out results/paper
	$(BIN)/sphflume study convergence $(DEV) --dx 0.01 0.005 0.0025 --out results/paper-dx
	$(BIN)/sphflume study convergence $(DEV) --dt 4e-4 2e-4 1e-4 --set run.t_end=22 \
	  --set output.average_window=1.5 \
	  --restart-from results/paper-dx/dx0.005/checkpoint.npz --out results/paper-dt
	$(BIN)/sphflume report results/paper results/paper-dx results/paper-dt --out results/report

bench: $(VENV)/.installed
	$(BIN)/python benchmarks/throughput.py

clean:
	rm -rf $(VENV) results
