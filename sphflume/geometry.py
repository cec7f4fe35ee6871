"""Initial particle sets: the bed (and tank walls) as WALL + two DUMMY layers, the
inflow piston, and the fluid lattice. A mirror bed (bed.treatment 'mirror') has no
bed particles: its ghosts are made every step (boundaries.mirror.MirrorBed).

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

from .particles import DUMMY, FLUID, INFLOW_DUMMY, INFLOW_WALL, INLET, OUTFLOW, WALL, Particles


@dataclass(frozen=True)
class PistonLayout:
    """Where the inflow's three columns sit in the particle arrays: slots
    [start, stop), the front column's indices (bed to top) and its rows below the
    inflow depth (those that melt)."""

    start: int
    stop: int
    front: np.ndarray
    fluid_rows: np.ndarray


@dataclass(frozen=True)
class Geometry:
    """The facts of a flume that the step and the analysis read: the lattice depth
    (n_rows dx), the bed polyline (extended flat far beyond both ends), the outflow line
    x_out (None for a tank), the inflow columns (None for a tank), the computational box
    and the initial free surface level."""

    depth: float
    n_rows: int
    poly: np.ndarray
    x_out: float | None
    piston: PistonLayout | None
    x_min: float
    x_max: float
    y_min: float
    surface: float

    def bed_height(self, x):
        """Bed level at x (m)."""
        return bed_height(self.poly, x)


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


def _domain(case, poly):
    """(x_lo, x_hi, solid boundary polyline) of the computational box: a tank's walls
    close the bed at x = 0 and L; a channel's box holds the inflow columns upstream and
    the outflow buffer downstream."""
    dx, h, L, H = case.numerics.dx, case.h, case.flume.length, case.flume.height
    if case.flume.type == "tank":
        yb0, yb1 = bed_height(poly, 0.0), bed_height(poly, L)
        inner = poly[(poly[:, 0] > 0) & (poly[:, 0] < L)]
        wall = np.vstack([[0.0, yb0 + H], [0.0, yb0], inner, [L, yb1], [L, yb1 + H]])
        return -3 * dx, L + 3 * dx, wall
    return -2.8 * dx - 2 * h - dx, L + case.outflow.buffer + 2 * h + dx, poly


def _walls(case, cand, solid, dist):
    """WALL (layer 0) and DUMMY (layers 1, 2) particles within 3 dx of the solid
    boundary, each dummy partnered with its nearest wall particle. A mirror bed has no
    particles of its own (ghosts of the fluid stand there); a tank keeps its side walls,
    corners included."""
    dx, L = case.numerics.dx, case.flume.length
    bnd = solid & (dist < 3 * dx)
    if case.bed.treatment == "mirror":
        bnd &= ((cand[:, 0] < 0) | (cand[:, 0] > L)) if case.flume.type == "tank" else False
    bpos = cand[bnd]
    layer = np.minimum(np.floor(dist[bnd] / dx), 2).astype(int)
    bkind = np.where(layer == 0, WALL, DUMMY).astype(np.int8)
    walls = np.flatnonzero(bkind == WALL)
    bpartner = np.full(bpos.shape[0], -1)
    if walls.size:
        _, near = cKDTree(bpos[walls]).query(bpos)
        bpartner = np.where(bkind == DUMMY, walls[near], -1)
    return bpos, bkind, bpartner


def _inflow_columns(case, poly, n_rows, first):
    """The piston: a wall column at x = -dx/2 (it melts past x_in + offset dx) and two
    dummy columns, extra_rows above the water; or, treatment 'buffer', three columns of
    inlet particles as deep as the water. Returns (positions, kinds, partners, layout)."""
    dx = case.numerics.dx
    buffer = case.inflow.treatment == "buffer"
    rows = bed_height(poly, 0.0) + (np.arange(n_rows + (0 if buffer else case.inflow.extra_rows))
                                    + 0.5) * dx
    cols = [-0.5 * dx, -1.5 * dx, -2.5 * dx]
    ppos = np.array([[x, y] for x in cols for y in rows])
    front = first + np.arange(rows.size)
    if buffer:
        pkind = np.full(ppos.shape[0], INLET, np.int8)
        ppartner = np.full(ppos.shape[0], -1)
    else:
        pkind = np.array([INFLOW_WALL if i == 0 else INFLOW_DUMMY for i in range(3)
                          for _ in rows], np.int8)
        ppartner = np.concatenate([np.full(rows.size, -1), front, front])
    layout = PistonLayout(start=first, stop=first + ppos.shape[0], front=front,
                          fluid_rows=np.arange(n_rows))
    return ppos, pkind, ppartner, layout


def _fill(case, parts, fl, poly, depth, piston):
    """The fluid (OUTFLOW past x_out) at rest, as a plug at U_feed or in the developed
    profile, and the hydrostatic pressure below the surface (the first PPE's warm start).
    Where the bed is not at the inflow's level (a trench, a step) the water column is
    D = surface - bed deep and the profile is stretched over it and scaled by d/D: the
    discharge is the inflow's everywhere, so the flume does not start with a surge."""
    tank, L = case.flume.type == "tank", case.flume.length
    u0 = case.flow.feed_velocity if (not tank and case.flow.start != "rest") else 0.0
    fk = np.where(fl[:, 0] > L, OUTFLOW, FLUID) if not tank else np.full(fl.shape[0], FLUID)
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
            parts.append(sel, v, k, rho0=case.fluid.rho0)
    if piston is not None:
        parts.vel[piston.start:piston.stop, 0] = u0
    g = np.hypot(*case.gvec)
    surf = bed_height(poly, 0.0) + depth
    wet = np.isin(parts.kind, (FLUID, OUTFLOW, WALL, INLET))
    parts.p[:] = np.where(wet, np.maximum(case.fluid.rho0 * g * (surf - parts.pos[:, 1]), 0.0), 0.0)
    return surf


def build(case):
    """The initial Particles of a case, and its Geometry."""
    dx, h, L = case.numerics.dx, case.h, case.flume.length
    tank = case.flume.type == "tank"
    poly = bed_polyline(case)
    n_rows = int(round(case.flow.depth / dx))
    depth = n_rows * dx  # the lattice depth
    x_lo, x_hi, boundary = _domain(case, poly)
    ymin = min(poly[:, 1].min(), bed_height(poly, x_lo), bed_height(poly, x_hi)) - 3 * dx
    cand = _lattice(x_lo, x_hi, ymin, bed_height(poly, 0.0) + case.flume.height, dx)
    solid = cand[:, 1] < bed_height(poly, cand[:, 0])
    if tank:
        solid |= (cand[:, 0] < 0) | (cand[:, 0] > L)
    dist = distance_to_polyline(cand, boundary)
    pos, kind, partner = _walls(case, cand, solid, dist)
    # fluid: lattice points at least 0.45 dx inside the fluid region, below the surface
    fl = cand[~solid & (dist > 0.45 * dx) & (cand[:, 1] < depth + 1e-9 + bed_height(poly, 0.0))]
    if not tank:
        fl = fl[(fl[:, 0] > 0) & (fl[:, 0] < L + case.outflow.buffer)]
    if case.flow.jitter > 0:
        rng = np.random.default_rng(12345)
        fl = fl + rng.uniform(-1, 1, fl.shape) * case.flow.jitter * dx
    piston = None
    if not tank:
        ppos, pkind, ppartner, piston = _inflow_columns(case, poly, n_rows, pos.shape[0])
        pos, kind = np.vstack([pos, ppos]), np.concatenate([kind, pkind])
        partner = np.concatenate([partner, ppartner])
    n = pos.shape[0]
    parts = Particles(pos=pos, vel=np.zeros((n, 2)), p=np.zeros(n),
                      rho=np.full(n, case.fluid.rho0), kind=kind, pid=np.arange(n),
                      partner=partner.astype(np.int64), n_boundary=n, next_id=n,
                      park=(x_lo, ymin - 3 * h, 3 * h, max(int((x_hi - x_lo) / (3 * h)), 1)))
    surf = _fill(case, parts, fl, poly, depth, piston)
    geo = Geometry(depth=depth, n_rows=n_rows, poly=poly, x_out=None if tank else float(L),
                   piston=piston, x_min=x_lo, x_max=x_hi, y_min=ymin, surface=surf)
    return parts, geo
