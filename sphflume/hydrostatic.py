"""Hydrostatic splitting, P = P_h + P' (pressure.hydrostatic): the predictor takes
-grad P_h / rho0 exactly and the PPE solves only the dynamic part P', so the truncated
kernel near the surface and the bed cannot distort the hydrostatic part. Without the
split (the paper's scheme) P_h = 0 and the PPE solves the whole pressure."""

import numpy as np
from numba import njit, prange

from .kernel import w
from .particles import FLUID


class Unsplit:
    """pressure.hydrostatic = false: the PPE solves P itself."""

    def __init__(self, case, geometry):
        self.gy = case.gvec[1]

    def pressure(self, parts):
        """P_h at every particle (Pa)."""
        return np.zeros(parts.n)

    def gy_solved(self):
        """The vertical gravity the solved pressure balances (dummies' increments)."""
        return self.gy

    def support(self, acc, f, m, rho0, h):
        """Add -grad P_h / rho0 to the fluid's predictor acceleration."""


class HydrostaticSplit(Unsplit):
    """P_h = rho0 |g_y| (eta_ref - y) below the flat reference level eta_ref (the
    initial water surface; the flume frame has the uniform-flow surface parallel to the
    bed). Linear, so the corrected gradient and the continuous Laplacian of it are
    exact; only P' = P - P_h is solved."""

    def __init__(self, case, geometry):
        super().__init__(case, geometry)
        self.rho0, self.surface = case.fluid.rho0, geometry.surface

    def pressure(self, parts):
        return self.rho0 * abs(self.gy) * (self.surface - parts.pos[:, 1])

    def gy_solved(self):
        return 0.0  # P_h carries the vertical part

    def support(self, acc, f, m, rho0, h):
        """-grad P_h / rho0 = (0, |g_y|) carries the fluid; a particle thrown clear of it
        loses that support smoothly and falls (kernel fill: 1 inside, 0.94 on a flat
        surface, V W(0) = 0.32 alone)."""
        vol = np.where(f.vol > 0, m / rho0, 0.0)
        _support(f.nb.indptr, f.nb.j, f.nb.wij, vol, w(0.0, h), f.kind, self.gy, acc)


@njit(cache=True, parallel=True)
def _support(indptr, jj, wij, vol, w0, kind, gy, acc):
    """acc_y -= g_y clip((fill - 0.4) / 0.3, 0, 1) at the fluid, fill = sum_b V_b W_ab
    (self included) with the rest volumes V_b."""
    for a in prange(indptr.shape[0] - 1):
        if kind[a] != FLUID:
            continue
        fill = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            fill += wij[k] * vol[jj[k]]
        fill += vol[a] * w0
        acc[a, 1] -= gy * min(max((fill - 0.4) / 0.3, 0.0), 1.0)


SPLITS = {False: Unsplit, True: HydrostaticSplit}  # pressure.hydrostatic
