"""The mirror-particle bed (Cummins & Rudman 1999; the paper's Appendix I) on a
polyline bed."""

import numpy as np
from numba import njit, prange

from .. import operators as op
from ..particles import DUMMY, FLUID, INFLOW_DUMMY, INFLOW_WALL, INLET, MIRROR, OUTFLOW
from ..pressure.assembly import EXCLUDED, MIRRORED
from .bed import Bed
from .wall_function import WALL_FUNCTIONS


@njit(cache=True, parallel=True)
def reflect_across_polyline(pos, cand, poly, reach):
    """For each particle cand[i]: the nearest segment of the polyline (fluid on its
    left), the signed distance s to that segment's line and the reflection
    r - 2 s n across it. Returns (keep: 0 <= s < reach, mirrored positions, unit
    normals n pointing into the fluid)."""
    n = cand.shape[0]
    keep = np.zeros(n, np.bool_)
    out = np.empty((n, 2))
    nrm = np.empty((n, 2))
    nseg = poly.shape[0] - 1
    for i in prange(n):
        x = pos[cand[i], 0]
        y = pos[cand[i], 1]
        best = np.inf
        bs = 0
        for s in range(nseg):
            ax, ay = poly[s, 0], poly[s, 1]
            tx, ty = poly[s + 1, 0] - ax, poly[s + 1, 1] - ay
            ln = np.sqrt(tx * tx + ty * ty)
            tx /= ln
            ty /= ln
            t = min(max((x - ax) * tx + (y - ay) * ty, 0.0), ln)
            dx = x - ax - t * tx
            dy = y - ay - t * ty
            d2 = dx * dx + dy * dy
            if d2 < best:
                best = d2
                bs = s
        ax, ay = poly[bs, 0], poly[bs, 1]
        tx, ty = poly[bs + 1, 0] - ax, poly[bs + 1, 1] - ay
        ln = np.sqrt(tx * tx + ty * ty)
        nx, ny = -ty / ln, tx / ln
        sd = (x - ax) * nx + (y - ay) * ny
        nrm[i, 0] = nx
        nrm[i, 1] = ny
        out[i, 0] = x - 2.0 * sd * nx
        out[i, 1] = y - 2.0 * sd * ny
        keep[i] = sd >= 0.0 and sd < reach
    return keep, out, nrm


class MirrorBed(Bed):
    """Mirror-particle bed (Cummins & Rudman 1999; the paper's Appendix I).

    Every step the fluid, outflow and inflow particles within 2h of the bed are
    reflected across the nearest bed segment. The ghosts (kind MIRROR, partner =
    the particle reflected) take part in the density, every operator and the PPE:
    velocity reflected (free slip: tangential kept, normal reversed); density copied;
    pressure copied with the hydrostatic increment rho0 g . (r_m - r) (so that
    dP/dn = rho0 g . n, dP'/dn = 0 for the dynamic part). Reflection is an isometry,
    so a pair (a, mirror of b) couples as (b, mirror of a) and the PPE matrix stays
    symmetric. With bed.wall_function = 'log-law' the bed also exerts the shear stress
    of the law of the wall, smooth or of roughness bed.roughness (boundaries.wall_function)."""

    SOURCES = (FLUID, OUTFLOW, INLET, INFLOW_WALL, INFLOW_DUMMY)

    def __init__(self, case, geometry):
        self.poly = np.ascontiguousarray(geometry.poly, float)
        self.reach = 2.0 * case.h
        self.wall_function = WALL_FUNCTIONS[case.bed.wall_function](case)
        self.idx = np.zeros(0, np.int64)
        self.src = np.zeros(0, np.int64)
        self.normal = np.zeros((0, 2))
        self.reflections = 0  # particles put back across the bed (keep_out)

    def rows(self, near_solid, side_walls):
        """No bed particles (ghosts of the fluid stand there); a tank keeps its end walls,
        corners included."""
        return near_solid & side_walls

    def update_ghosts(self, parts):
        """Remake the ghosts from the particles' current positions and velocities."""
        cand = np.flatnonzero(np.isin(parts.kind, self.SOURCES))
        keep, mpos, nrm = reflect_across_polyline(parts.pos, cand, self.poly, self.reach)
        self.src = cand[keep]
        self.normal = nrm[keep]
        self.idx = parts.set_mirrors(mpos[keep], np.zeros((self.src.size, 2)), self.src)
        self.reflect_velocity(parts.vel)

    def keep_out(self, parts):
        """The bed is impermeable: a fluid particle that the step carried across the bed
        line changes place with its mirror image (position and velocity reflected, as
        its ghost would have come out; Cummins & Rudman's mirror bed has no repulsion of
        its own)."""
        k = parts.kind
        cand = np.flatnonzero((k == FLUID) | (k == OUTFLOW))
        _, mpos, nrm = reflect_across_polyline(parts.pos, cand, self.poly, self.reach)
        # signed distance s < 0 below the line: r_mirror - r = -2 s n
        crossed = ((mpos - parts.pos[cand]) * nrm).sum(1) > 0.0
        if not crossed.any():
            return
        i, n = cand[crossed], nrm[crossed]
        parts.pos[i] = mpos[crossed]
        u = parts.vel[i]
        un = (u * n).sum(1)
        parts.vel[i] = u - 2.0 * np.minimum(un, 0.0)[:, None] * n
        self.reflections += int(i.size)

    def copy_density(self, rho):
        rho[self.idx] = rho[self.src]  # a ghost's own kernel is cut by the bed

    def reflect_velocity(self, vel):
        """Ghost velocities from their sources: R u (free slip), R = I - 2 n n^T."""
        u = vel[self.src]
        un = (u * self.normal).sum(1)
        vel[self.idx] = u - 2.0 * un[:, None] * self.normal

    def reflect_gradient(self, G, parts, nb):
        """Velocity gradients (du/dx, du/dy, dv/dx, dv/dy) of the ghosts from their
        sources': u_m(x) = R u(R x) gives R G R."""
        n = self.normal
        R = np.eye(2)[None] - 2.0 * n[:, :, None] * n[:, None, :]
        g = G[self.src].reshape(-1, 2, 2)
        G[self.idx] = (R @ g @ R).reshape(-1, 4)

    def shear_acceleration(self, parts, nb, vol, nu):
        return self.wall_function(self, parts, nb, vol, nu)

    def wall_layer(self, parts, vol):
        """The wall function's layer: the fluid particles with a ghost, their bed normals,
        their distances to the bed line (half the way to the ghost) and the ghosts'
        volumes (boundaries.wall_function)."""
        fl = parts.kind[self.src] == FLUID
        src, ghost = self.src[fl], self.idx[fl]
        y = 0.5 * np.hypot(*(parts.pos[src] - parts.pos[ghost]).T)
        return src, self.normal[fl], y, np.where(parts.kind == MIRROR, vol, 0.0)

    def ppe_roles(self, parts, role, rho0, gx, gy):
        """Ghost rows are MIRRORED (folded onto their source), ghosts of dummies stay out
        of the operator as the dummies do; returns each ghost's pressure offset from its
        source, the copy rule of operators.boundary_pressure applied to P = 0."""
        dum = np.isin(parts.kind[self.src], (DUMMY, INFLOW_DUMMY))
        role[self.idx] = np.where(dum, EXCLUDED, MIRRORED)
        return op.boundary_pressure(np.zeros(parts.n), parts.kind, parts.partner, parts.pos,
                                    rho0, gx, gy)

    def state(self):
        return dict(reflections=self.reflections)

    def set_state(self, s):
        self.reflections = int(s["reflections"])

    def summary(self):
        return dict(mirror_bed_reflections=self.reflections)
