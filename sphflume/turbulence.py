"""Sub-particle-scale (SPS) turbulence, Gotoh et al. (2001): the stress of the paper's
eqs. (3)-(4); its divergence eq. (17) is summed in operators.predictor_acceleration. The
strain rate comes from the kernel-gradient-corrected velocity gradient (exact for linear
fields, so a rigid-body motion gives nu_T = 0 to round-off).

The mixing-length closure (turbulence.model = "mixing-length") puts the same stress form on
Prandtl's length l = kappa y (1 - y/D)^(1/2) (Nezu & Nakagawa 1993; y the distance to the
bed, D the local depth) with van Driest's damping, instead of the particle-scale Cs dx:
its uniform flow carries tau = rho u*^2 (1 - y/d), which the particle-scale SPS of a 2D
flume cannot (`sphflume budget` measures it)."""

import numpy as np
from numba import njit, prange

from . import operators as op
from .constants import C_MU, KAPPA, VAN_DRIEST_A
from .geometry import bed_height, distance_to_polyline
from .particles import DUMMY, INFLOW_DUMMY, MIRROR
from .water_level import WaterLevel


class Laminar:
    """turbulence.model = 'none': the molecular viscosity nu0 alone."""

    SLOTS = ("nu_t",)  # the arrays kept per particle slot

    def __init__(self, case, geometry):
        self.nu_t = np.zeros(0)  # eddy viscosity of the last step, per particle

    def stress(self, parts, f, vel, bed, dt):
        """tau/rho per particle as (xx, xy, yy) rows, or None; f the step's fields."""
        return None

    def reorder(self, order, start):
        """The particle slots from start on were sorted by order (Simulation.reorder)."""
        for name in self.SLOTS:
            a = getattr(self, name)
            if a.shape[0] == start + order.size:
                a[start:] = a[order]

    def eddy_viscosity(self, n):
        """nu_T of the last step on n slots (0 where the last step had none)."""
        nu = np.zeros(n)
        k = min(n, self.nu_t.size)
        nu[:k] = self.nu_t[:k]
        return nu

    def point_fields(self, n):
        """The closure's per-particle fields on n slots, for the snapshots."""
        return {"eddy_viscosity": self.eddy_viscosity(n)}

    def state(self):
        return dict(nu_t=self.nu_t)

    def set_state(self, s):
        self.nu_t = np.array(s["nu_t"])


class EddyViscosity(Laminar):
    """The stress of eq. (3) from the corrected velocity gradient of the velocities the
    particles present (the viscous term's): dummies take their wall partner's
    gradient, ghosts their source's reflected (bed.reflect_gradient). Subclasses give
    nu_T = c_nu |S| and k = c_k |S|^2 per particle."""

    def stress(self, parts, f, vel, bed, dt):
        G, dum = velocity_gradient(parts, f, vel, bed)
        c_nu, c_k = self.coefficients(parts, dum)
        T, self.nu_t = eddy_stress(G, c_nu, c_k)
        return T


def velocity_gradient(parts, f, vel, bed):
    """(G, dummies): the corrected velocity gradient of the velocities the particles
    present, dummies given their wall partner's and ghosts their source's reflected."""
    G = op.velocity_gradient(*f.args, f.nb.fij, f.vol, f.L, vel)
    dum = (parts.kind == DUMMY) | (parts.kind == INFLOW_DUMMY)
    G[dum] = G[parts.partner[dum]]
    bed.reflect_gradient(G, parts, f.nb)
    return G, dum


class SPS(EddyViscosity):
    """turbulence.model = 'sps': nu_T = (Cs dx)^2 |S| (eq. 4), k = C_I dx^2 |S|^2."""

    def __init__(self, case, geometry):
        super().__init__(case, geometry)
        dx, tc = case.numerics.dx, case.turbulence
        self.cs_dx2, self.ci_dx2 = (tc.cs * dx) ** 2, tc.ci * dx ** 2

    def coefficients(self, parts, dummies):
        n = parts.n
        return np.full(n, self.cs_dx2), np.full(n, self.ci_dx2)


class MixingLength(EddyViscosity):
    """turbulence.model = 'mixing-length': nu_T = l^2 |S| with Prandtl's length
    (mixing_length) at each particle's distance y from the bed polyline and the local
    depth D = eta(x) - bed(x) to the water level of the step (WaterLevel, columns 2 dx
    wide): over a trench or a step the length follows the water column a particle is in."""

    def __init__(self, case, geometry):
        super().__init__(case, geometry)
        self.poly = geometry.poly
        self.u_star, self.nu, self.ks = case.u_star, case.fluid.nu, case.bed.roughness
        dx = case.numerics.dx
        self.level = WaterLevel(geometry.x_min, geometry.x_max, 2 * dx, dx)

    def local_depth(self, parts):
        """(D, s): the local depth eta(x) - bed(x) and each particle's depth s = eta(x) - y
        under the water level, both along the vertical."""
        eta = self.level.at(parts.pos[:, 0], self.level.level(parts.kind, parts.pos))
        depth = np.maximum(eta - bed_height(self.poly, parts.pos[:, 0]), 1e-12)
        return depth, eta - parts.pos[:, 1]

    def coefficients(self, parts, dummies):
        y = distance_to_polyline(parts.pos, self.poly)
        depth, below = self.local_depth(parts)
        lm = mixing_length(y, depth, self.u_star, self.nu, KAPPA, ks=self.ks, below=below)
        # as their gradient: dummies the wall's, mirror ghosts their source's
        copies = dummies | (parts.kind == MIRROR)
        lm[copies] = lm[parts.partner[copies]]
        l2 = np.asarray(lm, float) ** 2
        return l2, l2 / np.sqrt(C_MU)


def mixing_length(y, depth, u_star, nu, kappa=KAPPA, a_plus=VAN_DRIEST_A, ks=0.0,
                  below=None):
    """Prandtl's mixing length of a uniform open-channel flow, l = kappa y (1 - y/d)^(1/2)
    (Nezu & Nakagawa 1993) times van Driest's damping 1 - exp(-(y+ + dy+)/A+), y+ =
    y u*/nu, A+ = 26, with Cebeci & Chang's (1978) shift of a rough bed dy+ = 0.9
    (k_s+^(1/2) - k_s+ exp(-k_s+/6)) (no damping on a fully rough bed); depth may vary per
    particle. With nu_T = l^2 |S| the uniform flow's stress u*^2 (1 - y/d) gives
    du/dy = u*/(kappa y): the log law across the depth.

    y is the distance to the bed; the surface factor (1 - y/d) is the particle's depth
    under the surface over the local depth, below/depth (below defaults to depth - y, a
    flat bed's), so that l is zero at and above the surface over a sloping bed too. There
    the wall distance is shorter than the height: y/d stays at cos(theta) at the
    surface of a slope theta (l = 0.05 m over trench-1in3's 1:3 slope), and the k that
    the surface particles' own strain gives them then accelerates them without bound."""
    y = np.asarray(y, float)
    depth = np.asarray(depth, float)
    below = depth - y if below is None else np.asarray(below, float)
    under = np.clip(below / depth, 0.0, 1.0)
    ks_plus = ks * u_star / nu
    shift = 0.9 * (np.sqrt(ks_plus) - ks_plus * np.exp(-ks_plus / 6.0))
    damp = 1.0 - np.exp(-(np.maximum(y, 0.0) * u_star / nu + shift) / a_plus)
    return kappa * np.clip(y, 0.0, depth) * np.sqrt(under) * damp


@njit(cache=True, inline="always")
def strain_rate(G, a):
    """(S_xx, S_xy, S_yy, |S|^2 = 2 S_ij S_ij) of particle a from its velocity gradient
    G[a] = (du/dx, du/dy, dv/dx, dv/dy)."""
    sxx = G[a, 0]
    syy = G[a, 3]
    sxy = 0.5 * (G[a, 1] + G[a, 2])
    return sxx, sxy, syy, 2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy)


@njit(cache=True, parallel=True)
def eddy_stress(G, c_nu, c_k):
    """tau/rho = 2 nu_T S - (2/3) k I (eq. 3) with nu_T = c_nu |S| and k = c_k |S|^2,
    per particle (c_nu = (Cs dx)^2 and c_k = C_I dx^2 for the SPS of eq. 4)."""
    n = G.shape[0]
    T = np.empty((n, 3))
    nut = np.empty(n)
    for a in prange(n):
        sxx, sxy, syy, s2 = strain_rate(G, a)
        nu = c_nu[a] * np.sqrt(s2)
        k = c_k[a] * s2
        T[a, 0] = 2.0 * nu * sxx - 2.0 / 3.0 * k
        T[a, 1] = 2.0 * nu * sxy
        T[a, 2] = 2.0 * nu * syy - 2.0 / 3.0 * k
        nut[a] = nu
    return T, nut
