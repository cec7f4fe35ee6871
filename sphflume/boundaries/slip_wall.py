"""The fixed wall that slips (bed.treatment = 'dummy', bed.wall_velocity = 'slip'): the
wall and dummy rows of Koshizuka et al. (1998), which take any bed polyline (vertical
faces and corners included), presenting to the momentum equation what a mirror ghost
presents, so that the bed's shear stress is the log-law wall function's alone."""

import numpy as np

from .. import operators as op
from ..particles import DUMMY, FLUID, WALL
from .bed import FixedWallBed
from .mirror import reflect_across_polyline
from .wall_function import WALL_FUNCTIONS


class SlipWallBed(FixedWallBed):
    """The wall rows present R <u> and R <G> R, <.> the Shepard average over the fluid
    beside each wall particle (operators.shepard_fluid_average), R = I - 2 n n^T the
    reflection across the nearest bed segment; the dummies present their wall
    particle's. A mirror ghost presents R u and R G R of its source, so across the wall
    the tangential velocity is even and the shear stress odd: neither the viscous term
    (eq. 19) nor the eddy stress (eq. 17) carries momentum into the bed. The bed's shear
    stress is bed.wall_function's ('log-law': tau_w = rho u*^2, as on the mirror bed;
    'none': a frictionless wall). The wall particles stay in place and the PPE keeps
    their rows: the bed is impermeable as a fixed wall is."""

    def __init__(self, case, geometry):
        self.boundary = np.ascontiguousarray(geometry.boundary, float)
        self.reach = 2.0 * case.h
        self.wall_function = WALL_FUNCTIONS[case.bed.wall_function](case)
        self.walls = None  # the WALL particles, their normals and their dummies' walls

    def _rows(self, parts):
        """(walls, their unit normals into the fluid, dummies, each dummy's wall), found
        once: the wall rows do not move."""
        if self.walls is None:
            kind = parts.kind[:parts.n_boundary]
            walls = np.flatnonzero(kind == WALL)
            _, _, nrm = reflect_across_polyline(parts.pos, walls, self.boundary, self.reach)
            dummies = np.flatnonzero(kind == DUMMY)
            self.walls = walls, nrm, dummies, parts.partner[dummies]
        return self.walls

    def present_velocity(self, vb, parts, nb):
        """R <u> at the wall rows, their wall's at the dummies (vb changed in place)."""
        walls, n, dummies, partner = self._rows(parts)
        avg, found = op.shepard_fluid_average(nb.indptr, nb.j, nb.wij, parts.kind, vb,
                                              parts.n_boundary)
        u = avg[walls]
        slip = u - 2.0 * (u * n).sum(1)[:, None] * n
        vb[walls] = np.where(found[walls, None], slip, vb[walls])
        vb[dummies] = vb[partner]

    def reflect_gradient(self, G, parts, nb):
        """R <G> R at the wall rows (u(x) = R <u>(R x) across the wall), their wall's at
        the dummies: the strain the eddy stress sees is the mirror ghosts'."""
        walls, n, dummies, partner = self._rows(parts)
        avg, found = op.shepard_fluid_average(nb.indptr, nb.j, nb.wij, parts.kind, G,
                                              parts.n_boundary)
        R = np.eye(2)[None] - 2.0 * n[:, :, None] * n[:, None, :]
        g = (R @ avg[walls].reshape(-1, 2, 2) @ R).reshape(-1, 4)
        G[walls] = np.where(found[walls, None], g, G[walls])
        G[dummies] = G[partner]

    def shear_acceleration(self, parts, nb, vol, nu):
        return self.wall_function(self, parts, nb, vol, nu)

    def wall_layer(self, parts, vol):
        """The wall function's layer: the fluid particles within 2h of the bed line, their
        normals from the nearest segment, their distances to it, and the wall and dummy
        rows' volumes (boundaries.wall_function)."""
        fluid = np.flatnonzero(parts.kind == FLUID)
        keep, image, nrm = reflect_across_polyline(parts.pos, fluid, self.boundary, self.reach)
        src = fluid[keep]
        y = 0.5 * np.hypot(*(parts.pos[src] - image[keep]).T)
        solid = (parts.kind == WALL) | (parts.kind == DUMMY)
        return src, nrm[keep], y, np.where(solid, vol, 0.0)
