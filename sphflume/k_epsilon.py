"""The standard k-epsilon model (Launder & Spalding 1974) on the particles
(turbulence.model = 'k-epsilon'): the eddy viscosity of eq. (3)'s stress from two
transported quantities instead of a length fixed by the geometry, so that a free shear
layer leaving a step's lip carries the turbulence it has made, not a wall distance's.

Each particle carries k and epsilon along its path (the Lagrangian form needs no
advection term):

    Dk/Dt   = P - eps + div((nu + nu_T/sigma_k) grad k),
    Deps/Dt = (eps/k) (C1 P - C2 eps) + div((nu + nu_T/sigma_eps) grad eps),

P = nu_T |S|^2 (|S|^2 = 2 S:S), nu_T = C_mu k T with Durbin's (1996) time-scale bound
T = min(k/eps, 0.6/(sqrt(6) C_mu |S_ij|)), which keeps the normal stresses real where the
flow strains without shear (the stagnation point before reattachment) and does not bind
in the log layer. The sinks are taken implicitly (Patankar's positive form), the
diffusion explicitly by the Morris Laplacian (operators.scalar_diffusion).

The bed is a slipping bed with the log-law wall function (the mirror bed, or the fixed
wall with bed.wall_velocity = 'slip'): in the first row (y < dx) the production is the
wall's, P = u*^3/(kappa y) with the u* of the bed stress, and eps = C_mu^(3/4)
k^(3/2)/(kappa y), so that k finds u*^2/C_mu^(1/2) where the layer is in equilibrium and
keeps its own value where it is not (near reattachment u* -> 0). The walls and the free
surface pass no flux of k or eps. Fluid born at the inflow, and the initial fill, take
the uniform open-channel flow's profiles of Nezu & Nakagawa (1993, eqs. 5.7 and 5.8):
k/u*^2 = 4.78 exp(-2 y/D), eps D/u*^3 = 9.8 (y/D)^(-1/2) exp(-3 y/D).

The isotropic part -(2/3) k of the stress is left to the pressure (the solved P is
P + (2/3) rho k): at the free surface this drops (2/3) rho k, below 1% of rho g dx in
the flumes here."""

import numpy as np
from numba import njit, prange

from . import operators as op
from .boundaries.wall_function import wall_friction_velocity
from .constants import C_MU, KAPPA
from .geometry import bed_height
from .particles import DUMMY, FLUID, INFLOW_DUMMY, INFLOW_WALL, INLET, MIRROR, OUTFLOW
from .turbulence import Laminar, strain_rate, velocity_gradient

C1, C2 = 1.44, 1.92  # Launder & Sharma (1974)
SIGMA_K, SIGMA_EPS = 1.0, 1.3
DURBIN_ALPHA = 0.6
NEZU_DK, NEZU_E1 = 4.78, 9.8  # Nezu & Nakagawa (1993)
K_MIN, EPS_MIN = 1e-12, 1e-14  # floors (m^2/s^2, m^2/s^3): no division by zero


def nezu_profile(y, depth, u_star):
    """(k, eps) of uniform open-channel flow at heights y over a bed of depth D
    (Nezu & Nakagawa 1993): k/u*^2 = 4.78 exp(-2 xi), eps D/u*^3 = 9.8 xi^(-1/2)
    exp(-3 xi), xi = y/D taken within [0.01, 1]."""
    xi = np.clip(np.asarray(y, float) / depth, 0.01, 1.0)
    k = NEZU_DK * u_star ** 2 * np.exp(-2.0 * xi)
    eps = NEZU_E1 * u_star ** 3 / depth / np.sqrt(xi) * np.exp(-3.0 * xi)
    return np.maximum(k, K_MIN), np.maximum(eps, EPS_MIN)


@njit(cache=True, parallel=True)
def eddy_viscosity(k, eps, G):
    """(nu_T, |S|^2) per particle: nu_T = C_mu k min(k/eps, 0.6/(sqrt(6) C_mu |S_ij|))
    (Durbin 1996), |S|^2 = 2 S_ij S_ij from the velocity gradient G (xx, xy, yx, yy)."""
    n = k.shape[0]
    nut = np.empty(n)
    s2 = np.empty(n)
    bound = DURBIN_ALPHA / (np.sqrt(6.0) * C_MU)
    for a in prange(n):
        s2[a] = strain_rate(G, a)[3]
        t = k[a] / eps[a]
        s = np.sqrt(0.5 * s2[a])
        if s * t > bound:
            t = bound / s
        nut[a] = C_MU * k[a] * t
    return nut, s2


@njit(cache=True, parallel=True)
def boussinesq_stress(G, nut):
    """tau/rho = 2 nu_T S as (xx, xy, yy) rows (eq. 3 without its isotropic part)."""
    n = G.shape[0]
    T = np.empty((n, 3))
    for a in prange(n):
        sxx, sxy, syy, _ = strain_rate(G, a)
        T[a, 0] = 2.0 * nut[a] * sxx
        T[a, 1] = 2.0 * nut[a] * sxy
        T[a, 2] = 2.0 * nut[a] * syy
    return T


def advance(k, eps, prod, diff_k, diff_eps, dt):
    """One step of the two equations, sources explicit and sinks implicit: k' = (k +
    dt (P + D_k)) / (1 + dt eps/k), eps' = (eps + dt (C1 (eps/k) P + D_eps)) / (1 + dt
    C2 eps/k); positive for any dt."""
    rate = eps / k
    k_new = np.maximum(k + dt * (prod + diff_k), 0.0) / (1.0 + dt * rate)
    e_new = np.maximum(eps + dt * (C1 * rate * prod + diff_eps), 0.0) / (1.0 + dt * C2 * rate)
    return np.maximum(k_new, K_MIN), np.maximum(e_new, EPS_MIN)


class KEpsilon(Laminar):
    """turbulence.model = 'k-epsilon': k and eps per particle slot (module docstring).
    A slot whose particle id changed (fed at the inflow, or reused) starts from
    Nezu & Nakagawa's profile at its height."""

    SLOTS = ("nu_t", "k", "eps", "pid")

    def __init__(self, case, geometry):
        super().__init__(case, geometry)
        self.poly, self.surface = geometry.poly, geometry.surface
        self.u_star, self.nu, self.ks = case.u_star, case.fluid.nu, case.bed.roughness
        self.dx, self.h = case.numerics.dx, case.h
        self.k, self.eps = np.zeros(0), np.zeros(0)
        self.pid = np.zeros(0, np.int64)  # the particle each slot's k and eps belong to

    def stress(self, parts, f, vel, bed, dt):
        """Advance k and eps over dt (the wall's production and eps in the first row),
        then tau/rho = 2 nu_T S from the new nu_T."""
        G, _ = velocity_gradient(parts, f, vel, bed)
        self.adopt(parts)
        self.boundary_values(parts, f)
        nut, s2 = eddy_viscosity(self.k, self.eps, G)
        prod = nut * s2
        src, y, us = self.first_row(parts, f, bed)
        prod[src] = us ** 3 / (KAPPA * y)
        nb, kind = f.nb, parts.kind
        diff = [op.scalar_diffusion(nb.indptr, nb.j, nb.r, nb.fij, f.vol,
                                    self.nu + nut / sigma, phi, kind, self.h)
                for phi, sigma in ((self.k, SIGMA_K), (self.eps, SIGMA_EPS))]
        moving = (kind == FLUID) | (kind == OUTFLOW)
        k, eps = advance(self.k, self.eps, prod, *diff, dt)
        self.k[moving], self.eps[moving] = k[moving], eps[moving]
        self.eps[src] = C_MU ** 0.75 * self.k[src] ** 1.5 / (KAPPA * y)
        self.boundary_values(parts, f)
        self.nu_t, _ = eddy_viscosity(self.k, self.eps, G)
        return boussinesq_stress(G, self.nu_t)

    def adopt(self, parts):
        """Slots added since the last step, or holding another particle than the one
        their k and eps belong to, take the inflow profile at their height."""
        self.grow(parts.n)
        kind = parts.kind
        new = (parts.pid != self.pid) & ((kind == FLUID) | (kind == OUTFLOW))
        if new.any():
            self.k[new], self.eps[new] = self.inflow_values(parts.pos[new])
        self.pid[:] = parts.pid

    def grow(self, n):
        """Slots up to n (the particle arrays grew), belonging to no particle yet."""
        if self.k.size < n:
            extra = n - self.k.size
            self.k = np.concatenate([self.k, np.full(extra, K_MIN)])
            self.eps = np.concatenate([self.eps, np.full(extra, EPS_MIN)])
            self.pid = np.concatenate([self.pid, np.full(extra, -2, np.int64)])
        if self.nu_t.size < n:
            self.nu_t = np.concatenate([self.nu_t, np.zeros(n - self.nu_t.size)])

    def reorder(self, order, start):
        self.grow(start + order.size)  # the arrays may have grown since the last step
        super().reorder(order, start)

    def inflow_values(self, pos):
        """Nezu & Nakagawa's k and eps at heights above the local bed, over the initial
        depth there."""
        yb = bed_height(self.poly, pos[:, 0])
        depth = np.maximum(self.surface - yb, 2.0 * self.dx)
        return nezu_profile(pos[:, 1] - yb, depth, self.u_star)

    def boundary_values(self, parts, f):
        """What the boundary particles present to the diffusion: the inlet and the
        piston the inflow's profile, the bed rows the Shepard average of the fluid
        beside them (dummies their wall partner's), ghosts their source's: no flux
        through a wall."""
        kind = parts.kind
        inlet = (kind == INLET) | (kind == INFLOW_WALL) | (kind == INFLOW_DUMMY)
        if inlet.any():
            self.k[inlet], self.eps[inlet] = self.inflow_values(parts.pos[inlet])
        nb = f.nb
        both = np.stack([self.k, self.eps], axis=1)
        avg, found = op.shepard_fluid_average(nb.indptr, nb.j, nb.wij, kind, both,
                                              parts.n_boundary)
        self.k[found], self.eps[found] = avg[found, 0], avg[found, 1]
        copies = (kind == DUMMY) | (kind == MIRROR)
        self.k[copies] = self.k[parts.partner[copies]]
        self.eps[copies] = self.eps[parts.partner[copies]]

    def first_row(self, parts, f, bed):
        """(indices, y, u*): the fluid within dx of the bed line, with the wall
        function's friction velocity (boundaries.wall_function)."""
        src, nrm, y, _ = bed.wall_layer(parts, f.vol)
        near = y < self.dx
        src, nrm, y = src[near], nrm[near], y[near]
        us, _ = wall_friction_velocity(parts.vel[src], nrm, y, self.nu, self.ks)
        return src, y, us

    def point_fields(self, n):
        """nu_T, k (m^2/s^2) and eps (m^2/s^3) on n slots (0 where none yet)."""
        self.grow(n)
        return dict(eddy_viscosity=self.eddy_viscosity(n),
                    turbulent_kinetic_energy=self.k[:n].copy(),
                    dissipation_rate=self.eps[:n].copy())

    def state(self):
        return dict(nu_t=self.nu_t, k=self.k, eps=self.eps, pid=self.pid)

    def set_state(self, s):
        super().set_state(s)
        if "k" in s:  # a run restarted from another closure's state starts k and eps anew
            self.k, self.eps = np.array(s["k"]), np.array(s["eps"])
            self.pid = np.array(s["pid"], np.int64)
