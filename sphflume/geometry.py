"""The flume's frame (the frozen Geometry) and its initial particles: the solid
boundary's WALL + two DUMMY layers (the bed chooses which it keeps: a mirror bed
keeps only a tank's end walls), the inflow's own columns, and the fluid lattice.

The solid boundary is a polyline with the fluid on its left. Boundary particles
are the lattice points (x, y) = ((i + 1/2) dx, (j + 1/2) dx) on the solid side
within 3 dx of it; layer k = floor(distance / dx) is WALL for k = 0 and DUMMY for
k = 1, 2. So the boundary line is the face of the wall particles' volumes and the
fluid volume fills exactly the region above it (a flat bed y = 0 has its WALL row
at y = -dx/2).
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from . import boundaries
from .flume import FLUMES
from .particles import DUMMY, FLUID, INLET, OUTFLOW, WALL, Particles
from .standing_wave import StandingWave


@dataclass(frozen=True)
class Geometry:
    """The facts of a flume that the step and the analysis read: the lattice depth
    (n_rows dx), the bed polyline (extended flat far beyond both ends), the outflow line
    x_out (None for a tank), the computational box, its solid boundary (the bed, closed
    by a tank's walls) and the initial free surface level."""

    depth: float
    n_rows: int
    poly: np.ndarray
    x_out: float | None
    boundary: np.ndarray
    x_min: float
    x_max: float
    y_min: float
    surface: float

    def bed_height(self, x):
        """Bed level at x (m)."""
        return bed_height(self.poly, x)

    def level_up_to(self, x1):
        """True if the bed is flat at the inflow's level from the inflow to x1: there
        the uniform channel's references hold (the flow has met no change of bed)."""
        poly = self.poly
        xs = np.concatenate([poly[(poly[:, 0] >= 0.0) & (poly[:, 0] <= x1), 0], [0.0, x1]])
        return bool(np.all(np.abs(self.bed_height(xs) - self.bed_height(0.0)) < 1e-9))


def bed_polyline(case):
    """Bed polyline over the whole computational domain (flat y = 0 by default)."""
    pts = case.flume.bed
    if not pts:
        return np.array([[-1e3, 0.0], [1e3, 0.0]])
    pts = np.asarray(pts, float)
    # extend flat beyond the given points
    return np.vstack([[pts[0, 0] - 1e3, pts[0, 1]], pts, [pts[-1, 0] + 1e3, pts[-1, 1]]])


def bed_height(poly, x):
    return np.interp(x, poly[:, 0], poly[:, 1])


def distance_to_polyline(pts, poly):
    """Unsigned distance of each point to a polyline (vectorised over segments)."""
    best = np.full(pts.shape[0], np.inf)
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        t = np.clip(((pts - a) @ ab) / (ab @ ab), 0.0, 1.0)
        d = np.hypot(*(pts - (a + t[:, None] * ab)).T)
        np.minimum(best, d, out=best)
    return best


def _lattice(x0, x1, y0, y1, dx):
    xs = (np.floor(x0 / dx) + 0.5 + np.arange(int(np.ceil((x1 - x0) / dx)) + 2)) * dx
    ys = (np.floor(y0 / dx) + 0.5 + np.arange(int(np.ceil((y1 - y0) / dx)) + 2)) * dx
    xs = xs[(xs >= x0) & (xs <= x1)]
    ys = ys[(ys >= y0) & (ys <= y1)]
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel()])


def frame(case, flume):
    """The Geometry of a case in its flume (flume.Channel or flume.Tank)."""
    dx = case.numerics.dx
    poly = bed_polyline(case)
    n_rows = int(round(case.flow.depth / dx))
    depth = n_rows * dx  # the lattice depth
    x_lo, x_hi, boundary = flume.box(poly)
    ymin = min(poly[:, 1].min(), bed_height(poly, x_lo), bed_height(poly, x_hi)) - 3 * dx
    return Geometry(depth=depth, n_rows=n_rows, poly=poly, x_out=flume.x_out(),
                    boundary=boundary, x_min=x_lo, x_max=x_hi, y_min=ymin,
                    surface=bed_height(poly, 0.0) + depth)


def _walls(cand, dist, keep, dx):
    """WALL (layer 0) and DUMMY (layers 1, 2) particles at the lattice points `keep`,
    each dummy partnered with its nearest wall particle."""
    bpos = cand[keep]
    layer = np.minimum(np.floor(dist[keep] / dx), 2).astype(int)
    bkind = np.where(layer == 0, WALL, DUMMY).astype(np.int8)
    walls = np.flatnonzero(bkind == WALL)
    bpartner = np.full(bpos.shape[0], -1)
    if walls.size:
        _, near = cKDTree(bpos[walls]).query(bpos)
        bpartner = np.where(bkind == DUMMY, walls[near], -1)
    return bpos, bkind, bpartner


def _fill(case, flume, geo, parts, fl):
    """The fluid (OUTFLOW past x_out) at rest, as a plug at U_feed or in the developed
    profile, and the hydrostatic pressure below the surface (the first PPE's warm start).
    Where the bed is not at the inflow's level (a trench, a step) the water column is
    D = surface - bed deep and the profile is stretched over it and scaled by d/D: the
    discharge is the inflow's everywhere, so the flume does not start with a surge."""
    u0, depth, poly = flume.start_velocity(), geo.depth, geo.poly
    fk = flume.water_kinds(fl)
    bed0 = bed_height(poly, 0.0)
    for k in (FLUID, OUTFLOW):
        sel = fl[fk == k]
        if sel.size:
            bed = bed_height(poly, sel[:, 0])
            column = np.where(bed == bed0, depth, bed0 + depth - bed)
            v = np.zeros_like(sel)
            v[:, 0] = u0 * depth / column
            if case.flow.start == "developed":
                v[:, 0] *= case.developed_shape((sel[:, 1] - bed) / column)
            if case.flow.wave_amplitude > 0:
                v = StandingWave(case).start_velocity(sel, bed0)
            parts.append(sel, v, k, rho0=case.fluid.rho0)
    g = np.hypot(*case.gvec)
    wet = np.isin(parts.kind, (FLUID, OUTFLOW, WALL, INLET)) & ~flume.dry_at_start(parts.pos)
    parts.p[:] = np.where(wet, np.maximum(case.fluid.rho0 * g * (geo.surface - parts.pos[:, 1]),
                                          0.0), 0.0)


def lay(case, flume, geo, bed, inflow):
    """The initial Particles: the solid boundary's rows the bed keeps, the inflow's own
    columns (moving at the start velocity), then the fluid lattice below the surface."""
    dx, h, poly = case.numerics.dx, case.h, geo.poly
    cand = _lattice(geo.x_min, geo.x_max, geo.y_min, bed_height(poly, 0.0) + case.flume.height, dx)
    side = flume.side_walls(cand)
    solid = (cand[:, 1] < bed_height(poly, cand[:, 0])) | side
    dist = distance_to_polyline(cand, geo.boundary)
    pos, kind, partner = _walls(cand, dist, bed.rows(solid & (dist < 3 * dx), side), dx)
    ipos, ikind, ipartner = inflow.lay(pos.shape[0])
    n0 = pos.shape[0]
    pos, kind = np.vstack([pos, ipos]), np.concatenate([kind, ikind])
    partner = np.concatenate([partner, ipartner]).astype(np.int64)
    # fluid: lattice points at least 0.45 dx inside the fluid region, below the surface
    fl = cand[~solid & (dist > 0.45 * dx) & (cand[:, 1] < geo.surface + 1e-9)]
    fl = fl[flume.water(fl)]
    if case.flow.jitter > 0:
        rng = np.random.default_rng(12345)
        fl = fl + rng.uniform(-1, 1, fl.shape) * case.flow.jitter * dx
    n = pos.shape[0]
    vel = np.zeros((n, 2))
    vel[n0:, 0] = flume.start_velocity()
    x_lo, x_hi = geo.x_min, geo.x_max
    parts = Particles(pos=pos, vel=vel, p=np.zeros(n), rho=np.full(n, case.fluid.rho0),
                      kind=kind, pid=np.arange(n), partner=partner, n_boundary=n, next_id=n,
                      park=(x_lo, geo.y_min - 3 * h, 3 * h, max(int((x_hi - x_lo) / (3 * h)), 1)))
    _fill(case, flume, geo, parts, fl)
    return parts


def build(case):
    """The flume of a case, put together: (Particles, Geometry, flume kind, bed, inflow,
    outflow), every choice made once from its registry."""
    flume = FLUMES[case.flume.type](case)
    geo = frame(case, flume)
    bed = boundaries.make_bed(case, geo)
    inflow, outflow = flume.ends(geo)
    parts = lay(case, flume, geo, bed, inflow)
    return parts, geo, flume, bed, inflow, outflow
