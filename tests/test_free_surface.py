"""free_surface: the free-surface rule and the filter of particle-scale surface waves."""

from types import SimpleNamespace

import numpy as np

from sphflume import operators as op
from sphflume.free_surface import filter_surface_velocity, near_surface


def _surface_lattice(make_cloud, dx=0.01):
    """A 30 x 30 fluid lattice, its particles, its top rows (`near`: the surface and
    its neighbours) and their middle part away from the side edges (`mid`)."""
    cl = make_cloud(30, dx)
    parts = SimpleNamespace(kind=np.zeros(len(cl.pos), np.int8), pos=cl.pos)
    x, y = cl.pos[:, 0], cl.pos[:, 1]
    near = near_surface(cl.nb, cl.divr < 1.5) & (y > 0.2)  # the top rows only
    return cl, parts, near, near & (x > 0.08) & (x < 0.22)


def test_surface_filter_damps_the_particle_scale_and_keeps_a_smooth_v(make_cloud):
    """numerics.surface_filter: v <- v + beta (<v> - v) near the surface; a 3 dx wave
    (the surface mode the flume grows) loses most of itself in one full relaxation, a
    linear v field is kept to O(h^2)."""
    cl, parts, near, mid = _surface_lattice(make_cloud)
    nb, vol, n, dx = cl.nb, cl.vol, len(cl.pos), cl.dx
    x = cl.pos[:, 0]
    wave = 0.01 * np.cos(2 * np.pi * x / (3 * dx))
    vel = np.zeros((n, 2))
    vel[:, 1] = wave
    filter_surface_velocity(nb, parts, vel, near, vol, 1.0, cl.h)
    # measured: 0.35 of a 3 dx wave is left (0.40 of 4 dx, 0.67 of 6 dx, 0.97 of 20 dx)
    assert np.abs(vel[mid, 1]).max() < 0.45 * 0.01
    smooth = 0.02 * (x - 0.15)
    vel[:, 1] = smooth
    filter_surface_velocity(nb, parts, vel, near, vol, 1.0, cl.h)
    assert np.abs(vel[mid, 1] - smooth[mid]).max() < 1e-9  # Shepard mean of a linear field in x
    assert near.sum() > 0 and np.count_nonzero(mid) > 20


def test_surface_filter_of_u_keeps_a_shear_and_damps_the_particle_scale(make_cloud):
    """surface_filter_components = 'both': u <- u + beta (<u> - u - grad u . (<r> - r))
    near the surface. Below the truncated kernel the plain mean of a sheared u is biased
    by ~h du/dy (measured below); the linear correction keeps the shear to round-off,
    and a 3 dx wave in u is damped (measured: 0.48 of it is left by one full relaxation,
    against 0.35 for the v filter: the corrected gradient sees part of the wave)."""
    cl, parts, near, mid = _surface_lattice(make_cloud)
    nb, vol, n, dx = cl.nb, cl.vol, len(cl.pos), cl.dx
    x, y = cl.pos[:, 0], cl.pos[:, 1]

    def filtered(u):
        vel = np.column_stack([u, np.zeros(n)])
        G = op.velocity_gradient(*cl.args, nb.fij, vol, cl.L, vel)
        filter_surface_velocity(nb, parts, vel, near, vol, 1.0, cl.h, G)
        return vel

    shear = 0.5 + 2.0 * (y - 0.15) + 0.3 * (x - 0.15)
    vel = filtered(shear)
    assert np.abs(vel[mid, 0] - shear[mid]).max() < 1e-9
    assert np.abs(vel[mid, 1]).max() < 1e-12
    # what the correction removes: the plain Shepard mean's bias at the top row
    plain = np.column_stack([np.zeros(n), shear])
    filter_surface_velocity(nb, parts, plain, near, vol, 1.0, cl.h)
    assert np.abs(plain[mid, 1] - shear[mid]).max() > 0.1 * 2.0 * dx
    wave = 0.01 * np.cos(2 * np.pi * x / (3 * dx))
    vel = filtered(0.5 + wave)
    assert np.abs(vel[mid, 0] - 0.5).max() < 0.55 * 0.01
