"""hydraulics and post: the reference profiles, interpolation, profile errors and fits,
the shear-stress budget."""

import numpy as np
import pytest

from sphflume import hydraulics
from sphflume.post import budget, interpolation, profiles


def test_eq20_profile():
    y = np.array([0.0, 0.05, 0.1, 0.2])
    u = hydraulics.laminar_profile(y, 0.1, 0.2)
    assert np.allclose(u, [0.0, 0.15, 0.2, 0.2])
    # depth-averaged velocity of eq. (20) is 2/3 U_max
    yy = np.linspace(0, 0.1, 100001)
    assert abs(np.trapezoid(hydraulics.laminar_profile(yy, 0.1, 0.2), yy) / 0.1 - 0.2 * 2 / 3) < 1e-9


def test_interpolation_of_a_linear_field_near_a_cut_off_kernel(lattice):
    dx = 0.01
    pos = lattice(20, dx, jitter=0.1, seed=4)
    f = 2 * pos[:, 0] + 3 * pos[:, 1]
    vol = np.full(len(pos), dx * dx)
    pts = np.array([[0.1, 0.005], [0.1, 0.1], [0.195, 0.1]])  # bottom edge, centre, right edge
    exact = 2 * pts[:, 0] + 3 * pts[:, 1]
    mls = interpolation.interpolate(pos, vol, f, pts, 1.2 * dx, "mls")[:, 0]
    she = interpolation.interpolate(pos, vol, f, pts, 1.2 * dx, "shepard")[:, 0]
    assert np.abs(mls - exact).max() < 1e-10
    # Shepard is zeroth order: exact to a few % inside, biased at a cut-off kernel
    assert abs(she[1] - exact[1]) < 0.05 * abs(exact[1])
    assert abs(she[0] - exact[0]) > abs(mls[0] - exact[0])


def test_profile_errors():
    l2, mx = profiles.profile_errors([1.1, 2.0], [1.0, 2.0])
    assert np.isclose(l2, 0.1 / np.sqrt(5)) and np.isclose(mx, 0.05)


def test_power_law_fit_recovers_the_index():
    """Eq. (21) sampled at the particle rows: the fit returns m and U_max exactly."""
    y = (np.arange(40) + 0.5) * 0.005
    for m in (2.9, 6.0, 11.0):
        mf, uf = profiles.fit_power_law(y, hydraulics.power_law_profile(y, 0.2, 0.5, m), 0.2)
        assert mf == pytest.approx(m, rel=1e-5) and uf == pytest.approx(0.5, rel=1e-6)


def test_log_law_and_its_power_law_index():
    """u+ = y+ below y+ = 11.1, ln(y+)/0.41 + 5.2 above; at Re ~ 1e5 the log law fits
    eq. (21) with m = 8.4-8.8 (d = 0.1-0.4 m, the shipped turbulent cases), not 6."""
    us, nu = 0.02, 1e-6
    u = hydraulics.log_law_profile(np.array([5.0, 1e3]) * nu / us, us, nu)  # y+ = 5, 1000
    assert u[0] == pytest.approx(us * 5.0, rel=1e-12)
    assert u[1] == pytest.approx(us * (np.log(1e3) / 0.41 + 5.2), rel=1e-12)
    for d, ustar in ((0.1, 0.02474), (0.2, 0.01971), (0.4, 0.00984)):
        y = (np.arange(int(round(d / 0.005))) + 0.5) * 0.005
        m, _ = profiles.fit_power_law(y, hydraulics.log_law_profile(y, ustar, nu), d)
        assert 8.0 < m < 9.5


def test_rough_law_of_the_wall_limits():
    """A fully rough bed (k_s+ = 1000) holds Nikuradse's u/u* = ln(30 y/k_s)/kappa to 1%
    of u* (the blend leaves ln(1 + 1/(C k_s+))/kappa = 0.0087), a hydraulically smooth one
    (k_s+ = 0.01) the smooth law; the depth mean is the mean of the profile."""
    nu, us, d = 1e-6, 0.04, 0.25
    y = np.linspace(0.005, d, 50)
    rough = hydraulics.log_law_profile(y, us, nu, ks=0.025)
    assert np.abs(rough - us * np.log(30 * y / 0.025) / 0.41).max() < 1e-2 * us
    smooth = hydraulics.log_law_profile(y, us, nu)
    assert np.abs(hydraulics.log_law_profile(y, us, nu, ks=2.5e-7) - smooth).max() < 1e-2 * us
    yy = np.linspace(0.0, d, 200001)[1:]
    mean = np.trapezoid(hydraulics.log_law_profile(yy, us, nu, ks=0.025), yy) / d
    assert hydraulics.log_law_mean(d, us, nu, ks=0.025) == pytest.approx(mean, rel=1e-3)


def test_shear_stress_budget_of_a_sampled_shear_flow():
    """Samples of u = U(y) + a xi, v = -b xi (xi of unit variance): the budget returns
    the resolved Reynolds stress -<u'v'> = a b, the viscous nu0 dU/dy and the eddy
    <nu_T> dU/dy of the parabola, and the uniform flow's g S0 (d - y)."""
    rng = np.random.default_rng(3)
    d, dx, nu, nut, gs, a, b = 0.1, 0.005, 1e-4, 2e-5, 0.004, 0.02, 0.01
    y = rng.uniform(0, d, 400_000)
    xi = rng.standard_normal(y.size)
    U = lambda y: 3.0 * (y / d - 0.5 * (y / d) ** 2)  # noqa: E731
    u, v = U(y) + a * xi, -b * xi
    bud = budget.shear_stress_budget(y, u, v, np.full(y.size, nut), d, dx, nu, gs)
    yc = bud["y"]
    np.testing.assert_allclose(yc, (np.arange(20) + 0.5) * dx)
    np.testing.assert_allclose(bud["reynolds"], a * b, rtol=0.05)
    dudy = 3.0 / d * (1 - yc / d)
    inner = slice(1, -1)  # the one-sided end differences of the bin means are first order
    np.testing.assert_allclose(bud["viscous"][inner], nu * dudy[inner], rtol=0.05)
    np.testing.assert_allclose(bud["sps"][inner], nut * dudy[inner], rtol=0.05)
    np.testing.assert_allclose(bud["uniform"], gs * (d - yc))
    np.testing.assert_allclose(bud["total"], bud["reynolds"] + bud["sps"] + bud["viscous"])
    f = budget.carried_fraction(bud, 1.2 * dx, d)
    core = (yc > 2.4 * dx) & (yc < d - 2.4 * dx)
    exact = a * b + (nu + nut) * dudy
    assert f == pytest.approx(exact[core].sum() / (gs * (d - yc))[core].sum(), rel=0.03)
