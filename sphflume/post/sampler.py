"""The measured section: the time-averaged velocity and pressure profile at
x = output.section, and the reference it is judged against."""

import numpy as np

from ..hydraulics import laminar_profile, power_law_profile
from ..particles import FLUID, OUTFLOW
from .averages import Averages
from .batch_means import BatchMeans
from .interpolation import interpolate
from .profiles import power_law_amplitude, profile_points


class ProfileSampler:
    """Time average of the velocity profile at x = section (MLS kernel interpolation
    of the fluid velocity at the particle-row heights), over the final window, and the
    noise of that average (`noise`)."""

    def __init__(self, case, geometry, flume):
        self.case = case
        dx = case.numerics.dx
        # the sections, the inflow line, the bed line and the field grid of a flow
        self.averages = Averages(case, geometry) if flume.flowing else None
        bed = float(geometry.bed_height(case.output.section))
        # the water column at rest over the local bed: the lattice depth over a uniform bed
        column = flume.water_column(geometry, bed)
        self.points, self.y = profile_points(case.output.section, column, dx, bed)
        self.t_start = case.run.t_end - case.output.average_window
        self.next_t = self.t_start
        self.sum = np.zeros((self.y.size, 2))
        self.sum_p = np.zeros(self.y.size)
        self.n = 0
        window = case.output.average_window
        self.u_batches = BatchMeans(self.t_start, window, self.y.size)
        # the section's depth (the water's area over a slab as wide as the flow is deep,
        # over its width) and discharge q = sum V u / width: from the particles, with
        # each particle's volume m / rho0 (the summation density of the surface rows is
        # short of rho0 by their missing neighbours, so m / rho would count them large)
        x = case.output.section  # the slab stays inside the flume
        half = max(min(0.5 * case.flow.depth, x, case.flume.length - x), 2 * dx)
        self.slab = x + half * np.array([-1.0, 1.0])
        self.balance = BatchMeans(self.t_start, window, 2)

    def profile(self, sim):
        """Instantaneous (u, v, p) at the sample points."""
        P = sim.parts
        return self.interpolate(P.kind, P.pos, P.rho, np.column_stack([P.vel, P.p]))

    def interpolate(self, kind, pos, rho, values, points=None):
        """MLS kernel interpolation of the flow particles' (N, k) values at the sample
        points, or at `points` (a run's state or a snapshot's arrays)."""
        f = (kind == FLUID) | (kind == OUTFLOW)
        c = self.case
        vol = c.m / rho[f]
        return interpolate(pos[f], vol, values[f], self.points if points is None else points,
                           c.h, "mls")

    def maybe_sample(self, sim):
        if sim.t + 1e-12 < self.next_t:
            return
        res = self.profile(sim)
        if sim.t + 1e-12 >= self.t_start:
            ok = np.isfinite(res[:, 0])
            self.sum[ok] += res[ok, :2]
            self.sum_p[ok] += res[ok, 2]
            self.n += 1
            self.u_batches.add(sim.t, res[:, 0], ok)
            self.balance.add(sim.t, self.depth_and_discharge(sim.parts))
            self.next_t = sim.t + self.case.output.average_every
            if self.averages is not None:
                P = sim.parts
                fields = np.column_stack([P.vel, P.p])
                self.averages.add(P.kind, P.pos, lambda pts: self.interpolate(
                    P.kind, P.pos, P.rho, fields, pts))

    def depth_and_discharge(self, P):
        """(depth, q) at the section now: the flow particles' volume in the slab over its
        width (the water stands on the bed: its mean depth there) and sum V u over the
        width, V = m / rho0."""
        flow = (P.kind == FLUID) | (P.kind == OUTFLOW)
        x = P.pos[:, 0]
        inside = flow & (x >= self.slab[0]) & (x < self.slab[1])
        vol = self.case.m / self.case.fluid.rho0
        width = self.slab[1] - self.slab[0]
        return np.array([inside.sum() * vol / width, vol * P.vel[inside, 0].sum() / width])

    def state(self):
        """The accumulators, for a checkpoint (JSON: floats round-trip exactly)."""
        return dict(sum=self.sum.tolist(), sum_p=self.sum_p.tolist(), n=self.n,
                    u_batches=self.u_batches.state(), balance=self.balance.state(),
                    next_t=self.next_t, t_start=self.t_start,
                    averages=self.averages.state() if self.averages is not None else None)

    def restore(self, s):
        if abs(s.get("t_start", self.t_start) - self.t_start) > 1e-9:
            return  # run.t_end was extended: the window moved, start its average afresh
        self.sum, self.sum_p = np.array(s["sum"]), np.array(s["sum_p"])
        self.n, self.next_t = s["n"], s["next_t"]
        self.u_batches.restore(s.get("u_batches"))
        self.balance.restore(s.get("balance"))
        if self.averages is not None and s.get("averages") is not None:
            self.averages.restore(s["averages"])

    def mean(self):
        if self.n == 0:
            return None
        return self.sum / self.n, self.sum_p / self.n

    def noise(self):
        """The sampling noise of the mean u at each point (m/s, batch_means)."""
        return self.u_batches.noise()

    def section_balance(self):
        """The window's mean depth (m) and discharge (m^2/s) at the section with their
        noise: dict(depth, depth_noise, q, q_noise)."""
        (depth, q), (nd, nq) = self.balance.mean(), self.balance.noise()
        return dict(depth=float(depth), depth_noise=float(nd), q=float(q), q_noise=float(nq))


def reference_profile(case, y, depth, u):
    """The reference a channel profile is judged against: eq. (20) (laminar) or, with
    a turbulence model, the smooth-bed power law eq. (21) with m = 6 and the U_max
    that fits the computed profile best (the paper's Fig. 6-7 compare U/U_max)."""
    if case.turbulent:
        return power_law_profile(y, depth, power_law_amplitude(y, u, depth, 6.0), 6.0)
    return laminar_profile(y, depth, case.u_max)
