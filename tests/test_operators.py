import numpy as np
import pytest

from sphflume import operators as op
from sphflume.neighbour_search import density_at, find_neighbours
from sphflume.particles import FLUID, WALL
from sphflume.pressure.assembly import DIRICHLET, UNKNOWN, assemble


def _corrected(c):
    """Particles where the kernel-gradient correction is applied (L is not the identity
    fallback) or the kernel is full."""
    return c.inner | ~np.all(c.L == [1.0, 0.0, 0.0, 1.0], axis=1)


def test_neighbour_list_is_symmetric_and_complete(make_cloud):
    c = make_cloud(n=12, jitter=0.2)
    nb = c.nb
    pairs = {(a, int(b)) for a in range(len(c.pos)) for b in nb.j[nb.indptr[a]:nb.indptr[a + 1]]}
    d = np.hypot(*(c.pos[:, None, :] - c.pos[None, :, :]).transpose(2, 0, 1))
    brute = {(a, b) for a, b in zip(*np.nonzero(d < 2 * c.h)) if a != b}
    assert pairs == brute


def test_summation_density_of_a_lattice(make_cloud):
    c = make_cloud()
    # eq. (14) on a square lattice with h = 1.2 dx: within 0.05% of rho0
    assert np.abs(c.rho[c.inner] / c.rho0 - 1).max() < 5e-4
    assert np.abs(c.divr[c.inner] - 2).max() < 0.02


def test_density_at_moved_positions(make_cloud):
    """rho* over the step's pairs at r*: the summation density at r_t itself, and at
    moved positions that of a fresh search wherever no new pair formed."""
    c = make_cloud(jitter=0.1, seed=4)
    assert np.array_equal(density_at(c.nb, c.pos, c.h, c.m), c.rho)
    moved = c.pos + np.random.default_rng(5).normal(0, 0.05 * c.dx, c.pos.shape)
    fresh = find_neighbours(moved, c.h)
    rho = op.summation_density(fresh.indptr, fresh.wij, c.m, c.h)
    def pairs(nb, a):
        return set(nb.j[nb.indptr[a]:nb.indptr[a + 1]].tolist())

    same = np.array([pairs(fresh, a) <= pairs(c.nb, a) for a in range(len(c.pos))])
    assert same.sum() > 0.5 * same.size
    assert np.abs(density_at(c.nb, moved, c.h, c.m)[same] / rho[same] - 1).max() < 1e-12


@pytest.mark.parametrize("jitter", [0.0, 0.1])
def test_corrected_gradient_is_exact_for_linear_fields(jitter, make_cloud):
    c = make_cloud(jitter=jitter, seed=1)
    f = 3 * c.pos[:, 0] - 2 * c.pos[:, 1] + 7
    g = op.gradient_corrected(*c.args, c.nb.fij, c.vol, c.L, f)
    # wherever the correction applies, including the half kernels along the edges; it is
    # withheld only where det M < 0.25 (the lattice corners)
    ok = _corrected(c)
    assert ok.sum() > 0.98 * len(ok)
    assert np.abs(g[ok] - [3, -2]).max() < 1e-9


def test_symmetric_gradient_error_on_a_linear_field(make_cloud):
    c = make_cloud()
    f = 3 * c.pos[:, 0] - 2 * c.pos[:, 1]
    g = op.gradient_symmetric(*c.args, c.nb.fij, c.m, c.rho, f) * c.rho[:, None]
    err = np.abs(g[c.inner] - [3, -2]).max() / 3
    # eq. (15) on a regular lattice: measured 0.9% error (no first-order correction)
    assert err < 0.02


def test_corrected_divergence_exact_for_linear_velocity(jittered):
    c = jittered
    u = np.column_stack([2 * c.pos[:, 0] + c.pos[:, 1], 3 * c.pos[:, 1] - c.pos[:, 0]])
    d = op.divergence(*c.args, c.nb.fij, c.vol, c.L, u)
    assert np.abs(d[_corrected(c)] - 5).max() < 1e-9


def test_velocity_gradient_exact_for_linear_velocity(jittered):
    c = jittered
    u = np.column_stack([2 * c.pos[:, 0] + c.pos[:, 1], 3 * c.pos[:, 1] - c.pos[:, 0]])
    G = op.velocity_gradient(*c.args, c.nb.fij, c.vol, c.L, u)
    assert np.abs(G[_corrected(c)] - [2, 1, -1, 3]).max() < 1e-9


def _laplacian(c, p):
    n = len(c.pos)
    role = np.where(c.inner, UNKNOWN, DIRICHLET).astype(np.int8)
    A, b = assemble(c.nb, c.m, np.full(n, c.rho0), c.h, role, p, np.zeros(n))
    # unknown rows: A p - b = -lap(p)/rho (eq. 18)
    return -(A @ p - b)[c.inner] * c.rho0


def test_ppe_laplacian_of_a_quadratic_on_a_lattice(make_cloud):
    c = make_cloud()
    p = c.pos[:, 0] ** 2 + c.pos[:, 1] ** 2
    lap = _laplacian(c, p)
    # eq. (18) on a regular lattice: measured error 1.9% (eta^2 = 0.01 h^2 and truncation)
    assert np.abs(lap / 4 - 1).max() < 0.025


@pytest.mark.parametrize("dx", [0.01, 0.0025])
def test_viscous_term_of_a_quadratic_velocity(make_cloud, dx):
    """Eq. (19) on a lattice at h = 1.2 dx: nu lap u of u = y^2 is 2 nu short by the same
    1.9% at every dx (a zero-order error: eta^2 = 0.01 h^2 and the lattice quadrature of
    the kernel; without eta 0.9%)."""
    c = make_cloud(dx=dx)
    u = np.column_stack([c.pos[:, 1] ** 2, np.zeros(len(c.pos))])
    # particles whose neighbours' kernels are full too (their densities the lattice's)
    mid = 15 * dx
    deep = np.abs(c.pos - mid).max(1) < mid - 4.5 * c.h
    kind = np.zeros(len(c.pos), np.int8)
    acc = op.predictor_acceleration(*c.args, c.nb.r, c.nb.fij, c.m, c.rho, u, kind, 1.0, c.h,
                                    0.0, 0.0)
    assert np.allclose(acc[deep, 0] / 2, 0.98093, atol=1e-5)
    assert np.abs(acc[deep, 1]).max() < 1e-6


def test_symmetric_pressure_force_conserves_momentum(make_cloud):
    c = make_cloud(n=20, jitter=0.25, seed=7)
    p = np.random.default_rng(2).uniform(0, 1000, len(c.pos))
    g = op.gradient_symmetric(*c.args, c.nb.fij, c.m, c.rho, p)
    force = (c.m * g).sum(0)
    scale = (c.m * np.abs(g)).sum(0)
    assert np.all(np.abs(force) < 1e-12 * scale)


def _wall_and_fluid(lattice, dx=0.01, n=24):
    pos = lattice(n, dx)
    pos[:, 1] -= 3 * dx  # rows 0-2 below y = 0 are wall
    kind = np.where(pos[:, 1] < 0, WALL, FLUID).astype(np.int8)
    nb = find_neighbours(pos, 1.2 * dx)
    rho = op.summation_density(nb.indptr, nb.wij, 1000 * dx * dx, 1.2 * dx)
    vol = np.full(len(pos), dx * dx)
    _, L, _ = op.geometry(nb.indptr, nb.j, nb.rx, nb.ry, nb.fij, vol)
    return pos, kind, nb, vol, L, rho


def test_wall_divergence_of_the_source_sees_only_the_fluid_flux(lattice):
    pos, kind, nb, vol, L, _ = _wall_and_fluid(lattice)
    args = (nb.indptr, nb.j, nb.rx, nb.ry, nb.fij, vol, L)
    x = pos[:, 0]
    top = (kind == WALL) & (pos[:, 1] > -0.01) & (x > 0.05) & (x < 0.19)  # top wall row, mid
    # a wall sliding under the fluid (a piston over the bed) : the full divergence sees
    # the velocity jump between walls, the fluid-relative one sees nothing
    vel = np.zeros((len(pos), 2))
    vel[(kind == WALL) & (x < 0.12), 0] = 0.13
    full = op.divergence(*args, vel)
    rel = op.source_divergence(*args, vel, kind)
    assert np.abs(full[top & (np.abs(x - 0.12) < 0.02)]).max() > 1.0
    assert np.abs(rel[top]).max() < 1e-10
    # fluid moving along the wall: no flux into it
    vel = np.zeros((len(pos), 2))
    vel[kind == FLUID, 0] = 0.13
    assert np.abs(op.source_divergence(*args, vel, kind)[top]).max() < 1e-10
    # fluid approaching the wall at 1 cm/s: a compression (negative) at the wall
    vel = np.zeros((len(pos), 2))
    vel[kind == FLUID, 1] = -0.01
    assert (op.source_divergence(*args, vel, kind)[top] < -0.1).all()
