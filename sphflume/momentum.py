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
        self.m, self.rho0 = case.fluid.rho0 * case.numerics.dx ** 2, case.fluid.rho0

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


class Momentum:
    """Predictor and corrector of one step."""

    def __init__(self, case):
        self.m = case.fluid.rho0 * case.numerics.dx ** 2
        self.h, self.nu, self.rho0 = case.h, case.fluid.nu, case.fluid.rho0
        self.gx, self.gy = case.gvec
        # the velocity the wall particles present to eq. (19): their own (the paper's
        # zero) or the Adami et al. (2012) extrapolation 2 u_w - <u> (no-slip on the bed line)
        self.wall_mode = 1 if case.bed.wall_velocity == "extrapolated" else 0
        self.gradient = GRADIENTS[case.pressure.gradient](case)

    def predictor(self, parts, f, dt, turbulence, bed, split):
        """Eqs. (5)-(7): u* = u + (g + nu0 lap u + div(tau)/rho) dt, the viscous term
        eq. (19), the SPS stress divergence eq. (17), the hydrostatic support of a split
        pressure and the bed's modelled shear stress; ghosts' u* reflected."""
        nb, kind = f.nb, f.kind
        vb = op.shepard_fluid_velocity(nb.indptr, nb.j, nb.wij, kind, parts.vel, parts.vel,
                                       self.wall_mode, parts.n_boundary)
        T = turbulence.stress(parts, f, vb, bed)
        acc = op.predictor_acceleration(*f.args, nb.r, nb.fij, self.m, f.rho, vb, kind,
                                        self.nu, self.h, self.gx, self.gy, T)
        split.support(acc, f, self.m, self.rho0, self.h)
        shear = bed.shear_acceleration(parts, nb, f.vol, self.nu)
        if shear is not None:
            acc += shear
        ustar = parts.vel + dt * acc
        bed.reflect_velocity(ustar)
        return ustar

    def corrector(self, parts, f, ustar, p, dt, bed):
        """Eqs. (8)-(9): u_t+1 = u* - grad(P)/rho dt on the fluid (the solved part of a
        split pressure: P_h is already in the predictor); ghosts reflected."""
        gp = self.gradient.acceleration(f, p)
        unew = np.where(f.fluid[:, None], ustar - dt * gp, parts.vel)
        bed.reflect_velocity(unew)
        return unew
