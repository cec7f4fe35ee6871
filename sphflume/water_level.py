"""The water level eta(x) along the flume, from the particles: the top of the water in
columns of a fixed width (the highest flow particle's centre plus dx/2). The mixing
length reads the local depth from it; the run writes it as eta(x, t) and averages it
for the sections' free surface."""

import numpy as np
from numba import njit

from .particles import FLUID, OUTFLOW


@njit(cache=True)
def _column_tops(x, y, flow, x0, width, n):
    top = np.full(n, -np.inf)
    for a in range(x.shape[0]):
        if flow[a]:
            k = int(np.floor((x[a] - x0) / width))
            if 0 <= k < n and y[a] > top[k]:
                top[k] = y[a]
    return top


class WaterLevel:
    """Columns of width `width` from x0 to x1; level(parts) is eta at the column centres
    (NaN where a column holds no water), at(x, eta) the level at any x (empty columns
    bridged linearly)."""

    def __init__(self, x0, x1, width, dx):
        self.x0, self.width, self.dx = float(x0), float(width), float(dx)
        self.n = max(int(np.ceil((x1 - x0) / width)), 1)
        self.x = self.x0 + (np.arange(self.n) + 0.5) * width

    def level(self, kind, pos):
        """eta at the column centres: the top flow particle's centre + dx/2."""
        flow = (kind == FLUID) | (kind == OUTFLOW)
        top = _column_tops(pos[:, 0], pos[:, 1], flow, self.x0, self.width, self.n)
        return np.where(np.isfinite(top), top + 0.5 * self.dx, np.nan)

    def at(self, x, eta):
        """eta(x) from the column levels; NaN if no column holds water."""
        ok = np.isfinite(eta)
        if not ok.any():
            return np.full(np.shape(x), np.nan)
        return np.interp(x, self.x[ok], eta[ok])
