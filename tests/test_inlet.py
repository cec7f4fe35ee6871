"""The inlet buffer, the developed inflow, the wall source and the near-surface shift."""

import numpy as np
import pytest

from sphflume import case as C
from sphflume import operators as op
from sphflume.geometry import build
from sphflume.neighbours import find_neighbours
from sphflume.particles import FLUID, INLET, WALL
from sphflume.solver import Simulation

from conftest import Cloud, channel_case, lattice


def _case(**over):
    return channel_case({"numerics": {"dx": 0.0125}, "inflow": {"treatment": "buffer"}}, **over)


def test_buffer_is_three_columns_as_deep_as_the_water():
    c = _case()
    P, info = build(c)
    inlet = P.pos[P.kind == INLET]
    assert inlet.shape[0] == 3 * info["n_rows"]
    assert np.allclose(sorted(set(np.round(inlet[:, 0] / 0.0125, 6))), [-2.5, -1.5, -0.5])
    assert inlet[:, 1].max() < 0.1  # no rows above the water: no wall at the surface


def test_developed_inflow_rows_carry_the_feed_discharge():
    c = _case(flow={"inflow_profile": "developed", "start": "developed"})
    sim = Simulation(c)
    shape = sim.piston.row_shape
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


def test_buffer_feeds_exactly_its_discharge():
    c = _case(flow={"inflow_profile": "developed"})
    sim = Simulation(c)
    steps = 0
    while sim.t < 0.6:
        sim.step()
        steps += 1
    dx = c.numerics.dx
    # each row melts one particle per dx travelled: U_feed d t / dx^2, within one per row
    expect = c.flow.feed_velocity * c.flow.depth * sim.t / dx ** 2
    assert abs(sim.piston.created - expect) <= sim.piston.row_shape.size
    assert sim.piston.created > 0
    assert sim.accounting()["particle_balance"] == 0


def test_developed_inflow_needs_the_buffer():
    with pytest.raises(C.CaseError, match="inflow.treatment"):
        _case(flow={"inflow_profile": "developed"}, inflow={"treatment": "piston"})


def _wall_and_fluid(dx=0.01, n=24):
    pos = lattice(n, dx)
    pos[:, 1] -= 3 * dx  # rows 0-2 below y = 0 are wall
    kind = np.where(pos[:, 1] < 0, WALL, FLUID).astype(np.int8)
    nb = find_neighbours(pos, 1.2 * dx)
    rho = op.summation_density(nb.indptr, nb.wij, 1000 * dx * dx, 1.2 * dx)
    vol = np.full(len(pos), dx * dx)
    _, L, _ = op.geometry(nb.indptr, nb.j, nb.rx, nb.ry, nb.fij, vol)
    return pos, kind, nb, vol, L, rho


def test_wall_source_sees_only_the_fluid_flux():
    pos, kind, nb, vol, L, _ = _wall_and_fluid()
    args = (nb.indptr, nb.j, nb.rx, nb.ry, nb.fij, vol, L)
    x = pos[:, 0]
    top = (kind == WALL) & (pos[:, 1] > -0.01) & (x > 0.05) & (x < 0.19)  # top wall row, mid
    # a wall sliding under the fluid (a piston over the bed) : the full divergence sees
    # the velocity jump between walls, the fluid-relative one sees nothing
    vel = np.zeros((len(pos), 2))
    vel[(kind == WALL) & (x < 0.12), 0] = 0.13
    full = op.divergence(*args, vel)
    rel = op.wall_divergence(*args, vel, kind)
    assert np.abs(full[top & (np.abs(x - 0.12) < 0.02)]).max() > 1.0
    assert np.abs(rel[top]).max() < 1e-10
    # fluid moving along the wall: no flux into it
    vel = np.zeros((len(pos), 2))
    vel[kind == FLUID, 0] = 0.13
    assert np.abs(op.wall_divergence(*args, vel, kind)[top]).max() < 1e-10
    # fluid approaching the wall at 1 cm/s: a compression (negative) at the wall
    vel = np.zeros((len(pos), 2))
    vel[kind == FLUID, 1] = -0.01
    assert (op.wall_divergence(*args, vel, kind)[top] < -0.1).all()


@pytest.mark.parametrize("mode", ["none", "tangential"])
def test_shifting_does_not_lift_the_rows_below_a_flat_surface(mode):
    dx = 0.01
    cl = Cloud(24, dx)
    pos, nb, m, rho, vol, divr, normal = cl.pos, cl.nb, cl.m, cl.rho, cl.vol, cl.divr, cl.normal
    n = len(pos)
    kind = np.zeros(n, np.int8)
    surf = divr < 1.5
    c = _case(numerics={"dx": dx, "shifting_surface": mode})
    sim = Simulation.__new__(Simulation)
    sim.case, sim.h = c, 1.2 * dx
    sn = sim._shift_normal(nb, surf, normal)
    vel = np.zeros((n, 2))
    vel[:, 0] = 0.2
    from sphflume.kernel import w
    _, ds = op.xsph_and_shift(nb.indptr, nb.j, nb.rx, nb.ry, nb.wij, nb.fij, m, rho, vol, vel,
                              kind, sn, 0.0, 2.0, False, 1.2 * dx, dx, 2e-3, w(dx, 1.2 * dx))
    y, x = pos[:, 1], pos[:, 0]
    mid = (x > 0.06) & (x < 0.18)
    second = mid & (np.abs(y - (y.max() - dx)) < 1e-9)
    top = mid & (np.abs(y - y.max()) < 1e-9)
    assert np.abs(ds[top, 1]).max() < 1e-12  # the surface row never shifts across
    if mode == "tangential":
        assert np.abs(ds[second, 1]).max() < 1e-12
    else:
        # the truncated kernel shifts the second row across the surface layer (measured:
        # 0.01 dx a step, towards the interior), what 'tangential' removes
        assert np.abs(ds[second, 1]).min() > 0.005 * dx


def _surface_lattice(dx=0.01):
    """A 30 x 30 lattice as a bare Simulation sees it, its top rows (`near`: the surface
    and its neighbours) and their middle part away from the side edges (`mid`)."""
    from types import SimpleNamespace
    cl = Cloud(30, dx)
    n = len(cl.pos)
    sim = Simulation.__new__(Simulation)
    sim.h = 1.2 * dx
    sim.parts = SimpleNamespace(kind=np.zeros(n, np.int8), pos=cl.pos)
    x, y = cl.pos[:, 0], cl.pos[:, 1]
    near = sim._near_surface(cl.nb, cl.divr < 1.5) & (y > 0.2)  # the top rows only
    return cl, sim, near, near & (x > 0.08) & (x < 0.22)


def test_surface_filter_damps_the_particle_scale_and_keeps_a_smooth_v():
    """numerics.surface_filter: v <- v + beta (<v> - v) near the surface; a 3 dx wave
    (the surface mode the flume grows) loses most of itself in one full relaxation, a
    linear v field is kept to O(h^2)."""
    cl, sim, near, mid = _surface_lattice()
    nb, vol, n, dx = cl.nb, cl.vol, len(cl.pos), cl.dx
    x = cl.pos[:, 0]
    wave = 0.01 * np.cos(2 * np.pi * x / (3 * dx))
    vel = np.zeros((n, 2))
    vel[:, 1] = wave
    sim._filter_surface_v(nb, vel, near, vol, 1.0)
    # measured: 0.35 of a 3 dx wave is left (0.40 of 4 dx, 0.67 of 6 dx, 0.97 of 20 dx)
    assert np.abs(vel[mid, 1]).max() < 0.45 * 0.01
    smooth = 0.02 * (x - 0.15)
    vel[:, 1] = smooth
    sim._filter_surface_v(nb, vel, near, vol, 1.0)
    assert np.abs(vel[mid, 1] - smooth[mid]).max() < 1e-9  # Shepard mean of a linear field in x
    assert near.sum() > 0 and np.count_nonzero(mid) > 20


def test_surface_filter_of_u_keeps_a_shear_and_damps_the_particle_scale():
    """surface_filter_components = 'both': u <- u + beta (<u> - u - grad u . (<r> - r))
    near the surface. Below the truncated kernel the plain mean of a sheared u is biased
    by ~h du/dy (measured below); the linear correction keeps the shear to round-off,
    and a 3 dx wave in u is damped (measured: 0.48 of it is left by one full relaxation,
    against 0.35 for the v filter: the corrected gradient sees part of the wave)."""
    from sphflume import operators as op
    cl, sim, near, mid = _surface_lattice()
    nb, vol, n, dx = cl.nb, cl.vol, len(cl.pos), cl.dx
    x, y = cl.pos[:, 0], cl.pos[:, 1]

    def filtered(u):
        vel = np.column_stack([u, np.zeros(n)])
        G = op.velocity_gradient(*cl.args, nb.fij, vol, cl.L, vel)
        sim._filter_surface_v(nb, vel, near, vol, 1.0, G)
        return vel

    shear = 0.5 + 2.0 * (y - 0.15) + 0.3 * (x - 0.15)
    vel = filtered(shear)
    assert np.abs(vel[mid, 0] - shear[mid]).max() < 1e-9
    assert np.abs(vel[mid, 1]).max() < 1e-12
    # what the correction removes: the plain Shepard mean's bias at the top row
    plain = np.column_stack([np.zeros(n), shear])
    sim._filter_surface_v(nb, plain, near, vol, 1.0)
    assert np.abs(plain[mid, 1] - shear[mid]).max() > 0.1 * 2.0 * dx
    wave = 0.01 * np.cos(2 * np.pi * x / (3 * dx))
    vel = filtered(0.5 + wave)
    assert np.abs(vel[mid, 0] - 0.5).max() < 0.55 * 0.01


def test_developed_turbulent_inflow_is_the_log_law():
    """With a turbulence model the 'developed' inflow and start carry the smooth-wall log
    law with u* = sqrt(g d S0) (the equilibrium the bed treatments are compared against),
    at the feed discharge; at the default feed velocity (the log law's depth mean) the
    rows carry the log law itself."""
    from sphflume.analysis import log_law_profile
    c = channel_case({"numerics": {"dx": 0.0125}, "inflow": {"treatment": "buffer"},
                      "fluid": {"nu": 1e-6}, "flume": {"slope": 1e-3},
                      "turbulence": {"model": "sps"}},
                     flow={"inflow_profile": "developed", "start": "developed"})
    sim = Simulation(c)
    shape = sim.piston.row_shape
    n = shape.size
    assert abs(shape.mean() - 1.0) < 1e-12
    y = (np.arange(n) + 0.5) / n * c.flow.depth
    ref = log_law_profile(y, c.u_star, c.fluid.nu, C.KAPPA, C.LOG_B)
    assert np.allclose(shape / shape[-1], ref / ref[-1], rtol=1e-12)
    assert np.allclose(c.flow.feed_velocity * shape, ref, rtol=0.01)  # row mean vs depth mean
    f = sim.parts.kind == FLUID
    u, yf = sim.parts.vel[f, 0], sim.parts.pos[f, 1]
    assert np.allclose(u, log_law_profile(yf, c.u_star, c.fluid.nu, C.KAPPA, C.LOG_B),
                       rtol=0.01)


@pytest.mark.parametrize("mode", ["zero-gradient", "hydrostatic"])
def test_buffer_pressure_is_hydrostatic_plus_the_fluids_row_mean_or_hydrostatic(mode):
    """Fluid near the inlet at P = P_h + P'(row): the zero-gradient buffer takes each row's
    P', the hydrostatic buffer P_h alone (inflow.buffer_pressure)."""
    c = _case(inflow={"treatment": "buffer", "buffer_pressure": mode})
    sim = Simulation(c)
    P, pc = sim.parts, sim.piston
    dx, yb = c.numerics.dx, pc.yb
    p_h = 1000.0 * 9.81 * np.maximum(c.flow.depth - (P.pos[:, 1] - yb), 0.0)
    row = np.floor((P.pos[:, 1] - yb) / dx)
    P.p[:] = p_h + 7.0 * row + 3.0  # P' of row k: 7 k + 3 Pa
    pc.prescribe_pressure(P, p_h, c.h)
    b = P.kind == INLET
    expect = p_h[b] + (7.0 * row[b] + 3.0 if mode == "zero-gradient" else 0.0)
    assert np.allclose(P.p[b], expect, atol=1e-9)
