"""Sub-particle-scale (SPS) turbulence, Gotoh et al. (2001): the stress of the paper's
eqs. (3)-(4); its divergence eq. (17) is summed in operators.predictor_acceleration. The
strain rate comes from the kernel-gradient-corrected velocity gradient (exact for linear
fields, so a rigid-body motion gives nu_T = 0 to round-off).

The mixing-length closure (turbulence.model = "mixing-length") puts the same stress form on
Prandtl's length l = kappa y (1 - y/d)^(1/2) (Nezu & Nakagawa 1993) with van Driest's
damping, instead of the particle-scale Cs dx: its uniform flow carries tau = rho u*^2 (1 - y/d),
which the particle-scale SPS of a 2D flume cannot (sphflume budget)."""

import numpy as np
from numba import njit, prange



def sps_stress(G, cs_dx2, ci_dx2):
    """tau/rho = 2 nu_T S - (2/3) k I (eq. 3) with nu_T = (Cs dx)^2 |S| (eq. 4),
    |S| = (2 S_ij S_ij)^(1/2), and the Yoshizawa closure k = C_I dx^2 |S|^2 (the
    paper leaves k open). G rows are (du/dx, du/dy, dv/dx, dv/dy). Returns tau/rho as
    (xx, xy, yy) rows and nu_T."""
    n = G.shape[0]
    return eddy_stress(G, np.full(n, cs_dx2), np.full(n, ci_dx2))


def mixing_length(y, depth, u_star, nu, kappa=0.41, a_plus=26.0):
    """Prandtl's mixing length of a uniform open-channel flow, l = kappa y (1 - y/d)^(1/2)
    (Nezu & Nakagawa 1993) times van Driest's damping 1 - exp(-y+/A+), y+ = y u*/nu,
    A+ = 26; zero at and above the surface. With nu_T = l^2 |S| the uniform flow's stress
    u*^2 (1 - y/d) gives du/dy = u*/(kappa y): the log law across the depth."""
    eta = np.clip(np.asarray(y, float) / depth, 0.0, 1.0)
    damp = 1.0 - np.exp(-np.maximum(y, 0.0) * u_star / (nu * a_plus))
    return kappa * eta * depth * np.sqrt(1.0 - eta) * damp


def mixing_length_stress(G, lm, c_mu=0.09):
    """tau/rho of eq. (3) with nu_T = l^2 |S| and the equilibrium k = nu_T |S| / C_mu^(1/2)
    (production = dissipation, C_mu = 0.09), l from mixing_length. Returns (T, nu_T)."""
    l2 = np.asarray(lm, float) ** 2
    return eddy_stress(G, l2, l2 / np.sqrt(c_mu))


@njit(cache=True, parallel=True)
def eddy_stress(G, c_nu, c_k):
    """tau/rho = 2 nu_T S - (2/3) k I (eq. 3) with nu_T = c_nu |S| and k = c_k |S|^2,
    per particle (c_nu = (Cs dx)^2 and c_k = C_I dx^2 for the SPS of eq. 4)."""
    n = G.shape[0]
    T = np.empty((n, 3))
    nut = np.empty(n)
    for a in prange(n):
        sxx = G[a, 0]
        syy = G[a, 3]
        sxy = 0.5 * (G[a, 1] + G[a, 2])
        s2 = 2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy)
        nu = c_nu[a] * np.sqrt(s2)
        k = c_k[a] * s2
        T[a, 0] = 2.0 * nu * sxx - 2.0 / 3.0 * k
        T[a, 1] = 2.0 * nu * sxy
        T[a, 2] = 2.0 * nu * syy - 2.0 / 3.0 * k
        nut[a] = nu
    return T, nut
