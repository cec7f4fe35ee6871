"""CG iterations of the PPE as the AMG hierarchy ages: laminar-d010 from a plug start at
each dx, the systems of `--steps` steps after `--skip` captured from the run, then solved
again with a hierarchy that is

  fresh   set up on each system itself (what a set-up every step would give),
  kept    set up every 20 steps and kept in between, the finest matrix swapped in,
  joined  the same, with the rows that became unknowns since the set-up joined to a
          neighbour's prolongator row (what the solver does).

each with smoothed aggregation at the strength thresholds --theta (0: pyamg's default,
every coupling strong; 0.05: the solver's), set up every --every steps (20: the solver's),
and CG started (--start) from the solver's warm start (last: the last P' on the unknown
rows) or from it extrapolated in time (extrapolated: plus the change of each particle's
P' over the step before, matched by particle id). Prints one line per combination: the
mean iterations to 1e-6, the largest, the seconds its set-ups took and the mean time of
a solve (on --threads threads). The counts do not depend on the machine's load (unlike
the times). With --checkpoint the systems are those after a run's checkpoint (a
developed flow; the dx is the run's) instead of after a plug start; the hierarchy is
set up again wherever the run renumbered its particles (numerics.reorder_every).

    OPENBLAS_NUM_THREADS=1 python benchmarks/ppe_hierarchy.py [--dx 0.005 0.0025 0.00125]
        [--theta 0 0.05] [--hierarchy joined] [--every 20 40] [--start last extrapolated]
        [--checkpoint RUN/checkpoint.npz] [--threads 2]
"""

import argparse
import itertools
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numba  # noqa: E402
import numpy as np  # noqa: E402
import pyamg  # noqa: E402

from sphflume import case as C  # noqa: E402
from sphflume.io import checkpoint as ck  # noqa: E402
from sphflume.pressure.solver import AMGConjugateGradient  # noqa: E402
from sphflume.simulation import Simulation  # noqa: E402


def capture(dx, skip, steps, dt, checkpoint=None):
    """The (A, b, x0, renumbered, pid, x) of the PPE the run solved in the steps after
    `skip` (from a plug start, or from `checkpoint` with its own step): renumbered where
    the run sorted its particles before the solve, x the solution."""
    sets = [f"numerics.dx={dx}"] + ([] if checkpoint else [f"numerics.dt={dt}"])
    sim = Simulation(C.load("laminar-d010", sets))
    if checkpoint:
        ck.load(checkpoint, sim)
    systems, solve, first = [], sim.ppe._solve, sim.step_no + skip
    every = sim.case.numerics.reorder_every

    def grab(A, b, x0, bnorm):
        x, its, res = solve(A, b, x0, bnorm)
        if sim.step_no >= first:
            sorted_now = bool(every) and sim.step_no % every == 0 and sim.step_no > 0
            systems.append((A.copy(), b.copy(), None if x0 is None else np.array(x0),
                            sorted_now, sim.parts.pid.copy(), x.copy()))
        return x, its, res
    sim.ppe._solve = grab
    for _ in range(skip + steps):
        sim.step()
    return systems


def extrapolated(systems, k):
    """The warm start of system k plus each particle's change of P' over the step before
    (systems k-2 and k-1, matched by particle id), on the unknown rows."""
    A, _, x0, _, pid, _ = systems[k]
    x = np.array(x0, float)
    if k < 2:
        return x
    (_, _, _, _, pid1, x1), (_, _, _, _, pid2, x2) = systems[k - 1], systems[k - 2]
    rows = np.flatnonzero((np.diff(A.indptr) > 1) & (pid >= 0))
    o1, o2 = np.argsort(pid1), np.argsort(pid2)
    i1 = np.clip(np.searchsorted(pid1[o1], pid[rows]), 0, pid1.size - 1)
    i2 = np.clip(np.searchsorted(pid2[o2], pid[rows]), 0, pid2.size - 1)
    ok = (pid1[o1][i1] == pid[rows]) & (pid2[o2][i2] == pid[rows])
    x[rows[ok]] += x1[o1][i1[ok]] - x2[o2][i2[ok]]
    return x


def smoothed_aggregation(theta):
    def make(A):
        return pyamg.smoothed_aggregation_solver(A, symmetry="symmetric", max_coarse=500,
                                                 strength=("symmetric", {"theta": theta}))
    return make


def iterations(systems, how, theta, every=20, start="last"):
    """CG iterations on each system with the hierarchy `how` (fresh, kept, joined) set up
    every `every` steps, from the warm start `start` (last, extrapolated); the set-ups'
    seconds and the mean seconds of a solve."""
    counts, s, setup, solve, age = [], None, 0.0, 0.0, 0
    for k, (A, b, x0, renumbered, _, _) in enumerate(systems):
        if start == "extrapolated" and x0 is not None:
            x0 = extrapolated(systems, k)
        if how == "fresh" or age % every == 0 or renumbered:
            age = 0
            setup += s.setup_seconds if s is not None else 0.0
            s = AMGConjugateGradient(tol=1e-6, maxiter=500)
            s.make_hierarchy = smoothed_aggregation(theta)
            s._build(A)
        else:
            s._hierarchy.set_finest(A)
            if how == "joined":
                s._join(A)
        age += 1
        H = s._hierarchy
        if x0 is not None and H.residual_norm(b, x0) >= np.linalg.norm(b):
            x0 = None  # the solver's own rule for the warm start
        x = np.zeros_like(b) if x0 is None else np.array(x0, float)
        t = time.perf_counter()
        counts.append(H.solve(b, x, 1e-6, 500)[0])
        solve += time.perf_counter() - t
    return np.array(counts), setup + s.setup_seconds, solve / len(systems)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, nargs="+", default=[0.005, 0.0025, 0.00125])
    ap.add_argument("--skip", type=int, default=60, help="steps before the capture")
    ap.add_argument("--steps", type=int, default=40, help="systems captured")
    ap.add_argument("--dt", type=float, default=2e-3)
    ap.add_argument("--theta", type=float, nargs="+", default=[0.0, 0.05])
    ap.add_argument("--hierarchy", nargs="+", default=["fresh", "kept", "joined"])
    ap.add_argument("--every", type=int, nargs="+", default=[20], help="steps between set-ups")
    ap.add_argument("--start", nargs="+", default=["last"], choices=["last", "extrapolated"])
    ap.add_argument("--checkpoint", help="capture after this checkpoint (its dx: give it with --dx)")
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    numba.set_num_threads(min(a.threads, numba.config.NUMBA_NUM_THREADS))
    for dx in a.dx:
        systems = capture(dx, a.skip, a.steps, a.dt, a.checkpoint)
        iterations(systems[:2], "joined", 0.05)  # compiled before it is timed
        for theta, how, every, start in itertools.product(a.theta, a.hierarchy, a.every,
                                                          a.start):
            its, setup, solve = iterations(systems, how, theta, every, start)
            print(f"dx={dx} rows={systems[0][0].shape[0]} theta={theta} hierarchy={how} "
                  f"every={every} start={start} cg_iterations_mean={its.mean():.2f} "
                  f"max={its.max()} setup_s={setup:.2f} solve_ms={1e3 * solve:.2f}", flush=True)


if __name__ == "__main__":
    main()
