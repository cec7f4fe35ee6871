"""The log-law wall function of a slipping bed (the mirror bed, or the fixed wall with
bed.wall_velocity = 'slip'): the bed shear stress tau_w = rho u*^2 that a free-slip bed
does not exert, from the law of the wall of a smooth or rough
bed (bed.roughness, hydraulics.log_law_profile)."""

import numpy as np

from .. import operators as op
from ..constants import KAPPA, LOG_B
from ..hydraulics import ROUGH_C


def log_law_u_star(u, y, nu, ks=0.0, iters=30):
    """Friction velocity u* of the law of the wall at distance y for tangential speed u:
    u/u* = ln(y u*/nu)/kappa + B - Delta B(k_s u*/nu) on the log branch
    (hydraulics.log_law_profile: smooth for ks = 0, ln(30 y/k_s)/kappa fully rough),
    u/u* = y+ in the viscous sublayer (u* = sqrt(nu u / y)). The log branch holds where
    the sublayer's u* would put the particle above the crossing of the two laws; there
    Newton from the sublayer value (left of the root of a convex function: one step
    over it, then down monotonically). A particle among the roughness elements (y below
    k_s/10; the rough law's zero is at k_s/30) takes the stress it would have at k_s/10.
    Vectorised."""
    u = np.abs(np.asarray(u, float))
    y = np.maximum(np.asarray(y, float), np.maximum(0.1 * np.asarray(ks, float), 1e-12))
    c = ROUGH_C * np.asarray(ks, float) / nu

    def law(v):  # u+ of the log branch at u* = v
        return np.log(y * v / nu) / KAPPA + LOG_B - np.log1p(c * v) / KAPPA

    us = np.sqrt(nu * u / y)
    log_branch = law(np.maximum(us, 1e-12)) < us * y / nu
    v = np.where(log_branch, us, 1.0)
    for _ in range(iters):
        v = np.maximum(v, 1e-12)
        v = v - (v * law(v) - u) / (law(v) + 1.0 / (KAPPA * (1.0 + c * v)))
    return np.where(log_branch, np.maximum(v, 0.0), us)


def wall_shear_acceleration(parts, nb, solid_vol, src, nrm, y, nu, ks=0.0):
    """Acceleration of the fluid by the bed shear stress of the log-law wall function:
    a_a = -2 u*_a^2 t_a (n_a . grad gamma_a) at the near-bed fluid particles src, t_a
    the direction of a's tangential velocity, n_a the bed normal, y_a the distance to the
    bed line, gamma the fluid fraction of a's kernel (its gradient from the solid's
    volumes solid_vol: a mirror bed's ghosts, or a slip wall's rows; operators.
    kernel_gradient_sum). gamma rises from 1/2 on the bed to 1 at 2h, so 2 n . grad gamma
    integrates to one across the layer and sum_a m_a |a_a| = rho u*^2 times the bed
    length: the stress tau_w = rho u*^2 acts on the wetted bed (Mayrhofer et al. 2015
    apply a wall function through the same boundary term)."""
    acc = np.zeros((parts.n, 2))
    if src.size == 0:
        return acc
    g = op.kernel_gradient_sum(nb.indptr, nb.j, nb.rx, nb.ry, nb.fij, solid_vol)
    weight = 2.0 * np.maximum(-(g[src] * nrm).sum(1), 0.0)  # n.grad gamma = -n.solid gradient
    us, t = wall_friction_velocity(parts.vel[src], nrm, y, nu, ks)
    acc[src] = -(us * us * weight)[:, None] * t
    return acc


def wall_friction_velocity(u, nrm, y, nu, ks=0.0):
    """(u*, t): the law of the wall's friction velocity (log_law_u_star) of the
    velocities u at distances y from the bed of normals nrm, and the unit direction t
    of their tangential part."""
    ut = u - (u * nrm).sum(1)[:, None] * nrm
    speed = np.hypot(ut[:, 0], ut[:, 1])
    return log_law_u_star(speed, y, nu, ks), ut / np.maximum(speed, 1e-12)[:, None]


class FreeSlip:
    """bed.wall_function = 'none': the mirror bed exerts no shear stress (the paper's
    Appendix I)."""

    def __init__(self, case):
        pass

    def __call__(self, bed, parts, nb, vol, nu):
        return np.zeros((parts.n, 2))


class LogLawWall(FreeSlip):
    """bed.wall_function = 'log-law': tau_w = rho u*^2 of the law of the wall of a
    smooth bed or of roughness bed.roughness (wall_shear_acceleration)."""

    def __init__(self, case):
        self.roughness = case.bed.roughness

    def __call__(self, bed, parts, nb, vol, nu):
        """The stress on the near-bed layer the bed reports (bed.wall_layer)."""
        src, nrm, y, solid_vol = bed.wall_layer(parts, vol)
        return wall_shear_acceleration(parts, nb, solid_vol, src, nrm, y, nu, self.roughness)


WALL_FUNCTIONS = {"none": FreeSlip, "log-law": LogLawWall}  # bed.wall_function
