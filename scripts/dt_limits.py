"""What sets the adaptive step of a developed run: continue it for some steps and count
which limit bound each step (CFL, force, viscous, the cap), with the largest fluid
accelerations (u_t+1 - u_t)/dt and where they sit: along the flume, and the heights
(flume frame) of those within 0.1 m of its end and of the others.

    python scripts/dt_limits.py RUN [--steps 400] [--set numerics.dt_max=5e-3]

RUN is a run folder (its case.toml and checkpoint.npz); nothing is written.
"""

import argparse
import math
import os
from collections import Counter
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from sphflume import case as C  # noqa: E402
from sphflume.io import checkpoint  # noqa: E402
from sphflume.particles import FLUID  # noqa: E402
from sphflume.simulation import Simulation  # noqa: E402


def limits(sim):
    """The adaptive step's limits for the next step (s), as Simulation.time_step has them."""
    num, P = sim.case.numerics, sim.parts
    v = P.vel[P.kind == FLUID]
    umax = max(float(np.sqrt((v ** 2).sum(1)).max()), sim.case.flow.feed_velocity, 1e-6)
    nu_t = sim.turbulence.nu_t
    nu = sim.case.fluid.nu + (float(nu_t.max()) if nu_t.size else 0.0)
    return dict(cfl=num.cfl * sim.h / umax, viscous=0.125 * sim.h ** 2 / nu,
                force=0.25 * math.sqrt(sim.h / max(sim.acc_max, 1e-9)), cap=num.dt_max)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    run = Path(a.run)
    sim = Simulation(C.load(run / "case.toml", a.set))
    checkpoint.load(run / "checkpoint.npz", sim)
    bound, acc, where, steps, force, height = Counter(), [], [], [], [], []
    x_end = sim.geometry.x_max
    for _ in range(a.steps):
        P = sim.parts
        before = dict(zip(P.pid[P.kind == FLUID].tolist(), P.vel[P.kind == FLUID]))
        dt = sim.step()
        P = sim.parts
        fl = np.flatnonzero(P.kind == FLUID)
        u0 = np.array([before.get(i, v) for i, v in zip(P.pid[fl].tolist(), P.vel[fl])])
        a_fl = np.hypot(*(P.vel[fl] - u0).T) / dt
        top = fl[np.argsort(a_fl)[-3:]]
        where += (x_end - P.pos[top, 0]).tolist()
        height += P.pos[top, 1].tolist()
        acc.append(sim.acc_max)
        lim = limits(sim)
        bound[min(lim, key=lim.get)] += 1
        steps.append(dt)
        force.append(lim["force"])
    n = sum(bound.values())
    print("binding limit: " + ", ".join(f"{k} {v / n:.0%}" for k, v in bound.most_common()))
    print(f"the step dt (s): median {np.median(steps):.2e}, 10th percentile "
          f"{np.percentile(steps, 10):.2e}; the force limit's median {np.median(force):.2e}")
    p = np.percentile(acc, [50, 90, 99])
    print(f"largest fluid acceleration a step (m/s^2): median {p[0]:.1f}, 90th {p[1]:.1f}, "
          f"99th {p[2]:.1f}")
    d = np.array(where)
    print(f"the three largest each step: {np.mean(d < 0.27):.0%} within 0.27 m of the end of "
          f"the flume, {np.mean(d > x_end - 0.3):.0%} within 0.3 m of the inlet")
    y = np.array(height)
    for name, m in (("within 0.1 m of the end", d < 0.1), ("the others", d >= 0.1)):
        if m.any():
            q = np.percentile(y[m], [10, 50, 90])
            print(f"  {name} ({m.mean():.0%}): height (m) 10th percentile {q[0]:.4f}, "
                  f"median {q[1]:.4f}, 90th {q[2]:.4f}")


if __name__ == "__main__":
    main()
