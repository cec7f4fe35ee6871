"""Stage 3 of the step: the PPE eq. (12), lap(P)/rho = source, with the Laplacian
eq. (18) and the source of the case; the pressure it gives at every particle."""

import numpy as np

from . import operators as op
from .free_surface import near_surface
from .neighbours import density_at
from .particles import INLET, OUTFLOW
from .ppe import DIRICHLET, EXCLUDED, UNKNOWN, assemble


class DensitySource:
    """pressure.source = 'density': the paper's eq. (12), (rho0 - rho*)/(rho0 dt^2) with
    rho* summed at r* = r_t + u* dt (ghosts move with their u*, walls with theirs)."""

    def __init__(self, case):
        self.rho0, self.h = case.fluid.rho0, case.h
        self.m = case.fluid.rho0 * case.numerics.dx ** 2

    def __call__(self, parts, f, ustar, dt):
        moving = (f.fluid | f.ghost)[:, None]
        rho_star = density_at(f.nb, parts.pos + dt * np.where(moving, ustar, parts.vel), self.h,
                              self.m)
        return (self.rho0 - rho_star) / (self.rho0 * dt * dt)


class DivergenceSource(DensitySource):
    """pressure.source = 'divergence': div u*/dt. On wall rows only the fluid's flux
    towards the wall: the full div u* would mix the resting bed with the moving piston
    (U_feed/dx behind it) and drive a spurious pressure ramp there."""

    def __call__(self, parts, f, ustar, dt):
        nb = f.nb
        div = op.divergence(*f.args, nb.fij, f.vol, f.L, ustar)
        div = np.where(f.fluid, div, op.wall_divergence(*f.args, nb.fij, f.vol, f.L, ustar,
                                                         f.kind))
        return div / dt


class MixedSource(DivergenceSource):
    """pressure.source = 'mixed': div u*/dt plus the density relaxation
    alpha (rho0 - rho)/(rho0 dt^2) (Asai et al. 2012) on the fluid: compression
    everywhere, expansion only where the kernel is full (a deficit near the surface is
    truncation, not error; a wall's deficit is its geometry). alpha is the fraction a
    step removes at dt >= alpha_dt; below, it shrinks with dt so that the relaxation time
    and the velocity kick (alpha delta dx / dt) do not grow as dt falls."""

    def __init__(self, case):
        super().__init__(case)
        self.alpha, self.alpha_dt = case.pressure.alpha, case.pressure.alpha_dt

    def __call__(self, parts, f, ustar, dt):
        src = super().__call__(parts, f, ustar, dt)
        if self.alpha > 0:
            rho0, rho = self.rho0, f.rho
            near = near_surface(f.nb, f.surface)
            drho = np.where(near, np.minimum(rho0 - rho, 0.0), rho0 - rho)
            drho = np.where(f.fluid, drho, 0.0)
            src += self.alpha * min(1.0, dt / self.alpha_dt) * drho / (rho0 * dt * dt)
        return src


SOURCES = {"density": DensitySource, "divergence": DivergenceSource, "mixed": MixedSource}


class Projection:
    """The pressure of one step: roles of the PPE rows, the source, the solve, and the
    boundary particles' copies."""

    def __init__(self, case, solver, gradient, free_surface):
        self.source = SOURCES[case.pressure.source](case)
        self.solver, self.gradient, self.free_surface = solver, gradient, free_surface
        self.m, self.h, self.rho0 = self.source.m, case.h, case.fluid.rho0
        self.gx = case.gvec[0]

    def roles(self, parts, f, bed, split):
        """UNKNOWN: solved, not free surface; DIRICHLET: wet free surface and the open
        boundaries' particles; EXCLUDED: the rest (dummies, dry walls, air); the bed marks
        its ghosts. Returns (roles, Dirichlet values of P', ghost offsets)."""
        kind = f.kind
        role = np.full(parts.n, EXCLUDED, np.int8)
        role[f.solved & ~f.surface] = UNKNOWN
        open_bc = (kind == OUTFLOW) | (kind == INLET)
        role[(f.solved & f.surface & ~f.dry) | open_bc] = DIRICHLET
        pval = np.where(open_bc, parts.p, self.free_surface.pressure(f.normal))
        off = bed.ppe_roles(parts, role, self.rho0, self.gx, split.gy_solved())
        return role, pval, off

    def __call__(self, parts, f, ustar, dt, step, bed, inflow, split):
        """Solve for P' (P with split = 0), set P = P_h + P' on every particle; returns
        P' for the corrector."""
        ph = split.pressure(parts)
        inflow.prescribe_pressure(parts, ph)
        role, pval, off = self.roles(parts, f, bed, split)
        src = self.source(parts, f, ustar, dt)
        A, b = assemble(f.nb, self.m, self.gradient.ppe_density(f.rho), self.h, role,
                        pval - ph, src, parts.partner, off)
        # warm start: the last P' where it is unknown, the known values (b) elsewhere; a
        # dummy's last P carries its hydrostatic increment, and left in, it made the
        # start worse than zero
        p = self.solver.solve(A, b, x0=np.where(role == UNKNOWN, parts.p - ph, b), step=step)
        # dummies: P' of their wall partner (P_h carries the hydrostatic increment)
        p = op.boundary_pressure(p, f.kind, parts.partner, parts.pos, self.rho0, self.gx,
                                 split.gy_solved())
        parts.p = p + ph
        parts.p[f.dry] = 0.0  # air
        return p
