"""Inflow piston (particle melting, the paper's Fig. 1), the open outflow, and the
mirror bed (the paper's Appendix I)."""

import numpy as np
from numba import njit, prange

from . import operators as op
from .case import KAPPA, LOG_B
from .particles import FLUID, INFLOW_DUMMY, INFLOW_WALL, INLET, MIRROR, OUTFLOW


def row_means(y, yb, dx, values):
    """Means of each array in `values` over rows of height dx above the bed level yb
    (row 0 is the first fluid row); an empty row takes the value of the row below
    (the first non-empty one for the lowest). Returns (mask of the rows that hold
    samples, list of per-row means)."""
    bins = np.floor((y - yb) / dx).astype(int)
    nbin = max(int(bins.max()), 0) + 1
    bins = np.clip(bins, 0, nbin - 1)
    cnt = np.bincount(bins, minlength=nbin).astype(float)
    ok = cnt > 0
    idx = np.where(ok, np.arange(nbin), 0)
    if not ok[0]:
        idx[0] = int(np.argmax(ok))
    np.maximum.accumulate(idx, out=idx)
    out = []
    for v in values:
        mean = np.bincount(bins, v, nbin)
        mean[ok] /= cnt[ok]
        out.append(mean[idx])
    return ok, out


def row_of(y, yb, dx, nbin):
    return np.clip(np.floor((y - yb) / dx).astype(int), 0, nbin - 1)


class Piston:
    """The melting inflow piston.

    One INFLOW_WALL column and two INFLOW_DUMMY columns move at U_feed(t). When the
    wall column has passed x_in + offset dx, its particles below the inflow depth
    become FLUID, the first dummy column becomes the wall column and a new dummy
    column appears at the back. The same geometry is kept here by spawning a fluid
    column at the wall column's place and moving the three columns back by dx, so
    the piston keeps its particle indices (and its row partners) for the whole run.
    Rows above the inflow depth are not melted (FLUME-NOTES: the piston stands
    `extra_rows` dx above the water so the surface cannot climb over it).
    """

    def __init__(self, info, case):
        pc = info["piston"]
        self.sl = slice(pc["start"], pc["stop"])
        self.front = pc["front"]
        self.fluid_rows = pc["fluid_rows"]
        self.dx = case.numerics.dx
        self.x_melt = case.inflow.melt_offset * self.dx
        self.u_feed = case.flow.feed_velocity
        self.ramp = case.flow.ramp_time if case.flow.start == "rest" else 0.0
        self.rho0 = case.fluid.rho0
        self.created = 0
        self.buffer = case.inflow.treatment == "buffer"
        self.hydrostatic = case.inflow.buffer_pressure == "hydrostatic"
        n = self.front.size
        self.row_index = self.front[:, None] + n * np.arange(3)[None, :]
        eta = (np.arange(n) + 0.5) / n
        shape = (case.developed_shape(eta) if case.flow.inflow_profile == "developed"
                 else np.ones(n))
        self.row_shape = shape / shape.mean()  # the discharge stays U_feed d exactly
        self.yb = np.interp(0.0, info["poly"][:, 0], info["poly"][:, 1])

    def velocity(self, t):
        if self.ramp > 0 and t < self.ramp:
            return self.u_feed * t / self.ramp
        return self.u_feed

    def advance(self, parts, t, dt):
        """Move the piston over [t, t + dt] and melt its front column if due.

        Wall piston: the block moves as one and melts all its water rows at once.
        Buffer: each row moves at its own inflow velocity and melts on its own."""
        u = self.velocity(t + dt)
        if not self.buffer:
            parts.vel[self.sl, 0] = u
            parts.vel[self.sl, 1] = 0.0
            parts.pos[self.sl, 0] += u * dt
            if parts.pos[self.front[0], 0] > self.x_melt:
                self._melt(parts, self.front[self.fluid_rows], u)
                parts.pos[self.sl, 0] -= self.dx
            return
        ur = u * self.row_shape  # per row
        idx = self.row_index  # (rows, 3 columns)
        parts.vel[idx, 0] = ur[:, None]
        parts.vel[idx, 1] = 0.0
        parts.pos[idx, 0] += ur[:, None] * dt
        due = parts.pos[self.front, 0] > self.x_melt
        if due.any():
            self._melt(parts, self.front[due], ur[due])
            parts.pos[idx[due], 0] -= self.dx

    def _melt(self, parts, rows, u):
        new = parts.pos[rows].copy()
        vel = np.zeros_like(new)
        vel[:, 0] = u
        parts.append(new, vel, FLUID, p=parts.p[rows].copy(), rho0=self.rho0)
        self.created += rows.size

    def prescribe_pressure(self, parts, p_hydro, h):
        """Inlet buffer pressure: P_h plus, row by row, the mean P' = P - P_h of the
        fluid within 2h downstream of the inlet (zero normal gradient of P'), or P_h alone
        (inflow.buffer_pressure = 'hydrostatic'). The zero-gradient copy lags the fluid by
        a step; at d = 0.4 m, dx = 0.005, dt = 2e-3 that feedback grows (README)."""
        if self.hydrostatic:
            parts.p[self.sl] = p_hydro[self.sl]
            return
        x, y = parts.pos[:, 0], parts.pos[:, 1]
        up = (parts.kind == FLUID) & (x < self.x_melt + 2 * h)
        if not up.any():
            return
        _, (pp,) = row_means(y[up], self.yb, self.dx, (parts.p[up] - p_hydro[up],))
        sl = self.sl
        parts.p[sl] = p_hydro[sl] + pp[row_of(y[sl], self.yb, self.dx, pp.size)]

    def discharge(self, t):
        """Volume discharge per unit width fed by the piston (m^2/s)."""
        return self.velocity(t) * self.fluid_rows.size * self.dx


class Outflow:
    """Open outflow: FLUID past x_out becomes OUTFLOW, with prescribed (Dirichlet)
    pressure and velocity, and is deleted past x_out + buffer.

    velocity 'frozen': the paper, velocity and pressure frozen at crossing.
    velocity 'extrapolated': every step, row-wise zero-gradient values from the
    fluid within 2h upstream of x_out; the velocity is scaled so that the outflow
    discharge equals the inflow's (FLUME-NOTES: plain extrapolation fed the bed's
    deceleration back and the flume filled up); no row runs backwards (u >= 0) and the
    bed row's v is never negative.
    velocity 'radiating': the same, with the discharge q_in + sqrt(g d) (eta - d).
    """

    def __init__(self, info, case):
        self.x_out = info["x_out"]
        self.depth = case.flow.depth
        # long-wave speed for the radiation condition (gravity normal to the bed)
        self.c_wave = float(np.sqrt(abs(case.gvec[1]) * case.flow.depth))
        self.window = max(0.1, 4 * case.h)
        # the depth is low-passed over the wave's transit time through the window: the
        # raw per-step value jumps by up to 1 mm when a column enters or leaves it
        # (measured: 2% rms, 8.5% max of q a step at dx = 0.01)
        self.tau = self.window / self.c_wave
        self.eta = None
        self.x_del = self.x_out + case.outflow.buffer
        self.mode = case.outflow.velocity
        self.dx = case.numerics.dx
        self.h = case.h
        self.poly = info["poly"]
        self.deleted = 0

    def update(self, parts, q_in, dt=None):
        """Reclassify, prescribe and delete; returns the number deleted. dt (s) drives
        the low-pass of the radiating condition's depth (None: no filtering)."""
        x = parts.pos[:, 0]
        cross = (parts.kind == FLUID) & (x > self.x_out)
        parts.kind[cross] = OUTFLOW
        if self.mode != "frozen":
            self._extrapolate(parts, q_in, dt)
        gone = (parts.kind == OUTFLOW) & (x > self.x_del)
        k = int(gone.sum())
        if k:
            parts.remove(gone)
            self.deleted += k
        return k

    def outlet_depth(self, parts, yb):
        """Depth just upstream of x_out: the mean over columns of width dx (within
        `window`) of the highest fluid particle, plus dx/2 (the initial top row
        sits dx/2 below the surface d)."""
        x, y = parts.pos[:, 0], parts.pos[:, 1]
        x0 = self.x_out - self.window
        sel = (parts.kind == FLUID) & (x > x0) & (x <= self.x_out)
        if not sel.any():
            return self.depth
        col = np.floor((x[sel] - x0) / self.dx).astype(int)
        top = np.full(col.max() + 1, -np.inf)
        np.maximum.at(top, col, y[sel])
        top = top[np.isfinite(top)]
        return float(top.mean()) + 0.5 * self.dx - yb

    def _extrapolate(self, parts, q_in, dt):
        x, y = parts.pos[:, 0], parts.pos[:, 1]
        yb = np.interp(self.x_out, self.poly[:, 0], self.poly[:, 1])
        up = (parts.kind == FLUID) & (x > self.x_out - 2 * self.h)
        out = parts.kind == OUTFLOW
        if not up.any() or not out.any():
            return
        ok, (u, v, p) = row_means(y[up], yb, self.dx,
                                  (parts.vel[up, 0], parts.vel[up, 1], parts.p[up]))
        # no inflow through an outflow: a zero-gradient u lets a slow near-bed row run
        # backwards, and its OUTFLOW particles then drift upstream of x_out (measured,
        # laminar-d010 at dx = 0.005: the bed rows at -0.05 to -0.12 m/s from 6 s on,
        # frozen particles at x_out - 2 dx by 16 s, the corner emptied, its bed went dry
        # and a particle was thrown through it at 16.2 s)
        u = np.maximum(u, 0.0)
        q = u[ok].sum() * self.dx
        if self.mode == "radiating":
            # Sommerfeld condition for the long wave leaving the flume: its flux
            # perturbation is c eta' (c = sqrt(g d)), so q = q_in + c (eta - d)
            eta = self.outlet_depth(parts, yb)
            if self.eta is None or dt is None:
                self.eta = eta
            else:
                self.eta += min(1.0, dt / self.tau) * (eta - self.eta)
            q_in = q_in + self.c_wave * (self.eta - self.depth)
        if q > 0 and q_in > 0:
            u *= q_in / q
        bo = row_of(y[out], yb, self.dx, u.size)
        parts.vel[out, 0] = u[bo]
        # the bed row never sinks: an OUTFLOW particle does not feel the bed, and a
        # negative row-mean v carried one through the wall line in its 2 s in the buffer
        # (x = 3.559 m at dx = 0.01); v = 0 for all rows (a rigid outflow surface) blew
        # the flow up just upstream of x_out at t = 7.2-7.5 s in three dx = 0.005 runs
        v[0] = max(v[0], 0.0)
        parts.vel[out, 1] = v[bo]
        parts.p[out] = p[bo]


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


class MirrorBed:
    """Mirror-particle bed (Cummins & Rudman 1999; the paper's Appendix I).

    Every step the fluid, outflow and inflow particles within 2h of the bed are
    reflected across the nearest bed segment. The ghosts (kind MIRROR, partner =
    the particle reflected) take part in the density, every operator and the PPE:
    velocity reflected (free slip: tangential kept, normal reversed) or, for
    'mirror-noslip', reversed; density copied; pressure copied with the hydrostatic
    increment rho0 g . (r_m - r) (so that dP/dn = rho0 g . n, dP'/dn = 0 for the
    dynamic part). Reflection is an isometry, so a pair (a, mirror of b) couples
    as (b, mirror of a) and the PPE matrix stays symmetric."""

    SOURCES = (FLUID, OUTFLOW, INLET, INFLOW_WALL, INFLOW_DUMMY)

    def __init__(self, info, case):
        self.poly = np.ascontiguousarray(info["poly"], float)
        self.reach = 2.0 * case.h
        self.noslip = case.bed.treatment == "mirror-noslip"
        self.wall_function = case.bed.wall_function == "log-law"
        self.idx = np.zeros(0, np.int64)
        self.src = np.zeros(0, np.int64)
        self.normal = np.zeros((0, 2))
        self.reflections = 0  # particles put back across the bed (keep_out)

    def update(self, parts):
        """Remake the ghosts from the particles' current positions and velocities."""
        cand = np.flatnonzero(np.isin(parts.kind, self.SOURCES))
        keep, mpos, nrm = reflect_across_polyline(parts.pos, cand, self.poly, self.reach)
        self.src = cand[keep]
        self.normal = nrm[keep]
        self.idx = parts.set_mirrors(mpos[keep], np.zeros((self.src.size, 2)), self.src)
        self.reflect_velocity(parts.vel)
        return self.idx

    def keep_out(self, parts):
        """The bed is impermeable: a fluid particle that the step carried across the bed
        line changes place with its mirror image (position and velocity reflected, as
        its ghost would have come out; Cummins & Rudman's mirror bed has no repulsion of
        its own). Returns the number put back."""
        k = parts.kind
        cand = np.flatnonzero((k == FLUID) | (k == OUTFLOW))
        _, mpos, nrm = reflect_across_polyline(parts.pos, cand, self.poly, self.reach)
        # signed distance s < 0 below the line: r_mirror - r = -2 s n
        crossed = ((mpos - parts.pos[cand]) * nrm).sum(1) > 0.0
        if not crossed.any():
            return 0
        i, n = cand[crossed], nrm[crossed]
        parts.pos[i] = mpos[crossed]
        u = parts.vel[i]
        un = (u * n).sum(1)
        parts.vel[i] = u - 2.0 * np.minimum(un, 0.0)[:, None] * n
        self.reflections += int(i.size)
        return int(i.size)

    def reflect_velocity(self, vel):
        """Ghost velocities from their sources: R u (free slip) or -u (no-slip),
        R = I - 2 n n^T."""
        u = vel[self.src]
        if self.noslip:
            vel[self.idx] = -u
            return
        un = (u * self.normal).sum(1)
        vel[self.idx] = u - 2.0 * un[:, None] * self.normal

    def reflect_gradient(self, G):
        """Velocity gradients (du/dx, du/dy, dv/dx, dv/dy) of the ghosts from their
        sources': u_m(x) = R u(R x) gives R G R (free slip), u_m(x) = -u(R x) gives
        -G R (no-slip)."""
        n = self.normal
        R = np.eye(2)[None] - 2.0 * n[:, :, None] * n[:, None, :]
        g = G[self.src].reshape(-1, 2, 2)
        g = -g @ R if self.noslip else R @ g @ R
        G[self.idx] = g.reshape(-1, 4)


def log_law_u_star(u, y, nu, iters=30):
    """Friction velocity u* of the smooth-wall law at distance y for tangential speed u:
    u/u* = ln(y u*/nu)/kappa + B where y+ = y u*/nu > 11.06 (the log layer), u/u* = y+
    below (the viscous sublayer, u* = sqrt(nu u / y)). Newton on the log branch from the
    sublayer value; vectorised."""
    u = np.abs(np.asarray(u, float))
    y = np.maximum(np.asarray(y, float), 1e-12)
    us = np.sqrt(nu * u / y)
    log_branch = us * y / nu > 11.06
    v = np.where(log_branch, us, 0.0)
    for _ in range(iters):
        v = np.maximum(v, 1e-12)
        f = v * (np.log(y * v / nu) / KAPPA + LOG_B) - u
        fp = np.log(y * v / nu) / KAPPA + LOG_B + 1.0 / KAPPA
        v = v - f / fp
    return np.where(log_branch, np.maximum(v, 0.0), us)


def wall_shear_acceleration(mirror, parts, nb, vol, nu):
    """Acceleration of the fluid by the bed shear stress of the log-law wall function:
    a_a = -2 u*_a^2 t_a (n_a . grad gamma_a), t_a the direction of a's tangential
    velocity, n_a the bed normal, gamma the fluid fraction of a's kernel (its gradient
    from the ghosts, operators.kernel_gradient_sum). gamma rises from 1/2 on the bed to 1 at
    2h, so 2 n . grad gamma integrates to one across the layer and sum_a m_a |a_a| =
    rho u*^2 times the bed length: the stress tau_w = rho u*^2 acts on the wetted bed
    (Mayrhofer et al. 2015 apply a wall function through the same boundary term)."""
    acc = np.zeros((parts.n, 2))
    src = mirror.src
    fl = parts.kind[src] == FLUID
    src, nrm, ghost = src[fl], mirror.normal[fl], mirror.idx[fl]
    if src.size == 0:
        return acc
    g = op.kernel_gradient_sum(nb.indptr, nb.j, nb.rx, nb.ry, nb.fij,
                               np.where(parts.kind == MIRROR, vol, 0.0))
    weight = 2.0 * np.maximum(-(g[src] * nrm).sum(1), 0.0)  # n.grad gamma = -n.ghost gradient
    u = parts.vel[src]
    ut = u - (u * nrm).sum(1)[:, None] * nrm
    speed = np.hypot(ut[:, 0], ut[:, 1])
    y = 0.5 * np.hypot(*(parts.pos[src] - parts.pos[ghost]).T)
    us = log_law_u_star(speed, y, nu)
    t = ut / np.maximum(speed, 1e-12)[:, None]
    acc[src] = -(us * us * weight)[:, None] * t
    return acc
