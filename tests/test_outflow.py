"""The open outflow: the radiation condition for long waves (Sommerfeld)."""

import math

import numpy as np
import pytest

from sphflume.particles import FLUID, OUTFLOW
from sphflume.solver import Simulation

from conftest import channel_case


def _raise_outlet(sim, dz):
    """Lift the fluid just upstream of x_out by dz (a long wave's crest arriving)."""
    P, out = sim.parts, sim.outflow
    near = (P.kind == FLUID) & (P.pos[:, 0] > out.x_out - out.window)
    P.pos[near, 1] += dz


def _prescribed_discharge(sim, c):
    """sum over the rows the outflow extrapolates of its row velocity, times dx."""
    P, dx = sim.parts, c.numerics.dx
    out = P.kind == OUTFLOW
    up = (P.kind == FLUID) & (P.pos[:, 0] > sim.outflow.x_out - 2 * c.h)
    rows_up = np.unique(np.floor(P.pos[up, 1] / dx).astype(int))
    rows = np.floor(P.pos[out, 1] / dx).astype(int)
    return sum(P.vel[out, 0][rows == r].mean() for r in rows_up if (rows == r).any()) * dx


@pytest.mark.parametrize("dz", [0.0, 0.004, -0.003])
def test_radiating_outflow_passes_the_wave_flux(dz):
    c = channel_case(outflow={"velocity": "radiating"})
    sim = Simulation(c)
    _raise_outlet(sim, dz)
    yb = 0.0
    eta = sim.outflow.outlet_depth(sim.parts, yb)
    assert abs(eta - (c.flow.depth + dz)) < 1e-9
    q_in = sim.piston.discharge(0.0)
    sim.outflow.update(sim.parts, q_in)
    P = sim.parts
    # the outflow columns carry q_in + sqrt(g d) (eta - d), row by row
    out = P.kind == OUTFLOW
    assert out.any()
    expect = q_in + math.sqrt(c.fluid.gravity * c.flow.depth) * dz
    assert abs(_prescribed_discharge(sim, c) - expect) < 1e-3 * q_in

def test_extrapolated_outflow_keeps_the_inflow_discharge():
    c = channel_case(outflow={"velocity": "extrapolated"})
    sim = Simulation(c)
    _raise_outlet(sim, 0.004)
    q_in = sim.piston.discharge(0.0)
    sim.outflow.update(sim.parts, q_in)
    assert abs(_prescribed_discharge(sim, c) - q_in) < 1e-3 * q_in


@pytest.mark.parametrize("mode", ["extrapolated", "radiating"])
def test_outflow_rows_never_run_backwards(mode):
    """A slow near-bed row upstream running backwards must not make its OUTFLOW particles
    feed fluid back upstream (the open boundary would turn into an inflow); the rows
    still carry the discharge."""
    c = channel_case(outflow={"velocity": mode})
    sim = Simulation(c)
    P, out, dx = sim.parts, sim.outflow, c.numerics.dx
    up = (P.kind == FLUID) & (P.pos[:, 0] > out.x_out - 2 * c.h)
    low = up & (P.pos[:, 1] < 2 * dx)  # the two bed rows
    P.vel[low, 0] = -0.05
    q_in = sim.piston.discharge(0.0)
    out.update(P, q_in)
    o = P.kind == OUTFLOW
    rows = np.floor(P.pos[o, 1] / dx).astype(int)
    assert (P.vel[o, 0][rows < 2] == 0.0).all()
    assert (P.vel[o, 0] >= 0.0).all()
    assert abs(_prescribed_discharge(sim, c) - q_in) < 1e-3 * q_in


def test_radiating_depth_is_low_passed_over_the_transit_time():
    c = channel_case(outflow={"velocity": "radiating"})
    sim = Simulation(c)
    out = sim.outflow
    q_in = sim.piston.discharge(0.0)
    out.update(sim.parts, q_in, 1e-3)  # the first call takes the depth as it is
    assert abs(out.eta - c.flow.depth) < 1e-9
    assert abs(out.tau - out.window / math.sqrt(abs(c.gvec[1]) * c.flow.depth)) < 1e-12
    _raise_outlet(sim, 0.004)
    out.update(sim.parts, q_in, 1e-3)
    assert abs((out.eta - c.flow.depth) - 0.004 * 1e-3 / out.tau) < 1e-9


def test_particle_arrays_grow_by_a_margin_of_parked_slots():
    """The inflow creates a column at a time; the arrays (and the PPE matrix, one row per
    slot) grow in steps of at least GROW_MIN parked slots, not one column each."""
    from sphflume.particles import FLUID, PARKED, Particles
    n = 1000
    P = Particles(pos=np.zeros((n, 2)), vel=np.zeros((n, 2)), p=np.zeros(n),
                  rho=np.full(n, 1000.0), kind=np.full(n, FLUID, np.int8), pid=np.arange(n),
                  partner=np.full(n, -1, np.int64), next_id=n, park=(0.0, -100.0, 1.0, 50))
    sizes = set()
    for _ in range(20):  # 20 columns of 12
        idx = P.append(np.ones((12, 2)), np.zeros((12, 2)), FLUID)
        assert (P.kind[idx] == FLUID).all() and (P.pid[idx] >= n).all()
        sizes.add(P.n)
    assert sizes == {n + Particles.GROW_MIN}
    assert P.count(FLUID) == n + 240 and P.count(PARKED) == Particles.GROW_MIN - 240
    assert (P.pos[P.kind == PARKED, 1] == -100.0).all()
    assert len(set(P.pid[P.kind == FLUID])) == n + 240


def test_reorder_keeps_every_particle_and_brings_neighbours_together():
    """Simulation.reorder sorts the flow's slots by cell: the same particles (id, position,
    velocity, pressure, kind) afterwards, the bed and piston untouched, neighbour pairs
    closer in memory, and the run steps on."""
    from sphflume import case as C
    from sphflume.neighbours import find_neighbours
    from sphflume.solver import Simulation
    c = C.load("cases/laminar-d010.toml", ["numerics.dx=0.0125", "flume.length=1.0",
                                           "numerics.reorder_every=0"])
    sim = Simulation(c)
    for _ in range(5):
        sim.step()
    P = sim.parts
    # scramble the flow's slots, as years of refilled slots would
    nb0 = P.n_boundary
    perm = nb0 + np.random.default_rng(3).permutation(P.n - nb0)
    for k in ("pos", "vel", "p", "rho", "kind", "pid", "partner"):
        getattr(P, k)[nb0:] = getattr(P, k)[perm]
    sim.surface[nb0:] = sim.surface[perm]

    def state():
        a = P.physical()
        o = np.argsort(P.pid[a])
        return [x[a][o] for x in (P.pid, P.pos, P.vel, P.p, P.kind)]

    def spread():
        nb = find_neighbours(P.pos, c.h)
        a = np.repeat(np.arange(P.n), np.diff(nb.indptr))
        flow = (a >= nb0) & (nb.j >= nb0)  # pairs within the flow
        return float(np.mean(np.abs(a - nb.j)[flow]))

    before, s0, bed = state(), spread(), P.pos[:nb0].copy()
    sim.reorder()
    for x, y in zip(before, state()):
        assert np.array_equal(x, y)
    assert np.array_equal(P.pos[:nb0], bed)
    s1 = spread()
    print(f"mean |a - b| over neighbour pairs: {s0:.0f} scrambled, {s1:.0f} sorted")
    assert s1 < 0.2 * s0
    n_fluid = sim.fluid_count()
    sim.step()
    assert sim.fluid_count() >= n_fluid - 40 and sim.ppe.last_residual < 2e-6
