import numpy as np

from sphflume import analysis

from conftest import lattice


def test_eq20_profile():
    y = np.array([0.0, 0.05, 0.1, 0.2])
    u = analysis.laminar_profile(y, 0.1, 0.2)
    assert np.allclose(u, [0.0, 0.15, 0.2, 0.2])
    # depth-averaged velocity of eq. (20) is 2/3 U_max
    yy = np.linspace(0, 0.1, 100001)
    assert abs(np.trapezoid(analysis.laminar_profile(yy, 0.1, 0.2), yy) / 0.1 - 0.2 * 2 / 3) < 1e-9


def test_interpolation_of_a_linear_field_near_a_cut_off_kernel():
    dx = 0.01
    pos = lattice(20, dx, jitter=0.1, seed=4)
    f = 2 * pos[:, 0] + 3 * pos[:, 1]
    vol = np.full(len(pos), dx * dx)
    pts = np.array([[0.1, 0.005], [0.1, 0.1], [0.195, 0.1]])  # bottom edge, centre, right edge
    exact = 2 * pts[:, 0] + 3 * pts[:, 1]
    mls = analysis.interpolate(pos, vol, f, pts, 1.2 * dx, "mls")[:, 0]
    she = analysis.interpolate(pos, vol, f, pts, 1.2 * dx, "shepard")[:, 0]
    assert np.abs(mls - exact).max() < 1e-10
    # Shepard is zeroth order: exact to a few % inside, biased at a cut-off kernel
    assert abs(she[1] - exact[1]) < 0.05 * abs(exact[1])
    assert abs(she[0] - exact[0]) > abs(mls[0] - exact[0])


def test_profile_errors():
    l2, mx = analysis.profile_errors([1.1, 2.0], [1.0, 2.0])
    assert np.isclose(l2, 0.1 / np.sqrt(5)) and np.isclose(mx, 0.05)
