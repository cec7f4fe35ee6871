"""The per-step maxima and checks over the whole particle set, one pass each (numba):
numpy's masked copies and temporaries cost more than the arithmetic here."""

import numpy as np
from numba import njit, prange

CHUNKS = 64  # fixed partial maxima: the same result on any thread count


@njit(cache=True, parallel=True)
def max_speed_change(u1, u0, kind, which):
    """max |u1 - u0| (u0 None: max |u1|) over the particles of kind `which`; 0 if none."""
    n = u1.shape[0]
    part = np.zeros(CHUNKS)
    for c in prange(CHUNKS):
        m = 0.0
        for i in range(c * n // CHUNKS, (c + 1) * n // CHUNKS):
            if kind[i] == which:
                dx = u1[i, 0]
                dy = u1[i, 1]
                if u0 is not None:
                    dx -= u0[i, 0]
                    dy -= u0[i, 1]
                m = max(m, dx * dx + dy * dy)
        part[c] = m
    return np.sqrt(part.max())


@njit(cache=True, parallel=True)
def non_finite(pos, vel, p):
    """Mask of the particles with a NaN or inf in position, velocity or pressure."""
    n = p.shape[0]
    bad = np.zeros(n, np.bool_)
    for i in prange(n):
        s = pos[i, 0] + pos[i, 1] + vel[i, 0] + vel[i, 1] + p[i]
        bad[i] = not np.isfinite(s)
    return bad
