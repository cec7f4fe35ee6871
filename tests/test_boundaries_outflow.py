"""boundaries.outflow: the open outflow, its discharge and the radiation condition for
long waves (Sommerfeld)."""

import math

import numpy as np
import pytest

from sphflume.particles import FLUID, OUTFLOW
from sphflume.simulation import Simulation


def _lift_outlet(sim, dz):
    """Lift the fluid from the tailwater gauge to x_out by dz (the rows move, no water
    is added)."""
    P, out = sim.parts, sim.outflow
    reach = 2 * getattr(out, "window", max(0.1, 4 * sim.h))
    near = (P.kind == FLUID) & (P.pos[:, 0] > out.x_out - reach)
    P.pos[near, 1] += dz


def _source(sim, c):
    """The FLUID the outflow rows copy u and v from: the tailwater gauge's for the
    radiating outflow, the 2h beside x_out for the extrapolated one."""
    P, out = sim.parts, sim.outflow
    if hasattr(out, "gauged"):
        return out.gauged(P)[0]
    return (P.kind == FLUID) & (P.pos[:, 0] > out.x_out - 2 * c.h)


def _prescribed_discharge(sim, c):
    """sum over the rows the outflow extrapolates of its row velocity, times dx."""
    P, dx = sim.parts, c.numerics.dx
    out = P.kind == OUTFLOW
    up = (P.kind == FLUID) & (P.pos[:, 0] > sim.outflow.x_out - 2 * c.h)
    rows_up = np.unique(np.floor(P.pos[up, 1] / dx).astype(int))
    rows = np.floor(P.pos[out, 1] / dx).astype(int)
    return sum(P.vel[out, 0][rows == r].mean() for r in rows_up if (rows == r).any()) * dx


@pytest.mark.parametrize("dz", [0.0, 0.004, -0.003])
def test_radiating_outflow_passes_the_wave_flux(dz, channel_case):
    c = channel_case(outflow={"velocity": "radiating"})
    sim = Simulation(c)
    _lift_outlet(sim, dz)
    eta = sim.outflow.outlet_depth(sim.parts)
    assert abs(eta - (c.flow.depth + dz)) < 1e-9
    q_in = sim.inflow.discharge(0.0)
    # the wave's flux, and the tailgate's first 1e-3 s of integral
    expect = q_in + math.sqrt(c.fluid.gravity * c.flow.depth) * dz * (
        1 + 1e-3 / sim.outflow.t_integral)
    assert abs(sim.outflow.target_discharge(sim.parts, q_in, 1e-3) - expect) < 1e-6 * q_in
    sim.outflow.eta, sim.outflow.held = None, 0.0  # the first call again, for update()
    sim.outflow.update(sim.parts, q_in, 1e-3)
    P = sim.parts
    # the outflow columns carry q_in + sqrt(g d) (eta - D), row by row
    out = P.kind == OUTFLOW
    assert out.any()
    assert abs(_prescribed_discharge(sim, c) - expect) < 1e-3 * q_in

def test_extrapolated_outflow_keeps_the_inflow_discharge(channel_case):
    c = channel_case(outflow={"velocity": "extrapolated"})
    sim = Simulation(c)
    _lift_outlet(sim, 0.004)
    q_in = sim.inflow.discharge(0.0)
    sim.outflow.update(sim.parts, q_in, 1e-3)
    assert abs(_prescribed_discharge(sim, c) - q_in) < 1e-3 * q_in


@pytest.mark.parametrize("mode", ["extrapolated", "radiating"])
def test_outflow_rows_never_run_backwards(mode, channel_case):
    """A slow near-bed row upstream running backwards must not make its OUTFLOW particles
    feed fluid back upstream (the open boundary would turn into an inflow); the rows
    still carry the discharge."""
    c = channel_case(outflow={"velocity": mode})
    sim = Simulation(c)
    P, out, dx = sim.parts, sim.outflow, c.numerics.dx
    low = _source(sim, c) & (P.pos[:, 1] < 2 * dx)  # the two bed rows
    P.vel[low, 0] = -0.05
    q_in = sim.inflow.discharge(0.0)
    out.update(P, q_in, 1e-3)
    o = P.kind == OUTFLOW
    rows = np.floor(P.pos[o, 1] / dx).astype(int)
    assert (P.vel[o, 0][rows < 2] == 0.0).all()
    assert (P.vel[o, 0] >= 0.0).all()
    assert abs(_prescribed_discharge(sim, c) - q_in) < 1e-3 * q_in


def test_radiating_depth_is_low_passed_over_the_transit_time(channel_case):
    c = channel_case(outflow={"velocity": "radiating"})
    sim = Simulation(c)
    out = sim.outflow
    q_in = sim.inflow.discharge(0.0)
    out.update(sim.parts, q_in, 1e-3)  # the first call takes the depth as it is
    assert abs(out.eta - c.flow.depth) < 1e-9
    assert abs(out.tau - out.window / math.sqrt(abs(c.gvec[1]) * c.flow.depth)) < 1e-12
    _lift_outlet(sim, 0.004)
    out.update(sim.parts, q_in, 1e-3)
    assert abs((out.eta - c.flow.depth) - 0.004 * 1e-3 / out.tau) < 1e-9


def test_the_tailgate_integral_grows_with_a_standing_offset_and_is_bounded(channel_case):
    """A level held 2 mm above D adds c x 2 mm x t / T_i to the discharge (the proportional
    part alone leaves such an offset standing), up to 5% of the depth; it survives a
    checkpoint."""
    c = channel_case(outflow={"velocity": "radiating"})
    sim = Simulation(c)
    out, q_in = sim.outflow, sim.inflow.discharge(0.0)
    _lift_outlet(sim, 0.002)
    out.target_discharge(sim.parts, q_in, 1e-3)  # eta takes the lifted depth
    out.held = 0.0
    for _ in range(100):
        q = out.target_discharge(sim.parts, q_in, 0.01)
    assert abs(out.held - 0.002 * 1.0 / out.t_integral) < 1e-12
    assert abs(q - q_in - out.c_wave * (0.002 + out.held)) < 1e-12
    assert abs(out.t_integral - 4 * out.x_out / out.c_wave) < 1e-12
    twin = Simulation(c).outflow
    twin.set_state(out.state())
    assert twin.held == out.held
    for _ in range(10):
        out.target_discharge(sim.parts, q_in, 100.0)
    assert out.held == 0.05 * c.flow.depth


def test_the_radiating_outflow_holds_the_tailwater_level_it_is_given(channel_case):
    """outflow.level 1 cm above the uniform flow's: on the initial water the outflow
    drains less than the inflow feeds, by c x 1 cm with c = sqrt(g D) the long wave's
    speed in the tailwater D = 0.11 m, until the level stands there."""
    c = channel_case(outflow={"velocity": "radiating", "level": 0.11})
    sim = Simulation(c)
    q_in = sim.inflow.discharge(0.0)
    assert sim.outflow.tailwater == pytest.approx(0.11)
    expect = q_in - math.sqrt(abs(c.gvec[1]) * 0.11) * 0.01 * (
        1 + 1e-3 / sim.outflow.t_integral)
    assert abs(sim.outflow.target_discharge(sim.parts, q_in, 1e-3) - expect) < 1e-9


def test_a_tailwater_below_the_bed_is_refused(channel_case):
    from sphflume.case import CaseError
    with pytest.raises(CaseError, match="outflow.level"):
        channel_case(outflow={"level": -0.01})


def test_the_tailwater_gauge_stands_upstream_of_the_outlets_drawdown(channel_case):
    """The level is read over [x_out - 2W, x_out - W]: a surface drawn down over the
    last W (the fluid accelerating into the outflow rows) does not move it."""
    c = channel_case(outflow={"velocity": "radiating"})
    sim = Simulation(c)
    P, out = sim.parts, sim.outflow
    assert out.window == min(max(0.1, 4 * c.h), out.x_out / 4)
    assert out.gauge == pytest.approx((out.x_out - 2 * out.window, out.x_out - out.window))
    last = (P.kind == FLUID) & (P.pos[:, 0] > out.gauge[1])
    P.pos[last, 1] -= 0.003
    assert abs(out.outlet_depth(P) - c.flow.depth) < 1e-9
    _lift_outlet(sim, 0.002)
    assert abs(out.outlet_depth(P) - (c.flow.depth + 0.002)) < 1e-9


def test_the_radiating_rows_take_the_gauges_profile_not_the_outlets(channel_case):
    """A profile distorted beside x_out (its top rows 10% fast, its bed rows 10% slow)
    is not prescribed back on it: the OUTFLOW rows carry the gauge's profile, scaled
    to the discharge."""
    c = channel_case(outflow={"velocity": "radiating"})
    sim = Simulation(c)
    P, out, dx = sim.parts, sim.outflow, c.numerics.dx
    beside = (P.kind == FLUID) & (P.pos[:, 0] > out.x_out - 2 * c.h)
    top = P.pos[:, 1] > 0.5 * c.flow.depth
    P.vel[beside & top, 0] *= 1.1
    P.vel[beside & ~top, 0] *= 0.9
    gauge = _source(sim, c)
    rows_g = np.floor(P.pos[gauge, 1] / dx).astype(int)
    ug = {r: P.vel[gauge, 0][rows_g == r].mean() for r in np.unique(rows_g)}
    q_in = sim.inflow.discharge(0.0)
    out.update(P, q_in, 1e-3)
    o = P.kind == OUTFLOW
    rows = np.floor(P.pos[o, 1] / dx).astype(int)
    scale = q_in / (sum(ug.values()) * dx)
    for r in np.unique(rows):
        assert P.vel[o, 0][rows == r] == pytest.approx(scale * ug[r], rel=1e-9)


def test_a_short_flumes_gauge_keeps_to_its_last_half(channel_case):
    """In a 0.3-m flume W = 0.1 m would put the gauge at the inlet: W = x_out / 4."""
    c = channel_case(flume={"length": 0.3}, output={"section": 0.1})
    sim = Simulation(c)
    out = sim.outflow
    assert out.window == pytest.approx(0.075)
    assert out.gauge == pytest.approx((0.15, 0.225))
    assert abs(out.outlet_depth(sim.parts) - c.flow.depth) < 1e-9


def test_an_outlet_asked_for_no_discharge_is_shut_and_its_integral_stands(channel_case):
    """A tailwater 0.2 m above the water (a jump's, over a flume still at the fed depth):
    the target c (eta - D) + q_in is below zero, so the outflow rows stand still
    (unscaled, they let the stream run out) and J does not wind up while they do."""
    from sphflume.particles import OUTFLOW
    c = channel_case(outflow={"velocity": "radiating", "level": 0.3})
    sim = Simulation(c)
    out, P, q_in = sim.outflow, sim.parts, sim.inflow.discharge(0.0)
    assert q_in + out.c_wave * (out.outlet_depth(P) - out.tailwater) < 0
    assert (P.kind == OUTFLOW).sum() > 0  # the water past x_out starts as the outflow's
    out.held = 0.0
    for _ in range(20):
        out.prescribe(P, q_in, 0.01)
    assert out.held == 0.0
    assert np.all(P.vel[P.kind == OUTFLOW, 0] == 0.0)
