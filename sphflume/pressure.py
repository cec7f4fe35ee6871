"""The pressure Poisson equation eq. (12) with the Laplacian eq. (18).

The matrix has one row per particle, so its size changes only when particles are
created or deleted and an AMG hierarchy can be reused between steps:
- UNKNOWN rows: -lap(P)_a = -src_a, coefficients from eq. (18);
- DIRICHLET rows (free surface, outflow): identity, value moved to the neighbours'
  right-hand side (their columns are removed, so the matrix stays symmetric);
- EXCLUDED rows (dummies): identity with value 0, no coupling at all (their
  pressure is set from their wall particle after the solve);
- MIRRORED rows (ghosts of a mirror bed): identity; a neighbour's term
  k_am (P_a - P_m) with P_m = P_s + off_m is folded onto the ghost's source s
  (an unknown's column, or a known value on the right-hand side). Reflection keeps
  |r_a - r_m| = |r_s - r_a'|, so the folded matrix stays symmetric.
With equal masses the matrix is symmetric positive definite.
"""

import logging
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit, prange

from .operators import ETA2

log = logging.getLogger(__name__)

UNKNOWN = 0
DIRICHLET = 1
EXCLUDED = 2
MIRRORED = 3


class PPEError(RuntimeError):
    """The PPE solver did not reach its tolerance."""

    def __init__(self, step, residual, iterations, tol):
        self.step, self.residual, self.iterations, self.tol = step, residual, iterations, tol
        super().__init__(
            f"PPE did not converge at step {step}: relative residual {residual:.3e} "
            f"after {iterations} iterations (tolerance {tol:.1e})")


@njit(cache=True, inline="always")
def _column(b, role, partner):
    """The unknown a neighbour's pressure stands for: b, a mirror's source, or -1."""
    if role[b] == UNKNOWN:
        return b
    if role[b] == MIRRORED and role[partner[b]] == UNKNOWN:
        return partner[b]
    return -1


@njit(cache=True, parallel=True)
def _count(indptr, jj, role, partner):
    n = indptr.shape[0] - 1
    cnt = np.ones(n, np.int64)
    for a in prange(n):
        if role[a] != UNKNOWN:
            continue
        c = 1
        for k in range(indptr[a], indptr[a + 1]):
            if _column(jj[k], role, partner) >= 0:
                c += 1
        cnt[a] = c
    return cnt


@njit(cache=True, parallel=True)
def _fill(indptr, jj, r, fij, m, rho, h, role, pvalue, src, partner, off, aptr, aidx, adat,
          rhs):
    n = indptr.shape[0] - 1
    eta2 = ETA2 * h * h
    for a in prange(n):
        s = aptr[a]
        if role[a] != UNKNOWN:
            aidx[s] = a
            adat[s] = 1.0
            rhs[a] = pvalue[a] if role[a] == DIRICHLET else 0.0
            continue
        diag = 0.0
        b_rhs = -src[a]
        q = s + 1
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            rb = role[b]
            known = 0.0
            if rb == MIRRORED:
                known = off[b]
                b = partner[b]
                rb = role[b]
            if rb == EXCLUDED or rb == MIRRORED:
                continue
            rab = rho[a] + rho[b]
            kab = -8.0 * m * (r[k] * r[k] * fij[k]) / (rab * rab * (r[k] * r[k] + eta2))
            diag += kab
            b_rhs += kab * known
            if rb == UNKNOWN:
                aidx[q] = b
                adat[q] = -kab
                q += 1
            else:
                b_rhs += kab * pvalue[b]
        aidx[s] = a
        adat[s] = diag if diag > 0.0 else 1.0
        rhs[a] = b_rhs
        # columns in order: a sorted row halves the cost of a product or a sweep
        for i in range(s + 1, q):
            ci, vi = aidx[i], adat[i]
            k = i - 1
            while k >= s and aidx[k] > ci:
                aidx[k + 1] = aidx[k]
                adat[k + 1] = adat[k]
                k -= 1
            aidx[k + 1] = ci
            adat[k + 1] = vi


def assemble(nb, m, rho, h, role, pvalue, src, partner=None, off=None):
    """CSR matrix and right-hand side of the PPE (see module docstring); partner and
    off (Pa) are needed when roles include MIRRORED."""
    role = np.ascontiguousarray(role, np.int8)
    mirrored = bool((role == MIRRORED).any())
    if partner is None:
        partner = np.full(role.size, -1, np.int64)
    if off is None:
        off = np.zeros(role.size)
    cnt = _count(nb.indptr, nb.j, role, partner)
    n = cnt.shape[0]
    aptr = np.zeros(n + 1, np.int64)
    np.cumsum(cnt, out=aptr[1:])
    nnz = int(aptr[-1])
    aidx = np.empty(nnz, np.int32)
    adat = np.empty(nnz)
    rhs = np.empty(n)
    _fill(nb.indptr, nb.j, nb.r, nb.fij, m, rho, h, role, pvalue, src, partner, off, aptr, aidx,
          adat, rhs)
    A = sp.csr_matrix((adat, aidx, aptr), shape=(n, n))
    A.has_sorted_indices = True
    if mirrored:  # a source met directly and through its ghost: one entry
        A.sum_duplicates()
    return A, rhs


class PressureSolver:
    """One interface for the PPE solvers.

    method "amg-cg": conjugate gradients preconditioned by a pyamg V-cycle (amg
    "smoothed-aggregation" or "ruge-stuben"), warm-started from the last pressure. The
    full set-up (strength, aggregation, prolongators) runs every `rebuild_every` steps,
    when the system size changes, or when the iterations grow past 1.5x (+2) those after
    the last set-up; in the steps between, the whole hierarchy is kept and only the
    smoother sees the current matrix. With `refresh_every` = k > 0 the coarse operators
    are also recomputed from the current matrix every k steps (Galerkin products R A P,
    a fresh coarse LU; a quarter of a set-up): measured on laminar-d010 (dx = 0.005,
    steps 30-330 from the plug) it did not lower the iterations (10.8 with a refresh
    every step, 10.3 without at dt = 2e-3; 5.05 and 5.06 at 2e-4) and cost 9 ms a step,
    so it is off (0) by default. method "direct": sparse LU (small problems).
    """

    def __init__(self, method="amg-cg", tol=1e-6, maxiter=500, rebuild_every=50,
                 amg="smoothed-aggregation", refresh_every=0):
        if method not in ("amg-cg", "direct"):
            raise ValueError(f"unknown PPE solver {method!r}")
        if amg not in ("smoothed-aggregation", "ruge-stuben"):
            raise ValueError(f"unknown AMG method {amg!r}")
        self.amg = amg
        self.method, self.tol, self.maxiter, self.rebuild_every = method, tol, maxiter, rebuild_every
        self.refresh_every = refresh_every
        self._A_coarse = None  # the matrix the coarse operators were computed from
        self._ml = None
        self._M = None
        self._A_build = None  # the matrix of the last full set-up (kept for a resume)
        self._n = -1
        self._age = 0
        self._iters_at_build = 0
        self.last_iterations = 0
        self.last_residual = 0.0
        self.total_iterations = 0
        self.solves = 0
        self.rebuilds = 0
        self.setup_seconds = 0.0

    def _build(self, A):
        import pyamg
        t0 = time.perf_counter()
        # pyamg estimates spectral radii from numpy's global random generator: seed it
        # for the build, so the hierarchy is a function of A alone (a resumed run then
        # rebuilds it bit for bit), and give the caller's generator state back
        # a copy as given: pyamg sorts the indices in place, and the aggregation depends
        # on their order
        self._A_build = A.copy()
        state = np.random.get_state()
        np.random.seed(20150101)
        try:
            # coarse level by splu, not the default pinv: pinv takes a dense SVD of the
            # coarsest level (up to 500 x 500, ~0.1 s) at the first solve after each build
            if self.amg == "ruge-stuben":
                self._ml = pyamg.ruge_stuben_solver(A, max_coarse=500, coarse_solver="splu")
            else:
                self._ml = pyamg.smoothed_aggregation_solver(A, symmetry="symmetric",
                                                             max_coarse=500, coarse_solver="splu")
        finally:
            np.random.set_state(state)
        from pyamg.amg_core.relaxation import gauss_seidel
        self._gauss_seidel = gauss_seidel
        lv = self._ml.levels
        self._P = [sp.csr_matrix(lvl.P) for lvl in lv[:-1]]
        self._R = [sp.csr_matrix(lvl.R) for lvl in lv[:-1]]
        self._set_operators(A)
        self._M = spla.LinearOperator(A.shape, matvec=self._vcycle, dtype=float)
        self._n = A.shape[0]
        self._age = 0
        self.rebuilds += 1
        self.setup_seconds += time.perf_counter() - t0

    def invalidate(self):
        """Forget the hierarchy (the unknowns were renumbered): the next solve sets up."""
        self._ml = None

    def _set_operators(self, A):
        """The level matrices of A through the kept prolongators (Galerkin R A P) and
        the coarsest level's LU."""
        self._A = [A]
        self._A_coarse = A
        for P, R in zip(self._P, self._R):
            Ac = sp.csr_matrix(R @ (self._A[-1] @ P))
            Ac.sort_indices()
            self._A.append(Ac)
        self._lu = spla.splu(self._A[-1].tocsc())

    def _refresh(self, A):
        t0 = time.perf_counter()
        self._set_operators(A)
        self.setup_seconds += time.perf_counter() - t0

    def _vcycle(self, b):
        """One V-cycle, symmetric Gauss-Seidel before and after the coarse correction
        (pyamg's default smoothing, driven here without its per-call checks)."""
        gauss_seidel = self._gauss_seidel

        def smooth(A, x, b):
            n = A.shape[0]
            gauss_seidel(A.indptr, A.indices, A.data, x, b, 0, n, 1)
            gauss_seidel(A.indptr, A.indices, A.data, x, b, n - 1, -1, -1)

        b = np.ravel(b)
        bs, xs = [b], []
        for A, R in zip(self._A[:-1], self._R):  # down
            x = np.zeros_like(bs[-1])
            smooth(A, x, bs[-1])
            xs.append(x)
            bs.append(R @ (bs[-1] - A @ x))
        e = self._lu.solve(bs[-1])
        for lvl in range(len(xs) - 1, -1, -1):  # up
            x = xs[lvl]
            x += self._P[lvl] @ e
            smooth(self._A[lvl], x, bs[lvl])
            e = x
        return e

    def solve(self, A, b, x0=None, step=0):
        bnorm = np.linalg.norm(b)
        if bnorm == 0.0:
            self.last_iterations, self.last_residual = 0, 0.0
            return np.zeros_like(b)
        if self.method == "direct":
            x = spla.spsolve(A.tocsc(), b)
            its = 1
        else:
            # the hierarchy fits one system size (deleted particles are parked and their
            # slots reused, so the size changes only when the flume holds more particles)
            if self._ml is not None and A.shape[0] != self._n:
                self._ml = None
            stale = self._ml is None or self._age >= self.rebuild_every
            if stale or (self._iters_at_build and self.last_iterations > 1.5 * self._iters_at_build + 2):
                self._build(A)
                stale = True
            elif self.refresh_every and self._age % self.refresh_every == 0:
                self._refresh(A)
            else:
                # the smoother always sees the current matrix; the coarse levels keep
                # those of the last refresh (still a symmetric preconditioner)
                self._A[0] = A
            self._age += 1
            its = 0

            def count(_):
                nonlocal its
                its += 1

            # warm start only when it helps: the dynamic pressure P' of a split solve
            # changes a lot from step to step (measured |b - A x0| = 2 |b|)
            if x0 is not None and np.linalg.norm(b - A @ x0) >= bnorm:
                x0 = None
            x, info = spla.cg(A, b, x0=x0, rtol=self.tol, atol=0.0, maxiter=self.maxiter,
                              M=self._M, callback=count)
            if stale:
                self._iters_at_build = max(its, 1)
        res = float(np.linalg.norm(b - A @ x) / bnorm)
        self.last_iterations, self.last_residual = its, res
        self.total_iterations += its
        self.solves += 1
        log.debug("PPE step %d: %d iterations, residual %.2e", step, its, res)
        if not np.isfinite(res) or res > 2.0 * self.tol:
            raise PPEError(step, res, its, self.tol)
        return x
