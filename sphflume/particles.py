"""Particle kinds and the one state container of a run."""

from dataclasses import dataclass

import numpy as np

FLUID = 0
WALL = 1  # fixed wall layer on a solid boundary, PPE solved on it
DUMMY = 2  # two layers behind the wall; pressure from its wall partner, never solved
INFLOW_WALL = 3  # front column of the inflow piston, PPE solved
INFLOW_DUMMY = 4  # two columns behind it; pressure copied from the same row
OUTFLOW = 5  # past x_out: prescribed velocity and pressure (Dirichlet)
PARKED = 6  # a free slot: deleted particle waiting to be reused (not written out)
INLET = 7  # inflow buffer: prescribed velocity U_feed and pressure (Dirichlet)
MIRROR = 8  # ghost of a particle near a mirror bed, remade every step (not written out)

KIND_NAMES = {FLUID: "fluid", WALL: "wall", DUMMY: "dummy", INFLOW_WALL: "inflow_wall",
              INFLOW_DUMMY: "inflow_dummy", OUTFLOW: "outflow", PARKED: "parked",
              INLET: "inlet", MIRROR: "mirror"}


@dataclass
class Particles:
    """Arrays of one particle set. Boundary particles (bed, piston) come first and
    keep their indices for the whole run; fluid and outflow particles follow.

    partner[i] is, for a DUMMY / INFLOW_DUMMY, the index of the wall particle whose
    pressure it takes; -1 otherwise.

    Deleted particles are PARKED, not removed: their slots are reused by the next
    particles created, so that indices (and with them the PPE matrix ordering and its
    AMG hierarchy) stay put while the flume feeds and drains. Parked particles wait
    on a line of spots 3h apart below the domain, out of reach of every other particle.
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
    park: tuple = (0.0, -1e3, 1.0, 1)  # x0, y, spacing, number of spots
    _spot: int = 0

    GROW_MIN = 256  # fewest slots added when the arrays grow
    ARRAYS = ("pos", "vel", "p", "rho", "kind", "pid", "partner")  # one entry per slot

    @property
    def n(self):
        return self.pos.shape[0]

    def append(self, pos, vel, kind, p=None, rho0=1000.0):
        """Add particles, reusing parked slots first; returns their indices."""
        k = pos.shape[0]
        free = np.flatnonzero(self.kind == PARKED)[:k]
        extra = k - free.size
        if extra > 0:
            # grow by a margin of parked slots: the PPE matrix has one row per slot, and
            # each change of its size costs a full AMG set-up
            i0 = self.n
            grow = max(extra, self.GROW_MIN, i0 // 50)
            self.pos = np.concatenate([self.pos, np.zeros((grow, 2))])
            self.vel = np.concatenate([self.vel, np.zeros((grow, 2))])
            self.p = np.concatenate([self.p, np.zeros(grow)])
            self.rho = np.concatenate([self.rho, np.zeros(grow)])
            self.kind = np.concatenate([self.kind, np.zeros(grow, np.int8)])
            self.pid = np.concatenate([self.pid, np.zeros(grow, np.int64)])
            self.partner = np.concatenate([self.partner, np.full(grow, -1, np.int64)])
            free = np.concatenate([free, np.arange(i0, i0 + extra)])
            if grow > extra:
                spare = np.zeros(self.n, bool)
                spare[i0 + extra:] = True
                self.remove(spare)
        self.pos[free] = pos
        self.vel[free] = vel
        self.p[free] = 0.0 if p is None else p
        self.rho[free] = rho0
        self.kind[free] = kind
        self.pid[free] = np.arange(self.next_id, self.next_id + k)
        self.next_id += k
        return free

    def remove(self, mask):
        """Delete the particles where mask is True (never boundary particles): park them."""
        if mask[: self.n_boundary].any():
            raise ValueError("boundary particles cannot be removed")
        idx = np.flatnonzero(mask)
        x0, y, dx, nspot = self.park
        spots = (self._spot + np.arange(idx.size)) % nspot
        self._spot = int((self._spot + idx.size) % nspot)
        self.pos[idx, 0] = x0 + spots * dx
        self.pos[idx, 1] = y
        self.vel[idx] = 0.0
        self.p[idx] = 0.0
        self.kind[idx] = PARKED
        self.pid[idx] = -1
        self.partner[idx] = -1

    def physical(self):
        """Mask of the particles of the flow and its boundaries: neither parked nor the
        mirror ghosts (what outputs, counts and digests are made of)."""
        return (self.kind != PARKED) & (self.kind != MIRROR)

    def state(self):
        """Everything a checkpoint needs to restore this set exactly."""
        s = {k: getattr(self, k) for k in self.ARRAYS}
        s.update(n_boundary=self.n_boundary, next_id=self.next_id, park=list(self.park),
                 spot=self._spot)
        return s

    def set_state(self, s):
        for k in self.ARRAYS:
            setattr(self, k, np.array(s[k]))
        self.n_boundary, self.next_id = int(s["n_boundary"]), int(s["next_id"])
        self.park, self._spot = tuple(s["park"]), int(s["spot"])

    def set_mirrors(self, pos, vel, source):
        """Replace last step's mirror ghosts by new ones (parked slots are reused;
        ghosts carry no id). source[i] is the particle ghost i reflects."""
        old = self.kind == MIRROR
        if old.any():
            self.remove(old)
        if pos.shape[0] == 0:
            return np.zeros(0, np.int64)
        idx = self.append(pos, vel, MIRROR, rho0=self.rho[source])
        self.next_id -= pos.shape[0]
        self.pid[idx] = -1
        self.partner[idx] = source
        return idx
