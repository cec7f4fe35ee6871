"""Conjugate gradients preconditioned by an AMG V-cycle, in numba, on both cores.

pyamg builds the hierarchy (smoothed aggregation: prolongators P, restrictions R, coarse
operators R A P); the solve runs here. The smoother is a hybrid Gauss-Seidel
(the parallel smoother of hypre's BoomerAMG): the rows are cut into contiguous blocks,
Gauss-Seidel inside a block, Jacobi across blocks. The particles are kept in cell order,
so a block is a stretch of the flume and few of its couplings leave it; it brings CG to
the tolerance in about as many iterations as a serial sweep. The blocks (cut at equal
non-zeros) and the partial sums of every dot product depend on the matrix only, never
on the thread count, so that a run gives the same bits on 1 or 2 threads.
Indices are unsigned (no wrap-around test in numba's indexing). A hierarchy whose finest
matrix is larger than a last-level cache holds runs its V-cycle on float32 copies of the
level matrices, prolongators and restrictions (a third fewer bytes a non-zero): the
V-cycle is a preconditioner, and CG's own products and residuals stay in float64.
"""

import numpy as np
import scipy.sparse as sp
from numba import njit, prange

ROWS_PER_BLOCK = 2048  # a block of the hybrid smoother: at least this many rows
MAX_BLOCKS = 16
CHUNKS = 64  # partial sums of a dot product, row chunks of a product
PARALLEL_NNZ = 32768  # a product with fewer non-zeros runs in one thread
# above this many non-zeros in the finest matrix (24 MB in float64 with its indices,
# more than most last-level caches hold) the V-cycle reads float32 copies
COMPACT_NNZ = 2_000_000


@njit(cache=True, inline="always")
def _rows(ip, ix, dat, x, b, y, subtract, lo, hi):
    """y_i = (A x)_i, or b_i - (A x)_i, for the rows [lo, hi)."""
    for i in range(lo, hi):
        s = 0.0
        for k in range(ip[i], ip[i + 1]):
            s += dat[k] * x[ix[k]]
        y[i] = b[i] - s if subtract else s


@njit(cache=True)
def _balanced(ip, parts):
    """Row bounds of `parts` contiguous pieces with about equal non-zeros: the identity
    rows (free surface, dummies) cost almost nothing, so equal row counts would leave
    one thread idle."""
    nnz = ip[ip.shape[0] - 1]
    bounds = np.empty(parts + 1, np.uint64)
    for c in range(parts + 1):
        bounds[c] = np.searchsorted(ip, np.uint64(c) * nnz // np.uint64(parts))
    bounds[parts] = ip.shape[0] - 1
    return bounds


@njit(cache=True, parallel=True)
def _rows_parallel(ip, ix, dat, x, b, y, subtract):
    bounds = _balanced(ip, CHUNKS)
    for c in prange(CHUNKS):
        _rows(ip, ix, dat, x, b, y, subtract, bounds[c], bounds[c + 1])


@njit(cache=True)
def _product(ip, ix, dat, x, b, y, subtract):
    """A x or b - A x into y: on all threads for a large matrix, in this thread for a small
    one (a parallel region costs more than a coarse level's work); the same bits. The
    size is its non-zeros: the restriction to the first coarse level has few rows, but
    they are long (40 non-zeros each at dx = 0.005)."""
    n = ip.shape[0] - 1
    if ip[n] >= PARALLEL_NNZ:
        _rows_parallel(ip, ix, dat, x, b, y, subtract)
    else:
        _rows(ip, ix, dat, x, b, y, subtract, 0, n)


@njit(cache=True)
def matvec(ip, ix, dat, x, y):
    """y = A x (CSR)."""
    _product(ip, ix, dat, x, y, y, False)


@njit(cache=True)
def residual(ip, ix, dat, x, b, r):
    """r = b - A x."""
    _product(ip, ix, dat, x, b, r, True)


@njit(cache=True)
def _sum_parts(part):
    """The partial sums in order (in a parallel function, part.sum() would become a
    reduction whose order depends on the threads)."""
    total = 0.0
    for c in range(part.shape[0]):
        total += part[c]
    return total


@njit(cache=True, parallel=True)
def dot(a, b):
    """a . b from CHUNKS fixed partial sums (the same bits on any thread count)."""
    n = a.shape[0]
    part = np.zeros(CHUNKS)
    for c in prange(CHUNKS):
        s = 0.0
        for i in range(c * n // CHUNKS, (c + 1) * n // CHUNKS):
            s += a[i] * b[i]
        part[c] = s
    return _sum_parts(part)


@njit(cache=True, parallel=True)
def _step(x, r, p, q, alpha):
    """x += alpha p, r -= alpha q in one pass; returns r . r (fixed partial sums)."""
    n = x.shape[0]
    part = np.zeros(CHUNKS)
    for c in prange(CHUNKS):
        s = 0.0
        for i in range(c * n // CHUNKS, (c + 1) * n // CHUNKS):
            x[i] += alpha * p[i]
            r[i] -= alpha * q[i]
            s += r[i] * r[i]
        part[c] = s
    return _sum_parts(part)


@njit(cache=True, parallel=True)
def _direction(p, z, beta):
    """p = z + beta p."""
    for i in prange(p.shape[0]):
        p[i] = z[i] + beta * p[i]


@njit(cache=True, inline="always")
def _relax_row(ip, ix, dat, x, xo, b, i, lo, hi):
    """Gauss-Seidel update of row i: unknowns of the block [lo, hi) at their newest
    value, the others at the sweep's start (xo)."""
    s = b[i]
    d = 1.0
    for k in range(ip[i], ip[i + 1]):
        j = ix[k]
        if j == i:
            d = dat[k]
        elif j >= lo and j < hi:
            s -= dat[k] * x[j]
        else:
            s -= dat[k] * xo[j]
    x[i] = s / d


@njit(cache=True)
def _sweep_block(ip, ix, dat, x, xo, b, lo, hi, forward):
    """Gauss-Seidel over the rows [lo, hi) (unsigned bounds: compared with the column
    indices without conversion), forward or backward."""
    if forward:
        for i in range(lo, hi):
            _relax_row(ip, ix, dat, x, xo, b, i, lo, hi)
    else:
        one = np.uint64(1)
        for t in range(hi - lo):
            _relax_row(ip, ix, dat, x, xo, b, hi - one - t, lo, hi)


@njit(cache=True, parallel=True)
def _sweep_parallel(ip, ix, dat, x, xo, b, nblocks, forward):
    bounds = _balanced(ip, nblocks)
    for c in prange(nblocks):
        _sweep_block(ip, ix, dat, x, xo, b, bounds[c], bounds[c + 1], forward)


@njit(cache=True)
def hybrid_sweep(ip, ix, dat, x, xo, b, nblocks, forward):
    """One hybrid Gauss-Seidel sweep (forward or backward in every block); xo is
    overwritten with x at the sweep's start. Blocks run on all threads when there
    are several (their result does not depend on the order they run in)."""
    n = x.shape[0]
    xo[:] = x
    if nblocks > 1:
        _sweep_parallel(ip, ix, dat, x, xo, b, nblocks, forward)
    else:
        _sweep_block(ip, ix, dat, x, xo, b, np.uint64(0), np.uint64(n), forward)


@njit(cache=True)
def _dense_solve(inv, b, x):
    """x = inv b, the sum over a row in four running parts (a single running sum is one
    long chain of dependent additions: twice as slow at 237 rows). Not BLAS: its threads
    would compete with numba's for the same cores."""
    n = b.shape[0]
    m = n - n % 4
    for i in range(n):
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        s3 = 0.0
        for j in range(0, m, 4):
            s0 += inv[i, j] * b[j]
            s1 += inv[i, j + 1] * b[j + 1]
            s2 += inv[i, j + 2] * b[j + 2]
            s3 += inv[i, j + 3] * b[j + 3]
        for j in range(m, n):
            s0 += inv[i, j] * b[j]
        x[i] = (s0 + s1) + (s2 + s3)


@njit(cache=True)
def vcycle(A_ip, A_ix, A_dat, P_ip, P_ix, P_dat, R_ip, R_ix, R_dat, blocks, coarse_inv,
           xs, bs, rs, xos, r, z):
    """z = M r: one V(1,1)-cycle, a forward sweep before the coarse correction and a
    backward one after it (so that M is symmetric, as CG needs), the coarsest level
    solved exactly. A symmetric pair of sweeps on each side took 25-35% fewer iterations
    but 16-18% longer to the tolerance at dx = 0.0025 (docs/performance.md)."""
    nl = len(A_ip)
    bs[0][:] = r
    for lv in range(nl - 1):  # down
        x = xs[lv]
        x[:] = 0.0
        hybrid_sweep(A_ip[lv], A_ix[lv], A_dat[lv], x, xos[lv], bs[lv], blocks[lv], True)
        residual(A_ip[lv], A_ix[lv], A_dat[lv], x, bs[lv], rs[lv])
        matvec(R_ip[lv], R_ix[lv], R_dat[lv], rs[lv], bs[lv + 1])
    _dense_solve(coarse_inv, bs[nl - 1], xs[nl - 1])
    for lv in range(nl - 2, -1, -1):  # up
        x = xs[lv]
        matvec(P_ip[lv], P_ix[lv], P_dat[lv], xs[lv + 1], rs[lv])
        x += rs[lv]
        hybrid_sweep(A_ip[lv], A_ix[lv], A_dat[lv], x, xos[lv], bs[lv], blocks[lv], False)
    z[:] = xs[0]


@njit(cache=True)
def pcg(A_ip, A_ix, A_dat, V_dat, P_ip, P_ix, P_dat, R_ip, R_ix, R_dat, blocks, coarse_inv,
        xs, bs, rs, xos, b, x, tol, maxiter):
    """Preconditioned conjugate gradients from x to |b - A x| <= tol |b|; x is updated.
    A start x whose residual is not below |b| is replaced by zero (the dynamic pressure
    P' of a split solve can change so much in a step that the last one is a worse start).
    Returns (iterations, |b - A x| / |b|), the true residual, not CG's recurrence.
    The V-cycle reads the level matrices' values V_dat (A_dat, or float32 copies)."""
    ip, ix, dat = A_ip[0], A_ix[0], A_dat[0]
    n = b.shape[0]
    r = np.empty(n)
    z = np.empty(n)
    q = np.empty(n)
    residual(ip, ix, dat, x, b, r)
    bnorm = np.sqrt(dot(b, b))
    rnorm = np.sqrt(dot(r, r))
    if rnorm >= bnorm:
        x[:] = 0.0
        r[:] = b
        rnorm = bnorm
    its = 0
    if rnorm <= tol * bnorm:
        return its, rnorm / bnorm
    vcycle(A_ip, A_ix, V_dat, P_ip, P_ix, P_dat, R_ip, R_ix, R_dat, blocks, coarse_inv,
           xs, bs, rs, xos, r, z)
    p = z.copy()
    rz = dot(r, z)
    while its < maxiter:
        matvec(ip, ix, dat, p, q)
        alpha = rz / dot(p, q)
        rnorm = np.sqrt(_step(x, r, p, q, alpha))
        its += 1
        if rnorm <= tol * bnorm:
            break
        vcycle(A_ip, A_ix, V_dat, P_ip, P_ix, P_dat, R_ip, R_ix, R_dat, blocks, coarse_inv,
               xs, bs, rs, xos, r, z)
        rz_new = dot(r, z)
        _direction(p, z, rz_new / rz)
        rz = rz_new
    residual(ip, ix, dat, x, b, q)
    return its, np.sqrt(dot(q, q)) / bnorm


def n_blocks(n):
    """Blocks of the hybrid smoother for n rows: a function of n alone."""
    return max(1, min(MAX_BLOCKS, n // ROWS_PER_BLOCK))


def _csr(M):
    """(indptr, indices, data) of a scipy CSR matrix as pcg() reads them; its int32
    column indices are viewed as unsigned, not copied (they are >= 0)."""
    ix = M.indices
    ix = ix.view(np.uint32) if ix.dtype == np.int32 and ix.flags.c_contiguous else \
        np.ascontiguousarray(ix, np.uint32)
    return (np.ascontiguousarray(M.indptr, np.uint64), ix, np.ascontiguousarray(M.data, np.float64))


_EMPTY = sp.csr_matrix((0, 0))


def _csr_tuples(matrices):
    """(indptr, indices, data) of each matrix, as three tuples."""
    return tuple(zip(*(_csr(M) for M in matrices)))


def _first_replaced(tuples, M):
    """The (indptr, indices, data) tuples of a hierarchy's levels with the first level's
    arrays those of M."""
    return tuple((a,) + t[1:] for a, t in zip(_csr(M), tuples))


class Hierarchy:
    """The level operators of a pyamg hierarchy in the form pcg() reads, with the
    finest level's matrix replaceable between set-ups."""

    def __init__(self, levels, P, R):
        """levels: the level matrices A_0 (finest) .. A_L (coarsest, solved densely);
        P, R: the prolongators and restrictions between them (scipy CSR)."""
        # tuples of arrays, not numba typed lists: a tuple passes into the compiled
        # solver as it is, where a typed list's Python-side operations compile anew in
        # every process (3.6 s at each start); an empty P, R (one level) is padded with
        # one empty matrix that no loop reads
        self.cycle_dtype = np.float32 if levels[0].nnz > COMPACT_NNZ else np.float64
        self.A_ip, self.A_ix, self.A_dat = _csr_tuples(levels)
        self.V_dat = self._in_cycle(self.A_dat)
        self.P_ip, self.P_ix, P_dat = _csr_tuples(P or [_EMPTY])
        self.R_ip, self.R_ix, R_dat = _csr_tuples(R or [_EMPTY])
        self.P_dat, self.R_dat = self._in_cycle(P_dat), self._in_cycle(R_dat)
        self.blocks = np.array([n_blocks(A.shape[0]) for A in levels], np.int64)
        self.coarse_inv = np.linalg.inv(levels[-1].toarray())
        self.xs, self.bs, self.rs, self.xos = (tuple(np.zeros(A.shape[0]) for A in levels)
                                               for _ in range(4))

    def _in_cycle(self, dats):
        """Values as the V-cycle reads them (the same arrays in float64)."""
        return tuple(np.ascontiguousarray(d, self.cycle_dtype) for d in dats)

    def set_finest(self, A):
        """The current matrix on the finest level (the coarse ones stay those of the set-up)."""
        self.A_ip, self.A_ix, self.A_dat = _first_replaced((self.A_ip, self.A_ix, self.A_dat), A)
        self.V_dat = self._in_cycle(self.A_dat[:1]) + self.V_dat[1:]

    def set_first_prolongator(self, P, R):
        """The prolongator and restriction between the finest and the next level."""
        self.P_ip, self.P_ix, P_dat = _first_replaced((self.P_ip, self.P_ix, self.P_dat), P)
        self.R_ip, self.R_ix, R_dat = _first_replaced((self.R_ip, self.R_ix, self.R_dat), R)
        self.P_dat = self._in_cycle(P_dat[:1]) + self.P_dat[1:]
        self.R_dat = self._in_cycle(R_dat[:1]) + self.R_dat[1:]

    def residual_norm(self, b, x):
        """|b - A x| on the finest level, on all threads."""
        r = np.empty_like(b)
        residual(self.A_ip[0], self.A_ix[0], self.A_dat[0], x, b, r)
        return float(np.sqrt(dot(r, r)))

    def precondition(self, r):
        """z = M r, one V-cycle."""
        z = np.empty_like(r)
        vcycle(self.A_ip, self.A_ix, self.V_dat, self.P_ip, self.P_ix, self.P_dat, self.R_ip,
               self.R_ix, self.R_dat, self.blocks, self.coarse_inv, self.xs, self.bs, self.rs,
               self.xos, np.ascontiguousarray(r, float), z)
        return z

    def solve(self, b, x, tol, maxiter):
        """CG on the finest level's matrix from x (updated in place; zero if x is a worse
        start than zero); (iterations, true relative residual)."""
        return pcg(self.A_ip, self.A_ix, self.A_dat, self.V_dat, self.P_ip, self.P_ix,
                   self.P_dat, self.R_ip, self.R_ix, self.R_dat, self.blocks, self.coarse_inv,
                   self.xs, self.bs, self.rs, self.xos, b, x, tol, maxiter)
