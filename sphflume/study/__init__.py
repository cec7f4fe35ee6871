"""Studies: sets of ordinary runs (sweeps of case fields, tables of cases, convergence
series in dx or dt) made as tasks on Dask, recorded in study.json."""

from .plan import PlannedRun, StudyError, convergence_runs, sweep_runs, table_runs

__all__ = ["PlannedRun", "StudyError", "convergence_runs", "sweep_runs", "table_runs"]
