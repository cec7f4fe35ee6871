"""SPH operators on a CSR neighbour list (numba).

Conventions: r_ab = r_a - r_b, grad_a W_ab = r_ab * F_ab with F_ab = (dW/dr)/r <= 0,
V_b = m / rho_b. Every loop runs over particles in parallel, pairs inside.
"""

import numpy as np
from numba import njit, prange

from .kernel import w
from .particles import (
    DUMMY,
    FLUID,
    INFLOW_DUMMY,
    INFLOW_WALL,
    INLET,
    MIRROR,
    OUTFLOW,
    WALL,
)

ETA2 = 0.01  # eta^2 / h^2 in eqs. (18)-(19): keeps r -> 0 finite


@njit(cache=True, inline="always")
def _flowing(k):
    """Fluid, outflow and inlet particles and mirror ghosts: those that carry the
    flow's velocity."""
    return k == FLUID or k == OUTFLOW or k == INLET or k == MIRROR


def geometry(indptr, jj, rx, ry, fij, vol):
    """Position divergence div r (= 2 inside a 2D fluid, Lee et al. 2008), the
    first-order kernel-gradient correction L = M^-1 with
    M = sum_b V_b grad W_ab (x) (r_b - r_a) (Bonet & Lok 1999), as (N, 4) row-major
    2x2 matrices, and the unit outward normal -grad C / |grad C| (0 if grad C = 0).
    The volumes must be those the corrected operators use, or L M != I."""
    n = indptr.shape[0] - 1
    divr, L, nrm = np.empty(n), np.empty((n, 4)), np.empty((n, 2))
    geometry_update(indptr, jj, rx, ry, fij, vol, np.ones(n, np.bool_), divr, L, nrm)
    return divr, L, nrm


@njit(cache=True, parallel=True)
def geometry_update(indptr, jj, rx, ry, fij, vol, rows, divr, L, nrm):
    """geometry() in place, at the particles where `rows` is True (those whose
    neighbours' volumes changed)."""
    n = indptr.shape[0] - 1
    for a in prange(n):
        if not rows[a]:
            continue
        m00 = 0.0
        m01 = 0.0
        m11 = 0.0
        cx = 0.0
        cy = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            v = vol[jj[k]] * fij[k]
            cx += v * rx[k]
            cy += v * ry[k]
            m00 -= v * rx[k] * rx[k]
            m01 -= v * rx[k] * ry[k]
            m11 -= v * ry[k] * ry[k]
        divr[a] = m00 + m11
        gc = np.sqrt(cx * cx + cy * cy)
        nrm[a, 0] = -cx / gc if gc > 1e-12 else 0.0
        nrm[a, 1] = -cy / gc if gc > 1e-12 else 0.0
        det = m00 * m11 - m01 * m01
        # a sparse kernel (a particle sticking out of the surface) gives an ill-conditioned
        # M whose inverse amplifies noise: fall back to no correction (a flat surface has
        # det M ~ 0.5, a full kernel 1)
        if det > 0.25 and m00 > 0.25 and m11 > 0.25:
            L[a, 0] = m11 / det
            L[a, 1] = -m01 / det
            L[a, 2] = -m01 / det
            L[a, 3] = m00 / det
        else:
            L[a, 0] = 1.0
            L[a, 1] = 0.0
            L[a, 2] = 0.0
            L[a, 3] = 1.0


@njit(cache=True, parallel=True)
def kernel_sum(indptr, jj, wij, f, where):
    """sum_b f_b W_ab over each particle's neighbours (self excluded), for the columns
    of f (N, k), at the particles where `where` is True (0 elsewhere)."""
    n = indptr.shape[0] - 1
    nc = f.shape[1]
    out = np.zeros((n, nc))
    for a in prange(n):
        if not where[a]:
            continue
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            for c in range(nc):
                out[a, c] += wij[k] * f[b, c]
    return out


@njit(cache=True, parallel=True)
def kernel_gradient_sum(indptr, jj, rx, ry, fij, f):
    """sum_b f_b grad_a W_ab over each particle's neighbours (kernel_sum's gradient twin).
    With f = V on a mirror bed's ghosts, 0 elsewhere, it is -grad(gamma) of the fluid
    fraction gamma; over a flat bed sum_a V_a |grad gamma_a| is half the bed length
    (gamma is 1/2 on the bed)."""
    n = indptr.shape[0] - 1
    out = np.zeros((n, 2))
    for a in prange(n):
        gx = 0.0
        gy = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            c = f[jj[k]] * fij[k]
            gx += c * rx[k]
            gy += c * ry[k]
        out[a, 0] = gx
        out[a, 1] = gy
    return out


@njit(cache=True, parallel=True)
def any_neighbour(indptr, jj, mask):
    """True where the particle or one of its neighbours is in mask."""
    n = indptr.shape[0] - 1
    out = mask.copy()
    for a in prange(n):
        if out[a]:
            continue
        for k in range(indptr[a], indptr[a + 1]):
            if mask[jj[k]]:
                out[a] = True
                break
    return out


@njit(cache=True, parallel=True)
def summation_density(indptr, wij, m, h):
    """Summation density eq. (14), rho_a = sum_b m_b W_ab (self included)."""
    n = indptr.shape[0] - 1
    rho = np.empty(n)
    w0 = w(0.0, h)
    for a in prange(n):
        s = w0
        for k in range(indptr[a], indptr[a + 1]):
            s += wij[k]
        rho[a] = m * s
    return rho


@njit(cache=True, parallel=True)
def shepard_fluid_average(indptr, jj, wij, kind, field, n_boundary):
    """The Shepard average sum_b f_b W_ab / sum_b W_ab of a field (N, k) over the flowing
    neighbours of each WALL / DUMMY particle in [0, n_boundary): the fluid's value beside
    the wall. Returns (average, found); a wall particle with no flowing neighbour keeps
    its own value, found False."""
    out = field.copy()
    found = np.zeros(field.shape[0], np.bool_)
    for a in prange(n_boundary):
        if kind[a] != WALL and kind[a] != DUMMY:
            continue
        sw = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            if _flowing(kind[jj[k]]):
                sw += wij[k]
        if sw > 0.0:
            found[a] = True
            for c in range(field.shape[1]):
                s = 0.0
                for k in range(indptr[a], indptr[a + 1]):
                    b = jj[k]
                    if _flowing(kind[b]):
                        s += field[b, c] * wij[k]
                out[a, c] = s / sw
    return out, found


def shepard_fluid_velocity(indptr, jj, wij, kind, vel, wall_vel, mode, n_boundary):
    """Velocity the bed/wall particles present to the viscous term (eq. 19).

    mode 0: their own velocity (the paper: zero, no-slip by stagnant particles).
    mode 1: Adami et al. (2012) extrapolation 2 u_wall - u~, u~ the Shepard
            average of the surrounding fluid, so that no-slip holds on the wall face.
    Only particles [0, n_boundary) of kind WALL / DUMMY are changed.
    """
    out = vel.copy()
    if mode == 0:
        return out
    avg, found = shepard_fluid_average(indptr, jj, wij, kind, vel, n_boundary)
    out[found] = 2.0 * wall_vel[found] - avg[found]
    return out


@njit(cache=True, parallel=True)
def scalar_diffusion(indptr, jj, r, fij, vol, coeff, phi, kind, h):
    """div(K grad phi) of a scalar in Morris et al.'s (1997) form of eq. (19),
    sum_b V_b (K_a + K_b) (phi_a - phi_b) r_ab^2 F_ab / (r_ab^2 + eta^2), for FLUID and
    OUTFLOW particles (zero for all others). Neighbours of zero volume (dry walls) add
    nothing; the boundary's phi is whatever the caller gave it."""
    n = indptr.shape[0] - 1
    out = np.zeros(n)
    eta2 = ETA2 * h * h
    for a in prange(n):
        if kind[a] != FLUID and kind[a] != OUTFLOW:
            continue
        s = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            rr = r[k] * r[k]
            s += vol[b] * (coeff[a] + coeff[b]) * (phi[a] - phi[b]) * rr * fij[k] / (rr + eta2)
        out[a] = s
    return out


@njit(cache=True, parallel=True)
def predictor_acceleration(indptr, jj, rx, ry, r, fij, m, rho, vel_b, kind, nu, h, gx, gy,
                           T=None):
    """g + nu0 lap(u), the laminar viscous term eq. (19) (Morris et al. 1997), plus, if
    T (tau/rho as (xx, xy, yy) rows) is given, the SPS stress divergence eq. (17),
    sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad_a W_ab with tau = rho T; for FLUID
    particles, zero for all others. vel_b holds the velocities that boundary particles
    present (see shepard_fluid_velocity)."""
    n = indptr.shape[0] - 1
    acc = np.zeros((n, 2))
    eta2 = ETA2 * h * h
    for a in prange(n):
        if kind[a] != FLUID:
            continue
        ax = 0.0
        ay = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            c = 4.0 * m * nu * (r[k] * r[k] * fij[k]) / ((rho[a] + rho[b]) * (r[k] * r[k] + eta2))
            ax += c * (vel_b[a, 0] - vel_b[b, 0])
            ay += c * (vel_b[a, 1] - vel_b[b, 1])
            if T is not None:
                cxx = T[a, 0] / rho[a] + T[b, 0] / rho[b]
                cxy = T[a, 1] / rho[a] + T[b, 1] / rho[b]
                cyy = T[a, 2] / rho[a] + T[b, 2] / rho[b]
                wx = m * rx[k] * fij[k]
                wy = m * ry[k] * fij[k]
                ax += cxx * wx + cxy * wy
                ay += cxy * wx + cyy * wy
        acc[a, 0] = gx + ax
        acc[a, 1] = gy + ay
    return acc


def divergence(indptr, jj, rx, ry, fij, vol, L, vel):
    """Velocity divergence, the trace of the corrected velocity gradient: exact for
    linear fields, unlike eq. (16) whose zeroth-order error grows with |u|."""
    G = velocity_gradient(indptr, jj, rx, ry, fij, vol, L, vel)
    return G[:, 0] + G[:, 3]


@njit(cache=True, inline="always")
def _velocity_gradient_sums(indptr, jj, rx, ry, fij, vol, vel, a, kind, fluid_only):
    """sum_b V_b (u_b - u_a) (x) grad W_ab as (du_x, du_y, dv_x, dv_y) sums, over all
    neighbours or, if fluid_only, over the FLUID / OUTFLOW / INLET ones."""
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    for k in range(indptr[a], indptr[a + 1]):
        b = jj[k]
        if fluid_only and not _flowing(kind[b]):
            continue
        t0, t1, t2, t3 = _gradient_terms(rx, ry, fij, vol, vel, a, b, k)
        s0 += t0
        s1 += t1
        s2 += t2
        s3 += t3
    return s0, s1, s2, s3


@njit(cache=True, inline="always")
def _gradient_terms(rx, ry, fij, vol, vel, a, b, k):
    """Pair k's terms of _velocity_gradient_sums: V_b (u_b - u_a) (x) grad W_ab."""
    cu = vol[b] * (vel[b, 0] - vel[a, 0]) * fij[k]
    cv = vol[b] * (vel[b, 1] - vel[a, 1]) * fij[k]
    return cu * rx[k], cu * ry[k], cv * rx[k], cv * ry[k]


@njit(cache=True, inline="always")
def _corrected(L, a, s):
    """The corrected gradient L_a s of particle a's sums s (_velocity_gradient_sums):
    (du/dx, du/dy, dv/dx, dv/dy)."""
    return (L[a, 0] * s[0] + L[a, 1] * s[1], L[a, 2] * s[0] + L[a, 3] * s[1],
            L[a, 0] * s[2] + L[a, 1] * s[3], L[a, 2] * s[2] + L[a, 3] * s[3])


@njit(cache=True, parallel=True)
def source_divergence(indptr, jj, rx, ry, fij, vol, L, vel, kind):
    """The divergence the PPE source takes, in one pass: the fluid's own (the trace of
    the corrected gradient, as divergence); at a boundary particle, the divergence seen
    from the fluid only, the corrected trace of L sum_fluid V_b (u_b - u_a) (x) grad W,
    which measures the fluid's flux towards it (the other walls, a piston sliding over a
    resting bed, would otherwise enter as a spurious U_feed/dx divergence); 0 at the
    other flowing particles (outflow, inlet, ghosts)."""
    n = indptr.shape[0] - 1
    out = np.zeros(n)
    for a in prange(n):
        if kind[a] == FLUID:
            g = _corrected(L, a, _velocity_gradient_sums(indptr, jj, rx, ry, fij, vol, vel, a,
                                                         kind, False))
            out[a] = g[0] + g[3]
        elif not _flowing(kind[a]):
            s = _velocity_gradient_sums(indptr, jj, rx, ry, fij, vol, vel, a, kind, True)
            out[a] = s[0] * L[a, 0] + s[1] * L[a, 1] + s[2] * L[a, 2] + s[3] * L[a, 3]
    return out


@njit(cache=True, parallel=True)
def gradient_corrected(indptr, jj, rx, ry, fij, vol, L, f):
    """Kernel-gradient-corrected difference gradient, L_a sum_b V_b (f_b - f_a) grad W:
    exact for linear fields and free of the background-pressure error of eq. (15)."""
    n = indptr.shape[0] - 1
    out = np.empty((n, 2))
    for a in prange(n):
        gx = 0.0
        gy = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            c = vol[b] * (f[b] - f[a]) * fij[k]
            gx += c * rx[k]
            gy += c * ry[k]
        out[a, 0] = L[a, 0] * gx + L[a, 1] * gy
        out[a, 1] = L[a, 2] * gx + L[a, 3] * gy
    return out


@njit(cache=True, parallel=True)
def gradient_symmetric(indptr, jj, rx, ry, fij, m, rho, f):
    """Momentum-conserving pressure gradient eq. (15):
    (grad P / rho)_a = sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab."""
    n = indptr.shape[0] - 1
    out = np.empty((n, 2))
    for a in prange(n):
        gx = 0.0
        gy = 0.0
        fa = f[a] / (rho[a] * rho[a])
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            c = m * (fa + f[b] / (rho[b] * rho[b])) * fij[k]
            gx += c * rx[k]
            gy += c * ry[k]
        out[a, 0] = gx
        out[a, 1] = gy
    return out


@njit(cache=True, parallel=True)
def velocity_gradient(indptr, jj, rx, ry, fij, vol, L, vel):
    """Corrected velocity gradient G[a] = (du/dx, du/dy, dv/dx, dv/dy)."""
    n = indptr.shape[0] - 1
    out = np.empty((n, 4))
    none = np.zeros(1, np.int8)
    for a in prange(n):
        out[a, 0], out[a, 1], out[a, 2], out[a, 3] = _corrected(
            L, a, _velocity_gradient_sums(indptr, jj, rx, ry, fij, vol, vel, a, none, False))
    return out


@njit(cache=True, parallel=True)
def xsph_and_shift(indptr, jj, rx, ry, wij, fij, m, rho, vol, L, vel, kind, surf_normal,
                   eps, shift_a, h, dx, dt, w_dx):
    """Per FLUID particle: the XSPH velocity correction (Monaghan 1992),
    eps sum_b m_b/rho_ab (u_b - u_a) W_ab, and the Fickian shifting displacement
    dr = -D grad C with D = A h |u| dt (Skillen et al. 2013; it vanishes at rest, where
    the D = A h^2 of Lind et al. 2012 stirs still water), with the tensile term of
    Lind et al. (2012);
    particles at or near the free surface (surf_normal != 0) shift only along the
    surface (Lind et al. 2012): there grad C is mostly the kernel truncation, and its
    normal part would lift the rows below the surface into it.
    The shift is capped at 0.2 dx. In the same pass over the pairs, the corrected
    velocity gradient G at every particle (as velocity_gradient), which carries the
    velocity to the shifted position."""
    n = indptr.shape[0] - 1
    dv = np.zeros((n, 2))
    ds = np.zeros((n, 2))
    G = np.empty((n, 4))
    none = np.zeros(1, np.int8)
    for a in prange(n):
        if kind[a] != FLUID:
            G[a, 0], G[a, 1], G[a, 2], G[a, 3] = _corrected(
                L, a, _velocity_gradient_sums(indptr, jj, rx, ry, fij, vol, vel, a, none, False))
            continue
        # one loop over the neighbours for the gradient's sums and XSPH's and the
        # shift's (each sum in the same order as alone)
        s0, s1, s2, s3, xs, ys, cx, cy = _gradient_xsph_shift_sums(
            indptr, jj, rx, ry, wij, fij, m, rho, vol, vel, w_dx, a)
        G[a, 0], G[a, 1], G[a, 2], G[a, 3] = _corrected(L, a, (s0, s1, s2, s3))
        dv[a, 0], dv[a, 1] = eps * xs, eps * ys
        ds[a, 0], ds[a, 1] = _shift(cx, cy, vel, surf_normal, shift_a, h, dx, dt, a)
    return dv, ds, G


@njit(cache=True, parallel=True)
def clip_to_neighbours(indptr, jj, before, vel, kind):
    """vel at each FLUID particle clipped, per component, to the range of `before` over
    the particle and its neighbours, walls included (Barth & Jespersen 1989's limiter): a
    velocity carried to a shifted position by its Taylor expansion stays within the
    values it interpolates. In a smooth flow the range holds it (the shift is at most
    0.2 dx, the support 2.4 dx); beside an outlier, a particle thrown out of a splash,
    grad u . dr amplified it step by step (a dam break's run-up: 30 m/s, then 100)."""
    n = indptr.shape[0] - 1
    for a in prange(n):
        if kind[a] != FLUID:
            continue
        for c in range(2):
            lo = before[a, c]
            hi = lo
            for k in range(indptr[a], indptr[a + 1]):
                lo = min(lo, before[jj[k], c])
                hi = max(hi, before[jj[k], c])
            vel[a, c] = min(max(vel[a, c], lo), hi)


@njit(cache=True, parallel=True)
def relative_shift_correction(indptr, jj, rx, ry, fij, vol, vel, ds, kind):
    """numerics.shifting_correction = 'relative': the velocity change of a shifted
    particle from its pairs' relative displacement,
    du_a = sum_b Vbar_ab (u_b - u_a) ((dr_a - dr_b) / 2 . grad_a W_ab), at the fluid.
    The Taylor correction grad u . dr_a is this plus a pair term in the pair's mean
    displacement (dr_a + dr_b) / 2, which is symmetric in a and b: it changes the
    momentum. Here each pair term is antisymmetric (Vbar_ab = (V_a + V_b) / 2), so the
    fluid's momentum is conserved exactly; a uniform u and a coherent drift of the
    rows (dr_a = dr_b) are left alone, and a lone shift gets half of Taylor's."""
    n = indptr.shape[0] - 1
    out = np.zeros((n, 2))
    for a in prange(n):
        if kind[a] != FLUID:
            continue
        sx = 0.0
        sy = 0.0
        for k in range(indptr[a], indptr[a + 1]):
            b = jj[k]
            dxr = 0.5 * (ds[a, 0] - ds[b, 0])
            dyr = 0.5 * (ds[a, 1] - ds[b, 1])
            c = 0.5 * (vol[a] + vol[b]) * fij[k] * (dxr * rx[k] + dyr * ry[k])
            sx += c * (vel[b, 0] - vel[a, 0])
            sy += c * (vel[b, 1] - vel[a, 1])
        out[a, 0] = sx
        out[a, 1] = sy
    return out


@njit(cache=True, inline="always")
def _gradient_xsph_shift_sums(indptr, jj, rx, ry, wij, fij, m, rho, vol, vel, w_dx, a):
    """xsph_and_shift's sums at particle a: the velocity gradient's (as
    _velocity_gradient_sums), XSPH's sum_b m/rho_ab (u_b - u_a) W_ab and the shift's
    -grad C with its tensile term."""
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    s3 = 0.0
    xs = 0.0
    ys = 0.0
    cx = 0.0
    cy = 0.0
    for k in range(indptr[a], indptr[a + 1]):
        b = jj[k]
        t0, t1, t2, t3 = _gradient_terms(rx, ry, fij, vol, vel, a, b, k)
        s0 += t0
        s1 += t1
        s2 += t2
        s3 += t3
        c = m / (0.5 * (rho[a] + rho[b])) * wij[k]
        xs += c * (vel[b, 0] - vel[a, 0])
        ys += c * (vel[b, 1] - vel[a, 1])
        q = wij[k] / w_dx
        t = vol[b] * fij[k] * (1.0 + 0.2 * q * q * q * q)
        cx += t * rx[k]
        cy += t * ry[k]
    return s0, s1, s2, s3, xs, ys, cx, cy


@njit(cache=True, inline="always")
def _shift(cx, cy, vel, surf_normal, shift_a, h, dx, dt, a):
    """The shift of particle a from its sums (cx, cy): -D (cx, cy), D = A h |u| dt,
    along the surface near it, capped at 0.2 dx."""
    sx = 0.0
    sy = 0.0
    if shift_a > 0.0:
        d = shift_a * h * np.sqrt(vel[a, 0] ** 2 + vel[a, 1] ** 2) * dt
        sx = -d * cx
        sy = -d * cy
        nx = surf_normal[a, 0]
        ny = surf_normal[a, 1]
        if nx != 0.0 or ny != 0.0:
            dn = sx * nx + sy * ny
            sx -= dn * nx
            sy -= dn * ny
        s = np.sqrt(sx * sx + sy * sy)
        cap = 0.2 * dx
        if s > cap:
            sx *= cap / s
            sy *= cap / s
    return sx, sy


@njit(cache=True, parallel=True)
def boundary_pressure(p, kind, partner, pos, rho0, gx, gy):
    """DUMMY / INFLOW_DUMMY pressure from the wall particle it belongs to, and a
    MIRROR ghost's from the particle it reflects (a dummy's ghost: from that dummy's
    wall), with the hydrostatic increment rho0 g . (r_d - r_w) so that
    dP/dn = rho0 g . n holds (the paper's homogeneous Neumann condition when
    g . n = 0, e.g. the piston)."""
    out = p.copy()
    for a in prange(p.shape[0]):
        k = kind[a]
        if k == DUMMY or k == INFLOW_DUMMY or k == MIRROR:
            b = partner[a]
            if k == MIRROR and (kind[b] == DUMMY or kind[b] == INFLOW_DUMMY):
                b = partner[b]
            out[a] = p[b] + rho0 * (gx * (pos[a, 0] - pos[b, 0]) + gy * (pos[a, 1] - pos[b, 1]))
    return out


def is_solved(kind):
    """Kinds whose pressure the PPE solves (when not free surface)."""
    return (kind == FLUID) | (kind == WALL) | (kind == INFLOW_WALL)


def kernel_sums(nb, *fields, where=None):
    """sum_b f_b W_ab for each field f (N,), as one (N, k) array; only at the particles
    of the mask `where` (0 elsewhere), if given."""
    n = nb.indptr.shape[0] - 1
    where = np.ones(n, np.bool_) if where is None else np.ascontiguousarray(where, np.bool_)
    return kernel_sum(nb.indptr, nb.j, nb.wij, np.column_stack(fields).astype(float), where)
