"""boundaries.inflow: the melting piston's and the inlet buffer's columns, the
developed inflow, the buffer's pressure."""

import numpy as np
import pytest

from sphflume import case as C
from sphflume.geometry import build
from sphflume.hydraulics import log_law_profile
from sphflume.particles import FLUID, INLET
from sphflume.simulation import Simulation


def _case(channel_case, **over):
    return channel_case({"numerics": {"dx": 0.0125}, "inflow": {"treatment": "buffer"}}, **over)


def test_buffer_is_three_columns_as_deep_as_the_water(channel_case):
    c = _case(channel_case)
    P, info = build(c)[:2]
    inlet = P.pos[P.kind == INLET]
    assert inlet.shape[0] == 3 * info.n_rows
    assert np.allclose(sorted(set(np.round(inlet[:, 0] / 0.0125, 6))), [-2.5, -1.5, -0.5])
    assert inlet[:, 1].max() < 0.1  # no rows above the water: no wall at the surface


def test_developed_inflow_rows_carry_the_feed_discharge(channel_case):
    c = _case(channel_case, flow={"inflow_profile": "developed", "start": "developed"})
    sim = Simulation(c)
    shape = sim.inflow.row_shape
    n = shape.size
    assert abs(shape.mean() - 1.0) < 1e-12
    # the eq. (20) shape: slowest row at the bed, fastest at the surface, ratio as eq. (20)
    eta = (np.arange(n) + 0.5) / n
    ref = 2 * eta - eta ** 2
    assert np.allclose(shape / shape[-1], ref / ref[-1], rtol=1e-12)
    # the interior starts on the same profile (eq. 20 with U_mean = U_feed)
    f = sim.parts.kind == FLUID
    y = sim.parts.pos[f, 1]
    u = sim.parts.vel[f, 0]
    e = y / c.flow.depth
    assert np.allclose(u, 1.5 * c.flow.feed_velocity * (2 * e - e * e), rtol=1e-12)


def test_buffer_feeds_exactly_its_discharge(channel_case):
    c = _case(channel_case, flow={"inflow_profile": "developed"})
    sim = Simulation(c)
    steps = 0
    while sim.t < 0.6:
        sim.step()
        steps += 1
    dx = c.numerics.dx
    # each row melts one particle per dx travelled: U_feed d t / dx^2, within one per row
    expect = c.flow.feed_velocity * c.flow.depth * sim.t / dx ** 2
    assert abs(sim.inflow.created - expect) <= sim.inflow.row_shape.size
    assert sim.inflow.created > 0
    assert sim.accounting()["particle_balance"] == 0


def test_developed_inflow_needs_the_buffer(channel_case):
    with pytest.raises(C.CaseError, match="inflow.treatment"):
        _case(channel_case, flow={"inflow_profile": "developed"}, inflow={"treatment": "piston"})


def test_developed_turbulent_inflow_is_the_log_law(channel_case):
    """With a turbulence model the 'developed' inflow and start carry the smooth-wall log
    law with u* = sqrt(g d S0) (the equilibrium the bed treatments are compared against),
    at the feed discharge; at the default feed velocity (the log law's depth mean) the
    rows carry the log law itself."""
    c = channel_case({"numerics": {"dx": 0.0125}, "inflow": {"treatment": "buffer"},
                      "fluid": {"nu": 1e-6}, "flume": {"slope": 1e-3},
                      "turbulence": {"model": "sps"}},
                     flow={"inflow_profile": "developed", "start": "developed"})
    sim = Simulation(c)
    shape = sim.inflow.row_shape
    n = shape.size
    assert abs(shape.mean() - 1.0) < 1e-12
    y = (np.arange(n) + 0.5) / n * c.flow.depth
    ref = log_law_profile(y, c.u_star, c.fluid.nu)
    assert np.allclose(shape / shape[-1], ref / ref[-1], rtol=1e-12)
    assert np.allclose(c.flow.feed_velocity * shape, ref, rtol=0.01)  # row mean vs depth mean
    f = sim.parts.kind == FLUID
    u, yf = sim.parts.vel[f, 0], sim.parts.pos[f, 1]
    assert np.allclose(u, log_law_profile(yf, c.u_star, c.fluid.nu),
                       rtol=0.01)


@pytest.mark.parametrize("mode", ["zero-gradient", "hydrostatic"])
def test_buffer_pressure_is_hydrostatic_plus_the_fluids_row_mean_or_hydrostatic(mode, channel_case):
    """Fluid near the inlet at P = P_h + P'(row): the zero-gradient buffer takes each row's
    P', the hydrostatic buffer P_h alone (inflow.buffer_pressure)."""
    c = _case(channel_case, inflow={"treatment": "buffer", "buffer_pressure": mode})
    sim = Simulation(c)
    P, pc = sim.parts, sim.inflow
    dx, yb = c.numerics.dx, pc.yb
    p_h = 1000.0 * 9.81 * np.maximum(c.flow.depth - (P.pos[:, 1] - yb), 0.0)
    row = np.floor((P.pos[:, 1] - yb) / dx)
    P.p[:] = p_h + 7.0 * row + 3.0  # P' of row k: 7 k + 3 Pa
    pc.prescribe_pressure(P, p_h)
    b = P.kind == INLET
    expect = p_h[b] + (7.0 * row[b] + 3.0 if mode == "zero-gradient" else 0.0)
    assert np.allclose(P.p[b], expect, atol=1e-9)
