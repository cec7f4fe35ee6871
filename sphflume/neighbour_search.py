"""Cell-linked-list neighbour search (O(N)), returned as a CSR pair list.

Pairs exclude the particle itself. For every pair (a, b) we keep b, the separation
r_ab = r_a - r_b, its length, W_ab and F_ab = (dW/dr)/r so that grad_a W_ab = r_ab * F_ab:
the operators at r_t never recompute the kernel (rho* at r* does, density_at). The indices
are unsigned: numba then indexes without its negative-index (wrap-around) test, which
nearly halved every pair loop.

A periodic flume (flume.type = 'periodic') is periodic in x with period L: its cells
wrap around in x and every separation is taken to the nearest image, x_a - x_b - L
round((x_a - x_b) / L); every later operator reads r_ab from the pairs, so none of
them needs to know.
"""

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .kernel import SUPPORT, dw, w


@dataclass
class Neighbours:
    """CSR neighbour list: pairs of particle a are indptr[a]:indptr[a+1]."""

    indptr: np.ndarray  # (N+1,) uint64
    j: np.ndarray  # (M,) uint32, neighbour index
    rx: np.ndarray  # (M,) x_a - x_b
    ry: np.ndarray  # (M,) y_a - y_b
    r: np.ndarray  # (M,) |r_ab|
    wij: np.ndarray  # (M,) W_ab
    fij: np.ndarray  # (M,) (dW/dr)/r, grad_a W_ab = r_ab * fij
    period: float = 0.0  # the x-period L of a periodic flume; 0: none


@njit(cache=True)
def _cells(x, y, cell_x, cell_y, xmin, ymin, nx, ny):
    """Cell of every particle, x-major (c = cx ny + cy, so that a column's cells are
    contiguous), and the particles sorted by cell (a stable counting sort, O(N)):
    order[start[c]:start[c+1]] are cell c's."""
    n = x.shape[0]
    cid = np.empty(n, np.int64)
    start = np.zeros(nx * ny + 1, np.uint64)
    for i in range(n):
        cx = min(max(int((x[i] - xmin) / cell_x), 0), nx - 1)
        cy = min(max(int((y[i] - ymin) / cell_y), 0), ny - 1)
        cid[i] = cx * ny + cy
        start[cid[i] + 1] += np.uint64(1)
    for c in range(nx * ny):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, np.uint32)
    for i in range(n):
        order[fill[cid[i]]] = i
        fill[cid[i]] += np.uint64(1)
    return cid, order, start


@njit(cache=True, inline="always")
def _nearest(dx, period):
    """The x-separation to the nearest periodic image (unchanged if period = 0)."""
    return dx - period * np.floor(dx / period + 0.5) if period > 0.0 else dx


@njit(cache=True, inline="always")
def _stencil(cx, nx, period):
    """The x-range of cells around column cx (wrapped around if period > 0)."""
    return (cx - 1, cx + 2) if period > 0.0 else (max(cx - 1, 0), min(cx + 2, nx))


@njit(cache=True, parallel=True)
def _candidates(cid, start, nx, ny, period):
    """How many particles the 3x3 cells around each particle hold: a bound on its
    pairs, counted from the cells alone."""
    n = cid.shape[0]
    bound = np.zeros(n, np.uint64)
    for a in prange(n):
        cx = cid[a] // ny
        cy = cid[a] % ny
        lo, hi = _stencil(cx, nx, period)
        s = np.uint64(0)
        for ox in range(lo, hi):
            c = (ox % nx) * ny
            s += start[c + min(cy + 2, ny)] - start[c + max(cy - 1, 0)]
        bound[a] = s
    return bound


@njit(cache=True, parallel=True)
def _within(x, y, cid, order, start, nx, ny, r2max, period, slot, cand):
    """The particles closer than 2h to each particle a, through the 3x3 neighbouring
    cells, written to cand from slot[a]; returns their number per particle."""
    n = x.shape[0]
    cnt = np.zeros(n, np.uint64)
    for a in prange(n):
        cx = cid[a] // ny
        cy = cid[a] % ny
        k = slot[a]
        # a column's three cells are one stretch of `order`; x-major, as the particles
        # are kept in memory (Simulation.reorder): the neighbours then come in nearly
        # ascending index order
        lo, hi = _stencil(cx, nx, period)
        for ox in range(lo, hi):
            c = (ox % nx) * ny
            for s in range(start[c + max(cy - 1, 0)], start[c + min(cy + 2, ny)]):
                b = order[s]
                if b == a:
                    continue
                dx = _nearest(x[a] - x[b], period)
                dy = y[a] - y[b]
                if dx * dx + dy * dy < r2max:
                    cand[k] = b
                    k += np.uint64(1)
        cnt[a] = k - slot[a]
    return cnt


@njit(cache=True, parallel=True)
def _fill(x, y, h, period, slot, cand, indptr, jj, rx, ry, rr, wij, fij):
    """The pair list from each particle's neighbours in cand: b, r_ab, |r_ab|, W, F."""
    n = x.shape[0]
    for a in prange(n):
        for t in range(indptr[a + 1] - indptr[a]):
            k = indptr[a] + t
            b = cand[slot[a] + t]
            dx = _nearest(x[a] - x[b], period)
            dy = y[a] - y[b]
            r = np.sqrt(dx * dx + dy * dy)
            jj[k] = b
            rx[k] = dx
            ry[k] = dy
            rr[k] = r
            wij[k] = w(r, h)
            fij[k] = dw(r, h) / r if r > 0.0 else 0.0


def _x_cells(x, cell, period):
    """(first x, width, number) of the cells in x: at least 2h wide; with a period L the
    cells tile [0, L) and wrap around, at least three of them (or a pair would be found
    twice)."""
    if period <= 0.0:
        x0 = x.min() - 1e-9
        return x0, cell, max(int((x.max() - x0) / cell) + 1, 1)
    nx = int(period / cell)
    if nx < 3:
        raise ValueError(f"a period of {period} m holds {nx} cells of 2h = {cell} m; "
                         "at least 3 are needed")
    return 0.0, period / nx, nx


def find_neighbours(pos, h, period=0.0):
    """All pairs closer than 2h, by a cell list (periodic in x with period L > 0, the
    positions then in [0, L))."""
    x = np.ascontiguousarray(pos[:, 0])
    y = np.ascontiguousarray(pos[:, 1])
    cell = SUPPORT * h
    xmin, cell_x, nx = _x_cells(x, cell, period)
    ymin = y.min() - 1e-9
    ny = max(int((y.max() - ymin) / cell) + 1, 1)
    cid, order, start = _cells(x, y, cell_x, cell, xmin, ymin, nx, ny)
    r2max = cell * cell
    # one pass tests the distances (into slots sized by the cells' counts), one writes
    # the pairs: each candidate is tested once
    slot = np.zeros(x.shape[0] + 1, np.uint64)
    np.cumsum(_candidates(cid, start, nx, ny, period), out=slot[1:])
    cand = np.empty(int(slot[-1]), np.uint32)
    cnt = _within(x, y, cid, order, start, nx, ny, r2max, period, slot, cand)
    indptr = np.zeros(x.shape[0] + 1, np.uint64)
    np.cumsum(cnt, out=indptr[1:])
    m = int(indptr[-1])
    jj = np.empty(m, np.uint32)
    rx, ry, rr, wij, fij = (np.empty(m) for _ in range(5))
    _fill(x, y, h, period, slot, cand, indptr, jj, rx, ry, rr, wij, fij)
    return Neighbours(indptr, jj, rx, ry, rr, wij, fij, period)


@njit(cache=True, parallel=True)
def _density_at(x, y, h, m, indptr, jj, period):
    n = x.shape[0]
    rho = np.empty(n)
    w0 = w(0.0, h)
    for a in prange(n):
        s = w0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            dx = _nearest(x[a] - x[b], period)
            dy = y[a] - y[b]
            s += w(np.sqrt(dx * dx + dy * dy), h)
        rho[a] = m * s
    return rho


def density_at(nb, pos, h, m):
    """Summation density eq. (14) over the same pairs at other positions (pairs that
    moved apart beyond 2h add W = 0; used for rho* at r*), the kernel evaluated on the
    fly: nothing per pair is stored."""
    return _density_at(np.ascontiguousarray(pos[:, 0]), np.ascontiguousarray(pos[:, 1]), h, m,
                       nb.indptr, nb.j, nb.period)
