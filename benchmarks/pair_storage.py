"""What the pair list's stored kernel quantities buy: the corrected velocity gradient
(one of the step's pair passes) over laminar-d010's pairs, with the separations and
F_ab = (dW/dr)/r read from the pair list in float64 (as the step does), read in float32,
or recomputed from the positions in the loop (4 bytes a pair read instead of 28).

Prints the three times (the best of --repeat) on 1 thread and on --threads, and the
largest difference of the float32 result from the float64 one.

    OPENBLAS_NUM_THREADS=1 python benchmarks/pair_storage.py [--dx 0.005] [--threads 2]
"""

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numba  # noqa: E402
import numpy as np  # noqa: E402
from numba import njit, prange  # noqa: E402

from sphflume import case as C  # noqa: E402
from sphflume import operators as op  # noqa: E402
from sphflume.kernel import dw  # noqa: E402
from sphflume.neighbour_search import find_neighbours  # noqa: E402
from sphflume.simulation import Simulation  # noqa: E402


@njit(cache=True, parallel=True)
def velocity_gradient_recomputed(indptr, jj, x, y, h, vol, L, vel):
    """operators.velocity_gradient with r_ab and F_ab made from the positions."""
    n = indptr.shape[0] - 1
    out = np.empty((n, 4))
    for a in prange(n):
        s0 = s1 = s2 = s3 = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            rx = x[a] - x[b]
            ry = y[a] - y[b]
            r = np.sqrt(rx * rx + ry * ry)
            f = dw(r, h) / r if r > 0.0 else 0.0
            cu = vol[b] * (vel[b, 0] - vel[a, 0]) * f
            cv = vol[b] * (vel[b, 1] - vel[a, 1]) * f
            s0 += cu * rx
            s1 += cu * ry
            s2 += cv * rx
            s3 += cv * ry
        out[a, 0] = L[a, 0] * s0 + L[a, 1] * s1
        out[a, 1] = L[a, 2] * s0 + L[a, 3] * s1
        out[a, 2] = L[a, 0] * s2 + L[a, 1] * s3
        out[a, 3] = L[a, 2] * s2 + L[a, 3] * s3
    return out


def best(f, repeat):
    f()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, default=0.005)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=30)
    a = ap.parse_args()
    c = C.load("laminar-d010", [f"numerics.dx={a.dx}"])
    sim = Simulation(c)
    for _ in range(5):  # a flowing arrangement, not the lattice
        sim.step()
    P, h = sim.parts, sim.h
    nb = find_neighbours(P.pos, h)
    n = P.n
    vol, vel = np.full(n, c.m / c.fluid.rho0), P.vel.copy()
    L = np.tile([1.0, 0.0, 0.0, 1.0], (n, 1))
    x, y = np.ascontiguousarray(P.pos[:, 0]), np.ascontiguousarray(P.pos[:, 1])
    r32 = [nb.rx.astype(np.float32), nb.ry.astype(np.float32), nb.fij.astype(np.float32)]
    runs = {"stored_float64": lambda: op.velocity_gradient(nb.indptr, nb.j, nb.rx, nb.ry,
                                                          nb.fij, vol, L, vel),
            "stored_float32": lambda: op.velocity_gradient(nb.indptr, nb.j, *r32, vol, L, vel),
            "recomputed": lambda: velocity_gradient_recomputed(nb.indptr, nb.j, x, y, h, vol,
                                                               L, vel)}
    g64, g32 = runs["stored_float64"](), runs["stored_float32"]()
    print(f"particles={n} pairs_per_particle={nb.j.size / n:.1f} "
          f"float32_max_difference={np.abs(g32 - g64).max() / np.abs(g64).max():.1e} "
          "(of the largest gradient)", flush=True)
    for threads in sorted({1, a.threads}):
        numba.set_num_threads(threads)
        times = {k: best(f, a.repeat) for k, f in runs.items()}
        print(f"threads={threads} " + " ".join(f"{k}_ms={t * 1e3:.3f}" for k, t in times.items()),
              flush=True)


if __name__ == "__main__":
    main()
