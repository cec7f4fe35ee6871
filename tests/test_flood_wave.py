"""The unsteady inflow (inflow.hydrograph), the normal-depth outflow and the flood wave's
celerity (cases/flood-wave.toml): the analysis against a wave of known speed, the case's
rules, and the case itself (slow)."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sphflume import case as C
from sphflume.boundaries.inflow import MeltingPiston
from sphflume.flood_wave import _half_rise_times, celerity, diffusion_wave
from sphflume.runner import run
from sphflume.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "flood-wave.toml"


def test_the_inflow_follows_its_hydrograph():
    sim = Simulation(C.load(CASE, ["numerics.dx=0.01", "flow.depth=0.08"]))
    u = sim.inflow.velocity
    assert isinstance(sim.inflow, MeltingPiston)
    assert u(0.0) == pytest.approx(0.10464) and u(1.0) == pytest.approx(0.10464)
    assert u(3.0) == pytest.approx(0.5 * (0.10464 + 0.1308))  # half way up the ramp
    assert u(30.0) == pytest.approx(0.10464)  # held beyond the last point
    assert sim.inflow.discharge(8.0) == pytest.approx(0.1308 * 0.08)


def test_uniform_law_and_its_kinematic_celerity():
    c = C.load(CASE)
    # eq. (20): q = g S0 D^3 / (3 nu) = U D, c = dq/dD = 3 U
    assert c.uniform_discharge(0.04) == pytest.approx(c.flow.feed_velocity * 0.04, rel=1e-4)
    assert c.kinematic_celerity(0.04) == pytest.approx(3 * c.flow.feed_velocity, rel=1e-6)


def test_half_rise_celerity_of_a_wave_of_known_speed():
    # a tanh front moving at 0.3 m/s from t = 2 s: the measure returns its speed
    t, x = np.arange(0.0, 15.0, 0.05), np.linspace(0.0, 3.0, 31)
    q = 1.0 + 0.25 * 0.5 * (1 + np.tanh((t[:, None] - 2.0 - x[None, :] / 0.3) / 0.4))
    times = _half_rise_times(pd.DataFrame(q, index=t, columns=x), 2.0)
    assert celerity(times, 0.75, 2.25) == pytest.approx(0.3, rel=0.01)


def test_diffusion_wave_goes_to_the_kinematic_one_as_diffusion_vanishes():
    # a step fed at x = 0 from t = 1 s: with little diffusion its middle arrives at x / c
    t = np.arange(0.0, 12.0, 0.01)
    fed = (t > 1.0).astype(float)
    q = diffusion_wave(t, fed, 1.5, 0.3, 1e-3)
    assert t[np.argmax(q >= 0.5)] == pytest.approx(1.0 + 1.5 / 0.3, abs=0.05)
    assert q[-1] == pytest.approx(1.0, abs=0.02)


@pytest.mark.parametrize("sets, key, says", [
    (["inflow.hydrograph=[[1.0, 0.1], [2.0, 0.2]]"], "inflow.hydrograph", "start at t = 0"),
    (["inflow.hydrograph=[[0.0, 0.1], [0.0, 0.2]]"], "inflow.hydrograph", "t increasing"),
    (["inflow.hydrograph=[[0.0, 0.1], [2.0, -0.2]]"], "inflow.hydrograph", "between 0"),
    (["flow.feed_velocity=0.2"], "inflow.hydrograph", "must start at flow.feed_velocity"),
    (["flow.start='rest'"], "inflow.hydrograph", "flow.start"),
    (["inflow.hydrograph=[[0.0, 0.1], 2.0]"], "inflow.hydrograph", "[t, U_feed] pairs"),
    (["flume.slope=0", "flow.feed_velocity=0.10464"], "outflow.control", "flume.slope > 0"),
])
def test_bad_hydrographs_are_refused_by_name(sets, key, says):
    with pytest.raises(C.CaseError) as e:
        C.load(CASE, sets)
    assert e.value.key == key and says in str(e.value)


def test_a_hydrograph_needs_a_channel():
    with pytest.raises(C.CaseError, match="needs flume.type = 'channel'"):
        C.load(ROOT / "cases" / "still-water.toml", ["inflow.hydrograph=[[0, 0], [1, 0.1]]"])


@pytest.mark.slow
def test_flood_wave_travels_as_the_diffusion_wave(tmp_path):
    """The shipped case (dx = 0.005, 20 s, about 2.5 minutes on 2 cores): measured
    celerity 0.428 m/s (2026-12-25), the diffusion wave's 0.398, the kinematic 0.340."""
    s = run(C.load(CASE), tmp_path, quiet=True)
    fw = s["flood_wave"]
    assert s["status"] == "finished"
    assert fw["celerity_over_diffusion_wave"] == pytest.approx(1.0, abs=0.15)
    assert fw["celerity_m_per_s"] > fw["kinematic_celerity_base_m_per_s"]
    assert fw["kinematic_wave_number"] > 20
