"""Run every shipped case short and coarse and print its state digest and a few numbers.

    python scripts/short_cases.py [--steps 40] [--set KEY=VALUE ...] [CASE ...]

A change that claims to keep the results (a restructuring, a faster kernel with the same
arithmetic) must print the same digests before and after; a change of the arithmetic's
order shows here first, as digests that differ with numbers that agree to round-off.
"""

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]


def short_overrides(case):
    """A coarse version of a case: 8 particles over the depth, a 1-m flume (unless
    its bed is a polyline)."""
    from sphflume.case import load
    from sphflume.flume import FLUMES
    c = load(case)
    dx = c.flow.depth / 8
    over = [f"numerics.dx={dx}", "output.vtu=false"]
    if FLUMES[c.flume.type].flowing and not c.flume.bed:  # a bed polyline keeps its flume
        over += ["flume.length=1.0", "output.section=0.6"]
    return over


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="*")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args(argv)
    from sphflume.case import load
    from sphflume.io.checkpoint import state_digest
    from sphflume.particles import FLUID
    from sphflume.simulation import Simulation
    cases = a.cases or sorted(str(p) for p in (ROOT / "cases").glob("*.toml"))
    for path in cases:
        c = load(path, short_overrides(path) + a.set)
        sim = Simulation(c)
        for _ in range(a.steps):
            sim.step()
        P = sim.parts
        f = P.kind == FLUID
        print(f"{Path(path).stem:26s} t={sim.t:.6f} n={int(f.sum())} "
              f"u_mean={P.vel[f, 0].mean():.10f} p_mean={P.p[f].mean():.6f} "
              f"digest={state_digest(P)[:16]}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
