"""A tank's closed ends: walls of particles laid with the bed (the tank's solid
boundary closes the bed at x = 0 and x = L). An end wall feeds and drains nothing;
fluid behind it has leaked through."""


import numpy as np

from .inflow import Inflow
from .outflow import Outflow


class EndWall(Inflow, Outflow):
    """The upstream (side -1) or downstream (side +1) wall of a tank, its face at
    x_face; the particles of both walls are the tank's (flume.Tank.box)."""

    def __init__(self, x_face, side):
        self.x_face, self.side = x_face, side

    @classmethod
    def upstream(cls, case, geometry):
        return cls(-0.5 * case.numerics.dx, -1)

    @classmethod
    def downstream(cls, case, geometry):
        return cls(case.flume.length + 0.5 * case.numerics.dx, 1)

    def behind(self, parts):
        return self.side * (parts.pos[:, 0] - self.x_face) > 0

    def reflect(self, parts, mask):
        """numerics.leak = 'reflect': the particles `mask` mirrored back across the wall
        row's centre line, their velocity into the wall stopped."""
        parts.pos[mask, 0] = 2.0 * self.x_face - parts.pos[mask, 0]
        u = parts.vel[mask, 0]
        parts.vel[mask, 0] = np.minimum(u, 0.0) if self.side > 0 else np.maximum(u, 0.0)
        return True
