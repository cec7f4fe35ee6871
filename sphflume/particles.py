"""Particle kinds and the one state container of a run."""

from dataclasses import dataclass, field

import numpy as np

FLUID = 0
WALL = 1  # fixed wall layer on a solid boundary, PPE solved on it
DUMMY = 2  # two layers behind the wall; pressure from its wall partner, never solved
INFLOW_WALL = 3  # front column of the inflow piston, PPE solved
INFLOW_DUMMY = 4  # two columns behind it; pressure copied from the same row
OUTFLOW = 5  # past x_out: prescribed velocity and pressure (Dirichlet)

KIND_NAMES = {FLUID: "fluid", WALL: "wall", DUMMY: "dummy", INFLOW_WALL: "inflow_wall",
              INFLOW_DUMMY: "inflow_dummy", OUTFLOW: "outflow"}


@dataclass
class Particles:
    """Arrays of one particle set. Boundary particles (bed, piston) come first and
    keep their indices for the whole run; fluid and outflow particles follow.

    partner[i] is, for a DUMMY / INFLOW_DUMMY, the index of the wall particle whose
    pressure it takes; -1 otherwise.
    """

    pos: np.ndarray  # (N, 2) m
    vel: np.ndarray  # (N, 2) m/s
    p: np.ndarray  # (N,) Pa
    rho: np.ndarray  # (N,) kg/m^3
    kind: np.ndarray  # (N,) int8
    pid: np.ndarray  # (N,) int64, unique id, never reused
    partner: np.ndarray  # (N,) int64
    n_boundary: int = 0  # particles [0, n_boundary) are bed and piston
    next_id: int = 0
    extra: dict = field(default_factory=dict)

    @property
    def n(self):
        return self.pos.shape[0]

    def count(self, kind):
        return int(np.count_nonzero(self.kind == kind))

    def append(self, pos, vel, kind, p=None, rho0=1000.0):
        """Append particles at the end (fluid section); returns their indices."""
        k = pos.shape[0]
        i0 = self.n
        self.pos = np.concatenate([self.pos, pos])
        self.vel = np.concatenate([self.vel, vel])
        self.p = np.concatenate([self.p, np.zeros(k) if p is None else p])
        self.rho = np.concatenate([self.rho, np.full(k, rho0)])
        self.kind = np.concatenate([self.kind, np.full(k, kind, np.int8)])
        self.pid = np.concatenate([self.pid, np.arange(self.next_id, self.next_id + k)])
        self.partner = np.concatenate([self.partner, np.full(k, -1, np.int64)])
        self.next_id += k
        return np.arange(i0, i0 + k)

    def remove(self, mask):
        """Drop the particles where mask is True (never boundary particles)."""
        if mask[: self.n_boundary].any():
            raise ValueError("boundary particles cannot be removed")
        keep = ~mask
        for name in ("pos", "vel", "p", "rho", "kind", "pid", "partner"):
            setattr(self, name, getattr(self, name)[keep])
