"""Shared fixtures: the repository root, particle lattices with their neighbours, and
small validated channel cases."""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
if os.environ.get("PYTEST_XDIST_WORKER"):
    # one numba thread a worker: `make test` runs a worker on each core, and two threads
    # a worker on two cores made every parallel loop wait for the other worker's
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from pathlib import Path

import numpy as np
import pytest

from sphflume import operators as op
from sphflume.neighbour_search import find_neighbours

ROOT = Path(__file__).resolve().parents[1]


def _lattice(n, dx, jitter=0.0, seed=0):
    X, Y = np.meshgrid((np.arange(n) + 0.5) * dx, (np.arange(n) + 0.5) * dx, indexing="ij")
    pos = np.column_stack([X.ravel(), Y.ravel()])
    if jitter:
        pos += np.random.default_rng(seed).uniform(-jitter, jitter, pos.shape) * dx
    return pos


class Cloud:
    """A particle lattice with neighbours, density, volumes and the correction."""

    def __init__(self, n=30, dx=0.01, jitter=0.0, seed=0, rho0=1000.0):
        self.dx, self.h, self.rho0 = dx, 1.2 * dx, rho0
        self.m = rho0 * dx * dx
        self.pos = _lattice(n, dx, jitter, seed)
        self.nb = find_neighbours(self.pos, self.h)
        nb = self.nb
        self.rho = op.summation_density(nb.indptr, nb.wij, self.m, self.h)
        self.vol = self.m / self.rho
        self.divr, self.L, self.normal = op.geometry(nb.indptr, nb.j, nb.rx, nb.ry, nb.fij, self.vol)
        c = (n * dx) / 2
        # particles whose kernel support lies fully inside the lattice
        self.inner = np.abs(self.pos - c).max(1) < c - 2.5 * self.h
        self.args = (nb.indptr, nb.j, nb.rx, nb.ry)


def _channel_case(base_extra=None, **over):
    """A small validated channel case: S0 = 4e-4, nu = 1e-4, 1 m, dx = 0.01, with
    section tables merged over it."""
    from sphflume import case as C
    base = {"flume": {"slope": 4e-4, "length": 1.0}, "fluid": {"nu": 1e-4},
            "numerics": {"dx": 0.01}}
    for extra in (base_extra or {}, over):
        for k, v in extra.items():
            base.setdefault(k, {}).update(v)
    return C.from_dict(base)


@pytest.fixture
def root():
    """The repository's root folder (cases/ is below it)."""
    return ROOT


@pytest.fixture
def lattice():
    """lattice(n, dx, jitter=0, seed=0): (n*n, 2) cell-centred points of a square."""
    return _lattice


@pytest.fixture
def make_cloud():
    """make_cloud(n=30, dx=0.01, jitter=0, seed=0): a Cloud (lattice, neighbours, rho, L)."""
    return Cloud


@pytest.fixture
def cloud():
    return Cloud()


@pytest.fixture
def jittered():
    return Cloud(jitter=0.1, seed=3)


@pytest.fixture
def channel_case():
    """channel_case(base_extra=None, **sections): a small validated channel case."""
    return _channel_case
