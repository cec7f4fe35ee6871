"""The free surface: which particles carry the Dirichlet pressure (the paper's density
rule, or the position divergence of Lee et al. 2008), their pressure, the surface
normal of the rows below it, and the filter of particle-scale surface waves."""

import numpy as np

from . import operators as op
from .kernel import w
from .particles import FLUID, INLET, OUTFLOW


def near_surface(nb, surf):
    """Particles that are free surface or have a free-surface neighbour."""
    return op.any_neighbour(nb.indptr, nb.j, np.ascontiguousarray(surf, np.bool_))


def surface_normal(nb, surf, normal, h, near=None):
    """Unit surface normal at particles within a kernel of the free surface: the
    kernel-weighted mean of the free-surface particles' normals (0 elsewhere)."""
    s = np.where(surf, 1.0, 0.0)
    # 0 away from the surface: sum only where a surface particle is in reach
    if near is None:
        near = near_surface(nb, surf)
    n = op.kernel_sums(nb, s * normal[:, 0], s * normal[:, 1], where=near)
    n += (s * w(0.0, h))[:, None] * normal  # self term, same scale as the neighbours'
    g = np.sqrt((n ** 2).sum(1))
    return np.where(g[:, None] > 1e-12, n / np.maximum(g, 1e-300)[:, None], 0.0)


class FreeSurface:
    """The free-surface rule and the surface pressure of a case (case.pressure)."""

    def __init__(self, case):
        pc = case.pressure
        self.rho0, self.dx = case.fluid.rho0, case.numerics.dx
        self.gx, self.gy = case.gvec
        self.by_divergence = pc.free_surface == "divergence"
        self.fs_density, self.interior_divr = pc.fs_density, pc.fs_interior_divergence
        self.wall_dry_density = pc.wall_dry_density
        self.half_spacing = pc.surface_pressure == "half-spacing"

    def flags(self, divr, rho, kind, solved):
        """Dirichlet particles among the solved ones. Fluid: rho < fs_density rho0 (the
        paper's rule, with 0.99) or, by divergence, div r < 1.5 (Lee et al. 2008) or that
        density deficit where the kernel is not full (div r < fs_interior_divergence).
        A wall particle is dry well clear of the fluid rule's threshold: the wall at the
        water line sits at rho ~ 0.956 rho0 and must not flicker."""
        low = rho < self.fs_density * self.rho0
        if self.by_divergence:
            low = (divr < 1.5) | (low & (divr < self.interior_divr))
        return np.where(kind == FLUID, low, rho < self.wall_dry_density * self.rho0) & solved

    def pressure(self, normal):
        """Pressure of free-surface particles: 0 (the paper), or the weight of the half
        spacing of fluid above the particle centre, rho0 max(-g.n, 0) dx/2."""
        if not self.half_spacing:
            return 0.0
        gn = -(self.gx * normal[:, 0] + self.gy * normal[:, 1])
        return self.rho0 * np.maximum(gn, 0.0) * 0.5 * self.dx


def filter_surface_velocity(nb, parts, vel, sel, vol, beta, h, grad=None):
    """v <- v + beta (<v> - v) at `sel`, <v> the Shepard kernel mean of v over the
    flowing particles: removes the particle-scale part of v only (a smooth v, as in
    the developing zone, is its own kernel mean to O(h^2)). With `grad` (the
    velocity gradient, (N, 4)) also u <- u + beta (<u> - u - grad u . (<r> - r)):
    the linear correction keeps a sheared u below the truncated kernel of the
    surface, where the plain mean is biased by h du/dy."""
    k = parts.kind
    fw = np.where((k == FLUID) | (k == OUTFLOW) | (k == INLET), vol, 0.0)
    fw0 = fw * w(0.0, h)  # the self term
    if grad is None:
        s = op.kernel_sums(nb, fw, fw * vel[:, 1], where=sel)
        den = np.maximum(s[:, 0] + fw0, 1e-300)
        num = s[:, 1] + fw0 * vel[:, 1]
        vel[sel, 1] += beta * (num[sel] / den[sel] - vel[sel, 1])
        return
    pos = parts.pos
    s = op.kernel_sums(nb, fw, fw * vel[:, 0], fw * vel[:, 1], fw * pos[:, 0], fw * pos[:, 1],
                   where=sel)
    den = np.maximum(s[:, 0] + fw0, 1e-300)
    # sums of f_b - f_a (the self term adds nothing to a difference)
    d = (s[:, 1:] - s[:, :1] * np.column_stack([vel, pos])) / den[:, None]
    du = d[:, 0] - grad[:, 0] * d[:, 2] - grad[:, 1] * d[:, 3]
    vel[sel, 0] += beta * du[sel]
    vel[sel, 1] += beta * d[sel, 1]
