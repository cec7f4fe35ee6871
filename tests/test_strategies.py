"""Every registry against the choices its case field declares, and every registered
strategy against the property it exists for: each bed keeps still water at rest and
hydrostatic, each inflow feeds its discharge, each outflow drains it, each turbulence
model gives its eddy viscosity, each pressure gradient and PPE source its operator,
each PPE solver its solution, each wall function its bed stress, each flume kind its
ends."""

from types import SimpleNamespace

import numpy as np
import pytest

from sphflume import boundaries
from sphflume import case as C
from sphflume.boundaries.wall_function import WALL_FUNCTIONS
from sphflume.case.validate import choices_of, declared_type
from sphflume.flume import FLUMES
from sphflume.hydrostatic import SPLITS
from sphflume.momentum import GRADIENTS, WALL_VELOCITIES
from sphflume.particles import FLUID, OUTFLOW
from sphflume.pressure import DIRICHLET, SOURCES, UNKNOWN, assemble
from sphflume.pressure.solver import AMG_METHODS, SOLVERS, make_solver
from sphflume.simulation import Simulation
from sphflume.step_fields import step_fields
from sphflume.closures import MODELS

REGISTRIES = [("flume.type", FLUMES), ("bed.treatment", boundaries.BEDS),
              ("inflow.treatment", boundaries.INFLOWS), ("outflow.velocity", boundaries.OUTFLOWS),
              ("bed.wall_function", WALL_FUNCTIONS), ("bed.wall_velocity", WALL_VELOCITIES),
              ("turbulence.model", MODELS), ("pressure.source", SOURCES),
              ("pressure.gradient", GRADIENTS), ("pressure.solver", SOLVERS),
              ("pressure.amg", AMG_METHODS)]


@pytest.mark.parametrize("key,registry", REGISTRIES, ids=[k for k, _ in REGISTRIES])
def test_every_choice_has_a_strategy_and_every_strategy_a_choice(key, registry):
    section, name = key.split(".")
    assert set(registry) == set(choices_of(declared_type(section, name)))


def test_the_hydrostatic_split_is_chosen_by_its_flag():
    assert set(SPLITS) == {True, False} and declared_type("pressure", "hydrostatic") is bool


def _tank(**sections):
    base = {"flume": {"type": "tank", "length": 0.3, "height": 0.2},
            "flow": {"depth": 0.1}, "numerics": {"dx": 0.0125}}
    for k, v in sections.items():
        base.setdefault(k, {}).update(v)
    return C.from_dict(base)


def _fields(sim):
    """Stage 1 of a step at the simulation's present state."""
    sim.bed.update_ghosts(sim.parts)
    return step_fields(sim.parts, sim.bed, sim.free_surface, sim.h, sim.m, sim.rho0)


@pytest.mark.parametrize("bed", sorted(boundaries.BEDS))
def test_every_bed_keeps_still_water_at_rest_and_hydrostatic(bed):
    sim = Simulation(_tank(bed={"treatment": bed}))
    for _ in range(60):
        sim.step()
    P = sim.parts
    f = P.kind == FLUID
    g = abs(sim.case.gvec[1])
    assert np.hypot(*P.vel[f].T).max() < 0.01 * np.sqrt(g * 0.1)
    deep = f & (P.pos[:, 1] < 0.05) & (np.abs(P.pos[:, 0] - 0.15) < 0.1)
    p_ref = 1000.0 * g * (sim.geometry.surface - P.pos[deep, 1])
    assert np.abs(P.p[deep] / p_ref - 1).max() < 0.03


@pytest.mark.parametrize("inflow", sorted(boundaries.INFLOWS))
def test_every_inflow_feeds_its_discharge(inflow, channel_case):
    sim = Simulation(channel_case(inflow={"treatment": inflow}))
    t = 0.0
    while t < 0.2:
        t += sim.step()
    fed = sim.inflow.created * sim.dx ** 2  # m^2 of water per unit width
    expected = sim.case.flow.feed_velocity * sim.geometry.depth * t
    assert abs(fed - expected) <= sim.geometry.n_rows * sim.dx ** 2  # one column


@pytest.mark.parametrize("velocity", sorted(boundaries.OUTFLOWS))
def test_every_outflow_drains_what_is_fed(velocity, channel_case):
    """Over 0.3 s the water in the flume changes by less than a column of particles:
    what the outflow deletes keeps pace with what the inflow feeds."""
    sim = Simulation(channel_case(outflow={"velocity": velocity}))
    t = 0.0
    while t < 0.3:
        t += sim.step()
    acc = sim.accounting()
    assert acc["particles_deleted"] > 0 and acc["particle_balance"] == 0
    assert abs(acc["particles_now"] - acc["particles_initial"]) <= 2 * sim.geometry.n_rows


@pytest.mark.parametrize("model", sorted(MODELS))
def test_every_turbulence_model_gives_its_eddy_viscosity(model, channel_case):
    """A linear shear u = gamma y: none gives no stress; sps nu_T = (Cs dx)^2 gamma
    (eq. 4); the mixing length nu_T = l^2 gamma (zero at the bed, the largest inside);
    k-epsilon its C_mu k^2/eps, positive."""
    # k-epsilon takes the wall function's u* in the first row: a slipping bed
    bed = {"treatment": "mirror", "wall_function": "log-law"} if model == "k-epsilon" else {}
    c = channel_case(turbulence={"model": model}, fluid={"nu": 1e-6},
                     flow={"feed_velocity": 0.2}, bed=bed)
    sim = Simulation(c)
    P, gamma = sim.parts, 2.0
    P.vel[:, 0] = np.where(P.kind == FLUID, gamma * P.pos[:, 1], 0.0)
    f = _fields(sim)
    T = sim.turbulence.stress(P, f, P.vel, sim.bed, 1e-3)
    inner = (P.kind == FLUID) & (P.pos[:, 1] > 3 * sim.h) & (P.pos[:, 1] < 0.1 - 3 * sim.h) \
        & (P.pos[:, 0] > 0.3) & (P.pos[:, 0] < 0.7)
    if model == "none":
        assert T is None
        return
    nu_t = sim.turbulence.nu_t[inner]
    if model == "sps":
        np.testing.assert_allclose(nu_t, (c.turbulence.cs * c.numerics.dx) ** 2 * gamma,
                                   rtol=0.02)
    else:
        assert nu_t.max() > 0 and np.all(nu_t >= 0)
    np.testing.assert_allclose(T[inner, 1], nu_t * gamma, rtol=0.02)


@pytest.mark.parametrize("name", sorted(GRADIENTS))
def test_every_pressure_gradient_has_its_property(name, make_cloud):
    """'corrected' is exact for a linear pressure on a jittered lattice, whatever the
    background pressure; 'symmetric' (eq. 15) conserves momentum: its pair forces are
    equal and opposite, so they sum to zero for any pressure field."""
    cl = make_cloud(n=24, jitter=0.1, seed=2)
    c = C.from_dict({"flume": {"slope": 4e-4, "length": 1.0}, "fluid": {"nu": 1e-4},
                     "numerics": {"dx": cl.dx}, "pressure": {"gradient": name}})
    f = SimpleNamespace(args=cl.args, nb=cl.nb, vol=cl.vol, L=cl.L, rho=cl.rho)
    x, y = cl.pos.T
    grad = GRADIENTS[name](c)
    if name == "corrected":
        g = grad.acceleration(f, 1000.0 * (2.0 * x - 9.81 * y) + 5000.0)
        np.testing.assert_allclose(g[cl.inner], np.tile([2.0, -9.81], (cl.inner.sum(), 1)),
                                   atol=1e-8)
    else:
        p = np.random.default_rng(0).uniform(0, 2000.0, x.size)
        total = (c.m * grad.acceleration(f, p)).sum(0)
        assert np.abs(total).max() < 1e-9 * c.m * np.abs(grad.acceleration(f, p)).sum()


@pytest.mark.parametrize("name", sorted(SOURCES))
def test_every_ppe_source_sees_a_compression(name):
    """A uniform convergence u* = -a (r - r_c) inside still water: every source is
    negative there (rho* > rho0, div u* < 0), and the divergence's is div u*/dt =
    -2a/dt."""
    sim = Simulation(_tank(pressure={"source": name}))
    P = sim.parts
    f = _fields(sim)
    a, dt = 0.5, 1e-3
    centre = np.array([0.15, 0.05])
    ustar = np.where((P.kind == FLUID)[:, None], -a * (P.pos - centre), 0.0)
    src = sim.projection.source(P, f, ustar, dt)
    inner = (P.kind == FLUID) & (np.abs(P.pos - centre).max(1) < 0.02)
    assert (src[inner] < 0).all()
    if name == "divergence":
        np.testing.assert_allclose(src[inner], -2 * a / dt, rtol=0.02)


@pytest.mark.parametrize("name", sorted(SOLVERS))
def test_every_ppe_solver_solves_the_manufactured_problem(name, make_cloud):
    """P = sin(pi x) sin(pi y) on the unit square's interior, Dirichlet at its edge."""
    cl = make_cloud(n=30, dx=1 / 30)
    x, y = cl.pos.T
    exact = np.sin(np.pi * x) * np.sin(np.pi * y)
    edge = np.abs(cl.pos - 0.5).max(1) > 0.5 - 2.5 * cl.h
    role = np.where(edge, DIRICHLET, UNKNOWN).astype(np.int8)
    src = -2 * np.pi ** 2 * exact / cl.rho0
    A, b = assemble(cl.nb, cl.m, np.full(x.size, cl.rho0), cl.h, role, exact, src)
    solver = make_solver(C.from_dict({"flume": {"slope": 4e-4, "length": 1.0},
                                      "pressure": {"solver": name, "tol": 1e-10}}).pressure)
    p = solver.solve(A, b)
    assert np.abs(p - exact)[~edge].max() < 0.02 and solver.last_residual < 1e-8


@pytest.mark.parametrize("name", sorted(WALL_FUNCTIONS))
def test_every_wall_function_gives_its_bed_stress(name, channel_case):
    """Free slip exerts nothing; the log law decelerates the near-bed fluid only."""
    c = channel_case(bed={"treatment": "mirror", "wall_function": name}, fluid={"nu": 1e-6},
                     turbulence={"model": "mixing-length"}, flow={"feed_velocity": 0.3})
    sim = Simulation(c)
    P = sim.parts
    f = _fields(sim)
    acc = sim.bed.shear_acceleration(P, f.nb, f.vol, c.fluid.nu)
    fluid = P.kind == FLUID
    if name == "none":
        assert not acc.any()
        return
    near = fluid & (P.pos[:, 1] < sim.h) & (P.pos[:, 0] > 0.2) & (P.pos[:, 0] < 0.8)
    far = fluid & (P.pos[:, 1] > 3 * sim.h)
    assert (acc[near, 0] < 0).all() and not acc[far].any()


@pytest.mark.parametrize("kind", sorted(FLUMES))
def test_every_flume_kind_has_its_ends(kind):
    sections = dict(flume={"type": kind, "length": 0.4, "height": 0.2, "slope": 4e-4,
                           "measured_length": 0.2},
                    flow={"depth": 0.1}, numerics={"dx": 0.0125}, fluid={"nu": 1e-4})
    sim = Simulation(C.from_dict(sections))
    if kind == "tank":
        assert isinstance(sim.inflow, boundaries.EndWall) and sim.geometry.x_out is None
        assert not (sim.parts.kind == OUTFLOW).any() and sim.inflow.discharge(1.0) == 0.0
    elif kind == "periodic":  # no ends at all: nothing fed, nothing behind them
        assert sim.geometry.x_out is None and sim.inflow.discharge(1.0) == 0.0
        assert not sim.inflow.behind(sim.parts).any() and not sim.outflow.behind(sim.parts).any()
        assert not (sim.parts.kind == OUTFLOW).any() and sim.flume.period == 0.4
    else:
        assert sim.inflow.discharge(1.0) > 0 and sim.geometry.x_out == 0.4
        assert (sim.parts.kind == OUTFLOW).any()
