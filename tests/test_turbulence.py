"""SPS turbulence (eqs. 3, 4, 17) on a particle lattice, against analytic fields."""

import numpy as np
import pytest

from sphflume import operators as op
from sphflume import turbulence
from sphflume.particles import FLUID

CS, CI = 0.1, 0.0066


def _stress(cloud, vel):
    """tau/rho and nu_T of the SPS model (eq. 4): c_nu = (Cs dx)^2, c_k = C_I dx^2."""
    c = cloud
    G = op.velocity_gradient(*c.args, c.nb.fij, c.vol, c.L, vel)
    n = G.shape[0]
    return turbulence.eddy_stress(G, np.full(n, (CS * c.dx) ** 2), np.full(n, CI * c.dx ** 2))


def _mixing_length_stress(G, lm):
    """tau/rho and nu_T with nu_T = l^2 |S| and the equilibrium k = nu_T |S| / C_mu^(1/2)
    (MixingLength.coefficients)."""
    l2 = np.asarray(lm, float) ** 2
    return turbulence.eddy_stress(G, l2, l2 / np.sqrt(turbulence.C_MU))


def test_sps_stress_of_a_linear_shear(cloud):
    """u = gamma y: S_xy = gamma/2, |S| = gamma, nu_T = (Cs dx)^2 gamma (eq. 4),
    tau_xy/rho = nu_T gamma, tau_xx/rho = tau_yy/rho = -2/3 C_I dx^2 gamma^2 (eq. 3)."""
    gamma = 3.0
    vel = np.column_stack([gamma * cloud.pos[:, 1], np.zeros(cloud.pos.shape[0])])
    T, nut = _stress(cloud, vel)
    i = cloud.inner
    dx2 = cloud.dx ** 2
    np.testing.assert_allclose(nut[i], CS ** 2 * dx2 * gamma, rtol=1e-10)
    np.testing.assert_allclose(T[i, 1], CS ** 2 * dx2 * gamma ** 2, rtol=1e-10)
    np.testing.assert_allclose(T[i, 0], -2 / 3 * CI * dx2 * gamma ** 2, rtol=1e-10)
    np.testing.assert_allclose(T[i, 2], T[i, 0], rtol=1e-12)


def test_eddy_viscosity_vanishes_for_rigid_body_motion(jittered):
    """A translation plus a rotation has S = 0: nu_T = 0 to round-off, even on a
    jittered set (the corrected gradient is exact for linear fields)."""
    c = jittered
    om = 5.0
    x, y = c.pos[:, 0], c.pos[:, 1]
    vel = np.column_stack([0.3 - om * y, -0.1 + om * x])
    _, nut = _stress(c, vel)
    assert np.abs(nut[c.inner]).max() < 1e-12 * (CS * c.dx) ** 2 * om
    # the same field sheared has a finite nu_T: the test would see a wrong |S|
    vel[:, 0] += om * y
    _, nut = _stress(c, vel)
    assert nut[c.inner].min() > 0.5 * (CS * c.dx) ** 2 * om


def test_sps_stress_divergence_of_a_parabolic_shear(cloud):
    """u = gamma y^2 (y > 0): S_xy = gamma y, |S| = 2 gamma y, tau_xy/rho =
    4 (Cs dx)^2 gamma^2 y^2, tau_yy/rho = -8/3 C_I dx^2 gamma^2 y^2, so eq. (17) must
    give (8 (Cs dx)^2 gamma^2 y, -16/3 C_I dx^2 gamma^2 y)."""
    c = cloud
    gamma = 50.0
    y0 = 0.05  # keep y > 0 with a margin in the whole lattice: |y| = y
    y = c.pos[:, 1] + y0
    vel = np.column_stack([gamma * y ** 2, np.zeros_like(y)])
    T, _ = _stress(c, vel)
    kind = np.full(y.size, FLUID, np.int8)
    # eq. (17) alone: no gravity, nu0 = 0 (the laminar term then vanishes)
    acc = op.predictor_acceleration(*c.args, c.nb.r, c.nb.fij, c.m, c.rho, vel, kind, 0.0, c.h,
                                    0.0, 0.0, T)
    i = c.inner
    ax = 8 * (CS * c.dx) ** 2 * gamma ** 2 * y[i]
    ay = -16 / 3 * CI * c.dx ** 2 * gamma ** 2 * y[i]
    # measured: 0.8% (x) and 1.1% (y) on the h = 1.2 dx lattice
    assert np.abs(acc[i, 0] - ax).max() / ax.max() < 0.02
    assert np.abs(acc[i, 1] - ay).max() / np.abs(ay).max() < 0.02


@pytest.mark.parametrize("model", ["none", "sps"])
def test_sps_is_zero_or_not_in_the_predictor(model, channel_case):
    """The case switch reaches the step: 'sps' gives a positive nu_T in a shear flow,
    'none' leaves it zero (the snapshots carry it as eddy_viscosity only with 'sps')."""
    from sphflume.simulation import Simulation
    c = channel_case(turbulence={"model": model}, flow={"feed_velocity": 0.1})
    sim = Simulation(c)
    sim.parts.vel[sim.parts.kind == FLUID, 0] *= 1 + sim.parts.pos[sim.parts.kind == FLUID, 1]
    sim.step()
    if model == "sps":
        assert sim.turbulence.nu_t.max() > 0 and "eddy_viscosity" in sim.point_fields()
    else:
        assert sim.turbulence.eddy_viscosity(sim.parts.n).max() == 0 and sim.point_fields() == {}


def test_mixing_length_carries_the_uniform_flow_stress():
    """Fed the log law's gradient du/dy = u*/(kappa y), nu_T = l^2 |S| with
    l = kappa y (1 - y/d)^(1/2) gives tau_xy/rho = u*^2 (1 - y/d) (the uniform flow's
    stress) times van Driest's damping squared, which is 1 clear of the sublayer."""
    d, us, nu, kappa = 0.1, 0.025, 1e-6, 0.41
    y = np.linspace(0.001, 0.099, 50)
    lm = turbulence.mixing_length(y, d, us, nu, kappa)
    G = np.zeros((y.size, 4))
    G[:, 1] = us / (kappa * y)
    T, nut = _mixing_length_stress(G, lm)
    damp = 1 - np.exp(-y * us / (nu * 26.0))
    np.testing.assert_allclose(T[:, 1], us ** 2 * (1 - y / d) * damp ** 2, rtol=1e-10)
    assert damp.min() > 0.6  # y+ >= 25 here: the damping is a correction
    np.testing.assert_allclose(nut, kappa * us * y * (1 - y / d) * damp ** 2, rtol=1e-10)
    # no length at the bed, at the surface and above it
    np.testing.assert_array_equal(turbulence.mixing_length(np.array([0.0, d, 1.5 * d]), d, us,
                                                           nu, kappa), 0.0)


def test_mixing_length_vanishes_at_the_surface_over_a_slope():
    """Over a 1:3 slope the wall distance of a surface particle is cos(theta) of its
    height: the surface factor comes from its depth under the surface, so l is zero at
    the surface and above it, and at mid-depth it is kappa y (1/2)^(1/2)."""
    depth = 0.57
    cos = 3.0 / np.hypot(3.0, 1.0)
    height = np.array([depth, 1.2 * depth, 0.5 * depth])
    lm = turbulence.mixing_length(cos * height, depth, 0.04, 1e-6, ks=0.025,
                                  below=depth - height)
    np.testing.assert_array_equal(lm[:2], 0.0)
    np.testing.assert_allclose(lm[2], 0.41 * cos * 0.5 * depth * np.sqrt(0.5), rtol=1e-6)
    # without `below`, a flat bed's: the surface factor from y
    flat = turbulence.mixing_length(cos * height, depth, 0.04, 1e-6, ks=0.025)
    assert flat[0] > 0.04


def test_rough_bed_mixing_length_is_undamped():
    """On a fully rough bed (k_s+ = 1000) Cebeci & Chang's shift removes van Driest's
    damping: l = kappa y (1 - y/d)^(1/2) to 0.02% from the first particle up (y+ = 200), and the rough
    law's gradient u*/(kappa y) gives the uniform flow's stress u*^2 (1 - y/d)."""
    d, us, nu, ks = 0.25, 0.04, 1e-6, 0.025
    y = np.linspace(0.005, 0.245, 49)
    lm = turbulence.mixing_length(y, d, us, nu, ks=ks)
    np.testing.assert_allclose(lm, 0.41 * y * np.sqrt(1 - y / d), rtol=2e-4)
    G = np.zeros((y.size, 4))
    G[:, 1] = us / (0.41 * y)
    T, _ = _mixing_length_stress(G, lm)
    np.testing.assert_allclose(T[:, 1], us ** 2 * (1 - y / d), rtol=4e-4)


def test_mixing_length_follows_the_local_depth_over_a_trench():
    """Water standing at eta = 0.2 over a bed that drops from 0 to -0.15 (a trench): the
    column levels are the top row's centre + dx/2 = 0.2 exactly, and the depth each
    particle's mixing length uses is 0.2 - bed(x): 0.2 upstream, 0.35 in the trench."""
    from types import SimpleNamespace

    from sphflume.particles import FLUID
    from sphflume.water_level import WaterLevel
    dx = 0.01
    poly = np.array([[-1e3, 0.0], [1.0, 0.0], [1.5, -0.15], [3.0, -0.15], [1e3, -0.15]])
    X, Y = np.meshgrid((np.arange(300) + 0.5) * dx, (np.arange(-15, 20) + 0.5) * dx, indexing="ij")
    pos = np.column_stack([X.ravel(), Y.ravel()])
    pos = pos[pos[:, 1] > np.interp(pos[:, 0], poly[:, 0], poly[:, 1])]
    kind = np.full(pos.shape[0], FLUID, np.int8)
    level = WaterLevel(0.0, 3.0, 2 * dx, dx)
    np.testing.assert_allclose(level.level(kind, pos), 0.2, atol=1e-12)
    model = turbulence.MixingLength.__new__(turbulence.MixingLength)
    model.poly, model.level = poly, level
    D, below = model.local_depth(SimpleNamespace(kind=kind, pos=pos))
    np.testing.assert_allclose(D, 0.2 - np.interp(pos[:, 0], poly[:, 0], poly[:, 1]), atol=1e-12)
    np.testing.assert_allclose(below, 0.2 - pos[:, 1], atol=1e-12)
    assert D.min() == pytest.approx(0.2) and D.max() == pytest.approx(0.35)
