"""The hydraulic jump's measures (sphflume/hydraulic_jump.py) on a made jump: its toe,
the depths either side, Fr1 and Belanger's ratio, the jump's length."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from sphflume.hydraulic_jump import HydraulicJump, belanger_ratio


def test_belanger_ratio():
    assert belanger_ratio(1.0) == pytest.approx(1.0)
    assert belanger_ratio(3.0) == pytest.approx(0.5 * (np.sqrt(73.0) - 1.0))


def _case(y1=0.04, U1=1.8, level=0.144):
    return SimpleNamespace(fluid=SimpleNamespace(gravity=9.81), h=0.006,
                           flow=SimpleNamespace(depth=y1, feed_velocity=U1),
                           flume=SimpleNamespace(length=2.5),
                           outflow=SimpleNamespace(level=level))


GEO = SimpleNamespace(poly=np.array([[0.0, 0.0], [2.5, 0.0]]),
                      bed_height=lambda x: np.zeros_like(np.asarray(x, float)))


def _jump(toe, y1, y2, q, length):
    """water_level rows of a jump from y1 to y2 over `length` after the toe, at 3 times."""
    xs = np.arange(0.01, 2.5, 0.02)
    rows = []
    for t, dx in ((8.0, -0.01), (9.0, 0.0), (10.0, 0.01)):
        s = np.clip((xs - toe - dx) / length, 0.0, 1.0)
        rows.append(pd.DataFrame({"t_s": t, "x_m": xs, "eta_m": y1 + (y2 - y1) * s,
                                  "q_m2_per_s": q}))
    return pd.concat(rows)


def test_a_made_jump_is_measured():
    y1, q = 0.04, 0.072
    fr1 = q / (y1 * np.sqrt(9.81 * y1))
    y2 = y1 * belanger_ratio(fr1)
    s = HydraulicJump(_case(), GEO).summary(_jump(0.9, y1, y2, q, 6.0 * y2))
    # the toe is read where the rise has gone a tenth of its way (D = y2 here)
    assert s["toe_x_m"] == pytest.approx(0.9 + 0.6 * y2, abs=0.03)
    assert s["toe_drift_m_per_s"] == pytest.approx(0.01, abs=1e-3)
    assert s["upstream_depth_m"] == pytest.approx(y1) and s["downstream_depth_m"] == pytest.approx(y2)
    assert s["froude_upstream"] == pytest.approx(fr1)
    assert s["ratio_over_belanger"] == pytest.approx(1.0)
    # from there to 95% of the rise: 0.85 of the made ramp's 6 y2
    assert s["jump_length_over_y2"] == pytest.approx(6.0 * 0.85, abs=0.3)


def test_only_a_supercritical_feed_under_a_tailwater_is_a_jump():
    assert HydraulicJump.of(_case(), GEO) is not None
    assert HydraulicJump.of(_case(U1=0.3), GEO) is None  # subcritical
    assert HydraulicJump.of(_case(level=None), GEO) is None
    bumpy = SimpleNamespace(poly=np.array([[0.0, 0.0], [1.0, 0.1], [2.5, 0.0]]),
                            bed_height=GEO.bed_height)
    assert HydraulicJump.of(_case(), bumpy) is None


def test_the_roller_is_the_reversed_surface_flow_after_the_toe():
    """A made field: u = -0.2 m/s at the surface from 0.9 to 1.3 m (the roller), 0.5 m/s
    below it and elsewhere; rows above each column's surface never wet (NaN)."""
    y1, q = 0.04, 0.072
    y2 = y1 * belanger_ratio(q / (y1 * np.sqrt(9.81 * y1)))
    x = np.arange(0.005, 2.5, 0.01)
    y = np.arange(0.0025, 0.2, 0.01)
    eta = np.where(x < 0.9, y1, y2)
    u = np.where(y[:, None] < eta[None, :], 0.5, np.nan)
    top = (y[:, None] < eta[None, :]) & (y[:, None] >= eta[None, :] - 0.01)
    u[top & ((x >= 0.9) & (x <= 1.3))[None, :]] = -0.2
    table = _jump(0.9, y1, y2, q, 0.01)  # a sharp rise: the toe at 0.9 m
    s = HydraulicJump(_case(), GEO).summary(table, {"x": x, "u": u})
    assert s["roller_length_m"] == pytest.approx(1.3 - s["toe_x_m"], abs=0.011)
    assert s["roller_length_over_y2"] == pytest.approx(s["roller_length_m"] / y2)
    # no reversed surface flow: a roller of length zero; no field: not measured
    assert HydraulicJump(_case(), GEO).summary(table, {"x": x, "u": np.abs(u)})["roller_length_m"] == 0.0
    assert HydraulicJump(_case(), GEO).summary(table)["roller_length_m"] is None


def test_a_jump_pushed_to_the_inlet_stops_with_the_tailwater_to_lower():
    """Fluid pushed back through the piston stops the run (an inflow cannot reflect it),
    and in a jump's case the message names the tailwater against the fed stream's
    conjugate depth, 3.59 y1 at Fr1 = 2.87."""
    from sphflume import case as C
    from sphflume.particles import FLUID
    from sphflume.simulation import Simulation, SimulationError

    sim = Simulation(C.load("hydraulic-jump", ["numerics.dx=0.005", "flume.length=1.0"]))
    f = np.flatnonzero(sim.parts.kind == FLUID)
    sim.parts.pos[f[0]] = (-0.035, 0.02)  # behind the piston's three columns
    with pytest.raises(SimulationError, match=r"pushed back through the inflow.*"
                       r"outflow.level = 0.124 m.*conjugate depth is 0.144 m"):
        sim.remove_escaped()
