"""Kernel interpolation of particle fields onto points (Shepard, eq. 13, or linear
moving least squares)."""

import numpy as np
from numba import njit, prange
from scipy.spatial import cKDTree

from ..kernel import SUPPORT, w


@njit(cache=True, parallel=True)
def _interp(px, py, vol, f, qx, qy, nbr_ptr, nbr_idx, h, linear):
    nq = qx.shape[0]
    nf = f.shape[1]
    out = np.full((nq, nf), np.nan)
    for q in prange(nq):
        # moments of the kernel-weighted least-squares fit f = c0 + c1 dx + c2 dy
        A = np.zeros((3, 3))
        B = np.zeros((3, nf))
        for k in range(nbr_ptr[q], nbr_ptr[q + 1]):
            b = nbr_idx[k]
            dx = px[b] - qx[q]
            dy = py[b] - qy[q]
            wk = vol[b] * w(np.sqrt(dx * dx + dy * dy), h)
            basis = (1.0, dx, dy)
            for i in range(3):
                for j in range(3):
                    A[i, j] += wk * basis[i] * basis[j]
                for c in range(nf):
                    B[i, c] += wk * basis[i] * f[b, c]
        if A[0, 0] <= 0.0:
            continue
        if linear and abs(np.linalg.det(A)) > 1e-12 * A[0, 0] ** 3 * h ** 4:
            sol = np.linalg.solve(A, B)
            for c in range(nf):
                out[q, c] = sol[0, c]
        else:
            for c in range(nf):
                out[q, c] = B[0, c] / A[0, 0]
    return out


def interpolate(pos, vol, fields, points, h, method="shepard"):
    """Kernel interpolation of particle fields (N, k) onto points (M, 2).

    method 'shepard': sum_b V_b f_b W / sum_b V_b W (Shepard-normalised eq. 13).
    method 'mls': first-order (linear) moving least squares with the same kernel,
    exact for linear fields, so a profile is not biased next to a boundary where
    the kernel is cut off. Points with no particle within 2h get NaN."""
    fields = np.asarray(fields, float)
    if fields.ndim == 1:
        fields = fields[:, None]
    tree = cKDTree(pos)
    lists = tree.query_ball_point(points, SUPPORT * h)
    ptr = np.zeros(len(lists) + 1, np.int64)
    ptr[1:] = np.cumsum([len(x) for x in lists])
    idx = np.fromiter((i for x in lists for i in x), np.int64, ptr[-1])
    return _interp(np.ascontiguousarray(pos[:, 0]), np.ascontiguousarray(pos[:, 1]),
                   np.asarray(vol, float), fields, np.ascontiguousarray(points[:, 0]),
                   np.ascontiguousarray(points[:, 1]), ptr, idx, h, method == "mls")
