"""The Python interface: load a case, run it, open a run's folder.

    import sphflume
    case = sphflume.load_case("cases/tutorial.toml", {"run.t_end": 2.0})
    run = sphflume.run(case, out="results/tutorial")
    run.summary["profile_l2_error"], run.profile.head(), run.history.tail()
    for snap in run.snapshots():  # t, pos, vel, p, rho, kind, id per snapshot
        ...

The command line (`sphflume run`, `resume`, ...) is a thin layer over the same calls.
"""

import json
from pathlib import Path

import numpy as np
import pandas as pd

from .case import load
from .runner import run as run_case


def load_case(path, overrides=None):
    """A validated Case from a TOML file, with fields overridden by a dict
    ({"flow.depth": 0.15} or {"flow": {"depth": 0.15}}); a bad value raises
    sphflume.case.CaseError naming the field, its value and what is allowed."""
    return load(path, overrides or {})


class Run:
    """A run's folder: its case, summary, section profile, history and snapshots."""

    def __init__(self, folder):
        self.dir = Path(folder)
        if not (self.dir / "case.toml").is_file():
            raise FileNotFoundError(f"{self.dir}/ is not a run folder (no case.toml)")

    def __repr__(self):
        s = self.summary
        return f"Run({str(self.dir)!r}, status={s.get('status')!r}, t={s.get('t_end_s')})"

    @property
    def case(self):
        """The resolved case the run was made with."""
        return load(self.dir / "case.toml")

    @property
    def summary(self):
        """summary.json as a dict ({} while none was written)."""
        p = self.dir / "summary.json"
        return json.loads(p.read_text()) if p.is_file() else {}

    def _table(self, name):
        p = self.dir / name
        if not p.is_file():
            raise FileNotFoundError(f"{p} was not written (the run has no averaged profile "
                                    "or history yet)")
        return pd.read_csv(p)

    @property
    def profile(self):
        """The time-averaged section profile (profile.csv) as a pandas DataFrame."""
        return self._table("profile.csv")

    @property
    def history(self):
        """The instantaneous section values at every output time (history.csv)."""
        return self._table("history.csv")

    def snapshots(self):
        """The particle snapshots in time order, each a dict of numpy arrays (t, step,
        pos, vel, p, rho, kind, id and any extra field such as eddy_viscosity)."""
        for f in sorted((self.dir / "snapshots").glob("step_*.npz")):
            with np.load(f) as z:
                snap = {k: z[k] for k in z.files if k != "kind_names"}
            snap["t"], snap["step"] = float(snap["t"]), int(snap["step"])
            yield snap


def run(case_or_path, out=None, overrides=None, quiet=False, force=False, resume=False,
        restart_from=None):
    """Run a case (a Case, or a case file with optional overrides) into the folder `out`
    (default results/<case name>); returns the finished (or interrupted, or failed) Run.
    A folder holding another run raises sphflume.runner.OutputExists unless force;
    resume continues the run checkpointed in `out`; restart_from (a checkpoint.npz of
    another run, same geometry) starts from that run's flow state."""
    case = case_or_path
    if isinstance(case_or_path, (str, Path)):
        case = load_case(case_or_path, overrides)
    elif overrides:
        raise ValueError("overrides go with a case file; a Case is already resolved "
                         "(use dataclasses.replace on it, or load_case(path, overrides))")
    summary = run_case(case, out, quiet=quiet, force=force, resume=resume,
                       restart=restart_from)
    return Run(summary["output_dir"])


def open_run(folder):
    """The Run in a finished, interrupted or running folder."""
    return Run(folder)
