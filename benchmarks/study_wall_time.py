"""Wall time of a study on the local Dask cluster against the same runs made one after
another: a sweep of N runs of a case (by default four slopes of laminar-d010 at
dx = 0.01, 10 s of flow), first as `sphflume study sweep` (cores / T workers, T threads a
run), then each with `sphflume run` at all cores' threads, in the same sitting.

    OPENBLAS_NUM_THREADS=1 python benchmarks/study_wall_time.py [--case cases/laminar-d010.toml]
        [--vary flume.slope=3e-4,4e-4,5e-4,6e-4] [--set numerics.dx=0.01 --set run.t_end=10]
        [--threads-per-run 1] [--out DIR]

Prints `study: wall_s= workers= runs=`, `sequential: wall_s= threads=` and `speedup=`, and
checks that both give the same profiles (their state digests differ only where the thread
count changes the order of floating-point sums).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]


def _sphflume(*args):
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "sphflume.cli", *args], capture_output=True,
                       text=True, cwd=ROOT)
    if p.returncode != 0:
        sys.exit(f"sphflume {' '.join(args)} failed:\n{p.stderr}")
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", default="cases/laminar-d010.toml")
    ap.add_argument("--vary", action="append", default=None)
    ap.add_argument("--set", action="append", default=None)
    ap.add_argument("--threads-per-run", type=int, default=1)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    vary = a.vary or ["flume.slope=3e-4,4e-4,5e-4,6e-4"]
    sets = a.set or ["numerics.dx=0.01", "run.t_end=10"]
    out = Path(a.out or tempfile.mkdtemp(prefix="study-wall-"))
    opts = [x for v in vary for x in ("--vary", v)] + [x for s in sets for x in ("--set", s)]
    study_s = _sphflume("study", "sweep", a.case, *opts, "--threads-per-run",
                        str(a.threads_per_run), "--out", str(out / "study"))
    record = json.loads((out / "study" / "study.json").read_text())
    inv = record["invocations"][-1]
    print(f"study: wall_s={study_s:.1f} workers={inv['workers']} "
          f"threads_per_run={inv['threads_per_run']} runs={len(record['runs'])}")
    cores = os.cpu_count()
    seq_s = 0.0
    from sphflume.study.make import planned_runs
    for r in planned_runs(record["plan"]):
        fields = [x for k, v in r.fields.items() for x in ("--set", f"{k}={v}")]
        seq_s += _sphflume("run", a.case, *[x for s in sets for x in ("--set", s)], *fields,
                           "--set", f"run.threads={cores}", "--quiet",
                           "--out", str(out / "sequential" / r.name))
    print(f"sequential: wall_s={seq_s:.1f} threads={cores} runs={len(record['runs'])}")
    print(f"speedup={seq_s / study_s:.2f}")
    worst = 0.0
    import pandas as pd
    for r in record["runs"]:
        a_, b_ = (pd.read_csv(out / k / r["name"] / "profile.csv")["u_m_per_s"]
                  for k in ("study", "sequential"))
        worst = max(worst, float((a_ - b_).abs().max() / b_.abs().max()))
    print(f"largest profile difference study vs sequential: {worst:.2e} of the top speed")
    print(f"folders: {out}")


if __name__ == "__main__":
    main()
