"""Inflow piston (particle melting, the paper's Fig. 1) and the open outflow."""

import numpy as np

from .particles import FLUID, OUTFLOW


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

    def velocity(self, t):
        if self.ramp > 0 and t < self.ramp:
            return self.u_feed * t / self.ramp
        return self.u_feed

    def advance(self, parts, t, dt):
        """Move the piston over [t, t + dt] and melt its wall column if due."""
        u = self.velocity(t + dt)
        parts.vel[self.sl, 0] = u
        parts.vel[self.sl, 1] = 0.0
        parts.pos[self.sl, 0] += u * dt
        if parts.pos[self.front[0], 0] > self.x_melt:
            rows = self.front[self.fluid_rows]
            new = parts.pos[rows].copy()
            vel = np.zeros_like(new)
            vel[:, 0] = u
            parts.append(new, vel, FLUID, p=parts.p[rows].copy(), rho0=self.rho0)
            parts.pos[self.sl, 0] -= self.dx
            self.created += rows.size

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
    deceleration back and the flume filled up).
    """

    def __init__(self, info, case):
        self.x_out = info["x_out"]
        self.x_del = self.x_out + case.outflow.buffer
        self.mode = case.outflow.velocity
        self.dx = case.numerics.dx
        self.h = case.h
        self.poly = info["poly"]
        self.deleted = 0

    def update(self, parts, q_in):
        """Reclassify, prescribe and delete; returns the number deleted."""
        x = parts.pos[:, 0]
        cross = (parts.kind == FLUID) & (x > self.x_out)
        parts.kind[cross] = OUTFLOW
        if self.mode == "extrapolated":
            self._extrapolate(parts, q_in)
        gone = (parts.kind == OUTFLOW) & (x > self.x_del)
        k = int(gone.sum())
        if k:
            parts.remove(gone)
            self.deleted += k
        return k

    def _extrapolate(self, parts, q_in):
        x, y = parts.pos[:, 0], parts.pos[:, 1]
        yb = np.interp(self.x_out, self.poly[:, 0], self.poly[:, 1])
        up = (parts.kind == FLUID) & (x > self.x_out - 2 * self.h)
        out = parts.kind == OUTFLOW
        if not up.any() or not out.any():
            return
        bins_up = np.floor((y[up] - yb) / self.dx).astype(int)
        nbin = max(bins_up.max(), 0) + 1
        bins_up = np.clip(bins_up, 0, nbin - 1)
        cnt = np.bincount(bins_up, minlength=nbin).astype(float)
        u = np.bincount(bins_up, parts.vel[up, 0], nbin)
        v = np.bincount(bins_up, parts.vel[up, 1], nbin)
        p = np.bincount(bins_up, parts.p[up], nbin)
        ok = cnt > 0
        u[ok] /= cnt[ok]
        v[ok] /= cnt[ok]
        p[ok] /= cnt[ok]
        # empty bins take the value below (or above for the first)
        idx = np.where(ok, np.arange(nbin), 0)
        np.maximum.accumulate(idx, out=idx)
        u, v, p = u[idx], v[idx], p[idx]
        q = u[ok].sum() * self.dx
        if q > 0 and q_in > 0:
            u *= q_in / q
        bo = np.clip(np.floor((y[out] - yb) / self.dx).astype(int), 0, nbin - 1)
        parts.vel[out, 0] = u[bo]
        parts.vel[out, 1] = v[bo]
        parts.p[out] = p[bo]
