"""Stage 3 of the step: the PPE eq. (12), lap(P)/rho = source, with the Laplacian
eq. (18) and the source of the case; the pressure it gives at every particle."""

import numpy as np

from .. import operators as op
from ..particles import INLET, OUTFLOW
from .assembly import DIRICHLET, EXCLUDED, UNKNOWN, assemble, untied
from .solver import PPEError
from .source import SOURCES


class Projection:
    """The pressure of one step: roles of the PPE rows, the source, the solve, and the
    boundary particles' copies."""

    def __init__(self, case, solver, gradient, free_surface, bed, inflow, split):
        self.source = SOURCES[case.pressure.source](case)
        self.solver, self.gradient, self.free_surface = solver, gradient, free_surface
        self.bed, self.inflow, self.split = bed, inflow, split
        self.m, self.h, self.rho0 = case.m, case.h, case.fluid.rho0
        self.gx = case.gvec[0]

    def roles(self, parts, f):
        """UNKNOWN: solved, not free surface; DIRICHLET: wet free surface and the open
        boundaries' particles; EXCLUDED: the rest (dummies, dry walls, air); the bed marks
        its ghosts. Returns (roles, Dirichlet values of P', ghost offsets)."""
        kind = f.kind
        role = np.full(parts.n, EXCLUDED, np.int8)
        role[f.solved & ~f.surface] = UNKNOWN
        open_bc = (kind == OUTFLOW) | (kind == INLET)
        role[(f.solved & f.surface & ~f.dry) | open_bc] = DIRICHLET
        pval = np.where(open_bc, parts.p, self.free_surface.pressure(f.normal))
        off = self.bed.ppe_roles(parts, role, self.rho0, self.gx, self.split.gy_solved())
        return role, pval, off

    def __call__(self, parts, f, ustar, dt, step):
        """Solve for P' (P with split = 0), set P = P_h + P' on every particle; returns
        P' for the corrector."""
        split = self.split
        ph = split.pressure(parts)
        self.inflow.prescribe_pressure(parts, ph)
        role, pval, off = self.roles(parts, f)
        src = self.source(parts, f, ustar, dt)
        rho = self.gradient.ppe_density(f.rho)
        A, b = assemble(f.nb, self.m, rho, self.h, role, pval - ph, src, parts.partner, off)
        # warm start: the last P' where it is unknown, the known values (b) elsewhere; a
        # dummy's last P carries its hydrostatic increment, and left in, it made the
        # start worse than zero
        try:
            p = self.solver.solve(A, b, x0=np.where(role == UNKNOWN, parts.p - ph, b),
                                  step=step)
        except (PPEError, np.linalg.LinAlgError, ZeroDivisionError):
            lone = untied(A, role)
            if not lone.size:
                raise
            # a drop in a corner, all of its support walls: no free surface is found, and
            # its pressure has no reference; it is air-bounded, so P = 0 there
            role[lone], pval[lone] = DIRICHLET, 0.0
            A, b = assemble(f.nb, self.m, rho, self.h, role, pval - ph, src, parts.partner, off)
            self.solver.invalidate()
            p = self.solver.solve(A, b, step=step)
        # dummies: P' of their wall partner (P_h carries the hydrostatic increment)
        p = op.boundary_pressure(p, f.kind, parts.partner, parts.pos, self.rho0, self.gx,
                                 split.gy_solved())
        parts.p = p + ph
        parts.p[f.dry] = 0.0  # air
        return p
