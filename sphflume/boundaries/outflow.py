"""The open outflow at the downstream end of a channel, by outflow.velocity: the
paper's frozen particles, the row-wise extrapolation of the fluid upstream, and rows
copied from a tailwater gauge with a radiation condition for long waves."""

import numpy as np

from ..particles import FLUID, OUTFLOW
from .end import End
from .rows import row_means, row_of


class Outflow(End):
    """What the time step asks of the downstream end; the defaults do nothing."""

    deleted = 0

    def update(self, parts, q_in, dt):
        """After the position update: reclassify, prescribe and delete outflow particles."""


class FrozenOutflow(Outflow):
    """outflow.velocity = 'frozen', the paper's: FLUID past x_out becomes OUTFLOW, with
    the velocity and pressure it had when it crossed (Dirichlet in the PPE), and is
    deleted past x_out + buffer."""

    def __init__(self, case, geometry):
        self.x_out = geometry.x_out
        self.x_del = self.x_out + case.outflow.buffer
        self.dx, self.h = case.numerics.dx, case.h
        self.yb = float(geometry.bed_height(self.x_out))
        self.deleted = 0

    def update(self, parts, q_in, dt):
        x = parts.pos[:, 0]
        cross = (parts.kind == FLUID) & (x > self.x_out)
        parts.kind[cross] = OUTFLOW
        self.prescribe(parts, q_in, dt)
        gone = (parts.kind == OUTFLOW) & (x > self.x_del)
        k = int(gone.sum())
        if k:
            parts.remove(gone)
            self.deleted += k

    def prescribe(self, parts, q_in, dt):
        """The OUTFLOW particles' velocity and pressure (frozen: as they crossed)."""

    def state(self):
        return dict(deleted=self.deleted)

    def set_state(self, s):
        self.deleted = int(s["deleted"])


class ExtrapolatedOutflow(FrozenOutflow):
    """outflow.velocity = 'extrapolated': every step, row-wise zero-gradient values from
    the fluid within 2h upstream of x_out; the velocity is scaled so that the outflow
    discharge equals the inflow's (a plain extrapolation fed the bed's deceleration
    back and the flume filled up); no row runs backwards (u >= 0) and the bed row's v
    is never negative. A long wave reflects from it as from a wall."""

    def target_discharge(self, parts, q_in, dt):
        """The discharge the outflow rows are scaled to: the inflow's."""
        return q_in

    def beside(self, parts):
        """The FLUID particles within 2h upstream of x_out."""
        return (parts.kind == FLUID) & (parts.pos[:, 0] > self.x_out - 2 * self.h)

    def rows(self, parts):
        """(ok, u, v, p): per-row means the OUTFLOW rows take (ok marks the rows of u
        that hold samples; u and v share their rows, p may have rows of its own): the
        zero-gradient values of the fluid beside x_out."""
        up = self.beside(parts)
        if not up.any():
            return None
        ok, means = row_means(parts.pos[up, 1], self.yb, self.dx,
                              (parts.vel[up, 0], parts.vel[up, 1], parts.p[up]))
        return (ok, *means)

    def prescribe(self, parts, q_in, dt):
        out = parts.kind == OUTFLOW
        rows = self.rows(parts) if out.any() else None
        if rows is None:
            return
        ok, u, v, p = rows
        # no inflow through an outflow: a zero-gradient u lets a slow near-bed row run
        # backwards, and its OUTFLOW particles then drift upstream of x_out (measured,
        # laminar-d010 at dx = 0.005: the bed rows at -0.05 to -0.12 m/s from 6 s on,
        # frozen particles at x_out - 2 dx by 16 s, the corner emptied, its bed went dry
        # and a particle was thrown through it at 16.2 s)
        u = np.maximum(u, 0.0)
        q = u[ok].sum() * self.dx
        q_out = self.target_discharge(parts, q_in, dt)
        if q > 0:
            # a target at or below zero shuts the outlet, as a tailgate closed while the
            # flume fills: left unscaled, the rows let a supercritical stream run out
            # (a hydraulic jump's tailwater, 0.144 m over y1 = 0.04 m, never rose)
            u *= max(q_out, 0.0) / q
        y = parts.pos[out, 1]
        row = row_of(y, self.yb, self.dx, u.size)
        parts.vel[out, 0] = u[row]
        # the bed row never sinks: an OUTFLOW particle does not feel the bed, and a
        # negative row-mean v carried one through the wall line in its 2 s in the buffer
        # (x = 3.559 m at dx = 0.01); v = 0 for all rows (a rigid outflow surface) blew
        # the flow up just upstream of x_out at t = 7.2-7.5 s in three dx = 0.005 runs
        v[0] = max(v[0], 0.0)
        parts.vel[out, 1] = v[row]
        parts.p[out] = p[row_of(y, self.yb, self.dx, p.size)]


class RadiatingOutflow(ExtrapolatedOutflow):
    """outflow.velocity = 'radiating': rows (u and v those of the tailwater gauge's rows,
    p that beside x_out) scaled to the discharge
    q_in + c (eta - D) + c J, eta the depth at a gauge upstream of the outlet's
    drawdown, D = outflow.level - bed the tailwater depth and c = sqrt(g D). The
    c (eta - D) part is Sommerfeld's condition for the long wave (its flux perturbation
    is c eta'), so that long waves leave the flume.
    J = int (eta - D) dt / T_i is the tailgate's slow hand: the rows' discharge is not
    the flux that crosses x_out (the fluid there lags them), and the proportional part
    alone left the level 1.1 mm above D at dx = 0.01 (0.3 mm at 0.005, laminar-d010);
    J grows until eta = D. T_i = 4 L / c damps the flume's storage L deta/dt = q_in -
    q_out critically.

    The gauge spans [x_out - 2 W, x_out - W], W = max(0.1 m, 4h) (at most x_out / 4),
    as a laboratory's tailgate is set by a gauge upstream of the gate: the fluid
    accelerates into the outflow rows (they lead it), so a laminar flow draws down over
    the last ~0.1 m (0.36 mm at dx = 0.0025, 0.19 mm at 0.005, laminar-d020-developed
    over 20-32 s), and a level held there lifted the channel upstream of it by that much
    at the finest dx."""

    def __init__(self, case, geometry):
        super().__init__(case, geometry)
        self.tailwater = case.outflow.level - self.yb  # the depth the outflow holds
        # the long wave's speed where it leaves, in the tailwater (gravity normal to the
        # bed): under a hydraulic jump's tailwater, the fed depth's speed (y1 = 0.04 m
        # against D = 0.144 m, half of it) drained the flume too slowly, and the jump
        # travelled upstream while the level rose (docs/measurements.md)
        self.c_wave = float(np.sqrt(abs(case.gvec[1]) * self.tailwater))
        # in a flume shorter than 8 W the gauge keeps to its last half, clear of the inlet
        self.window = min(max(0.1, 4 * case.h), 0.25 * geometry.x_out)
        self.gauge = (geometry.x_out - 2 * self.window, geometry.x_out - self.window)
        self.bed_height = geometry.bed_height
        # the depth is low-passed over the wave's transit time through the window: the
        # raw per-step value jumps by up to 1 mm when a column enters or leaves it
        # (measured: 2% rms, 8.5% max of q a step at dx = 0.01)
        self.tau = self.window / self.c_wave
        self.t_integral = 4 * geometry.x_out / self.c_wave
        self.eta = None
        self.held = 0.0  # J (m)
        # J is kept within 5% of the depth: a start far from the level (a plug, a dry
        # outlet) must not wind it up
        self.held_limit = 0.05 * self.tailwater
        self.rating = case.uniform_discharge if case.outflow.control == "normal-depth" else None

    def gauged(self, parts):
        """The FLUID particles over the tailwater gauge and their heights above the bed."""
        x, y = parts.pos[:, 0], parts.pos[:, 1]
        x0, x1 = self.gauge
        sel = (parts.kind == FLUID) & (x > x0) & (x <= x1)
        return sel, y[sel] - self.bed_height(x[sel])

    def rows(self, parts):
        """u and v from the rows of the tailwater gauge, p from the fluid beside x_out.
        Copied from the fluid beside x_out, the rows' u and v are a loop with no
        restoring hand: a distortion of the profile there is prescribed back on the
        fluid that made it, and at dx = 0.0025 it grew over the last 0.2 m (the bed
        rows 10% slower and the top 2% faster at x_out, the fluid rising into the
        rows at 5-7 mm/s) and reached the section 0.4 m upstream. The gauge, W to 2W
        upstream, sees the channel's profile; the level between it and x_out is held
        by the local pressure."""
        sel, above = self.gauged(parts)
        if not sel.any():
            return super().rows(parts)
        up = self.beside(parts)
        if not up.any():
            return None
        _, (p,) = row_means(parts.pos[up, 1], self.yb, self.dx, (parts.p[up],))
        ok, (u, v) = row_means(above, 0.0, self.dx, (parts.vel[sel, 0], parts.vel[sel, 1]))
        return ok, u, v, p

    def outlet_depth(self, parts):
        """Depth at the tailwater gauge: the mean over its columns of width dx of the
        highest fluid particle, plus dx/2 (the initial top row sits dx/2 below the
        surface d)."""
        sel, above = self.gauged(parts)
        if not sel.any():
            return self.tailwater
        col = np.floor((parts.pos[sel, 0] - self.gauge[0]) / self.dx).astype(int)
        top = np.full(col.max() + 1, -np.inf)
        np.maximum.at(top, col, above)
        top = top[np.isfinite(top)]
        return float(top.mean()) + 0.5 * self.dx

    def target_discharge(self, parts, q_in, dt):
        eta = self.outlet_depth(parts)
        if self.eta is None:
            self.eta = eta
        else:
            self.eta += min(1.0, dt / self.tau) * (eta - self.eta)
        if self.rating is not None:
            # outflow.control = 'normal-depth': the discharge the uniform flow carries at
            # the gauged depth, so a flood wave leaves at its own depth
            return self.rating(self.eta)
        rise = self.eta - self.tailwater
        held = float(np.clip(self.held + dt * rise / self.t_integral,
                             -self.held_limit, self.held_limit))
        q = q_in + self.c_wave * (rise + held)
        if q > 0.0:
            # J stands still while the outlet is shut (the filling under a jump's
            # tailwater wound it to its limit, and the flume then filled past the level
            # for the seconds J took to unwind)
            self.held = held
        return q

    def state(self):
        return dict(deleted=self.deleted, eta=self.eta, held=self.held)

    def set_state(self, s):
        self.deleted, self.eta = int(s["deleted"]), s["eta"]
        self.held = float(s.get("held", 0.0))
