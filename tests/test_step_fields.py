"""step_fields: the step's fields at r_t (density, free surface, dry walls)."""

import numpy as np

from sphflume import case as C
from sphflume.particles import FLUID, WALL
from sphflume.simulation import Simulation
from sphflume.step_fields import step_fields


def test_still_tank_fields():
    """A 0.2 m tank: the interior at rho0 (summation density of the lattice, 0.3%), the
    top fluid row free surface and nothing below it, the side walls above the water dry."""
    c = C.from_dict({"flume": {"type": "tank", "length": 0.3, "height": 0.3},
                     "flow": {"depth": 0.2}, "numerics": {"dx": 0.01}})
    sim = Simulation(c)
    P = sim.parts
    f = step_fields(P, sim.bed, sim.free_surface, sim.h, sim.m, sim.rho0)
    fluid, y = P.kind == FLUID, P.pos[:, 1]
    inner = fluid & (y > 0.05) & (y < 0.15) & (np.abs(P.pos[:, 0] - 0.15) < 0.1)
    assert np.abs(f.rho[inner] / 1000 - 1).max() < 0.003
    top = fluid & (y > 0.19)
    assert f.surface[top].all() and not f.surface[fluid & (y < 0.17)].any()
    high_wall = (P.kind == WALL) & (y > 0.25)
    assert f.dry[high_wall].all() and not f.dry[(P.kind == WALL) & (y < 0.1)].any()
    assert (f.vol[f.dry] == 0).all()
