"""hydrostatic: the split P = P_h + P' and the support -grad P_h / rho0 it gives."""

import numpy as np
import pytest

from sphflume import case as C
from sphflume.hydrostatic import SPLITS, HydrostaticSplit, Unsplit
from sphflume.simulation import Simulation
from sphflume.step_fields import step_fields


def _tank(**pressure):
    return C.from_dict({"flume": {"type": "tank", "length": 0.3, "height": 0.3},
                        "flow": {"depth": 0.2}, "numerics": {"dx": 0.01},
                        "pressure": pressure})


def test_hydrostatic_pressure_is_linear_below_the_initial_surface():
    sim = Simulation(_tank())
    split = sim.split
    assert isinstance(split, HydrostaticSplit) and split.gy_solved() == 0.0
    y = sim.parts.pos[:, 1]
    np.testing.assert_allclose(split.pressure(sim.parts), 1000 * 9.81 * (0.2 - y), rtol=1e-12)
    assert isinstance(SPLITS[False](_tank(hydrostatic=False), sim.geometry), Unsplit)


def test_support_carries_the_fluid_and_fades_for_a_thrown_particle():
    """Inside the water -grad P_h / rho0 = |g_y| cancels gravity exactly (kernel fill 1);
    a particle alone in the air keeps none of it and falls."""
    sim = Simulation(_tank())
    P = sim.parts
    i = np.flatnonzero(P.kind == 0)[-1]
    P.pos[i] = [0.15, 0.28]  # 8 cm above the surface, alone
    f = step_fields(P, sim.bed, sim.free_surface, sim.h, sim.m, sim.rho0)
    acc = np.zeros((P.n, 2))
    sim.split.support(acc, f, sim.m, sim.rho0, sim.h)
    inner = (P.kind == 0) & (P.pos[:, 1] < 0.15) & (P.pos[:, 1] > 0.05) \
        & (np.abs(P.pos[:, 0] - 0.15) < 0.1)
    assert acc[inner, 1] == pytest.approx(9.81, rel=1e-12)
    assert acc[i, 1] == 0.0 and np.all(acc[:, 0] == 0.0)
