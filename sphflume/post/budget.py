"""The shear-stress budget of a channel flow from particle samples: what the flow
carries against what a uniform flow needs."""

import numpy as np


def shear_stress_budget(y, u, v, nu_t, depth, dx, nu, g_s0):
    """The shear-stress budget of a channel flow, per unit density, in bins of height dx
    above the bed: resolved Reynolds stress -<u'v'>, the SPS stress <nu_T> dU/dy
    (the xy entry of eq. 3 for a parallel flow), the viscous stress nu0 dU/dy, and what a
    uniform flow carries, g S0 (d - y) (the momentum balance d tau/dy = -rho g S0 behind
    eqs. 20 and 21; u*^2 (1 - y/d) with u* = sqrt(g d S0)). A uniform flow has
    total = uniform at every height; where the total falls short the flow above
    accelerates and the flow below brakes. y, u, v, nu_t are samples (particles of one or
    many snapshots within a reach); fluctuations are taken about each bin's mean.
    Returns a dict of arrays over the bins."""
    y, u, v, nu_t = (np.asarray(a, float) for a in (y, u, v, nu_t))
    nb = max(int(round(depth / dx)), 1)
    b = np.floor(y / dx).astype(np.int64)
    ok = (b >= 0) & (b < nb)
    b, u, v, nu_t = b[ok], u[ok], v[ok], nu_t[ok]
    n = np.bincount(b, minlength=nb).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        um = np.bincount(b, u, nb) / n
        vm = np.bincount(b, v, nb) / n
        uv = np.bincount(b, (u - um[b]) * (v - vm[b]), nb) / n
        ntm = np.bincount(b, nu_t, nb) / n
    yc = (np.arange(nb) + 0.5) * dx
    dudy = np.gradient(um, yc) if nb > 1 else np.zeros(nb)
    out = dict(y=yc, samples=n, u=um, nu_t=ntm, reynolds=-uv, sps=ntm * dudy,
               viscous=nu * dudy, uniform=g_s0 * (depth - yc))
    out["total"] = out["reynolds"] + out["sps"] + out["viscous"]
    return out


def carried_fraction(budget, h, depth):
    """Share of the uniform flow's shear stress the flow carries, sum(total) /
    sum(uniform) over the bins clear of the bed's and the surface's kernel layers
    (2h < y < d - 2h: there the wall function, the dummies and the truncated support
    act instead of a stress)."""
    y = budget["y"]
    core = (y > 2 * h) & (y < depth - 2 * h) & np.isfinite(budget["total"])
    if not core.any():
        core = np.isfinite(budget["total"])
    return float(budget["total"][core].sum() / budget["uniform"][core].sum())
