"""Throughput of the ISPH step on the flowing flume (plug start): laminar-d010 by
default, and the turbulent (SPS, fixed bed) and mirror-bed cases.

Prints one line per case and dx: case= particles= steps= wall_s= particle_steps_per_s=
ppe_iters= dt= ms_per_step= , after a warm-up (numba compilation and the first AMG
set-up); then one phase= line per stage of the step (its wall time, exclusive of the
stages it calls) and an output: line (a checkpoint's cost, the peak memory, and the
memory per particle: what the process holds after the steps above what it held
before building the flume); with --profile, also
the top functions by cProfile.
`particles` counts the flow and its boundaries; a mirror bed's ghosts (remade every
step) are not counted, their cost is in the wall time.

    OPENBLAS_NUM_THREADS=1 python benchmarks/throughput.py [--steps 500] [--dx 0.005 0.0025]
        [--case laminar-d010 turbulent-d010 mirror-d010] [--from RUN/checkpoint.npz]

It first prints `machine:` figures (memory bandwidth, single-core speed) measured at that
moment: this machine's shared cores run 2-3x slower at some hours, and the figures say
which hour a line was measured in.
"""

import argparse
import cProfile
import os
import pstats
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numba  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from sphflume import case as C  # noqa: E402
from sphflume import simulation as sim_module  # noqa: E402
from sphflume import step_fields as step_fields_module  # noqa: E402
from sphflume.pressure import projection as projection_module  # noqa: E402
from sphflume.io import checkpoint  # noqa: E402
from sphflume.pressure import amg_cg  # noqa: E402
from sphflume.simulation import Simulation  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def machine_probe():
    """Two figures of this machine at this moment, to compare runs across machines and
    across the shared cores' slow hours: a numpy triad's bandwidth (the particle kernels
    are bandwidth-bound) and a pure-Python loop (single-core speed)."""
    import numpy as np
    a, b = np.random.rand(2_000_000), np.random.rand(2_000_000)
    t = time.perf_counter()
    for _ in range(20):
        c = a * 1.1 + b
    triad = 20 * 3 * a.nbytes / (time.perf_counter() - t) / 1e9
    t = time.perf_counter()
    s = 0
    for i in range(1_000_000):
        s += i
    loop = (time.perf_counter() - t) * 1e3
    del c
    print(f"machine: triad_GB_per_s={triad:.1f} python_loop_1e6_ms={loop:.0f}", flush=True)


class PhaseTimer:
    """Wall time of each stage of Simulation.step, by wrapping the calls it makes (undone
    by restore()): a phase's time excludes the phases it calls (the neighbour search
    inside stage 1, the assembly and the solve inside the projection)."""

    def __init__(self, sim):
        self.total, self._stack, self._undo = {}, [], []
        for obj, attr, phase in (
                (sim_module, "step_fields", "density, kernel correction, free surface"),
                (step_fields_module, "find_neighbours", "neighbour search"),
                (sim.momentum, "predictor", "predictor (viscous, turbulence)"),
                (sim.projection, "source", "PPE source"),
                (projection_module, "assemble", "PPE assembly"),
                (sim, "projection", "PPE roles and boundary pressures"),
                (sim.ppe, "_build", "AMG set-up"),
                (amg_cg.Hierarchy, "solve", "CG iterations"),
                (sim.momentum, "corrector", "corrector"),
                (sim, "advection", "advection (XSPH, shifting, surface filter)"),
                (sim.bed, "update_ghosts", "boundaries (bed, inflow, outflow)"),
                (sim.bed, "keep_out", "boundaries (bed, inflow, outflow)"),
                (sim.inflow, "advance", "boundaries (bed, inflow, outflow)"),
                (sim.inflow, "damp", "boundaries (bed, inflow, outflow)"),
                (sim.outflow, "update", "boundaries (bed, inflow, outflow)"),
                (sim, "check_health", "health watch"),
                (sim, "remove_escaped", "health watch"),
                (sim, "reorder", "cell reorder")):
            f = getattr(obj, attr)
            self._undo.append((obj, attr, obj.__dict__.get(attr, None)))
            setattr(obj, attr, self._timed(f, phase))

    def _timed(self, f, phase):
        stack, total = self._stack, self.total

        def g(*a, **k):
            stack.append(0.0)
            t = time.perf_counter()
            try:
                return f(*a, **k)
            finally:
                dt = time.perf_counter() - t
                inner = stack.pop()
                total[phase] = total.get(phase, 0.0) + dt - inner
                if stack:
                    stack[-1] += dt
        return g

    def restore(self):
        for obj, attr, before in reversed(self._undo):
            if before is None:
                delattr(obj, attr)  # an instance's bound method: the class's again
            else:
                setattr(obj, attr, before)

    def exclusive(self, wall):
        """Seconds per phase, largest first; the rest of step() as 'other'."""
        out = dict(sorted(self.total.items(), key=lambda kv: -kv[1]))
        out["other (Python in step, dt)"] = wall - sum(self.total.values())
        return out


def peak_rss_mb():
    """Peak resident memory of this process so far (MB)."""
    import resource
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def rss_mb():
    """Resident memory now (MB; Linux /proc, else the peak)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:
        return peak_rss_mb()


def bench(name, dx, steps, warmup, threads, profile, overrides, start=None):
    c = C.load(name, [f"numerics.dx={dx}", *overrides])  # a shipped case by name
    rss0 = rss_mb()  # the interpreter, numba and the compiled kernels
    sim = Simulation(c)
    if start:  # a developed state (a run's checkpoint.npz of the same case and dx)
        checkpoint.load(start, sim)
    for _ in range(warmup):
        sim.step()
    it0, n0 = sim.ppe.total_iterations, sim.ppe.solves
    phases = PhaseTimer(sim)
    prof = cProfile.Profile() if profile else None
    ps = 0
    t0 = time.perf_counter()
    if prof:
        prof.enable()
    for _ in range(steps):
        sim.step()
        ps += sim.n_active
    if prof:
        prof.disable()
    wall = time.perf_counter() - t0
    iters = (sim.ppe.total_iterations - it0) / max(sim.ppe.solves - n0, 1)
    print(f"case={name}@dx={dx} particles={sim.n_active} steps={steps} wall_s={wall:.2f} "
          f"particle_steps_per_s={ps / wall:.0f} ppe_iters={iters:.1f} dt={sim.dt:.2e} "
          f"ms_per_step={wall / steps * 1e3:.1f} "
          f"threads={threads} ppe_tol={c.pressure.tol:g} openblas_threads=1", flush=True)
    for phase, sec in phases.exclusive(wall).items():
        print(f"phase={phase} ms_per_step={sec / steps * 1e3:.2f} share={sec / wall:.3f}",
              flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        checkpoint.save(os.path.join(tmp, "checkpoint.npz"), sim, {})
        ck = time.perf_counter() - t
    per_ckpt = c.output.interval / sim.dt  # steps between checkpoints at the default interval
    print(f"output: checkpoint_ms={ck * 1e3:.1f} "
          f"checkpoint_share={ck / (per_ckpt * wall / steps):.5f} "
          f"peak_rss_MB={peak_rss_mb():.0f} "
          f"kB_per_particle={(rss_mb() - rss0) * 1024 / sim.parts.n:.2f}",
          flush=True)
    phases.restore()
    if prof:
        pstats.Stats(prof).sort_stats("tottime").print_stats(12)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--warmup", type=int, default=50)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.005, 0.0025])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--case", nargs="+", default=["laminar-d010"],
                    help="case names in cases/, e.g. turbulent-d010 mirror-d010")
    ap.add_argument("--profile", action="store_true", help="print where the time goes")
    ap.add_argument("--set", action="append", default=[], help="case override, e.g. numerics.dt=2e-4")
    ap.add_argument("--from", dest="start", default=None,
                    help="start from this checkpoint.npz (one case, one dx: a developed flow)")
    a = ap.parse_args()
    numba.set_num_threads(min(a.threads, numba.config.NUMBA_NUM_THREADS))
    machine_probe()
    with threadpool_limits(1):
        for name in a.case:
            for dx in a.dx:
                bench(name, dx, a.steps, a.warmup, a.threads, a.profile, a.set, a.start)


if __name__ == "__main__":
    main()
