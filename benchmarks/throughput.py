"""Throughput of the ISPH step on the flowing flume (plug start): laminar-d010 by
default, and the turbulent (SPS, fixed bed) and mirror-bed cases.

Prints one line per case and dx: case= particles= steps= wall_s= particle_steps_per_s=
ppe_iters= dt= ms_per_step= , after a warm-up (numba compilation and the first AMG
set-up); then one phase= line per stage of the step (its wall time, exclusive of the
stages it calls) and an output: line (a checkpoint's cost, the peak memory, and the
memory per particle: what the process holds after the steps above what it held
before building the flume); a working_set: line (bytes a particle of the particle
arrays, the pair list, the PPE matrix and the AMG hierarchy) and a traffic: line (the
array bytes a step streams, counted over 10 more steps, and the step's time over the
time the triad would take to stream them); with --profile, also the top functions by
cProfile.
`particles` counts the flow and its boundaries; a mirror bed's ghosts (remade every
step) are not counted, their cost is in the wall time.

    OPENBLAS_NUM_THREADS=1 python benchmarks/throughput.py [--steps 500] [--dx 0.005 0.0025]
        [--case laminar-d010 turbulent-d010 mirror-d010] [--from RUN/checkpoint.npz]

It first prints `machine:` figures (a numba triad's memory bandwidth on 1 thread and on
--threads, single-core speed) measured at that moment: this machine's shared cores run 2-3x slower at some hours, and the figures say
which hour a line was measured in.
"""

import argparse
import cProfile
import dataclasses
import os
import pstats
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numba  # noqa: E402
import numpy as np  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from sphflume import advection, free_surface, hydrostatic  # noqa: E402
from sphflume import case as C  # noqa: E402
from sphflume import operators  # noqa: E402
from sphflume import simulation as sim_module  # noqa: E402
from sphflume import step_fields as step_fields_module  # noqa: E402
from sphflume.neighbour_search import find_neighbours  # noqa: E402
from sphflume.pressure import projection as projection_module  # noqa: E402
from sphflume.pressure import source as source_module  # noqa: E402
from sphflume.io import checkpoint  # noqa: E402
from sphflume.pressure import amg_cg  # noqa: E402
from sphflume.simulation import Simulation  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@numba.njit(parallel=True, cache=True)
def _triad(a, b, c):
    for i in numba.prange(a.shape[0]):
        c[i] = a[i] * 1.1 + b[i]


def triad_bandwidth(threads):
    """GB/s of a numba triad c = 1.1 a + b over 48 MB on `threads` threads (the step's
    passes are loops of this kind; the arrays are larger than a 32 MB L3), the best of
    three."""
    a, b = np.random.rand(2_000_000), np.random.rand(2_000_000)
    c = np.empty_like(a)
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    _triad(a, b, c)
    best = np.inf
    for _ in range(3):  # the best of three: the shared cores are noisy
        t = time.perf_counter()
        for _ in range(10):
            _triad(a, b, c)
        best = min(best, time.perf_counter() - t)
    numba.set_num_threads(before)
    return 10 * 3 * a.nbytes / best / 1e9


def machine_probe(threads):
    """Figures of this machine at this moment, to compare runs across machines and
    across the shared cores' slow hours: a numba triad's bandwidth on 1 thread and on
    `threads` (the particle kernels are bandwidth-bound) and a pure-Python loop
    (single-core speed). Returns the triad's GB/s on `threads`."""
    one, many = triad_bandwidth(1), triad_bandwidth(threads)
    t = time.perf_counter()
    s = 0
    for i in range(1_000_000):
        s += i
    loop = (time.perf_counter() - t) * 1e3
    print(f"machine: triad_GB_per_s={many:.1f} (threads={threads}; 1 thread {one:.1f}, "
          f"gain {many / one:.2f}x) python_loop_1e6_ms={loop:.0f}", flush=True)
    return many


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


def _nbytes(v):
    """Bytes of the arrays in v (an array, a tuple or list of them, a dataclass of them)."""
    if isinstance(v, np.ndarray):
        return v.nbytes
    if isinstance(v, (tuple, list)):
        return sum(_nbytes(x) for x in v)
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return sum(_nbytes(getattr(v, f.name)) for f in dataclasses.fields(v))
    return 0


def cg_iteration_bytes(H):
    """Bytes one CG iteration streams through its arrays: on every level of the V-cycle
    the level matrix four times (a symmetric smoothing before and after) and once for
    the residual, P and R once; on the finest one more product, and the CG vectors
    (x, r, p, q, z: about 12 passes of n doubles in the updates and dot products). The
    V-cycle reads its own copies of the values (float32 in a large hierarchy)."""
    total = 0
    for lv in range(len(H.A_ip)):
        a = H.A_ip[lv].nbytes + H.A_ix[lv].nbytes + H.V_dat[lv].nbytes
        n = H.A_ip[lv].size - 1
        total += 5 * a + 8 * 8 * n  # x, xo, b read and written by each sweep, roughly
        if lv < len(H.P_ip) and H.P_ip[lv].size > 1:
            total += sum(M[lv].nbytes for M in (H.P_ip, H.P_ix, H.P_dat, H.R_ip, H.R_ix, H.R_dat))
    a0 = H.A_ip[0].nbytes + H.A_ix[0].nbytes + H.A_dat[0].nbytes
    return total + a0 + 12 * 8 * (H.A_ip[0].size - 1)


class TrafficCounter:
    """An estimate of the bytes a step streams: every pair operator, the neighbour
    search, rho* and the PPE assembly count the arrays they are given and return; the
    CG counts cg_iteration_bytes a iteration. Arrays re-read from cache are counted as
    streamed, so this is the step's array traffic, an upper bound of what it moves
    from memory."""

    def __init__(self, sim):
        self.bytes, self._undo = 0, []
        targets = [(operators, name) for name, f in vars(operators).items()
                   if hasattr(f, "py_func") and not name.startswith("_")]
        # the passes that live beside their concept (the surface normal and filter, the
        # hydrostatic support, the particle move)
        targets += [(mod, name) for mod in (free_surface, hydrostatic, advection)
                    for name, f in vars(mod).items()
                    if hasattr(f, "py_func") and f.__module__ == mod.__name__]
        targets += [(step_fields_module, "find_neighbours"), (source_module, "density_at"),
                    (projection_module, "assemble")]
        for obj, attr in targets:
            f = getattr(obj, attr)
            self._undo.append((obj, attr, f))
            setattr(obj, attr, self._counted(f))
        solve = amg_cg.Hierarchy.solve
        self._undo.append((amg_cg.Hierarchy, "solve", solve))
        counter = self

        def counted_solve(H, b, x, tol, maxiter):
            its, res = solve(H, b, x, tol, maxiter)
            counter.bytes += its * cg_iteration_bytes(H)
            return its, res
        amg_cg.Hierarchy.solve = counted_solve

    def _counted(self, f):
        def g(*a, **k):
            out = f(*a, **k)
            self.bytes += _nbytes(a) + _nbytes(tuple(k.values())) + _nbytes(out)
            return out
        return g

    def restore(self):
        for obj, attr, f in reversed(self._undo):
            setattr(obj, attr, f)


def working_set(sim):
    """Bytes a particle of what a step works on: the particle arrays, the pair list, the
    PPE matrix and the AMG hierarchy (every level's A, P and R)."""
    n = sim.parts.n
    H = sim.ppe._hierarchy
    parts = {"particles": sum(getattr(sim.parts, k).nbytes for k in sim.parts.ARRAYS),
             "pairs": _nbytes(find_neighbours(sim.parts.pos, sim.h)),
             "ppe_matrix": _nbytes((H.A_ip[0], H.A_ix[0], H.A_dat[0])) if H else 0,
             "hierarchy": (_nbytes((H.A_ip[1:], H.A_ix[1:], H.A_dat[1:], H.P_ip, H.P_ix,
                                    H.P_dat, H.R_ip, H.R_ix, H.R_dat))
                           # the V-cycle's float32 copies, when it has them
                           + (_nbytes(H.V_dat) if H.V_dat[0] is not H.A_dat[0] else 0)
                           if H else 0)}
    return {k: v / n for k, v in parts.items()}


def traffic(sim, step_s, triad, steps=10):
    """Prints the working set a particle and the array bytes a step streams (over
    `steps` more steps), and the step's time over the time to stream those bytes at the
    triad's bandwidth: near 1, the step is at the memory limit."""
    ws = working_set(sim)
    counter = TrafficCounter(sim)
    try:
        for _ in range(steps):
            sim.step()
    finally:
        counter.restore()
    per_step = counter.bytes / steps
    stream_s = per_step / (triad * 1e9)
    print("working_set: " + " ".join(f"{k}_B_per_particle={v:.0f}" for k, v in ws.items())
          + f" total_B_per_particle={sum(ws.values()):.0f}", flush=True)
    print(f"traffic: MB_per_step={per_step / 1e6:.1f} kB_per_particle_step="
          f"{per_step / sim.parts.n / 1e3:.2f} stream_ms={stream_s * 1e3:.2f} "
          f"step_over_stream={step_s / stream_s:.2f}", flush=True)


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


def bench(name, dx, steps, warmup, threads, profile, overrides, start=None, triad=None):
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
    traffic(sim, wall / steps, triad)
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
    triad = machine_probe(numba.get_num_threads())
    with threadpool_limits(1):
        for name in a.case:
            for dx in a.dx:
                bench(name, dx, a.steps, a.warmup, a.threads, a.profile, a.set, a.start, triad)


if __name__ == "__main__":
    main()
