import numpy as np

from sphflume import case as C
from sphflume.geometry import bed_height, build
from sphflume.particles import DUMMY, FLUID, INFLOW_DUMMY, INFLOW_WALL, OUTFLOW, WALL


def _case(channel_case, **over):
    return channel_case(**over)


def test_flat_channel_layers_and_piston(channel_case):
    c = _case(channel_case)
    P, info = build(c)[:2]
    dx = 0.01
    walls, dummies = P.pos[P.kind == WALL], P.pos[P.kind == DUMMY]
    assert np.allclose(walls[:, 1], -dx / 2)
    assert set(np.round(dummies[:, 1] / dx, 6)) == {-1.5, -2.5}
    # every dummy takes the pressure of the wall particle above it
    part = P.partner[P.kind == DUMMY]
    assert np.allclose(P.pos[part, 0], dummies[:, 0])
    fl = P.pos[P.kind == FLUID]
    assert fl[:, 1].min() == np.float64(dx / 2) and abs(fl[:, 1].max() - (0.1 - dx / 2)) < 1e-12
    assert (P.kind == OUTFLOW).sum() > 0 and (P.pos[P.kind == OUTFLOW, 0] > 1.0).all()
    # piston: one wall column and two dummy columns, 5 rows above the water
    assert (P.kind == INFLOW_WALL).sum() == 10 + 5 and (P.kind == INFLOW_DUMMY).sum() == 30
    assert np.all(P.vel[P.kind == FLUID, 0] == c.flow.feed_velocity)


def test_polyline_bed_puts_boundary_below_and_fluid_above(channel_case):
    bed = [[0.0, 0.0], [0.3, 0.0], [0.45, -0.05], [0.6, -0.05], [0.75, 0.0], [1.0, 0.0]]
    c = _case(channel_case, flume={"bed": bed})
    P, info = build(c)[:2]
    poly = info.poly
    b = np.arange(P.n) < P.n_boundary
    bedb = b & ((P.kind == WALL) | (P.kind == DUMMY))
    assert np.all(P.pos[bedb, 1] < bed_height(poly, P.pos[bedb, 0]))
    fl = (P.kind == FLUID) | (P.kind == OUTFLOW)
    assert np.all(P.pos[fl, 1] > bed_height(poly, P.pos[fl, 0]))
    # the trench is filled up to the flat surface
    inside = fl & (np.abs(P.pos[:, 0] - 0.5) < 0.05)
    assert P.pos[inside, 1].min() < -0.04


def test_tank_has_walls_on_three_sides():
    c = C.from_dict({"flume": {"type": "tank", "length": 0.4, "height": 0.3},
                     "flow": {"depth": 0.2}, "numerics": {"dx": 0.01}})
    P, info = build(c)[:2]
    w = P.pos[P.kind == WALL]
    assert np.isclose(w[:, 0].min(), -0.005) and np.isclose(w[:, 0].max(), 0.405)
    assert (P.kind == FLUID).sum() == 40 * 20
    assert info.x_out is None and not (P.kind == INFLOW_WALL).any()
