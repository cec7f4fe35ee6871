"""The free surface: which particles carry the Dirichlet pressure (the paper's density
rule, or the position divergence of Lee et al. 2008), their pressure, the surface
normal of the rows below it, and the filter of particle-scale surface waves."""

import numpy as np
from numba import njit, prange

from . import operators as op
from .kernel import w
from .particles import FLUID, INLET, OUTFLOW


def near_surface(nb, surf):
    """Particles that are free surface or have a free-surface neighbour."""
    return op.any_neighbour(nb.indptr, nb.j, np.ascontiguousarray(surf, np.bool_))


def surface_normal(nb, surf, normal, h, near=None):
    """Unit surface normal at particles within a kernel of the free surface: the
    kernel-weighted mean of the free-surface particles' normals (0 elsewhere)."""
    if near is None:
        near = near_surface(nb, surf)
    return _surface_normal(nb.indptr, nb.j, nb.wij, np.ascontiguousarray(surf, np.bool_),
                           normal, np.ascontiguousarray(near, np.bool_), w(0.0, h))


@njit(cache=True, parallel=True)
def _surface_normal(indptr, jj, wij, surf, normal, near, w0):
    """sum_b W_ab n_b over the surface particles b, the particle's own n_b W(0) added
    if it is one (the same scale as the neighbours'), normalised; 0 away from the
    surface (no surface particle in reach)."""
    n = indptr.shape[0] - 1
    out = np.zeros((n, 2))
    for a in prange(n):
        if not near[a]:
            continue
        nx = 0.0
        ny = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            if surf[b]:
                nx += wij[k] * normal[b, 0]
                ny += wij[k] * normal[b, 1]
        if surf[a]:
            nx += w0 * normal[a, 0]
            ny += w0 * normal[a, 1]
        g = np.sqrt(nx * nx + ny * ny)
        if g > 1e-12:
            out[a, 0] = nx / g
            out[a, 1] = ny / g
    return out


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
    both = grad is not None
    new = _filtered(nb.indptr, nb.j, nb.wij, fw, vel, parts.pos,
                    grad if both else np.zeros((1, 4)), np.ascontiguousarray(sel, np.bool_),
                    beta, w(0.0, h), both)
    vel[:] = new  # vel itself outside `sel` (a copy: cheaper than a masked assignment)


@njit(cache=True, parallel=True)
def _filtered(indptr, jj, wij, fw, vel, pos, grad, sel, beta, w0, both):
    """The filtered velocities at `sel` (vel elsewhere), from the sums over the
    neighbours' weights fw_b W_ab of 1, u, v, x, y: read from vel before any is
    changed."""
    n = indptr.shape[0] - 1
    out = vel.copy()
    for a in prange(n):
        if not sel[a]:
            continue
        s0 = 0.0
        su = 0.0
        sv = 0.0
        sx = 0.0
        sy = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            c = wij[k] * fw[b]
            s0 += c
            sv += wij[k] * (fw[b] * vel[b, 1])
            if both:
                su += wij[k] * (fw[b] * vel[b, 0])
                sx += wij[k] * (fw[b] * pos[b, 0])
                sy += wij[k] * (fw[b] * pos[b, 1])
        fw0 = fw[a] * w0  # the self term
        den = max(s0 + fw0, 1e-300)
        if not both:
            out[a, 1] = vel[a, 1] + beta * ((sv + fw0 * vel[a, 1]) / den - vel[a, 1])
            continue
        # sums of f_b - f_a (the self term adds nothing to a difference)
        du = (su - s0 * vel[a, 0]) / den
        dv = (sv - s0 * vel[a, 1]) / den
        ex = (sx - s0 * pos[a, 0]) / den
        ey = (sy - s0 * pos[a, 1]) / den
        out[a, 0] = vel[a, 0] + beta * (du - grad[a, 0] * ex - grad[a, 1] * ey)
        out[a, 1] = vel[a, 1] + beta * dv
    return out
