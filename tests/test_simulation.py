"""simulation: the step's bookkeeping (cell order, accounting)."""

from pathlib import Path

import numpy as np

from sphflume import case as C
from sphflume.neighbour_search import find_neighbours
from sphflume.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]


def test_reorder_keeps_every_particle_and_brings_neighbours_together():
    """Simulation.reorder sorts the flow's slots by cell: the same particles (id, position,
    velocity, pressure, kind) afterwards, the bed and piston untouched, neighbour pairs
    closer in memory, and the run steps on."""
    c = C.load(ROOT / "cases" / "laminar-d010.toml", ["numerics.dx=0.0125", "flume.length=1.0",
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

    def state():
        a = P.physical()
        o = np.argsort(P.pid[a])
        return [x[a][o] for x in (P.pid, P.pos, P.vel, P.p, P.kind)]

    def spread():
        nb = find_neighbours(P.pos, c.h)
        a = np.repeat(np.arange(P.n), np.diff(nb.indptr).astype(np.int64))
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
