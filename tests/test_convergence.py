"""The convergence measure of eqs. (22)-(27) on synthetic profiles of known order."""

import numpy as np
import pytest

from sphflume.hydraulics import laminar_profile
from sphflume.post import convergence


@pytest.mark.parametrize("p", [1.0, 1.25, 2.0])
def test_order_and_extrapolation_of_profiles_with_a_known_error(p):
    """u_h = u + C h^p s(y) at h = 0.01, 0.005, 0.0025: CR = p to round-off (eq. 24:
    E_01/E_12 = 2^p) and the Richardson profile is u itself."""
    d, h = 0.2, np.array([0.01, 0.005, 0.0025])
    y = np.linspace(0.001, d, 57)
    exact = laminar_profile(y, d, 0.5)
    shape = np.sin(np.pi * y / d) + 0.3
    runs = [convergence.on_common_points(y, exact + 40.0 * hh ** p * shape, d)[1] for hh in h]
    cr, e01, e12 = convergence.order(h, runs)
    assert cr == pytest.approx(p, rel=1e-9)
    assert e01 / e12 == pytest.approx(2 ** p, rel=1e-9)
    yc, u_exact = convergence.on_common_points(y, exact, d)
    assert yc.size == 40 and yc[0] == pytest.approx(d / 80)
    np.testing.assert_allclose(convergence.richardson(h, runs, cr), u_exact, atol=1e-9)


def test_uneven_resolutions_use_eq_22():
    """h = 4e-4, 3e-4, 1e-4 (not halved): E_01/E_12 = ((h0 - h1)/(h1 - h2))^CR holds for
    a linear error, CR = 1."""
    h = np.array([4e-4, 3e-4, 1e-4])
    u = [np.full(40, 1.0) + 100 * hh for hh in h]
    assert convergence.order(h, u)[0] == pytest.approx(1.0, rel=1e-9)


def test_a_series_of_profile_tables_gives_its_order_on_the_common_depth():
    """Three profile.csv tables sampled at their own rows y = (k + 1/2) dx with an error
    C dx^1.25 s(y): the series' CR is 1.25, the points lie where every run has rows, the
    Richardson profile is the law there to a tenth of the finest run's error, and each run's error against it is its own."""
    import pandas as pd
    d, p = 0.2, 1.25
    dxs = [0.01, 0.005, 0.0025]
    tables = []
    for dx in dxs:
        y = (np.arange(round(d / dx)) + 0.5) * dx
        law = laminar_profile(y, d, 0.3)
        tables.append(pd.DataFrame({"y_m": y, "u_m_per_s": law + 2.0 * dx ** p * np.sin(np.pi * y / d),
                                    "u_ref_m_per_s": law}))
    c = convergence.study_order("numerics.dx", dxs, tables, d, ["a", "b", "c"])
    assert c["points"] == 40 and c["y_range_m"] == pytest.approx([0.005, 0.195])
    # linear interpolation of a smooth profile adds an error of order dx^2: CR within 2%
    assert c["CR"] == pytest.approx(p, rel=0.02)
    yc = np.asarray(c["y_m"])
    exact = laminar_profile(yc, d, 0.3)
    finest = np.abs(np.asarray(c["u_m_per_s"][2]) - exact).max()
    # the extrapolation removes the dx^1.25 error; what is left is the interpolation's
    assert np.abs(np.asarray(c["u_richardson_m_per_s"]) - exact).max() < 0.1 * finest
    errors = [r["l2_vs_law"] for r in c["runs"]]
    assert errors[0] / errors[1] == pytest.approx(2 ** p, rel=0.03)


def test_an_unequal_refinement_is_solved_for_its_order():
    """dx = 0.02, 0.01, 0.004 with an exact error C dx^2: CR = 2 (eq. 22 as written, for
    a constant ratio, would read 2.49)."""
    h = np.array([0.02, 0.01, 0.004])
    u = [np.full(40, 1.0) + 30.0 * hh ** 2 for hh in h]
    cr, e01, e12 = convergence.order(h, u)
    assert cr == pytest.approx(2.0, rel=1e-9)
    assert np.log(e01 / e12) / np.log((h[0] - h[1]) / (h[1] - h[2])) == pytest.approx(2.49, abs=0.01)


def test_richardson_only_where_the_runs_converge_monotonically():
    """Three profiles that converge at every point but one, where the middle run
    overshoots: the extrapolated profile leaves that point out."""
    import pandas as pd
    d = 0.2
    dxs = [0.01, 0.005, 0.0025]
    y = np.linspace(0.005, 0.195, 40)
    law = laminar_profile(y, d, 0.3)
    tables = []
    for k, dx in enumerate(dxs):
        u = law + 5.0 * dx ** 1.5
        if k == 1:
            u = u.copy()
            u[10] = law[10] - 1e-3  # overshoots the limit
        tables.append(pd.DataFrame({"y_m": y, "u_m_per_s": u, "u_ref_m_per_s": law}))
    c = convergence.study_order("numerics.dx", dxs, tables, d, ["a", "b", "c"])
    assert c["monotone_points"] == 39 and c["monotone"][10] is False
    assert c["u_richardson_m_per_s"][10] is None and c["norm"] == "RMS over the points"


def _tables_with_noise(dxs, y, law, error, noise):
    import pandas as pd
    return [pd.DataFrame({"y_m": y, "u_m_per_s": law + error(dx), "u_ref_m_per_s": law,
                          "u_noise_m_per_s": np.full(y.size, noise)}) for dx in dxs]


def test_a_cr_from_differences_within_the_noise_is_unresolved():
    """E = RMS difference; its noise from two runs with mean noise n at every point is
    sqrt(2) n. A series whose finer E is within twice that is 'unresolved' (its CR kept
    as CR_measured); the same series with a tenth of the noise gives its order."""
    d, dxs = 0.2, [4e-4, 2e-4, 1e-4]
    y = np.linspace(0.005, 0.195, 40)
    law = laminar_profile(y, d, 0.3)
    error = lambda h: 1.0 * h * np.ones_like(y)  # noqa: E731 - E_01 = 2e-4, E_12 = 1e-4
    c = convergence.study_order("numerics.dt", dxs, _tables_with_noise(dxs, y, law, error, 4e-5),
                                d, ["a", "b", "c"])
    assert c["noise"] == pytest.approx([np.sqrt(2) * 4e-5] * 2, rel=1e-9)
    assert c["CR"] == "unresolved" and c["CR_measured"] == pytest.approx(1.0, rel=1e-6)
    assert convergence.cr_text(c).startswith("unresolved (1.00")
    c = convergence.study_order("numerics.dt", dxs, _tables_with_noise(dxs, y, law, error, 4e-6),
                                d, ["a", "b", "c"])
    assert c["CR"] == pytest.approx(1.0, rel=1e-6) and convergence.cr_text(c) == "1.00"


def test_profiles_without_noise_keep_their_cr():
    """profile.csv tables without u_noise (older runs): noise None, the CR as measured."""
    import pandas as pd
    d, dxs = 0.2, [0.01, 0.005, 0.0025]
    y = np.linspace(0.005, 0.195, 40)
    law = laminar_profile(y, d, 0.3)
    tables = [pd.DataFrame({"y_m": y, "u_m_per_s": law + dx, "u_ref_m_per_s": law}) for dx in dxs]
    c = convergence.study_order("numerics.dx", dxs, tables, d, ["a", "b", "c"])
    assert c["noise"] == [None, None] and c["CR"] == pytest.approx(1.0, rel=1e-6)


def test_the_sampler_gives_the_noise_of_its_window_mean():
    """The sampler's batch means: samples u = 0.1 + a drift + white noise of sd s over
    the window, one per average_every (80 a 4-s window, 10 a block): its noise is the
    standard error s / sqrt(80), the median over the 10 rows within 25% (one point's
    8-block estimate scatters by about 30%), whatever the drift (a flow still
    developing); the mean is the samples' mean. The section's depth and discharge come
    from the particles in a slab as wide as the flow is deep: a lattice 0.2 m deep at
    0.3 m/s gives 0.2 m and 0.06 m^2/s with no noise, whatever the summation density of
    its surface row."""
    from types import SimpleNamespace

    from sphflume.case import load
    from sphflume.case import shipped
    from sphflume.geometry import build
    from sphflume.post.batch_means import BLOCKS
    from sphflume.post.sampler import ProfileSampler
    c = load(shipped.path("laminar-d020-developed"), ["output.average_window=4",
                                                       "run.t_end=4", "numerics.dx=0.02"])
    sampler = ProfileSampler(c, *build(c)[1:3])
    sampler.averages = None  # only the profile here
    ny, sd, rng = sampler.y.size, 0.01, np.random.default_rng(3)
    draws = []
    sampler.profile = lambda sim: draws[-1]
    from sphflume.particles import FLUID
    dx = c.numerics.dx
    gx, gy = np.meshgrid(np.arange(0.6 + dx / 2, 1.0, dx), np.arange(dx / 2, 0.2, dx))
    pos = np.column_stack([gx.ravel(), gy.ravel()])
    n = len(pos)
    rho = np.where(pos[:, 1] > 0.2 - dx, 0.6, 1.0) * c.fluid.rho0  # the surface row's deficit
    parts = SimpleNamespace(kind=np.full(n, FLUID), pos=pos, rho=rho,
                            vel=np.column_stack([np.full(n, 0.3), np.zeros(n)]))
    for k in range(80):
        u = 0.1 + 0.5 * k * 0.05 * np.linspace(0, 1, ny) + sd * rng.standard_normal(ny)
        draws.append(np.column_stack([u, np.zeros(ny), np.zeros(ny)]))
        sampler.maybe_sample(SimpleNamespace(t=k * 0.05, parts=parts))
    b = sampler.section_balance()
    assert b["depth"] == pytest.approx(0.2, rel=1e-12) and b["q"] == pytest.approx(0.06, rel=1e-12)
    assert b["depth_noise"] == pytest.approx(0.0, abs=1e-15)
    assert sampler.n == 80 and list(sampler.u_batches.n[:, 0]) == [80 // BLOCKS] * BLOCKS
    noise = sampler.noise()
    expected = sd / np.sqrt(80)
    assert np.median(noise) == pytest.approx(expected, rel=0.25)
    np.testing.assert_allclose(sampler.mean()[0][:, 0], np.mean([d[:, 0] for d in draws], axis=0))
    # a checkpoint without the blocks: the noise is unknown, not zero
    state = sampler.state()
    del state["u_batches"]
    sampler.restore(state)
    assert np.all(np.isnan(sampler.noise()))


def test_the_normalised_series_measures_the_shape_alone():
    """Profiles of one shape whose magnitude alone converges (u = (1 + C dx) U(y)): in
    m/s the series has order 1; as U/U_max every difference vanishes."""
    import pandas as pd

    from sphflume.hydraulics import power_law_profile
    d, dxs = 0.4, [0.02, 0.01, 0.005]
    y = np.linspace(0.01, 0.39, 40)
    law = power_law_profile(y, d, 0.6)
    tables = [pd.DataFrame({"y_m": y, "u_m_per_s": (1 + 3 * dx) * law, "u_ref_m_per_s": law})
              for dx in dxs]
    assert convergence.study_order("numerics.dx", dxs, tables, d, "abc")["CR"] == pytest.approx(1.0)
    n = convergence.normalised_order(dxs, tables)
    assert max(n["E"]) < 1e-12
    yc = 0.01 + (np.arange(40) + 0.5) * 0.38 / 40
    np.testing.assert_allclose(n["u_over_u_max"][0], np.interp(yc, y, law) / law.max(),
                               rtol=1e-12)


def test_a_window_lengthened_k_times_keeps_its_blocks():
    """Batch means of a window lengthened 3 times from the same start (a run extended to
    beat its noise): each 3 old blocks are merged into one, so the blocks, the mean and
    the noise are those of one window that had been 3 times longer from the start. A
    length that is not a whole multiple leaves the noise unknown, not wrong."""
    from sphflume.post.batch_means import BatchMeans
    rng = np.random.default_rng(5)
    t = np.arange(0.0, 12.0, 0.05) + 0.01
    u = 0.1 + 0.01 * rng.standard_normal((t.size, 3))
    whole = BatchMeans(0.0, 12.0, 3)
    for ti, ui in zip(t, u):
        whole.add(ti, ui)
    short = BatchMeans(0.0, 4.0, 3)
    for ti, ui in zip(t[t < 4.0], u[t < 4.0]):
        short.add(ti, ui)
    longer = BatchMeans(0.0, 12.0, 3)
    longer.restore(short.state())
    for ti, ui in zip(t[t >= 4.0], u[t >= 4.0]):
        longer.add(ti, ui)
    np.testing.assert_array_equal(longer.n, whole.n)
    np.testing.assert_allclose(longer.mean(), whole.mean(), rtol=1e-12)
    np.testing.assert_allclose(longer.noise(), whole.noise(), rtol=1e-9)
    odd = BatchMeans(0.0, 10.0, 3)
    odd.restore(short.state())
    assert np.all(np.isnan(odd.noise()))
