"""Sub-particle-scale (SPS) turbulence, Gotoh et al. (2001): the stress of the paper's
eqs. (3)-(4); its divergence eq. (17) is summed in operators.predictor_acceleration. The
strain rate comes from the kernel-gradient-corrected velocity gradient (exact for linear
fields, so a rigid-body motion gives nu_T = 0 to round-off)."""

import numpy as np
from numba import njit, prange



@njit(cache=True, parallel=True)
def sps_stress(G, cs_dx2, ci_dx2):
    """tau/rho = 2 nu_T S - (2/3) k I (eq. 3) with nu_T = (Cs dx)^2 |S| (eq. 4),
    |S| = (2 S_ij S_ij)^(1/2), and the Yoshizawa closure k = C_I dx^2 |S|^2 (the
    paper leaves k open). G rows are (du/dx, du/dy, dv/dx, dv/dy). Returns tau/rho as
    (xx, xy, yy) rows and nu_T."""
    n = G.shape[0]
    T = np.empty((n, 3))
    nut = np.empty(n)
    for a in prange(n):
        sxx = G[a, 0]
        syy = G[a, 3]
        sxy = 0.5 * (G[a, 1] + G[a, 2])
        s2 = 2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy)
        nu = cs_dx2 * np.sqrt(s2)
        k = ci_dx2 * s2
        T[a, 0] = 2.0 * nu * sxx - 2.0 / 3.0 * k
        T[a, 1] = 2.0 * nu * sxy
        T[a, 2] = 2.0 * nu * syy - 2.0 / 3.0 * k
        nut[a] = nu
    return T, nut
