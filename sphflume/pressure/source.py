"""The source of the PPE eq. (12), chosen by pressure.source: the paper's density
form, the velocity divergence, or the mix of both (Asai et al. 2012)."""

import numpy as np

from .. import operators as op
from ..free_surface import near_surface
from ..neighbour_search import density_at


class DensitySource:
    """pressure.source = 'density': the paper's eq. (12), (rho0 - rho*)/(rho0 dt^2) with
    rho* summed at r* = r_t + u* dt (ghosts move with their u*, walls with theirs)."""

    def __init__(self, case):
        self.rho0, self.h, self.m = case.fluid.rho0, case.h, case.m

    def __call__(self, parts, f, ustar, dt):
        moving = (f.fluid | f.ghost)[:, None]
        rho_star = density_at(f.nb, parts.pos + dt * np.where(moving, ustar, parts.vel), self.h,
                              self.m)
        return (self.rho0 - rho_star) / (self.rho0 * dt * dt)


class DivergenceSource(DensitySource):
    """pressure.source = 'divergence': div u*/dt. On wall rows only the fluid's flux
    towards the wall: the full div u* would mix the resting bed with the moving piston
    (U_feed/dx behind it) and drive a spurious pressure ramp there."""

    def __call__(self, parts, f, ustar, dt):
        return op.source_divergence(*f.args, f.nb.fij, f.vol, f.L, ustar, f.kind) / dt


class MixedSource(DivergenceSource):
    """pressure.source = 'mixed': div u*/dt plus the density relaxation
    alpha (rho0 - rho)/(rho0 dt^2) (Asai et al. 2012) on the fluid: compression
    everywhere, expansion only where the kernel is full (a deficit near the surface is
    truncation, not error; a wall's deficit is its geometry). alpha is the fraction a
    step removes at dt >= alpha_dt; below, it shrinks with dt so that the relaxation time
    and the velocity kick (alpha delta dx / dt) do not grow as dt falls."""

    def __init__(self, case):
        super().__init__(case)
        self.alpha, self.alpha_dt = case.pressure.alpha, case.pressure.alpha_dt

    def __call__(self, parts, f, ustar, dt):
        src = super().__call__(parts, f, ustar, dt)
        if self.alpha > 0:
            rho0, rho = self.rho0, f.rho
            near = near_surface(f.nb, f.surface)
            drho = np.where(near, np.minimum(rho0 - rho, 0.0), rho0 - rho)
            drho = np.where(f.fluid, drho, 0.0)
            src += self.alpha * min(1.0, dt / self.alpha_dt) * drho / (rho0 * dt * dt)
        return src


SOURCES = {"density": DensitySource, "divergence": DivergenceSource, "mixed": MixedSource}
