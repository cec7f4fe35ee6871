"""A hydraulic jump: a supercritical inflow (flow.depth y1 at flow.feed_velocity U1,
Fr1 = U1 / sqrt(g y1) > 1) meets a tailwater held by the outflow (outflow.level above
y1), and jumps to the subcritical depth. Measured on water_level.csv over the averaging
window, each column's depth = eta - bed:

- the toe, at each output the first column from the inlet whose depth exceeds
  y1 + 0.1 (D - y1) (D the tailwater depth: where the surface starts to rise), its
  time-mean position and drift (the slope of a straight line through it);
- the upstream depth y1 and discharge q, the means over 0.3 m of columns ending 2 D before
  the mean toe (clear of the rise; at least 3 h from the inlet), and
  Fr1 = q / (y1 sqrt(g y1));
- the downstream depth y2, the mean over the columns from 8 D after the toe to 0.2 m
  before the outlet;
- y2 / y1 against Belanger's momentum balance, 1/2 (sqrt(1 + 8 Fr1^2) - 1) (Belanger
  1828; Chow 1959, Open-channel hydraulics, eq. 3-19);
- the jump's length, from the toe to where the time-mean depth first reaches
  y1 + 0.95 (y2 - y1), against about 6 y2 (Peterka 1958, Hydraulic design of stilling
  basins and energy dissipators, USBR Engineering Monograph 25: L / y2 = 6.1 for
  4.5 < Fr1 < 13; below Fr1 = 4.5 his curve falls, and it is not given here);
- the roller's length, from the averaged velocity field (flow_field.npz): the reach from
  the toe over which the time-mean u at each column's highest wet point runs upstream
  (the surface roller's reversed flow), to the last column of that reach."""

import numpy as np


def belanger_ratio(fr1):
    """y2 / y1 of the momentum balance across a jump on a level bed."""
    return 0.5 * (np.sqrt(1.0 + 8.0 * fr1 * fr1) - 1.0)


class HydraulicJump:
    """The jump of a channel case fed supercritical under a tailwater."""

    def __init__(self, case, geometry):
        self.g = float(case.fluid.gravity)
        self.y1_fed = float(case.flow.depth)
        self.x_in = 3.0 * case.h
        self.x_out = float(case.flume.length)
        self.bed = geometry.bed_height
        self.tailwater = float(case.outflow.level) - float(self.bed(np.array([self.x_out]))[0])

    @classmethod
    def of(cls, case, geometry):
        """The case's jump, or None: a flat bed, a supercritical feed, a tailwater above
        the fed depth."""
        flat = np.ptp(np.asarray(geometry.poly)[:, 1]) == 0
        fr = case.flow.feed_velocity / np.sqrt(case.fluid.gravity * case.flow.depth)
        level = case.outflow.level
        if flat and fr > 1.0 and level is not None and level > case.flow.depth:
            return cls(case, geometry)
        return None

    def summary(self, table, field=None):
        """summary.json's `hydraulic_jump` from water_level.csv rows in the window, and
        the roller from the averaged velocity field (flow_field.npz's x and u), if given."""
        depth = table.pivot(index="t_s", columns="x_m", values="eta_m")
        x = depth.columns.to_numpy()
        depth = depth - self.bed(x)
        q = table.pivot(index="t_s", columns="x_m", values="q_m2_per_s")
        t = depth.index.to_numpy()
        D, y1f = self.tailwater, self.y1_fed
        risen = depth.to_numpy() > y1f + 0.1 * (D - y1f)
        inside = x > self.x_in
        toes = np.array([x[inside & r][0] if (inside & r).any() else np.nan for r in risen])
        ok = np.isfinite(toes)
        if ok.sum() < 2:
            return dict(toe_x_m=None, note="no jump in the flume over the window")
        toe = float(np.mean(toes[ok]))
        drift = float(np.polyfit(t[ok], toes[ok], 1)[0])
        up = (x >= max(toe - 2.0 * D - 0.3, self.x_in)) & (x <= toe - 2.0 * D)
        down = (x >= toe + 8.0 * D) & (x <= self.x_out - 0.2)
        if not up.any() or not down.any():
            return dict(toe_x_m=toe, toe_drift_m_per_s=drift,
                        note="the toe lies too near an end to gauge both depths")
        mean = depth.mean().to_numpy()
        y1, y2 = float(mean[up].mean()), float(mean[down].mean())
        q1 = float(q.mean().to_numpy()[up].mean())
        fr1 = q1 / (y1 * np.sqrt(self.g * y1))
        reach = np.flatnonzero((x > toe) & (mean >= y1 + 0.95 * (y2 - y1)))
        length = float(x[reach[0]] - toe) if reach.size else None
        belanger = float(belanger_ratio(fr1))
        roller = None if field is None else roller_length(field, toe, D)
        return dict(toe_x_m=toe, toe_drift_m_per_s=drift, toe_std_m=float(np.std(toes[ok])),
                    upstream_depth_m=y1, downstream_depth_m=y2, discharge_m2_per_s=q1,
                    froude_upstream=float(fr1), measured_ratio=y2 / y1,
                    belanger_ratio=belanger, ratio_over_belanger=y2 / y1 / belanger,
                    jump_length_m=length,
                    jump_length_over_y2=None if length is None else length / y2,
                    peterka_length_over_y2=6.1 if fr1 >= 4.5 else None,
                    roller_length_m=roller,
                    roller_length_over_y2=None if roller is None else roller / y2)


def surface_velocity(field):
    """Per column of the averaged field: the time-mean u at its highest wet point (NaN
    where the column is never wet)."""
    u = np.asarray(field["u"], float)  # (rows y, columns x)
    wet = np.isfinite(u)
    top = np.where(wet.any(axis=0), u.shape[0] - 1 - np.argmax(wet[::-1], axis=0), 0)
    return np.where(wet.any(axis=0), u[top, np.arange(u.shape[1])], np.nan)


def roller_length(field, toe, depth):
    """The roller's length (m): from the toe to the last column of the first reach of
    reversed surface velocity that starts within `depth` of it; 0 if there is none."""
    x = np.asarray(field["x"], float)
    back = surface_velocity(field) < 0.0
    start = np.flatnonzero(back & (x >= toe - depth) & (x <= toe + depth))
    if not start.size:
        return 0.0
    k = start[0]
    while k + 1 < x.size and back[k + 1]:
        k += 1
    return float(x[k] - toe)
