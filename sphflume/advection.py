"""Stage 5 of the step: the particles move. Eq. (10) (or its symplectic form) with the
XSPH correction, Fickian shifting with a Taylor velocity correction, and the filter of
particle-scale surface waves."""

import numpy as np

from . import operators as op
from .free_surface import filter_surface_velocity, near_surface, surface_normal
from .kernel import w
from .particles import OUTFLOW


class Advection:
    def __init__(self, case):
        num = case.numerics
        self.m, self.h, self.dx = case.m, case.h, num.dx
        self.w_dx = w(num.dx, case.h)
        self.xsph, self.shifting = num.xsph, num.shifting
        # eq. (10) averages u_t and u_t+1; with the surface's restoring force taken at r_t
        # that update amplifies a wave of frequency w by 1 + (w dt)^2 / 4 a step (the
        # shortest surface waves grow in about a second); the symplectic update
        # r_t+1 = r_t + u_t+1 dt keeps their amplitude
        self.trapezoidal = num.position_update == "trapezoidal"
        self.filter_rate = num.surface_filter
        self.filter_u = num.surface_filter_components == "both"

    def __call__(self, parts, f, unew, dt):
        """New positions and the velocities that go with them (unew is changed)."""
        nb, fluid = f.nb, f.fluid
        surf = f.surface & fluid
        near = near_surface(nb, surf)
        dv, ds = op.xsph_and_shift(*f.args, nb.wij, nb.fij, self.m, f.rho, f.vol, unew, f.kind,
                                   surface_normal(nb, surf, f.normal, self.h, near),
                                   self.xsph, self.shifting, self.h, self.dx, dt, self.w_dx)
        adv = 0.5 * (parts.vel + unew) + dv if self.trapezoidal else unew + dv
        moving = fluid | (f.kind == OUTFLOW)
        newpos = parts.pos + np.where(moving[:, None],
                                      dt * np.where(fluid[:, None], adv, parts.vel), 0.0)
        G = None
        if self.shifting > 0:
            G = op.velocity_gradient(*f.args, nb.fij, f.vol, f.L, unew)
            newpos += ds
            unew[:, 0] += G[:, 0] * ds[:, 0] + G[:, 1] * ds[:, 1]
            unew[:, 1] += G[:, 2] * ds[:, 0] + G[:, 3] * ds[:, 1]
        if self.filter_rate > 0:
            grad = None
            if self.filter_u:
                grad = G if G is not None else op.velocity_gradient(*f.args, nb.fij, f.vol, f.L,
                                                                    unew)
            filter_surface_velocity(nb, parts, unew, fluid & near, f.vol,
                                    min(1.0, self.filter_rate * dt), self.h, grad)
        return newpos
