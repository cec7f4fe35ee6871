"""The paper's convergence measure (eqs. 22-27): profiles of three runs at resolutions
h1 > h2 > h3 (particle spacings or time steps), their differences E at 40 points over
the depth, the order CR, and the Richardson-extrapolated profile."""

import numpy as np

POINTS = 40  # the paper's "40 points from each subfigure"


def on_common_points(y, u, depth, n=POINTS):
    """A profile resampled at n points (k + 1/2) d / n over the depth (linear between
    its samples, held at its end values beyond them); returns (y_common, u)."""
    yc = (np.arange(n) + 0.5) * depth / n
    y, u = np.asarray(y, float), np.asarray(u, float)
    ok = np.isfinite(u)
    return yc, np.interp(yc, y[ok], u[ok])


def order(h, u):
    """CR of eq. (22) from three profiles u[0..2] at resolutions h[0] > h[1] > h[2] on the
    same points: E_01 / E_12 = ((h0 - h1) / (h1 - h2))^CR, E the RMS difference of the
    consecutive profiles (eq. 24: 2^CR for halved steps). Returns (CR, E_01, E_12)."""
    h = np.asarray(h, float)
    u = [np.asarray(x, float) for x in u]
    e01 = float(np.sqrt(np.mean((u[0] - u[1]) ** 2)))
    e12 = float(np.sqrt(np.mean((u[1] - u[2]) ** 2)))
    ratio = (h[0] - h[1]) / (h[1] - h[2])
    if e12 == 0.0 or e01 == 0.0:
        return float("nan"), e01, e12
    return float(np.log(e01 / e12) / np.log(ratio)), e01, e12


def richardson(h, u, cr):
    """The profile extrapolated to h -> 0 from the two finest runs with order cr:
    u2 + (u2 - u1) / ((h1/h2)^cr - 1)."""
    r = float(h[1]) / float(h[2])
    u1, u2 = np.asarray(u[1], float), np.asarray(u[2], float)
    return u2 + (u2 - u1) / (r ** cr - 1.0)
