"""The measurements of a channel over any bed: point averages under water, sections
from the local bed to the averaged surface, separation and reattachment, the inflow
pressure line, and the series of water level, discharge and probes."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from sphflume.geometry import build
from sphflume.particles import FLUID
from sphflume.post import sections
from sphflume.post.averages import Averages, PointAverage
from sphflume.post.series import Series

TRENCH = [[0.0, 0.0], [0.4, 0.0], [0.55, -0.05], [0.85, -0.05], [1.0, 0.0], [1.4, 0.0]]


def test_point_average_counts_only_wet_samples():
    """Two samples, a point dry in one: its mean is the wet sample's; a point wet in
    fewer than half the samples is not reported; p's standard deviation over time."""
    a = PointAverage(np.zeros((3, 2)))
    a.add(np.array([[1.0, 0, 10], [2, 0, 20], [3, 0, 30]]), np.array([True, True, False]))
    a.add(np.array([[3.0, 0, 30], [9, 0, 99], [np.nan, 0, 0]]), np.array([True, False, True]))
    m = a.mean()
    assert m["u"][0] == 2.0 and m["u"][1] == 2.0 and np.isnan(m["u"][2])
    assert m["p_std"][0] == pytest.approx(10.0) and m["p_std"][1] == 0.0
    np.testing.assert_array_equal(m["wet_fraction"], [1.0, 0.5, 0.0])


def _still(case, u=None):
    """The case's particles, the fluid moving at u(x, y) (default: at rest)."""
    parts, geo = build(case)[:2]
    if u is not None:
        f = parts.kind == FLUID
        parts.vel[f, 0] = u(parts.pos[f, 0], parts.pos[f, 1])
    return parts, geo


def _sample(avg, parts, values):
    avg.add(parts.kind, parts.pos, lambda pts: values(pts))


def test_sections_reach_the_local_surface_and_name_their_reference(channel_case):
    """Over a trench the section in its middle reports the whole water column (bed -0.05 m
    to the surface 0.1 m: 15 rows of 0.01 m, the surface found to half a spacing) and no
    uniform-flow reference; the section upstream of the trench keeps eq. (20)."""
    c = channel_case({"flume": {"bed": TRENCH, "slope": 1e-3, "length": 1.4},
                      "output": {"section": 0.7, "sections": [0.2]}})
    parts, geo = _still(c)
    avg = Averages(c, geo)
    _sample(avg, parts, lambda pts: np.column_stack([pts[:, 1], 0 * pts[:, 0], pts[:, 0]]))
    (floor, s_floor), (up, s_up) = sections.section_profiles(c, geo, avg)
    assert s_floor["x_m"] == 0.7 and s_floor["bed_m"] == -0.05 and s_floor["reference"] is None
    assert s_floor["depth_m"] == pytest.approx(0.15, abs=1e-9)
    np.testing.assert_allclose(floor["y"], (np.arange(15) + 0.5) * 0.01)
    assert np.all(floor["x"] == 0.7) and np.all(floor["bed"] == -0.05)
    np.testing.assert_allclose(floor["u"], floor["elevation"], atol=1e-9)  # u = y, MLS exact
    assert s_up["reference"] == "eq. (20)" and up["y"].size == 10 and "u_ref" in up
    assert not geo.level_up_to(0.39 + 2 * c.h) and geo.level_up_to(0.3 + 2 * c.h)


def test_sections_against_measured_profiles(channel_case, tmp_path):
    """output.reference: measured points within dx of a section are compared at their
    elevations (u = elevation measured, u = elevation computed: L2 0; a 10% offset: 0.1);
    a file without the columns is refused naming the field."""
    import pandas as pd

    from sphflume import case as C
    z = np.linspace(-0.04, 0.09, 8)
    for scale, l2 in ((1.0, 0.0), (1.1, 0.1)):
        f = tmp_path / "measured.csv"
        pd.DataFrame(dict(x_m=0.7, elevation_m=z, u_m_per_s=z / scale)).to_csv(f, index=False)
        c = channel_case({"flume": {"bed": TRENCH, "slope": 1e-3, "length": 1.4},
                          "output": {"section": 0.7, "reference": str(f)}})
        parts, geo = _still(c)
        avg = Averages(c, geo)
        _sample(avg, parts, lambda pts: np.column_stack([pts[:, 1], 0 * pts[:, 0], pts[:, 0]]))
        (_, s), = sections.section_profiles(c, geo, avg)
        assert s["measured_points_inside"] == 8
        assert s["l2_error_measured"] == pytest.approx(l2, abs=1e-5)
    (tmp_path / "bad.csv").write_text("x,y\n1,2\n")
    with pytest.raises(C.CaseError, match="missing: x_m") as e:
        channel_case({"output": {"reference": str(tmp_path / "bad.csv")}})
        C.measured_profiles(str(tmp_path / "bad.csv"))
    assert e.value.key == "output.reference"


def test_separation_is_the_longest_reversed_stretch_along_the_bed(channel_case):
    """A near-bed u < 0 from x = 0.55 to 0.75 m (and a speck of reversed flow at 0.2 m,
    shorter than 2 h) gives separation 0.55, reattachment 0.75 to a spacing."""
    c = channel_case({"flume": {"bed": TRENCH, "slope": 1e-3, "length": 1.4}})
    parts, geo = _still(c)
    avg = Averages(c, geo)

    def u(pts):
        x = pts[:, 0]
        back = ((x > 0.55) & (x < 0.75)) | ((x > 0.2) & (x < 0.205))
        return np.column_stack([np.where(back, -0.1, 0.3), 0 * x, 0 * x])
    _sample(avg, parts, u)
    sep = sections.separation(c, avg)
    assert sep["separation_x_m"] == pytest.approx(0.555, abs=0.01)
    assert sep["reattachment_x_m"] == pytest.approx(0.745, abs=0.01)
    assert sep["recirculation_length_m"] == pytest.approx(0.19, abs=0.02)
    assert sep["state"] == "detached" and sep["backflow_fraction"]["peak"] == 1.0
    assert sep["reversed_wall_stress"]["from_x_m"] == pytest.approx(0.555, abs=0.01)
    avg2 = Averages(c, geo)
    _sample(avg2, parts, lambda pts: np.column_stack([0.3 + 0 * pts[:, 0], 0 * pts[:, 0], 0 * pts[:, 0]]))
    attached = sections.separation(c, avg2)
    assert attached["state"] == "attached" and "separation_x_m" not in attached
    assert attached["backflow_fraction"]["peak"] == 0.0


def test_backflow_fraction_gives_simpsons_states(channel_case):
    """Near-bed flow reversed in 3 of 10 samples at x = 0.6-0.7 m: backflow 30% there,
    time-mean u_t > 0, so 'intermittent' (Simpson: 20-50%); reversed in 6 of 10, with a
    mean still downstream, 'transitory'; reversed in 1 of 100 nowhere else, 'incipient'."""
    c = channel_case({"flume": {"bed": TRENCH, "slope": 1e-3, "length": 1.4}})
    parts, geo = _still(c)

    def states(n_back, n):
        avg = Averages(c, geo)
        for i in range(n):
            def u(pts, back=i < n_back):
                x = pts[:, 0]
                # reversed samples are weak, forward ones strong: the mean stays forward
                ux = np.where((x > 0.6) & (x < 0.7) & back, -0.01, 0.3)
                return np.column_stack([ux, 0 * x, 0 * x])
            _sample(avg, parts, u)
        return sections.separation(c, avg)
    s = states(3, 10)
    assert s["state"] == "intermittent" and s["backflow_fraction"]["peak"] == pytest.approx(0.3)
    assert 0.6 < s["backflow_fraction"]["x_m"] < 0.7 and s["reversed_wall_stress"] is None
    assert states(6, 10)["state"] == "transitory"
    assert states(1, 100)["state"] == "incipient"


def test_an_eddy_above_the_lowest_line_is_found_on_a_higher_one(channel_case):
    """Reversed flow 1.5-5 dx above the bed only (the lowest line, dx up, stays forward):
    the recirculation is reported on the 2-dx line, the wall stress is not reversed."""
    c = channel_case({"flume": {"bed": TRENCH, "slope": 1e-3, "length": 1.4}})
    parts, geo = _still(c)
    dx = c.numerics.dx

    def u(pts):
        x, y = pts[:, 0], pts[:, 1] - geo.bed_height(pts[:, 0])
        back = (x > 0.3) & (x < 0.5) & (y > 1.5 * dx) & (y < 5 * dx)
        return np.column_stack([np.where(back, -0.05, 0.2), 0 * x, 0 * x])
    avg = Averages(c, geo)
    _sample(avg, parts, u)
    s = sections.separation(c, avg)
    assert s["recirculation_height_m"] == pytest.approx(2 * dx)
    assert s["separation_x_m"] == pytest.approx(0.305, abs=0.015)
    assert s["reversed_wall_stress"] is None and s["state"] == "attached"


def test_inflow_pressure_of_still_water_is_hydrostatic(channel_case):
    """The initial state's hydrostatic pressure, interpolated onto the inflow line: L2
    within 1% of rho g (eta - y) and no noise over identical samples."""
    c = channel_case()
    parts, geo = _still(c)
    avg = Averages(c, geo)
    from sphflume.post.interpolation import interpolate
    f = parts.kind == FLUID
    vol = np.full(f.sum(), c.numerics.dx ** 2)
    vals = np.column_stack([parts.vel[f], parts.p[f]])
    for _ in range(2):
        _sample(avg, parts, lambda pts: interpolate(parts.pos[f], vol, vals, pts, c.h, "mls"))
    s, table = sections.inflow_pressure(c, avg)
    assert s["l2_error"] < 0.01 and s["noise"] < 1e-9
    assert s["depth_m"] == pytest.approx(geo.depth, abs=1e-9)
    # Fig. A4's lines at 4 h (the first), 2 h, 8 h, 0.25 and 0.5 m (within the first
    # half of this flume): all hydrostatic
    xs = [ln["x_m"] for ln in s["lines"]]
    want = [4 * c.h, 2 * c.h, 8 * c.h] + [x for x in (0.25, 0.5) if x < 0.5 * c.flume.length]
    assert len(want) >= 4 and xs == pytest.approx(want, abs=1e-5)
    assert all(ln["l2"] < 0.01 and ln["noise"] < 1e-9 for ln in s["lines"])


def test_discharge_and_water_level_of_a_uniform_stream(channel_case):
    """A flume full at depth d moving at U: eta = d in every column and q = U d to the
    particles' lattice (columns of whole particles)."""
    c = channel_case()
    parts, geo = _still(c, lambda x, y: 0.2 + 0 * x)
    sampler = SimpleNamespace(interpolate=None)
    rows = Series(c, geo, sampler).level_rows(0.0, parts)
    eta = np.array([r["eta"] for r in rows])
    q = np.array([r["q"] for r in rows])
    np.testing.assert_allclose(eta, geo.depth, atol=1e-12)
    np.testing.assert_allclose(q[:-1], 0.2 * geo.depth, rtol=1e-9)


@pytest.fixture(scope="module")
def coarse_trench(tmp_path_factory):
    """cases/trench-1in3.toml at dx = 0.02 (20 rows upstream) on a shortened reach (1.5 m
    before the trench, 1 m after), 10 s, averaged over the last 5 s."""
    from sphflume import case as C
    from sphflume.runner import run
    root = Path(__file__).resolve().parents[1]
    c = C.load(root / "cases" / "trench-1in3.toml", [
        "numerics.dx=0.02", "flume.bed=[[0.0, 0.0], [1.5, 0.0], [2.025, -0.175], "
        "[6.025, -0.175], [6.55, 0.0], [7.55, 0.0]]", "output.section=4.025",
        "output.sections=[]", "run.t_end=10", "output.average_window=5", "output.vtu=false"])
    return run(c, tmp_path_factory.mktemp("trench"), quiet=True)


@pytest.mark.slow
def test_the_steep_trench_slows_the_near_bed_flow_at_the_slope_s_foot(coarse_trench):
    """Under the laboratory's flow (d = 0.39 m, 0.51 m/s) the near-bed flow over the 1:3
    slope is slowest at its foot (x = 2.025 m): measured 2026-12-23 at dx = 0.02, the
    time-mean along-bed velocity dx above the bed falls to 0.021 m/s at x = 2.03 m and
    stays downstream ('attached'; with the earlier symmetric V-cycle, 6% backflow there:
    'incipient'). This closure does not detach it, where the laboratory saw a
    recirculation. The inflow region's pressure is hydrostatic within 3% (measured L2
    0.41%, noise 0.68% of the bed's hydrostatic pressure); nothing lost."""
    s = coarse_trench
    assert s["status"] == "finished" and s["particles_lost"] == 0 and s["particle_balance"] == 0
    low = s["recirculation"]["lines"][0]
    assert 1.9 <= low["slowest_x_m"] <= 2.3 and low["slowest_u_t_m_per_s"] < 0.1 * 0.51
    assert s["inflow_pressure"]["l2_error"] < 0.03 and s["inflow_pressure"]["noise"] < 0.03
    (floor,) = s["sections"]
    assert floor["depth_m"] == pytest.approx(0.39 + 0.175, abs=0.03)
    # the discharge through the floor's section is the inflow's
    assert floor["u_mean_m_per_s"] * floor["depth_m"] == pytest.approx(0.51 * 0.39, rel=0.05)


def test_the_flow_field_reaches_a_tailwater_above_the_fed_surface(channel_case):
    """A jump's tailwater (outflow.level 0.3 m over a 0.1-m feed) stands above the fed
    surface: the averaged field's grid and the sections reach over it (they stopped at
    the fed surface + d/2, 0.15 m), and a level at the fed surface leaves them as they were."""
    high = channel_case(outflow={"level": 0.3})
    geo = build(high)[1]
    assert Averages(high, geo).grid_y.max() > 0.3
    assert Averages(high, geo).sections[0][2].max() > 0.3
    plain = channel_case()
    assert Averages(plain, build(plain)[1]).grid_y.max() < 0.16
