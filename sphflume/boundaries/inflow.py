"""The inflow at the upstream end of a channel: the paper's melting piston (its Fig. 1)
and the open inlet buffer, each laying its own three columns of particles."""

import numpy as np

from ..particles import FLUID, INFLOW_DUMMY, INFLOW_WALL, INLET
from .end import End
from .rows import row_means, row_of


class Inflow(End):
    """What the time step asks of the upstream end, stage by stage; the defaults do
    nothing."""

    created = 0

    def lay(self, first):
        """The end's own particles, placed at slots from `first` on: (positions, kinds,
        partners)."""
        return np.zeros((0, 2)), np.zeros(0, np.int8), np.zeros(0, np.int64)

    def prescribe_pressure(self, parts, p_hydro):
        """Before the PPE: Dirichlet pressures of open inlet particles."""

    def damp(self, parts, vel, dt):
        """After the corrector: the inlet sponge, if any."""

    def advance(self, parts, t, dt):
        """After the position update: move the inflow over [t, t + dt], feed fluid."""

    def discharge(self, t):
        """Volume discharge per unit width fed at time t (m^2/s)."""
        return 0.0


class MeltingPiston(Inflow):
    """inflow.treatment = 'piston': the paper's melting piston.

    One INFLOW_WALL column and two INFLOW_DUMMY columns move at U_feed(t). When the
    wall column has passed x_in + offset dx, its particles below the inflow depth
    become FLUID, the first dummy column becomes the wall column and a new dummy
    column appears at the back. The same geometry is kept here by spawning a fluid
    column at the wall column's place and moving the three columns back by dx, so
    the piston keeps its particle indices (and its row partners) for the whole run.
    Rows above the inflow depth are not melted: the piston stands `extra_rows` dx
    above the water so that the surface cannot climb over it.
    """

    def __init__(self, case, geometry):
        self.dx = case.numerics.dx
        self.yb = geometry.bed_height(0.0)
        self.fluid_rows = np.arange(geometry.n_rows)  # the rows below the inflow depth
        self.height = geometry.n_rows + case.inflow.extra_rows  # rows of a column
        self.x_melt = case.inflow.melt_offset * self.dx
        self.u_feed = case.flow.feed_velocity
        self.ramp = case.flow.ramp_time if case.flow.start == "rest" else 0.0
        self.hydrograph = np.asarray(case.inflow.hydrograph, float).reshape(-1, 2)
        self.rho0 = case.fluid.rho0
        self.surface = geometry.surface
        self.sponge = (case.inflow.damping_length, case.inflow.damping_rate)
        self.created = 0

    KINDS = (INFLOW_WALL, INFLOW_DUMMY, INFLOW_DUMMY)  # the front column, then the two behind

    def lay(self, first):
        """Three columns at x = -dx/2, -3dx/2, -5dx/2 from the bed up; each dummy takes the
        pressure of the front column's particle in its row."""
        dx = self.dx
        rows = self.yb + (np.arange(self.height) + 0.5) * dx
        pos = np.array([[x, y] for x in (-0.5 * dx, -1.5 * dx, -2.5 * dx) for y in rows])
        self.front = first + np.arange(rows.size)
        self.sl = slice(first, first + pos.shape[0])
        kind = np.repeat(np.array(self.KINDS, np.int8), rows.size)
        partner = np.where(kind == INFLOW_DUMMY, np.tile(self.front, 3), -1)
        return pos, kind, partner.astype(np.int64)

    def velocity(self, t):
        """U_feed(t): ramped from rest over flow.ramp_time when the run starts at rest,
        or the inflow.hydrograph's, linearly interpolated."""
        if self.hydrograph.size:
            return float(np.interp(t, self.hydrograph[:, 0], self.hydrograph[:, 1]))
        if self.ramp > 0 and t < self.ramp:
            return self.u_feed * t / self.ramp
        return self.u_feed

    def advance(self, parts, t, dt):
        """The block moves as one and melts all its water rows at once."""
        u = self.velocity(t + dt)
        parts.vel[self.sl, 0] = u
        parts.vel[self.sl, 1] = 0.0
        parts.pos[self.sl, 0] += u * dt
        if parts.pos[self.front[0], 0] > self.x_melt:
            self._melt(parts, self.front[self.fluid_rows], u)
            parts.pos[self.sl, 0] -= self.dx

    def _melt(self, parts, rows, u):
        new = parts.pos[rows].copy()
        vel = np.zeros_like(new)
        vel[:, 0] = u
        parts.append(new, vel, FLUID, p=parts.p[rows].copy(), rho0=self.rho0)
        self.created += rows.size

    def damp(self, parts, vel, dt):
        """Sponge over inflow.damping_length downstream of the inlet: the vertical
        velocity relaxes at damping_rate (1 - x/length)^2 (damps the surface waves the
        inlet sheds)."""
        length, rate = self.sponge
        if length <= 0:
            return
        s = 1.0 - parts.pos[:, 0] / length
        sel = (parts.kind == FLUID) & (s > 0)
        vel[sel, 1] *= np.exp(-rate * dt * s[sel] ** 2)

    def discharge(self, t):
        return self.velocity(t) * self.fluid_rows.size * self.dx

    def behind(self, parts):
        """Behind the wall column, below the water surface (through the piston)."""
        xf = parts.pos[self.front[0], 0]
        return (parts.pos[:, 0] < xf - 0.5 * self.dx) & (parts.pos[:, 1] < self.surface)

    def state(self):
        return dict(created=self.created)

    def set_state(self, s):
        self.created = int(s["created"])


class InletBuffer(MeltingPiston):
    """inflow.treatment = 'buffer': the piston's three columns as open INLET particles
    as deep as the water, each row moving at its own inflow velocity (uniform U_feed,
    or the developed profile at the same discharge) and melting on its own, with a
    prescribed (Dirichlet) pressure: no wall at the inlet, so no corner with the bed
    or the surface."""

    KINDS = (INLET, INLET, INLET)

    def __init__(self, case, geometry):
        super().__init__(case, geometry)
        n = self.height = geometry.n_rows  # as deep as the water
        eta = (np.arange(n) + 0.5) / n
        shape = (case.developed_shape(eta) if case.flow.inflow_profile == "developed"
                 else np.ones(n))
        self.row_shape = shape / shape.mean()  # the discharge stays U_feed d exactly
        self.hydrostatic = case.inflow.buffer_pressure == "hydrostatic"
        self.h = case.h

    def lay(self, first):
        pos, kind, partner = super().lay(first)
        n = self.front.size
        self.row_index = self.front[:, None] + n * np.arange(3)[None, :]
        return pos, kind, np.full(kind.size, -1, np.int64)

    def advance(self, parts, t, dt):
        ur = self.velocity(t + dt) * self.row_shape  # per row
        idx = self.row_index  # (rows, 3 columns)
        parts.vel[idx, 0] = ur[:, None]
        parts.vel[idx, 1] = 0.0
        parts.pos[idx, 0] += ur[:, None] * dt
        due = parts.pos[self.front, 0] > self.x_melt
        if due.any():
            self._melt(parts, self.front[due], ur[due])
            parts.pos[idx[due], 0] -= self.dx

    def prescribe_pressure(self, parts, p_hydro):
        """P_h plus, row by row, the mean P' = P - P_h of the fluid within 2h downstream
        of the inlet (zero normal gradient of P'), or P_h alone
        (inflow.buffer_pressure = 'hydrostatic'). The zero-gradient copy lags the fluid
        by a step; at d = 0.4 m, dx = 0.005, dt = 2e-3 that feedback grows."""
        if self.hydrostatic:
            parts.p[self.sl] = p_hydro[self.sl]
            return
        x, y = parts.pos[:, 0], parts.pos[:, 1]
        up = (parts.kind == FLUID) & (x < self.x_melt + 2 * self.h)
        if not up.any():
            return
        _, (pp,) = row_means(y[up], self.yb, self.dx, (parts.p[up] - p_hydro[up],))
        sl = self.sl
        parts.p[sl] = p_hydro[sl] + pp[row_of(y[sl], self.yb, self.dx, pp.size)]
