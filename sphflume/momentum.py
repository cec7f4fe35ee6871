"""The momentum stages of the projection method: the predictor eqs. (5)-(7) and the
corrector eqs. (8)-(9), with the pressure gradient of the case (eq. 15, or the
kernel-gradient-corrected difference form)."""

import numpy as np

from . import operators as op


class SymmetricGradient:
    """pressure.gradient = 'symmetric': eq. (15), momentum-conserving,
    (grad P / rho)_a = sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab; the PPE
    uses the same particle densities."""

    def __init__(self, case):
        self.m, self.rho0 = case.m, case.fluid.rho0

    def ppe_density(self, rho):
        return rho

    def acceleration(self, f, p):
        """grad P / rho (N, 2)."""
        return op.gradient_symmetric(*f.args, f.nb.fij, self.m, f.rho, p)


class CorrectedGradient(SymmetricGradient):
    """pressure.gradient = 'corrected': L_a sum_b V_b (P_b - P_a) grad W / rho0, exact for
    linear fields and free of the zeroth-order error of eq. (15) that grows with the
    absolute pressure (near the bed it outweighs the flow's driving force g S0)."""

    def ppe_density(self, rho):
        return np.full(rho.size, self.rho0)

    def acceleration(self, f, p):
        return op.gradient_corrected(*f.args, f.nb.fij, f.vol, f.L, p) / self.rho0


GRADIENTS = {"symmetric": SymmetricGradient, "corrected": CorrectedGradient}


# bed.wall_velocity, as the operator's mode; 'slip' starts from the wall's own velocity,
# which the slipping bed replaces (boundaries.slip_wall)
WALL_VELOCITIES = {"zero": 0, "extrapolated": 1, "slip": 0}


class Momentum:
    """Predictor and corrector of one step, with the collaborators they read: the
    turbulence model, the bed, the hydrostatic split and the pressure gradient."""

    def __init__(self, case, turbulence, bed, split):
        self.m, self.h, self.nu, self.rho0 = case.m, case.h, case.fluid.nu, case.fluid.rho0
        self.gx, self.gy = case.gvec
        # the velocity the wall particles present to eq. (19): their own (the paper's
        # zero) or the Adami et al. (2012) extrapolation 2 u_w - <u> (no-slip on the bed line)
        self.wall_mode = WALL_VELOCITIES[case.bed.wall_velocity]
        self.gradient = GRADIENTS[case.pressure.gradient](case)
        self.turbulence, self.bed, self.split = turbulence, bed, split

    def predictor(self, parts, f, dt):
        """Eqs. (5)-(7): u* = u + (g + nu0 lap u + div(tau)/rho) dt, the viscous term
        eq. (19), the SPS stress divergence eq. (17), the hydrostatic support of a split
        pressure and the bed's modelled shear stress; ghosts' u* reflected."""
        nb, kind, bed = f.nb, f.kind, self.bed
        vb = op.shepard_fluid_velocity(nb.indptr, nb.j, nb.wij, kind, parts.vel, parts.vel,
                                       self.wall_mode, parts.n_boundary)
        bed.present_velocity(vb, parts, nb)
        # a laminar model's stress is None: the operator is then compiled without the
        # stress divergence (eq. 17), not run over zeros
        T = self.turbulence.stress(parts, f, vb, bed, dt)
        acc = op.predictor_acceleration(*f.args, nb.r, nb.fij, self.m, f.rho, vb, kind,
                                        self.nu, self.h, self.gx, self.gy, T)
        self.split.support(acc, f, self.m, self.rho0, self.h)
        acc += bed.shear_acceleration(parts, nb, f.vol, self.nu)
        ustar = parts.vel + dt * acc
        bed.reflect_velocity(ustar)
        return ustar

    def corrector(self, parts, f, ustar, p, dt):
        """Eqs. (8)-(9): u_t+1 = u* - grad(P)/rho dt on the fluid (the solved part of a
        split pressure: P_h is already in the predictor); ghosts reflected."""
        gp = self.gradient.acceleration(f, p)
        unew = np.where(f.fluid[:, None], ustar - dt * gp, parts.vel)
        self.bed.reflect_velocity(unew)
        return unew
