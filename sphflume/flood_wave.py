"""A flood wave: the discharge fed to a uniform flow rises (inflow.hydrograph), and the
rise travels down the flume. Its celerity is measured from water_level.csv: at each
column the time its discharge q (and its level eta), smoothed over 0.5 s, first crosses
the middle between its value before the rise and its largest after it; a straight line
through those times over the middle half of the flume gives the celerity of the rise's
middle.

Against it stand:
- the kinematic wave (Lighthill & Whitham 1955, Proc. R. Soc. Lond. A 229, 281): the
  celerity c = dq/dD of the case's own uniform-flow law (3 U for eq. 20), at the base
  depth and at the depth of the rise's middle;
- the diffusion wave (Hayami 1951; the linearised Saint-Venant equations without inertia),
  dq/dt + c dq/dx = K d^2q/dx^2 with K = q / (2 S0), fed the inlet's q(t): the same
  measure applied to its solution q(x, t) = q0 + int (q_in - q0)(tau) k(x, t - tau) dtau,
  k(x, s) = x / (2 sqrt(pi K s^3)) exp(-(x - c s)^2 / (4 K s)), with c and K at the
  rise's middle. Where the flume is short against c / K, diffusion carries the rise's
  middle ahead of c, and this is the celerity to compare with."""

import numpy as np
import pandas as pd
from scipy.optimize import brentq

SMOOTH_S = 0.5  # the running mean over which each column's series is smoothed


def _half_rise_times(series, t_rise):
    """(x, t) of each column's first crossing of the middle of its rise after t_rise
    (series: a DataFrame indexed by t, one column per x)."""
    t = series.index.to_numpy()
    dt = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    s = series.rolling(max(int(round(SMOOTH_S / dt)), 1), center=True, min_periods=1).mean()
    before, after = s[t <= t_rise].mean(), s[t > t_rise].max()
    out = []
    for j, x in enumerate(s.columns):
        v, half = s.iloc[:, j].to_numpy(), before.iloc[j] + 0.5 * (after.iloc[j] - before.iloc[j])
        k = np.flatnonzero((v[1:] >= half) & (v[:-1] < half) & (t[1:] > t_rise))
        if k.size and after.iloc[j] > before.iloc[j]:
            k = k[0]
            out.append((float(x), t[k] + (half - v[k]) / (v[k + 1] - v[k]) * (t[k + 1] - t[k])))
    return np.array(out).reshape(-1, 2)


def celerity(times, x0, x1):
    """The slope dx/dt of the arrival times over x0 <= x <= x1 (least squares); None for
    fewer than 3 columns."""
    sel = (times[:, 0] >= x0) & (times[:, 0] <= x1)
    if sel.sum() < 3:
        return None
    return float(np.polyfit(times[sel, 1], times[sel, 0], 1)[0])


def diffusion_wave(t, q_in, x, c, k):
    """q(x, t) - q0 of the diffusion wave fed q_in(t) - q0 at x = 0 (Hayami's kernel)."""
    dt = t[1] - t[0]
    out = np.zeros_like(t)
    for i in range(2, t.size):
        s = t[i] - t[:i]
        kern = x / (2 * np.sqrt(np.pi * k * s ** 3)) * np.exp(-(x - c * s) ** 2 / (4 * k * s))
        out[i] = np.trapezoid(kern * q_in[:i], dx=dt)
    return out


class FloodWave:
    """The rise of a case's inflow.hydrograph and what it should travel at."""

    def __init__(self, case):
        self.case = case
        hg = np.asarray(case.inflow.hydrograph, float)
        self.hydrograph, self.depth = hg, float(case.flow.depth)
        self.q0 = hg[0, 1] * self.depth
        self.q_peak = hg[:, 1].max() * self.depth
        up = np.flatnonzero(hg[:, 1] > hg[0, 1])
        self.t_rise = float(hg[up[0] - 1, 0]) if up.size else float(hg[-1, 0])
        self.length = float(case.flume.length)

    def normal_depth(self, q):
        """The depth D whose uniform flow carries q (the case's law)."""
        law = self.case.uniform_discharge
        return brentq(lambda D: law(D) - q, 0.2 * self.depth, 5.0 * self.depth)

    def summary(self, table):
        """summary.json's `flood_wave`, from water_level.csv's table."""
        c = self.case
        x0, x1 = 0.25 * self.length, 0.75 * self.length
        q = table.pivot(index="t_s", columns="x_m", values="q_m2_per_s")
        eta = table.pivot(index="t_s", columns="x_m", values="eta_m")
        t_q = _half_rise_times(q, self.t_rise)
        mid_q = 0.5 * (self.q0 + self.q_peak)
        d_mid = self.normal_depth(mid_q)
        c_mid, k_mid = c.kinematic_celerity(d_mid), mid_q / (2 * c.flume.slope)
        t = np.arange(0.0, float(q.index.max()) + 1e-9, 0.02)
        fed = np.interp(t, self.hydrograph[:, 0], self.hydrograph[:, 1]) * self.depth - self.q0
        xs = np.linspace(x0, x1, 7)
        theory = pd.DataFrame({x: diffusion_wave(t, fed, x, c_mid, k_mid) for x in xs}, index=t)
        measured = celerity(t_q, x0, x1)
        hayami = celerity(_half_rise_times(theory, self.t_rise), x0, x1)
        return dict(
            discharge_base_m2_per_s=self.q0, discharge_peak_m2_per_s=self.q_peak,
            reach_m=[x0, x1], celerity_m_per_s=measured,
            celerity_from_level_m_per_s=celerity(_half_rise_times(eta, self.t_rise), x0, x1),
            kinematic_celerity_base_m_per_s=c.kinematic_celerity(self.depth),
            kinematic_celerity_mid_m_per_s=c_mid, depth_mid_m=d_mid,
            diffusion_wave_celerity_m_per_s=hayami, diffusivity_m2_per_s=k_mid,
            celerity_over_diffusion_wave=(measured / hayami if measured and hayami else None),
            kinematic_wave_number=c.fluid.gravity * c.flume.slope * self.length
            / (self.q0 / self.depth) ** 2,
            reference="kinematic wave c = dq/dD of the uniform law (Lighthill & Whitham "
                      "1955); diffusion wave with K = q / (2 S0) (Hayami 1951)")
