"""Time averages of the flow at fixed points over the averaging window: the sections
(output.sections, from the local bed to the averaged free surface), the pressure line
of the inflow region (the paper's Fig. A4, at several distances), lines 1, 2, 4 and 8
particle spacings above the bed (separation, reattachment and the backflow fraction) and
a grid over the flume (the averaged velocity field).

A point counts in a sample only while it is under water: above the local bed and below
the water level of that instant (water_level.WaterLevel). Its average is reported where
it was wet in at least half of the samples."""

import numpy as np

from ..water_level import WaterLevel

WET_FRACTION = 0.5  # a point wet in fewer samples than this is not reported
BED_LINES = (1, 2, 4, 8)  # heights of the lines along the bed, in dx


class PointAverage:
    """Running sums of (u, v, p) and p^2 at fixed points, over the samples that found
    each point under water."""

    def __init__(self, points):
        self.points = np.asarray(points, float)
        n = self.points.shape[0]
        self.sum, self.sum_p2 = np.zeros((n, 3)), np.zeros(n)
        self.wet, self.samples = np.zeros(n), 0

    def add(self, values, wet):
        """One sample: (n, 3) values of (u, v, p) and the points under water now."""
        wet = wet & np.isfinite(values[:, 0])
        self.sum[wet] += values[wet]
        self.sum_p2[wet] += values[wet, 2] ** 2
        self.wet += wet
        self.samples += 1

    def mean(self):
        """(u, v, p, p_std, wet_fraction) per point; NaN where rarely wet."""
        frac = self.wet / max(self.samples, 1)
        ok = frac >= WET_FRACTION
        n = np.where(ok, self.wet, np.nan)
        m = self.sum / n[:, None]
        var = np.maximum(self.sum_p2 / n - m[:, 2] ** 2, 0.0)
        return dict(u=m[:, 0], v=m[:, 1], p=m[:, 2], p_std=np.sqrt(var), wet_fraction=frac)

    def state(self):
        return dict(sum=self.sum.tolist(), sum_p2=self.sum_p2.tolist(), wet=self.wet.tolist(),
                    samples=self.samples)

    def restore(self, s):
        self.sum, self.sum_p2 = np.array(s["sum"]), np.array(s["sum_p2"])
        self.wet, self.samples = np.array(s["wet"]), int(s["samples"])


def inflow_lines(h, length):
    """x of the inflow region's pressure lines: 4 h (Fig. A4's) first, then 2 h, 8 h,
    0.25 m and 0.5 m, those inside the first half of the flume."""
    return [x for x in (4 * h, 2 * h, 8 * h, 0.25, 0.5) if x == 4 * h or x < 0.5 * length]


def vertical_points(x, bed, top, dx):
    """Heights above the local bed (j + 1/2) dx up to `top`, and the points (x, bed + y)."""
    n = max(int(np.ceil((top - bed) / dx)), 1)
    y = (np.arange(n) + 0.5) * dx
    return y, np.column_stack([np.full(n, x), bed + y])


def bed_line(poly, x0, x1, dx, offset):
    """Points `offset` above the bed along its normal, every dx from x0 to x1; returns
    (x along the flume, points, the bed's unit tangent there)."""
    x = np.arange(x0 + 0.5 * dx, x1, dx)
    yb = np.interp(x, poly[:, 0], poly[:, 1])
    slope = np.gradient(yb, x)
    norm = np.hypot(slope, 1.0)[:, None]
    nrm = np.column_stack([-slope, np.ones_like(x)]) / norm
    tangent = np.column_stack([np.ones_like(x), slope]) / norm
    return x, np.column_stack([x, yb]) + offset * nrm, tangent


class BedLineAverage(PointAverage):
    """A line at a fixed height above the bed: the running sums, and how many samples
    found the along-bed velocity u . t reversed (the backflow fraction of Simpson 1989,
    Annu. Rev. Fluid Mech. 21, 205: the fraction of time the flow moves upstream)."""

    def __init__(self, points, tangent, height):
        super().__init__(points)
        self.tangent, self.height = np.asarray(tangent, float), float(height)
        self.back = np.zeros(self.points.shape[0])

    def add(self, values, wet):
        wet = wet & np.isfinite(values[:, 0])
        along = values[:, 0] * self.tangent[:, 0] + values[:, 1] * self.tangent[:, 1]
        self.back += wet & (along < 0)
        super().add(values, wet)

    def mean(self):
        """PointAverage.mean with u_t (the time-mean along-bed velocity) and backflow
        (the fraction of the wet samples with u . t < 0)."""
        m = super().mean()
        m["u_t"] = m["u"] * self.tangent[:, 0] + m["v"] * self.tangent[:, 1]
        m["backflow"] = np.where(np.isfinite(m["u"]), self.back / np.maximum(self.wet, 1),
                                 np.nan)
        return m

    def state(self):
        return dict(super().state(), back=self.back.tolist())

    def restore(self, s):
        super().restore(s)
        self.back = np.array(s.get("back", np.zeros(self.points.shape[0])), float)


class Averages:
    """The point sets of a channel run, sampled together with the section profile
    (post.sampler.ProfileSampler), and the averaged water level eta(x)."""

    def __init__(self, case, geometry):
        dx, h, poly = case.numerics.dx, case.h, geometry.poly
        self.case, self.geometry = case, geometry
        L = case.flume.length
        self.level = WaterLevel(0.0, L, 2 * dx, dx)
        self.eta_sum, self.eta_n = np.zeros(self.level.n), np.zeros(self.level.n)
        # above any surface: the fed one's, or a tailwater held higher (a jump's)
        surface = max(geometry.surface, case.outflow.level or -np.inf)
        top = surface + max(0.5 * geometry.depth, 3 * dx)
        self.sections = []
        for x in case.output.sections:
            bed = float(geometry.bed_height(x))
            y, pts = vertical_points(x, bed, top, dx)
            self.sections.append((x, bed, y, PointAverage(pts)))
        # the inflow region's pressure lines (Fig. A4): 4 h past the inflow threshold
        # (the figure's), and the others of inflow_lines
        self.inflow_lines = []
        for x in inflow_lines(h, L):
            y, pts = vertical_points(x, float(geometry.bed_height(x)), top, dx)
            self.inflow_lines.append((x, y, PointAverage(pts)))
        self.x_inflow, self.y_inflow, self.inflow = self.inflow_lines[0]
        # lines BED_LINES dx above the bed (separation: sections.separation); the lowest
        # is in the viscous or wall-function layer, where u . t has the wall stress's sign.
        # They stop 2 h short of the outlet, whose removal of particles reverses the
        # near-bed flow there at times (laminar-d010: 32% of the samples in the last column)
        lines = [bed_line(poly, 0.0, L - 2 * h, dx, k * dx) for k in BED_LINES]
        self.x_bed = lines[0][0]
        self.bed_lines = [BedLineAverage(pts, tangent, k * dx)
                          for k, (_, pts, tangent) in zip(BED_LINES, lines)]
        self.bed = self.bed_lines[0]
        gx = np.arange(0.5 * dx, L, 2 * dx)
        gy = np.arange(float(poly[:, 1].min()) + 0.5 * dx, top, 2 * dx)
        X, Y = np.meshgrid(gx, gy)
        self.grid_x, self.grid_y = gx, gy
        self.grid = PointAverage(np.column_stack([X.ravel(), Y.ravel()]))
        # (a checkpoint's sets restore in this order: new sets go last)
        self.sets = ([a for *_, a in self.sections] + [self.inflow, self.bed, self.grid]
                     + self.bed_lines[1:] + [a for *_, a in self.inflow_lines[1:]])
        self.points = np.vstack([a.points for a in self.sets])
        self.below_bed = self.points[:, 1] < geometry.bed_height(self.points[:, 0])

    def add(self, kind, pos, values):
        """One sample from the particles' state; values(points) interpolates (u, v, p)."""
        eta = self.level.level(kind, pos)
        ok = np.isfinite(eta)
        self.eta_sum[ok] += eta[ok]
        self.eta_n += ok
        wet = (self.points[:, 1] < self.level.at(self.points[:, 0], eta)) & ~self.below_bed
        res = values(self.points)
        k = 0
        for a in self.sets:
            n = a.points.shape[0]
            a.add(res[k:k + n], wet[k:k + n])
            k += n

    def water_level(self):
        """The averaged water level at the column centres (NaN where never wet)."""
        return self.eta_sum / np.where(self.eta_n > 0, self.eta_n, np.nan)

    def eta_at(self, x):
        return float(self.level.at(x, self.water_level()))

    def state(self):
        return dict(eta_sum=self.eta_sum.tolist(), eta_n=self.eta_n.tolist(),
                    sets=[a.state() for a in self.sets])

    def restore(self, s):
        self.eta_sum, self.eta_n = np.array(s["eta_sum"]), np.array(s["eta_n"])
        for a, st in zip(self.sets, s["sets"]):
            a.restore(st)
