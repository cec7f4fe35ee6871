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

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from numba import njit, prange

from ..operators import ETA2

UNKNOWN = 0
DIRICHLET = 1
EXCLUDED = 2
MIRRORED = 3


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
                b = np.uint32(partner[b])  # unsigned, as jj: no wrap-around test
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
    # the columns come in the neighbour list's order (a few ascending runs): sorting
    # them cost 0.7 ms a step and the solve gained nothing from it (laminar-d010,
    # dx = 0.005, docs/performance.md); the AMG set-up sorts a copy
    A = sp.csr_matrix((adat, aidx, aptr), shape=(n, n))
    if mirrored:  # a source met directly and through its ghost: one entry
        A.sum_duplicates()
    return A, rhs


def untied(A, role):
    """The UNKNOWN rows of groups coupled to no known value (no Dirichlet neighbour):
    a drop the walls surround, whose support they fill so that it is not seen as free
    surface. Such a group's rows sum to zero, so A is singular there (pure Neumann)."""
    unk = np.flatnonzero(role == UNKNOWN)
    d = A.diagonal()[unk]
    tie = np.asarray(A[unk].sum(axis=1)).ravel() > 1e-10 * d
    n, label = connected_components(A[unk][:, unk], directed=False)
    tied = np.bincount(label, weights=tie.astype(float), minlength=n) > 0
    return unk[~tied[label]]
