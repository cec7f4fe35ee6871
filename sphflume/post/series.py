"""Time series written at every output interval: the probes' u, v, p (output.probes)
and the water level eta(x, t) and discharge per unit width q(x, t) along the flume, as
long tables (one row per time and point) that pandas pivots; in a tank started with a
standing wave, the wave's amplitude against linear theory, and in a dam break the surge
front (both at every step: `transient`)."""

import numpy as np

from ..particles import FLUID, OUTFLOW
from ..dam_break import DamBreak
from ..standing_wave import StandingWave
from ..water_level import WaterLevel

COLUMN_WIDTH = 4  # dx: the columns of eta(x, t) and q(x, t)


class Series:
    """The probes and the columns of a channel run; rows(sim) are this instant's."""

    def __init__(self, case, geometry, sampler):
        dx = case.numerics.dx
        self.case, self.sampler = case, sampler
        self.probes = np.asarray(case.output.probes, float).reshape(-1, 2)
        self.level = WaterLevel(0.0, case.flume.length, COLUMN_WIDTH * dx, dx)
        self.transient = transient(case, geometry)

    def transient_rows(self, t, parts):
        """This instant's row of a transient's table (none without one)."""
        return self.transient.rows(t, parts) if self.transient else []

    def probe_rows(self, t, parts):
        if not len(self.probes):
            return []
        P = parts
        res = self.sampler.interpolate(P.kind, P.pos, P.rho, np.column_stack([P.vel, P.p]),
                                       self.probes)
        return [dict(t=t, probe=k, x=float(x), y=float(y), u=float(r[0]), v=float(r[1]),
                     p=float(r[2])) for k, ((x, y), r) in enumerate(zip(self.probes, res))]

    def level_rows(self, t, parts):
        """eta per column and q = sum_a u_a V_a / width over the column's flow particles,
        V = m / rho0 (not m / rho: the surface rows' summation density is short)."""
        P, lv = parts, self.level
        eta = lv.level(P.kind, P.pos)
        flow = (P.kind == FLUID) | (P.kind == OUTFLOW)
        k = np.floor((P.pos[flow, 0] - lv.x0) / lv.width).astype(np.int64)
        inside = (k >= 0) & (k < lv.n)
        vol = self.case.m / self.case.fluid.rho0
        q = np.bincount(k[inside], weights=P.vel[flow, 0][inside] * vol, minlength=lv.n) / lv.width
        return [dict(t=t, x=float(x), eta=float(e), q=float(qq)) for x, e, qq in zip(lv.x, eta, q)]


def transient(case, geometry):
    """What a tank's transient records at every step: a standing wave's amplitude, a
    dam break's front, or nothing."""
    if case.flow.wave_amplitude > 0:
        return StandingWave(case)
    if case.flow.column_width is not None:
        return DamBreak(case, geometry)
    return None
