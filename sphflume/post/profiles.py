"""Vertical profiles: where a section is sampled, error norms against a reference, and
the least-squares fit of the power law eq. (21) (the paper's Fig. 7)."""

import numpy as np
from scipy.optimize import minimize_scalar

from ..hydraulics import power_law_profile


def profile_errors(u, u_ref):
    """Relative L2 error over the depth and the largest error relative to max |u_ref|."""
    u, u_ref = np.asarray(u), np.asarray(u_ref)
    ok = np.isfinite(u)
    e = u[ok] - u_ref[ok]
    l2 = float(np.sqrt((e ** 2).sum() / (u_ref[ok] ** 2).sum()))
    return l2, float(np.abs(e).max() / np.abs(u_ref[ok]).max())


def profile_points(x, depth, dx, bed=0.0):
    """Sample heights of a vertical profile: the particle-row centres (j + 1/2) dx."""
    n = max(int(round(depth / dx)), 1)
    y = (np.arange(n) + 0.5) * dx
    return np.column_stack([np.full(n, x), bed + y]), y


def power_law_amplitude(y, u, depth, m):
    """The U_max that fits eq. (21) of index m to a profile best in least squares,
    sum u phi / sum phi^2 with phi = (y/d)^(1/m) (the profile's own surface value
    lies between samples, so it is fitted rather than read)."""
    y, u = np.asarray(y, float), np.asarray(u, float)
    ok = np.isfinite(u) & (y > 0)
    phi = np.clip(y[ok] / depth, 0.0, 1.0) ** (1.0 / m)
    return float((u[ok] * phi).sum() / (phi * phi).sum())


def fit_power_law(y, u, depth):
    """Least-squares fit of eq. (21), u = U_max (y/d)^(1/m), to a computed profile
    (the paper's Fig. 7): m in [1, 50], U_max by power_law_amplitude for each m.
    Returns (m, U_max)."""
    y, u = np.asarray(y, float), np.asarray(u, float)
    ok = np.isfinite(u) & (y > 0)
    y, u = y[ok], u[ok]

    def cost(m):
        return float(((u - power_law_profile(y, depth, power_law_amplitude(y, u, depth, m), m))
                      ** 2).sum())
    res = minimize_scalar(cost, bounds=(1.0, 50.0), method="bounded", options=dict(xatol=1e-6))
    return float(res.x), power_law_amplitude(y, u, depth, res.x)
