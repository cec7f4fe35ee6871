"""projection: the PPE's sources and the roles of its rows."""

from types import SimpleNamespace

import numpy as np

from sphflume import case as C
from sphflume.particles import DUMMY, FLUID
from sphflume.pressure.assembly import DIRICHLET, EXCLUDED, UNKNOWN
from sphflume.pressure.source import DivergenceSource, MixedSource
from sphflume.simulation import Simulation
from sphflume.step_fields import step_fields


def _tank():
    return C.from_dict({"flume": {"type": "tank", "length": 0.3, "height": 0.3},
                        "flow": {"depth": 0.2}, "numerics": {"dx": 0.01}})


def test_divergence_source_of_a_linear_velocity(jittered):
    """div u*/dt of u* = (a x, 0) is a/dt inside the fluid; a solenoidal u* gives 0."""
    cl = jittered
    f = SimpleNamespace(args=cl.args, nb=cl.nb, vol=cl.vol, L=cl.L, rho=cl.rho,
                        kind=np.zeros(len(cl.pos), np.int8), fluid=np.ones(len(cl.pos), bool))
    x, y = cl.pos[:, 0], cl.pos[:, 1]
    src = DivergenceSource(_tank())
    dt, i = 1e-3, cl.inner
    u = np.column_stack([0.5 * x, np.zeros_like(x)])
    np.testing.assert_allclose(src(None, f, u, dt)[i], 0.5 / dt, rtol=1e-9)
    u = np.column_stack([0.5 * x + 0.2 * y, -0.5 * y + 0.1])
    assert np.abs(src(None, f, u, dt)[i]).max() < 1e-6 / dt


def test_roles_of_a_still_tank():
    """Interior fluid and wet walls are unknowns, the top fluid row Dirichlet, dummies and
    dry walls excluded; the mixed source of the lattice at rest is its density term only,
    alpha (rho0 - rho)/(rho0 dt^2) inside (the lattice's summation density is 0.02% short
    of rho0 there)."""
    sim = Simulation(_tank())
    P = sim.parts
    f = step_fields(P, sim.bed, sim.free_surface, sim.h, sim.m, sim.rho0)
    role, pval, off = sim.projection.roles(P, f)
    fluid, y = P.kind == FLUID, P.pos[:, 1]
    assert (role[fluid & (y < 0.17)] == UNKNOWN).all()
    assert (role[fluid & (y > 0.19)] == DIRICHLET).all()
    assert (role[P.kind == DUMMY] == EXCLUDED).all() and (role[f.dry] == EXCLUDED).all()
    assert not off.any()  # a particle bed has no ghosts to offset
    assert isinstance(sim.projection.source, MixedSource)
    dt = 2e-3
    src = sim.projection.source(P, f, np.zeros((P.n, 2)), dt)
    inner = fluid & (y > 0.05) & (y < 0.15) & (np.abs(P.pos[:, 0] - 0.15) < 0.1)
    expect = 0.05 * (1000.0 - f.rho[inner]) / (1000.0 * dt * dt)
    np.testing.assert_allclose(src[inner], expect, rtol=1e-6, atol=1e-9)
