"""Solving the PPE, chosen by pressure.solver: AMG-preconditioned conjugate gradients
with a hierarchy reused between steps ('amg-cg'), or a sparse LU for small systems
('direct'). Both keep the same counters and raise PPEError the same way."""

import logging
import time

import numpy as np
import pyamg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .amg_cg import Hierarchy

log = logging.getLogger(__name__)


class PPEError(RuntimeError):
    """The PPE solver did not reach its tolerance."""

    def __init__(self, step, residual, iterations, tol):
        self.step, self.residual, self.iterations, self.tol = step, residual, iterations, tol
        super().__init__(
            f"PPE did not converge at step {step}: relative residual {residual:.3e} "
            f"after {iterations} iterations (tolerance {tol:.1e})")


# couplings weaker than this fraction of the diagonal's geometric mean are not strong:
# on laminar-d010's systems CG then takes 4.8 iterations a step instead of 7.3 (dx =
# 0.005; `python benchmarks/ppe_hierarchy.py`, docs/performance.md), for set-ups 1.2x as long
STRENGTH_THETA = 0.05


def _smoothed_aggregation(A):
    return pyamg.smoothed_aggregation_solver(A, symmetry="symmetric", max_coarse=500,
                                             strength=("symmetric", {"theta": STRENGTH_THETA}))


def _ruge_stuben(A):
    return pyamg.ruge_stuben_solver(A, max_coarse=500)


AMG_METHODS = {"smoothed-aggregation": _smoothed_aggregation,  # pressure.amg
               "ruge-stuben": _ruge_stuben}


class DirectLU:
    """pressure.solver = 'direct': a sparse LU of every system (small problems, and the
    reference the iterative solver is tested against)."""

    COUNTERS = ("last_iterations", "last_residual", "total_iterations", "solves", "rebuilds")

    def __init__(self, tol=1e-6, maxiter=500):
        self.tol, self.maxiter = tol, maxiter
        self.last_iterations, self.last_residual = 0, 0.0
        self.total_iterations = self.solves = self.rebuilds = 0
        self.setup_seconds = 0.0

    @classmethod
    def of(cls, pressure):
        """The solver of a case's [pressure] section."""
        return cls(pressure.tol, pressure.maxiter)

    def solve(self, A, b, x0=None, step=0):
        """The pressure of A p = b; PPEError if the residual exceeds twice the tolerance."""
        bnorm = np.linalg.norm(b)
        if bnorm == 0.0:
            self.last_iterations, self.last_residual = 0, 0.0
            return np.zeros_like(b)
        x, its, res = self._solve(A, b, x0, bnorm)
        self.last_iterations, self.last_residual = its, res
        self.total_iterations += its
        self.solves += 1
        log.debug("PPE step %d: %d iterations, residual %.2e", step, its, res)
        if not np.isfinite(res) or res > 2.0 * self.tol:
            raise PPEError(step, res, its, self.tol)
        return x

    def _solve(self, A, b, x0, bnorm):
        x = spla.spsolve(A.tocsc(), b)
        return x, 1, float(np.linalg.norm(b - A @ x)) / bnorm

    def invalidate(self):
        """The unknowns were renumbered (nothing is kept between solves here)."""

    def reset_counters(self):
        """Start the iteration statistics afresh (a run restarted from another's state)."""
        self.total_iterations = self.solves = self.rebuilds = 0

    def state(self):
        return {k.lstrip("_"): getattr(self, k) for k in self.COUNTERS}

    def set_state(self, s):
        for k in self.COUNTERS:
            setattr(self, k, s[k.lstrip("_")])


def _unprolongated(A, P):
    """Rows that are unknowns of A (more than their diagonal) but have no row in the
    prolongator P: particles that were identity rows at the set-up (parked slots the
    inflow has filled since, surface particles now inside the water)."""
    return np.flatnonzero((np.diff(A.indptr) > 1) & (np.diff(P.indptr) == 0))


def join_new_rows(A, P):
    """(P', rows, sources): P with each unprolongated row of A given the prolongator row
    of its most strongly coupled neighbour that has one (rows whose neighbours have none
    yet take theirs in the next round). A column the inflow feeds is thereby in the coarse
    space at once; without it the coarse correction misses it until the next set-up, and
    CG takes 12-17 iterations instead of 8-9 (laminar-d010, dx = 0.0025, 10 steps after a
    set-up: docs/performance.md)."""
    rows_all, sources_all = [], []
    todo = _unprolongated(A, P)
    while todo.size:
        has = np.diff(P.indptr) > 0
        rows, sources = [], []
        for i in todo:  # a column of the inflow: tens of rows, not the flume's
            lo, hi = A.indptr[i], A.indptr[i + 1]
            j, a = A.indices[lo:hi], np.abs(A.data[lo:hi])
            ok = (j != i) & has[j]
            if ok.any():
                rows.append(i)
                sources.append(j[ok][np.argmax(a[ok])])
        if not rows:
            break  # an island of new rows: the smoother alone until the next set-up
        P = copy_rows(P, np.array(rows), np.array(sources))
        rows_all += rows
        sources_all += sources
        todo = _unprolongated(A, P)
    return P, np.array(rows_all, np.int64), np.array(sources_all, np.int64)


def copy_rows(P, rows, sources):
    """P with its (empty) rows `rows` set to its rows `sources`, indices sorted (so that
    joining in one go or in rounds gives the same arrays, and the same bits)."""
    S = sp.csr_matrix((np.ones(rows.size), (rows, sources)), shape=(P.shape[0], P.shape[0]))
    return sp.csr_matrix(P + S @ P).sorted_indices()


class AMGConjugateGradient(DirectLU):
    """pressure.solver = 'amg-cg': conjugate gradients preconditioned by an AMG V-cycle
    (hierarchy by pyamg, pressure.amg; the solve in numba on all threads, amg_cg),
    warm-started from the last pressure. The full set-up (strength, aggregation,
    prolongators, coarse operators) runs every `rebuild_every` steps, when the system
    size changes, or when the iterations grow past 1.5x (+2) those after the last
    set-up; in the steps between, the hierarchy is kept, the smoother sees the current
    matrix, and rows that became unknowns join the coarse space of a neighbour
    (join_new_rows)."""

    COUNTERS = DirectLU.COUNTERS + ("_iters_at_build", "_age")

    def __init__(self, tol=1e-6, maxiter=500, rebuild_every=20, amg="smoothed-aggregation"):
        super().__init__(tol, maxiter)
        self.rebuild_every, self.make_hierarchy = rebuild_every, AMG_METHODS[amg]
        self._ml = None
        self._hierarchy = None
        self._A_build = None  # the matrix of the last full set-up (kept for a resume)
        self._n = -1
        self._age = 0
        self._iters_at_build = 0

    @classmethod
    def of(cls, pressure):
        return cls(pressure.tol, pressure.maxiter, pressure.rebuild_every, pressure.amg)

    def _build(self, A):
        t0 = time.perf_counter()
        # a copy as given: pyamg sorts the indices in place, and the aggregation depends
        # on their order
        self._A_build = A.copy()
        # pyamg estimates spectral radii from numpy's global random generator: seed it
        # for the build, so the hierarchy is a function of A alone (a resumed run then
        # rebuilds it bit for bit), and give the caller's generator state back
        state = np.random.get_state()
        np.random.seed(20150101)
        try:
            self._ml = self.make_hierarchy(A)
        finally:
            np.random.set_state(state)
        lv = self._ml.levels
        self._P = [sp.csr_matrix(lvl.P) for lvl in lv[:-1]]
        self._R = [sp.csr_matrix(lvl.R) for lvl in lv[:-1]]
        self._hierarchy = Hierarchy([sp.csr_matrix(lvl.A) for lvl in lv], self._P, self._R)
        self._joined = (np.empty(0, np.int64), np.empty(0, np.int64))  # rows, sources
        self._n = A.shape[0]
        self._age = 0
        self.rebuilds += 1
        self.setup_seconds += time.perf_counter() - t0

    def invalidate(self):
        """Forget the hierarchy (the unknowns were renumbered): the next solve sets up."""
        self._ml = None

    def _due(self):
        """A full set-up is due: none yet, a new system size (parked slots are reused,
        so the size changes only when the flume holds more particles), its age, or
        iterations that grew since the last set-up."""
        return (self._ml is None or self._age >= self.rebuild_every
                or (self._iters_at_build
                    and self.last_iterations > 1.5 * self._iters_at_build + 2))

    def _solve(self, A, b, x0, bnorm):
        if self._ml is not None and A.shape[0] != self._n:
            self._ml = None
        fresh = self._due()
        if fresh:
            self._build(A)
        else:
            # the smoother always sees the current matrix; the coarse levels keep those
            # of the last set-up (still a symmetric preconditioner)
            self._hierarchy.set_finest(A)
            self._join(A)
        self._age += 1
        x = np.zeros_like(b) if x0 is None else np.array(x0, float)
        its, res = self._hierarchy.solve(b, x, self.tol, self.maxiter)
        if not fresh and not res <= 2.0 * self.tol:
            # a kept hierarchy that no longer fits the system (a violent flow's step):
            # set up on this system and solve again from the start
            self._build(A)
            self._age = 1
            x = np.zeros_like(b)
            more, res = self._hierarchy.solve(b, x, self.tol, self.maxiter)
            its, fresh = its + more, True
        if fresh:
            self._iters_at_build = max(its, 1)
        return x, its, res

    def _join(self, A):
        """New unknowns into the first prolongator (and its transpose), remembered in
        order so that a resumed run joins them the same way. (A hierarchy of one level,
        a small system solved densely, has no coarse space to join.)"""
        if not self._P:
            return
        P, rows, sources = join_new_rows(A, self._P[0])
        if rows.size:
            self._set_first_prolongator(P)
            self._joined = tuple(np.concatenate([a, b]) for a, b in
                                 zip(self._joined, (rows, sources)))

    def _set_first_prolongator(self, P):
        self._P[0], self._R[0] = P, sp.csr_matrix(P.T)
        self._hierarchy.set_first_prolongator(self._P[0], self._R[0])

    def state(self):
        """Counters, the matrix of the last full set-up and the rows joined since: the
        set-up is a function of that matrix alone, so a resumed run rebuilds the same
        hierarchy bit for bit."""
        s = super().state()
        A = self._A_build
        if A is not None:
            s.update(matrix_data=A.data, matrix_indices=A.indices, matrix_indptr=A.indptr,
                     joined_rows=self._joined[0], joined_sources=self._joined[1])
        return s

    def set_state(self, s):
        self._ml = None
        if "matrix_indptr" in s:
            n = s["matrix_indptr"].size - 1
            self._build(sp.csr_matrix((s["matrix_data"], s["matrix_indices"],
                                       s["matrix_indptr"]), shape=(n, n)))
            rows = np.asarray(s.get("joined_rows", []), np.int64)
            sources = np.asarray(s.get("joined_sources", []), np.int64)
            if rows.size:
                # a row joined later may have copied one joined earlier: copy from where
                # that one's row came (rows are joined once, in this order)
                origin = {}
                for i, j in zip(rows.tolist(), sources.tolist()):
                    origin[i] = origin.get(j, j)
                self._set_first_prolongator(copy_rows(self._P[0], rows,
                                                      np.array([origin[i] for i in rows])))
                self._joined = (rows, sources)
        super().set_state(s)


SOLVERS = {"amg-cg": AMGConjugateGradient, "direct": DirectLU}  # pressure.solver


def make_solver(pressure):
    """The PPE solver of a case's [pressure] section."""
    return SOLVERS[pressure.solver].of(pressure)
