"""The measured section: the time-averaged velocity and pressure profile at
x = output.section, and the reference it is judged against."""

import numpy as np

from ..hydraulics import laminar_profile, power_law_profile
from ..particles import FLUID, OUTFLOW
from .averages import Averages
from .interpolation import interpolate
from .profiles import power_law_amplitude, profile_points

# the averaging window is cut into this many consecutive blocks; the scatter of their
# means about a straight line in time is the window mean's sampling noise (the batch-means
# estimate of its standard error: blocks long against the flow's correlation time count
# as independent; the line keeps a flow that still develops, as after a start, from
# counting its own change as noise)
BLOCKS = 8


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
        self.block_sum = np.zeros((BLOCKS, self.y.size))
        self.block_n = np.zeros((BLOCKS, self.y.size))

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
            k = self._block(sim.t)
            self.block_sum[k, ok] += res[ok, 0]
            self.block_n[k, ok] += 1
            self.next_t = sim.t + self.case.output.average_every
            if self.averages is not None:
                P = sim.parts
                fields = np.column_stack([P.vel, P.p])
                self.averages.add(P.kind, P.pos, lambda pts: self.interpolate(
                    P.kind, P.pos, P.rho, fields, pts))

    def _block(self, t):
        """The block of the window that time t falls in."""
        length = self.case.output.average_window / BLOCKS
        return min(max(int((t - self.t_start) / length), 0), BLOCKS - 1) if length > 0 else 0

    def state(self):
        """The accumulators, for a checkpoint (JSON: floats round-trip exactly)."""
        return dict(sum=self.sum.tolist(), sum_p=self.sum_p.tolist(), n=self.n,
                    block_sum=self.block_sum.tolist(), block_n=self.block_n.tolist(),
                    next_t=self.next_t, t_start=self.t_start,
                    averages=self.averages.state() if self.averages is not None else None)

    def restore(self, s):
        if abs(s.get("t_start", self.t_start) - self.t_start) > 1e-9:
            return  # run.t_end was extended: the window moved, start its average afresh
        self.sum, self.sum_p = np.array(s["sum"]), np.array(s["sum_p"])
        self.n, self.next_t = s["n"], s["next_t"]
        if np.shape(s.get("block_n")) == self.block_n.shape:
            self.block_sum, self.block_n = np.array(s["block_sum"]), np.array(s["block_n"])
        else:  # a checkpoint without these blocks: the window's noise is unknown
            self.block_n[:] = np.nan
        if self.averages is not None and s.get("averages") is not None:
            self.averages.restore(s["averages"])

    def mean(self):
        if self.n == 0:
            return None
        return self.sum / self.n, self.sum_p / self.n

    def noise(self):
        """The sampling noise of the mean u at each point (m/s): the scatter of the
        BLOCKS block means about their least-squares line in time (BLOCKS - 2 degrees
        of freedom) over sqrt(BLOCKS). NaN where a block holds no sample (a window
        shorter than BLOCKS samples, or one resumed from a checkpoint that kept no
        blocks)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            means = self.block_sum / self.block_n
        full = np.all(self.block_n > 0, axis=0)
        t = np.arange(BLOCKS, dtype=float)
        line = np.polynomial.polynomial.polyfit(t, np.where(full, means, 0.0), 1)
        fitted = line[0][None, :] + line[1][None, :] * t[:, None]
        scatter = np.sqrt(np.sum((np.where(full, means, 0.0) - fitted) ** 2, axis=0)
                          / (BLOCKS - 2))
        return np.where(full, scatter / np.sqrt(BLOCKS), np.nan)


def reference_profile(case, y, depth, u):
    """The reference a channel profile is judged against: eq. (20) (laminar) or, with
    a turbulence model, the smooth-bed power law eq. (21) with m = 6 and the U_max
    that fits the computed profile best (the paper's Fig. 6-7 compare U/U_max)."""
    if case.turbulent:
        return power_law_profile(y, depth, power_law_amplitude(y, u, depth, 6.0), 6.0)
    return laminar_profile(y, depth, case.u_max)
