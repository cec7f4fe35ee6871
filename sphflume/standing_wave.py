"""A standing wave in a closed tank: the first sloshing mode, eta = a cos(k x) sin(omega t)
with k = pi / L, started at the instant its surface is flat and its velocity largest
(the linear potential flow of Lamb 1932, Hydrodynamics, art. 227; the SPH test of
Colagrossi et al. 2013, Phys. Rev. E 87, 023302). It needs no surface shape, so the
lattice starts regular and hydrostatic, and it is a transient: its amplitude at a fixed
time depends on the time step, which a steady profile hardly does.

What is measured is the mode's amplitude A(t) = (2 / L) sum_a V_a cos(k x_a) over the
water (the volume-weighted first moment, exact for the linear mode, smooth in the
particle positions: no surface has to be found), against linear theory:
omega^2 = g k tanh(k H), decaying as exp(-2 nu k^2 t) (Lamb art. 348, a free-slip
bottom; no-slip walls add their boundary layers' damping)."""

import numpy as np
from scipy.optimize import curve_fit

from .particles import FLUID


class StandingWave:
    """The first mode of a tank of length L and still depth H, amplitude a."""

    key, file = "waves", "wave.csv"  # the runner's per-step record and its table

    def __init__(self, case):
        self.a = float(case.flow.wave_amplitude)
        self.length, self.depth = float(case.flume.length), float(case.flow.depth)
        self.k = np.pi / self.length
        g = float(case.fluid.gravity)
        self.omega = float(np.sqrt(g * self.k * np.tanh(self.k * self.depth)))
        self.decay = 2.0 * float(case.fluid.nu) * self.k ** 2  # Lamb art. 348
        self.volume = case.m / case.fluid.rho0

    @property
    def period(self):
        return 2.0 * np.pi / self.omega

    def start_velocity(self, pos, bed):
        """u, v of the linear mode at its flat-surface instant (eta rising at x = 0): the
        gradient of phi = (a omega / k) cos(k x) cosh(k z) / sinh(k H), z the height above
        the bed. Its pressure is then hydrostatic (d phi / dt = 0)."""
        x, z = pos[:, 0], pos[:, 1] - bed  # z: height above the bed
        s = self.a * self.omega / np.sinh(self.k * self.depth)
        u = -s * np.sin(self.k * x) * np.cosh(self.k * z)
        v = s * np.cos(self.k * x) * np.sinh(self.k * z)
        return np.column_stack([u, v])

    def amplitude(self, parts):
        """A(t): the water's first cosine moment, (2 / L) sum V_a cos(k x_a)."""
        water = parts.kind == FLUID
        return float(2.0 / self.length * self.volume * np.cos(self.k * parts.pos[water, 0]).sum())

    def linear(self, t):
        """A(t) of linear theory: a exp(-2 nu k^2 t) sin(omega t)."""
        t = np.asarray(t, float)
        return self.a * np.exp(-self.decay * t) * np.sin(self.omega * t)

    def rows(self, t, parts):
        """This instant's row of wave.csv."""
        return [dict(t=t, amplitude=self.amplitude(parts), linear=float(self.linear(t)))]


def fit(t, amplitude):
    """(a, omega, decay, phase) of a exp(-decay t) sin(omega t + phase) fitted to A(t) by
    least squares (scipy), from the record's largest |A| and its zero crossings as the
    first guess; None for fewer than 8 samples or a fit that does not converge."""
    t, amplitude = np.asarray(t, float), np.asarray(amplitude, float)
    if t.size < 8:
        return None
    a0 = float(np.max(np.abs(amplitude)))
    # the first guess of omega: from the zero crossings, half a period apart
    sign = np.sign(amplitude[1:])  # A(0) = 0 is not a crossing
    cross = t[2:][np.diff(sign) != 0]
    w0 = np.pi / float(np.mean(np.diff(cross))) if cross.size > 1 else np.pi / max(t[-1], 1e-9)

    def model(t, a, w, g, ph):
        return a * np.exp(-g * t) * np.sin(w * t + ph)

    try:
        p, _ = curve_fit(model, t, amplitude, p0=[a0, w0, 0.0, 0.0], maxfev=20000)
    except RuntimeError:
        return None
    return dict(a=float(p[0]), omega=float(p[1]), decay=float(p[2]), phase=float(p[3]))


def wave_summary(wave, table):
    """summary.json's `standing_wave`: the fitted period and decay rate of A(t) (the
    table of wave.csv) against linear theory and Lamb's viscous decay."""
    t, amp = table["t_s"].to_numpy(), table["amplitude_m"].to_numpy()
    f = fit(t, amp)
    s = dict(amplitude_m=wave.a, period_linear_s=wave.period, decay_lamb_per_s=wave.decay,
             rms_vs_linear_m=float(np.sqrt(np.mean((amp - wave.linear(t)) ** 2))),
             reference="linear theory, omega^2 = g k tanh(k H), decay 2 nu k^2 (Lamb 1932)")
    if f is not None:
        s.update(period_s=2 * np.pi / f["omega"], period_error=2 * np.pi / f["omega"] / wave.period - 1,
                 decay_per_s=f["decay"], fitted_amplitude_m=f["a"])
    return s
