"""The k-epsilon model: its decay, its log layer, its diffusion operator, its bound and
its wall and inflow values, each against the analytic answer."""

import numpy as np
import pytest

from sphflume import k_epsilon as ke
from sphflume import operators as op
from sphflume.constants import C_MU, KAPPA
from sphflume.io import checkpoint
from sphflume.particles import FLUID, PARKED
from sphflume.simulation import Simulation
from sphflume.step_fields import step_fields


def test_homogeneous_turbulence_decays_as_the_model_says():
    """Without production or diffusion k(t) = k0 (1 + (C2 - 1) eps0 t/k0)^(-1/(C2 - 1))
    and eps = eps0 (k/k0)^C2: the implicit sinks follow it to first order in dt."""
    k0, e0, t_end = 1e-3, 1e-4, 20.0  # two eddy turnovers k0/eps0 ... and beyond
    k, e = np.array([k0]), np.array([e0])
    steps = 4000
    zero = np.zeros(1)
    for _ in range(steps):
        k, e = ke.advance(k, e, zero, zero, zero, t_end / steps)
    exact = k0 * (1.0 + (ke.C2 - 1.0) * e0 * t_end / k0) ** (-1.0 / (ke.C2 - 1.0))
    assert k[0] == pytest.approx(exact, rel=2e-3)
    assert e[0] == pytest.approx(e0 * (exact / k0) ** ke.C2, rel=5e-3)


def test_the_sinks_keep_k_and_eps_positive_at_any_step():
    k, e = ke.advance(np.array([1e-4]), np.array([1.0]), np.zeros(1), np.array([-1.0]),
                      np.array([-50.0]), 10.0)
    assert k[0] > 0 and e[0] > 0


def test_the_log_layer_is_in_equilibrium():
    """k = u*^2/C_mu^(1/2), eps = u*^3/(kappa y) and du/dy = u*/(kappa y): nu_T = kappa u*
    y (Durbin's bound does not bind) and the production nu_T |S|^2 equals eps."""
    us, y = 0.03, np.array([0.002, 0.01, 0.05])
    k = np.full(y.size, us ** 2 / np.sqrt(C_MU))
    eps = us ** 3 / (KAPPA * y)
    G = np.zeros((y.size, 4))
    G[:, 1] = us / (KAPPA * y)  # du/dy
    nut, s2 = ke.eddy_viscosity(k, eps, G)
    np.testing.assert_allclose(nut, KAPPA * us * y, rtol=1e-12)
    np.testing.assert_allclose(nut * s2, eps, rtol=1e-12)


def test_durbin_bounds_the_eddy_viscosity_of_a_pure_strain():
    """Plane strain u = (s x, -s y) with k/eps large: nu_T = C_mu k 0.6/(sqrt(6) C_mu |S_ij|),
    |S_ij| = sqrt(2) s, so that the normal stresses 2/3 k - 2 nu_T s stay positive."""
    s, k = 2.0, np.array([1e-2])
    G = np.array([[s, 0.0, 0.0, -s]])
    nut, _ = ke.eddy_viscosity(k, np.array([1e-8]), G)
    bound = ke.DURBIN_ALPHA / (np.sqrt(6.0) * np.sqrt(2.0) * s)
    assert nut[0] == pytest.approx(k[0] * bound, rel=1e-12)
    assert 2.0 / 3.0 * k[0] - 2.0 * nut[0] * s > 0


@pytest.mark.parametrize("coeff", ["constant", "linear"])
def test_scalar_diffusion_against_analytic_fields(coeff, make_cloud):
    """div(K grad phi) of phi = x^2 + y^2: 4 K for a constant K, and for K = 1 + 10 x,
    4 K + 20 x; at the interior particles of a lattice within 2.5%, the lattice sum of
    the kernel's second moment at h = 1.2 dx as for eq. (19) (the Morris form is not
    consistent on a disordered set, as eq. 19 is not; the viscous term lives with it)."""
    cl = make_cloud(n=30)
    x, y = cl.pos.T
    phi = x ** 2 + y ** 2
    K = np.full(x.size, 2e-3) if coeff == "constant" else 1.0 + 10.0 * x
    nb = cl.nb
    kind = np.full(x.size, FLUID, np.int8)
    d = op.scalar_diffusion(nb.indptr, nb.j, nb.r, nb.fij, cl.vol, K, phi, kind, cl.h)
    exact = 4.0 * K + (0.0 if coeff == "constant" else 20.0 * x)
    err = np.abs(d[cl.inner] - exact[cl.inner]) / np.abs(exact[cl.inner])
    assert err.max() < 0.025


def test_nezu_profile_at_mid_depth():
    k, eps = ke.nezu_profile(np.array([0.05]), 0.1, 0.02)
    assert k[0] == pytest.approx(4.78 * 0.02 ** 2 * np.exp(-1.0))
    assert eps[0] == pytest.approx(9.8 * 0.02 ** 3 / 0.1 / np.sqrt(0.5) * np.exp(-1.5))


@pytest.fixture
def ke_channel(channel_case):
    c = channel_case(turbulence={"model": "k-epsilon"}, fluid={"nu": 1e-6},
                     flow={"feed_velocity": 0.2}, bed={"treatment": "mirror",
                                                       "wall_function": "log-law"})
    return Simulation(c)


def test_a_channel_starts_from_nezu_and_takes_the_wall_law_in_the_first_row(ke_channel):
    """The fill takes Nezu & Nakagawa's k; the first row's eps is C_mu^(3/4) k^(3/2)/(kappa y);
    a slot refilled by another particle starts again from the inflow's profile."""
    sim = ke_channel
    P, model = sim.parts, sim.turbulence
    sim.bed.update_ghosts(P)
    f = step_fields(P, sim.bed, sim.free_surface, sim.h, sim.m, sim.rho0)
    model.stress(P, f, P.vel, sim.bed, 1e-3)
    src, y, _ = model.first_row(P, f, sim.bed)
    assert src.size > 0
    np.testing.assert_allclose(model.eps[src], C_MU ** 0.75 * model.k[src] ** 1.5 / (KAPPA * y),
                               rtol=1e-12)
    mid = np.flatnonzero((P.kind == FLUID) & (np.abs(P.pos[:, 1] - 0.05) < 0.004))[:5]
    k_fill, _ = ke.nezu_profile(P.pos[mid, 1], sim.case.flow.depth, sim.case.u_star)
    np.testing.assert_allclose(model.k[mid], k_fill, rtol=0.02)  # one step of change
    model.k[mid] = 1.0
    P.pid[mid] += 10 ** 9  # another particle in these slots
    model.adopt(P)
    np.testing.assert_allclose(model.k[mid], k_fill, rtol=1e-12)


def test_a_k_epsilon_channel_resumes_bit_for_bit(ke_channel, tmp_path):
    """k and eps are in the checkpoint: a channel resumed after 4 steps makes the same
    next 3 steps as the run that went on."""
    sim = ke_channel
    for _ in range(4):
        sim.step()
    checkpoint.save(tmp_path / "c.npz", sim, {})
    for _ in range(3):
        sim.step()
    again = Simulation(sim.case)
    checkpoint.load(tmp_path / "c.npz", again)
    for _ in range(3):
        again.step()
    np.testing.assert_array_equal(again.parts.pos, sim.parts.pos)
    np.testing.assert_array_equal(again.turbulence.k, sim.turbulence.k)
    assert np.isfinite(sim.turbulence.k).all() and (sim.turbulence.nu_t >= 0).all()


def test_k_and_eps_follow_their_particles_when_the_slots_are_sorted(ke_channel):
    """Simulation.reorder moves k and eps with the particles, also when the particle
    arrays grew since the last step (the slots' values are not restarted)."""
    sim = ke_channel
    sim.step()
    model, P = sim.turbulence, sim.parts
    fluid = P.kind == FLUID
    before = dict(zip(P.pid[fluid], model.k[fluid]))
    n0, extra = P.n, int((P.kind == PARKED).sum()) + 1
    far = np.column_stack([np.linspace(0.1, 0.9, extra), np.full(extra, -50.0)])
    P.append(far, np.zeros((extra, 2)), FLUID)  # more than the parked slots: grows
    assert P.n > n0
    P.remove((P.kind == FLUID) & (P.pos[:, 1] < -10.0))
    sim.reorder()
    model.adopt(P)
    moved = P.kind == FLUID
    np.testing.assert_array_equal(model.k[moved], [before[i] for i in P.pid[moved]])


def test_the_snapshots_carry_k_and_eps(ke_channel):
    sim = ke_channel
    sim.step()
    fields = sim.point_fields()
    assert set(fields) == {"eddy_viscosity", "turbulent_kinetic_energy", "dissipation_rate"}
    fluid = sim.parts.kind == FLUID
    np.testing.assert_array_equal(fields["turbulent_kinetic_energy"][fluid],
                                  sim.turbulence.k[fluid])
    assert all(v.shape == (sim.parts.n,) for v in fields.values())
