"""Post-processing: kernel interpolation of particle fields, the analytical
profiles, error norms."""

import numpy as np
from numba import njit, prange
from scipy.spatial import cKDTree

from .kernel import SUPPORT, w


@njit(cache=True, parallel=True)
def _interp(px, py, vol, f, qx, qy, nbr_ptr, nbr_idx, h, linear):
    nq = qx.shape[0]
    nf = f.shape[1]
    out = np.full((nq, nf), np.nan)
    for q in prange(nq):
        # moments of the kernel-weighted least-squares fit f = c0 + c1 dx + c2 dy
        A = np.zeros((3, 3))
        B = np.zeros((3, nf))
        for k in range(nbr_ptr[q], nbr_ptr[q + 1]):
            b = nbr_idx[k]
            dx = px[b] - qx[q]
            dy = py[b] - qy[q]
            wk = vol[b] * w(np.sqrt(dx * dx + dy * dy), h)
            basis = (1.0, dx, dy)
            for i in range(3):
                for j in range(3):
                    A[i, j] += wk * basis[i] * basis[j]
                for c in range(nf):
                    B[i, c] += wk * basis[i] * f[b, c]
        if A[0, 0] <= 0.0:
            continue
        if linear and abs(np.linalg.det(A)) > 1e-12 * A[0, 0] ** 3 * h ** 4:
            sol = np.linalg.solve(A, B)
            for c in range(nf):
                out[q, c] = sol[0, c]
        else:
            for c in range(nf):
                out[q, c] = B[0, c] / A[0, 0]
    return out


def interpolate(pos, vol, fields, points, h, method="shepard"):
    """Kernel interpolation of particle fields (N, k) onto points (M, 2).

    method 'shepard': sum_b V_b f_b W / sum_b V_b W (Shepard-normalised eq. 13).
    method 'mls': first-order (linear) moving least squares with the same kernel,
    exact for linear fields, so a profile is not biased next to a boundary where
    the kernel is cut off. Points with no particle within 2h get NaN."""
    fields = np.asarray(fields, float)
    if fields.ndim == 1:
        fields = fields[:, None]
    tree = cKDTree(pos)
    lists = tree.query_ball_point(points, SUPPORT * h)
    ptr = np.zeros(len(lists) + 1, np.int64)
    ptr[1:] = np.cumsum([len(x) for x in lists])
    idx = np.fromiter((i for x in lists for i in x), np.int64, ptr[-1])
    return _interp(np.ascontiguousarray(pos[:, 0]), np.ascontiguousarray(pos[:, 1]),
                   np.asarray(vol, float), fields, np.ascontiguousarray(points[:, 0]),
                   np.ascontiguousarray(points[:, 1]), ptr, idx, h, method == "mls")


def laminar_profile(y, depth, u_max):
    """Eq. (20): U / U_max = 2 [y/d - (y/d)^2 / 2], U_max = g S0 d^2 / (2 nu0)."""
    eta = np.clip(np.asarray(y) / depth, 0.0, 1.0)
    return u_max * 2.0 * (eta - 0.5 * eta ** 2)


def hydrostatic(y, surface, rho0, g):
    return rho0 * g * np.maximum(surface - np.asarray(y), 0.0)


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


def grid_points(x0, x1, y0, y1, spacing):
    """Cell-centred points of a regular grid (for Fig. 3-style field maps); returns
    (points (M, 2), shape (ny, nx)) so that values.reshape(shape) is an image."""
    xs = np.arange(x0 + spacing / 2, x1, spacing)
    ys = np.arange(y0 + spacing / 2, y1, spacing)
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel(), Y.ravel()]), X.shape


def power_law_profile(y, depth, u_max, m=6.0):
    """Eq. (21): U / U_max = (y/d)^(1/m); m = 6 for a smooth bed (Cheng 2007)."""
    eta = np.clip(np.asarray(y, float) / depth, 0.0, 1.0)
    return u_max * eta ** (1.0 / m)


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
    from scipy.optimize import minimize_scalar
    y, u = np.asarray(y, float), np.asarray(u, float)
    ok = np.isfinite(u) & (y > 0)
    y, u = y[ok], u[ok]

    def cost(m):
        return float(((u - power_law_profile(y, depth, power_law_amplitude(y, u, depth, m), m))
                      ** 2).sum())
    res = minimize_scalar(cost, bounds=(1.0, 50.0), method="bounded", options=dict(xatol=1e-6))
    return float(res.x), power_law_amplitude(y, u, depth, res.x)


def log_law_profile(y, u_star, nu, kappa=0.41, b=5.2):
    """Smooth-wall law of the wall in wall units: u+ = y+ in the viscous sublayer,
    u+ = ln(y+)/kappa + B above the crossing of the two (y+ = 11.1 for kappa = 0.41,
    B = 5.2), u* = sqrt(g d S0)."""
    yp = np.maximum(np.asarray(y, float) * u_star / nu, 1e-12)
    return u_star * np.maximum(np.minimum(yp, np.log(yp) / kappa + b), 0.0)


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
