"""particles: the one state container, its parked slots and its state."""

import numpy as np

from sphflume.particles import FLUID, PARKED, Particles


def test_particle_arrays_grow_by_a_margin_of_parked_slots():
    """The inflow creates a column at a time; the arrays (and the PPE matrix, one row per
    slot) grow in steps of at least GROW_MIN parked slots, not one column each."""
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
    assert np.count_nonzero(P.kind == FLUID) == n + 240
    assert np.count_nonzero(P.kind == PARKED) == Particles.GROW_MIN - 240
    assert (P.pos[P.kind == PARKED, 1] == -100.0).all()
    assert len(set(P.pid[P.kind == FLUID])) == n + 240


def test_state_round_trips():
    """Particles.state() and set_state() carry every array and counter."""
    n = 10
    P = Particles(pos=np.random.default_rng(0).normal(size=(n, 2)), vel=np.ones((n, 2)),
                  p=np.arange(n, dtype=float), rho=np.full(n, 1000.0),
                  kind=np.full(n, FLUID, np.int8), pid=np.arange(n),
                  partner=np.full(n, -1, np.int64), next_id=n, park=(0.0, -100.0, 1.0, 50))
    P.remove(np.arange(n) == 3)
    Q = Particles(pos=np.zeros((1, 2)), vel=np.zeros((1, 2)), p=np.zeros(1), rho=np.zeros(1),
                  kind=np.zeros(1, np.int8), pid=np.zeros(1, np.int64),
                  partner=np.zeros(1, np.int64))
    Q.set_state(P.state())
    for k in Particles.ARRAYS:
        assert np.array_equal(getattr(P, k), getattr(Q, k))
    assert (Q.n_boundary, Q.next_id, Q.park, Q._spot) == (P.n_boundary, P.next_id, P.park, P._spot)
