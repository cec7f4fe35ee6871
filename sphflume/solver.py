"""The ISPH time step (projection method, eqs. 5-12) and the run state.

One step, as the paper writes it (with the options of the case):
  1. neighbours at r_t; summation density eq. (14); free-surface flags;
  2. predictor eqs. (5)-(7): u* = u_t + (g + nu0 lap u) dt, viscous term eq. (19);
  3. PPE eq. (12) with the Laplacian eq. (18), source from the case
     ('density': (rho0 - rho*)/(rho0 dt^2) with rho* at r* = r_t + u* dt);
  4. corrector eqs. (8)-(9): u_{t+1} = u* - grad(P)/rho dt;
  5. position eq. (10): r_{t+1} = r_t + (u_t + u_{t+1})/2 dt + XSPH, then shifting.
"""

import math

import numpy as np

from . import operators as op
from . import turbulence
from .boundaries import MirrorBed, Outflow, Piston, wall_shear_acceleration
from .case import KAPPA
from .geometry import build, distance_to_polyline
from .kernel import w
from .neighbours import at_positions, find_neighbours
from .particles import DUMMY, FLUID, INFLOW_DUMMY, INLET, MIRROR, OUTFLOW, PARKED
from .pressure import DIRICHLET, EXCLUDED, MIRRORED, UNKNOWN, PressureSolver, assemble


def _kernel_sum(nb, *fields, where=None):
    """sum_b f_b W_ab for each field f (N,), as one (N, k) array; only at the particles
    of the mask `where` (0 elsewhere), if given."""
    n = nb.indptr.shape[0] - 1
    where = np.ones(n, np.bool_) if where is None else np.ascontiguousarray(where, np.bool_)
    return op.kernel_sum(nb.indptr, nb.j, nb.wij, np.column_stack(fields).astype(float), where)


def free_surface_flags(divr, rho, rho0, pc):
    """Free-surface particles (Dirichlet P): 'density', rho < fs_density rho0 (the paper's
    rule, with 0.99); 'divergence', div r < 1.5 (Lee et al. 2008) or that density deficit
    where the kernel is not full (div r < fs_interior_divergence; pc = case.pressure)."""
    low = rho < pc.fs_density * rho0
    if pc.free_surface != "divergence":
        return low
    return (divr < 1.5) | (low & (divr < pc.fs_interior_divergence))


class SimulationError(RuntimeError):
    """A numerical failure: names the condition, the step and the time."""


class Simulation:
    def __init__(self, case):
        self.case = case
        self.parts, self.info = build(case)
        self.dx, self.h = case.numerics.dx, case.h
        self.rho0 = case.fluid.rho0
        self.m = self.rho0 * self.dx ** 2
        self.gx, self.gy = case.gvec
        self.t = 0.0
        self.step_no = 0
        self.dt = None
        self.acc_max = math.hypot(self.gx, self.gy)
        pc = case.pressure
        self.ppe = PressureSolver(pc.solver, pc.tol, pc.maxiter, pc.rebuild_every, pc.amg,
                                  pc.refresh_every)
        channel = case.flume.type == "channel"
        self.piston = Piston(self.info, case) if channel else None
        self.outflow = Outflow(self.info, case) if channel else None
        self.mirror = MirrorBed(self.info, case) if case.bed.treatment != "dummy" else None
        self.nu_t = np.zeros(self.parts.n)  # SPS eddy viscosity of the last step
        self.w_dx = w(self.dx, self.h)
        self.surface = np.zeros(self.parts.n, bool)
        self.n_fluid0 = self.fluid_count()
        self.lost = 0

    # ------------------------------------------------------------------
    @property
    def n_active(self):
        """Particles of the flow and its boundaries (mirror ghosts not counted)."""
        return int(np.count_nonzero(self.parts.physical()))

    def fluid_count(self):
        k = self.parts.kind
        return int(np.count_nonzero((k == FLUID) | (k == OUTFLOW)))

    def time_step(self):
        """Fixed dt, or the adaptive limit min(CFL, viscous, force, dt_max)."""
        num = self.case.numerics
        if num.dt != "auto":
            return num.dt
        k = self.parts.kind
        v = self.parts.vel[k == FLUID]
        umax = max(float(np.sqrt((v ** 2).sum(1)).max()) if v.size else 0.0,
                   self.case.flow.feed_velocity, 1e-6)
        nu = self.case.fluid.nu + (float(self.nu_t.max()) if self.nu_t.size else 0.0)
        dt = min(num.cfl * self.h / umax,
                 0.125 * self.h ** 2 / nu,
                 0.25 * math.sqrt(self.h / max(self.acc_max, 1e-9)),
                 num.dt_max)
        if dt < num.dt_min:
            raise SimulationError(f"dt = {dt:.3e} s fell below numerics.dt_min at step "
                                  f"{self.step_no}, t = {self.t:.4f} s")
        return dt

    def reorder(self):
        """Sort the slots after the bed and piston by cell of size 2h (x-major, parked
        slots last): the flow shears and the inflow refills freed slots, so without it
        neighbours drift apart in memory and every pair loop and sparse product slows
        (laminar-d010 after 40 s: the AMG set-up took 6x its time at the start). The
        PPE ordering changes, so the next solve builds a new hierarchy."""
        P, nb0 = self.parts, self.parts.n_boundary
        if P.n == nb0:
            return
        ghosts = P.kind == MIRROR
        if ghosts.any():  # remade at the next update
            P.remove(ghosts)
        x, y = P.pos[nb0:, 0], P.pos[nb0:, 1]
        cell = 2.0 * self.h
        cx = np.floor((x - x.min()) / cell).astype(np.int64)
        cy = np.floor((y - y.min()) / cell).astype(np.int64)
        key = cx * (int(cy.max()) + 1) + cy
        key[P.kind[nb0:] == PARKED] = np.iinfo(np.int64).max
        order = nb0 + np.argsort(key, kind="stable")
        for name in P.ARRAYS:
            getattr(P, name)[nb0:] = getattr(P, name)[order]
        inv = np.arange(P.n)
        inv[order] = np.arange(nb0, P.n)
        moved = P.partner >= nb0
        P.partner[moved] = inv[P.partner[moved]]
        for a in (self.surface, self.nu_t):
            if a.size == P.n:
                a[nb0:] = a[order]
        self.ppe.invalidate()

    def step(self):
        c, P = self.case, self.parts
        pc = c.pressure
        k = c.numerics.reorder_every
        if k and self.step_no % k == 0 and self.step_no > 0:
            self.reorder()
        dt = self.dt = self.time_step()
        m, h, rho0 = self.m, self.h, self.rho0
        mir = self.mirror
        if mir is not None:
            mir.update(P)
        kind = P.kind
        fluid = kind == FLUID
        ghost = kind == MIRROR

        # 1. neighbours, density, free surface
        nb = find_neighbours(P.pos, h)
        args = (nb.indptr, nb.j, nb.rx, nb.ry)
        rho = op.summation_density(nb.indptr, nb.wij, m, h)
        if mir is not None:
            rho[mir.idx] = rho[mir.src]  # a ghost's own kernel is cut by the bed
        P.rho = rho
        boundary = np.arange(P.n) < P.n_boundary
        vol = np.where(boundary, m / rho0, m / rho)
        divr, L, normal = op.geometry(*args, nb.fij, vol)
        surf = free_surface_flags(divr, rho, rho0, pc)
        solved = op.is_solved(kind)
        # a wall particle is dry (Dirichlet) well clear of the fluid rule's threshold: the
        # wall at the water line sits at rho ~ 0.956 rho0 and must not flicker
        surf = np.where(kind == FLUID, surf, rho < pc.wall_dry_density * rho0) & solved
        self.surface = surf
        # dry walls (and their dummies) stand in air: they take no part in the pressure
        # operators, or a surface particle beside them would feel their pressure jump
        dry = surf & (kind != FLUID)
        dry[P.partner >= 0] |= dry[P.partner[P.partner >= 0]]
        if dry.any():
            vol = np.where(dry, 0.0, vol)
            _, L, normal = op.geometry(*args, nb.fij, vol)

        # 2. predictor
        mode = 1 if c.bed.wall_velocity == "extrapolated" else 0
        vb = op.shepard_fluid_velocity(nb.indptr, nb.j, nb.wij, kind, P.vel, P.vel, mode,
                                       P.n_boundary)
        T = self._sps_stress(nb, args, vol, L, vb) if c.turbulent else None
        acc = op.predictor_acceleration(*args, nb.r, nb.fij, m, rho, vb, kind, c.fluid.nu, h,
                                        self.gx, self.gy, T)
        ph = None
        if pc.hydrostatic:
            ph = self.hydrostatic_pressure()
            # -grad P_h / rho0 = (0, |g_y|) carries the fluid; a particle thrown clear of it
            # loses that support smoothly and falls (kernel fill: 1 inside, 0.94 on a flat
            # surface, V W(0) = 0.32 alone)
            fill = self._kernel_fill(nb, np.where(vol > 0, m / rho0, 0.0))
            support = np.clip((fill - 0.4) / 0.3, 0.0, 1.0)
            acc[fluid, 1] -= self.gy * support[fluid]
        if mir is not None and mir.wall_function:
            acc += wall_shear_acceleration(mir, P, nb, vol, c.fluid.nu)
        ustar = P.vel + dt * acc
        if mir is not None:
            mir.reflect_velocity(ustar)

        # 3. PPE
        role = np.full(P.n, EXCLUDED, np.int8)
        role[solved & ~surf] = UNKNOWN
        open_bc = (kind == OUTFLOW) | (kind == INLET)
        if self.piston is not None and self.piston.buffer:
            self.piston.prescribe_pressure(P, np.zeros(P.n) if ph is None else ph, self.h)
        role[(solved & surf & ~dry) | open_bc] = DIRICHLET
        pval = np.where(open_bc, P.p, self.surface_pressure(normal))
        if ph is not None:
            pval = pval - ph
        gy_p = self.gy if ph is None else 0.0  # P_h carries the vertical part
        off = None
        if mir is not None:
            # ghosts of dummies stay out of the operator, as the dummies do
            dum = np.isin(kind[mir.src], (DUMMY, INFLOW_DUMMY))
            role[mir.idx] = np.where(dum, EXCLUDED, MIRRORED)
            # a ghost's pressure offset from its source: the copy rule of the corrector's
            # boundary_pressure applied to P = 0
            off = op.boundary_pressure(np.zeros(P.n), kind, P.partner, P.pos, rho0, self.gx, gy_p)
        if pc.source == "density":
            pos_star = P.pos + dt * np.where((fluid | ghost)[:, None], ustar, P.vel)
            nbs = at_positions(nb, pos_star, h)
            rho_star = op.summation_density(nbs.indptr, nbs.wij, m, h)
            src = (rho0 - rho_star) / (rho0 * dt * dt)
        else:
            # wall rows: the fluid's flux towards the wall only; the full div u* mixes
            # the resting bed with the moving piston (U_feed/dx behind the piston) and
            # drove a spurious pressure ramp there
            div = op.divergence(*args, nb.fij, vol, L, ustar)
            if pc.wall_source == "fluid":
                div = np.where(fluid, div, op.wall_divergence(*args, nb.fij, vol, L, ustar, kind))
            src = div / dt
            if pc.source == "mixed" and pc.alpha > 0:
                # density relaxation: compression everywhere, expansion only where the
                # kernel is full (a deficit near the surface is truncation, not error)
                # (fluid only: a wall's deficit is its geometry, e.g. the bed behind the
                # piston, and relaxing it gave pressure jumps when the wall went dry)
                near = self._near_surface(nb, surf)
                drho = np.where(near, np.minimum(rho0 - rho, 0.0), rho0 - rho)
                drho = np.where(fluid, drho, 0.0)
                # alpha is the fraction a step at dt >= alpha_dt; below, the fraction
                # shrinks with dt so that the relaxation time and the velocity kick
                # (alpha delta dx / dt) do not grow as dt falls (FLUME-NOTES: stiff source)
                src += pc.alpha * min(1.0, dt / pc.alpha_dt) * drho / (rho0 * dt * dt)
        rho_c = rho if pc.gradient == "symmetric" else np.full(P.n, rho0)
        A, b = assemble(nb, m, rho_c, h, role, pval, src, P.partner, off)
        x0 = P.p if ph is None else P.p - ph
        p = self.ppe.solve(A, b, x0=x0, step=self.step_no)
        # dummies: P' of their wall partner (P_h carries the hydrostatic increment)
        p = op.boundary_pressure(p, kind, P.partner, P.pos, rho0, self.gx, gy_p)
        P.p = p if ph is None else p + ph
        P.p[dry] = 0.0  # air

        # 4. corrector, on the solved part only (P_h is already in the predictor)
        if pc.gradient == "symmetric":
            gp = op.gradient_symmetric(*args, nb.fij, m, rho, p)
        else:
            gp = op.gradient_corrected(*args, nb.fij, vol, L, p) / rho0
        unew = np.where(fluid[:, None], ustar - dt * gp, P.vel)
        if mir is not None:
            mir.reflect_velocity(unew)

        # 5. positions: eq. (10) + XSPH, then shifting with a Taylor velocity correction
        # particles within a kernel of the fluid's free surface (shift normal, filter)
        near_fs = self._near_surface(nb, surf & fluid)
        dv, ds = op.xsph_and_shift(*args, nb.wij, nb.fij, m, rho, vol, unew, kind,
                                   self._shift_normal(nb, surf & fluid, normal, near_fs),
                                   c.numerics.xsph, c.numerics.shifting,
                                   c.numerics.shifting_model == "lind", h, self.dx, dt, self.w_dx)
        # eq. (10) averages u_t and u_t+1; with the surface's restoring force taken at r_t
        # that update amplifies a wave of frequency w by 1 + (w dt)^2 / 4 a step (the
        # shortest surface waves grow in about a second); the symplectic update
        # r_t+1 = r_t + u_t+1 dt keeps their amplitude
        if c.numerics.position_update == "symplectic":
            adv = unew + dv
        else:
            adv = 0.5 * (P.vel + unew) + dv
        moving = fluid | (kind == OUTFLOW)
        newpos = P.pos + np.where(moving[:, None], dt * np.where(fluid[:, None], adv, P.vel), 0.0)
        G = None
        if c.numerics.shifting > 0:
            if mir is not None and mir.noslip:
                # the no-slip ghosts' -u is an odd extension: over a plug it jumps by 2u
                # across the bed, and the shift's Taylor term G.ds with that gradient pumped
                # momentum into the first rows (mirror-noslip, dx = 0.0125, no SPS: first
                # row 0.54 -> 0.72 m/s in 4 s; 0.53-0.54 with the fluid's own gradient)
                vf = np.where(ghost, 0.0, vol)
                G = op.velocity_gradient(*args, nb.fij, vf, op.geometry(*args, nb.fij, vf)[1],
                                         unew)
            else:
                G = op.velocity_gradient(*args, nb.fij, vol, L, unew)
            newpos += ds
            unew[:, 0] += G[:, 0] * ds[:, 0] + G[:, 1] * ds[:, 1]
            unew[:, 1] += G[:, 2] * ds[:, 0] + G[:, 3] * ds[:, 1]
        if c.numerics.surface_filter > 0:
            grad = None
            if c.numerics.surface_filter_components == "both":
                grad = G if G is not None else op.velocity_gradient(*args, nb.fij, vol, L, unew)
            self._filter_surface_v(nb, unew, fluid & near_fs, vol,
                                   min(1.0, c.numerics.surface_filter * dt), grad)
        if self.piston is not None and c.inflow.damping_length > 0:
            s = 1.0 - P.pos[:, 0] / c.inflow.damping_length
            sponge = fluid & (s > 0)
            unew[sponge, 1] *= np.exp(-c.inflow.damping_rate * dt * s[sponge] ** 2)
        a = (unew[fluid] - P.vel[fluid]) / dt
        self.acc_max = float(np.sqrt((a ** 2).sum(1)).max()) if a.size else 0.0
        P.vel = unew
        P.pos = newpos
        if mir is not None:
            mir.keep_out(P)

        # boundaries
        if self.piston is not None:
            self.piston.advance(P, self.t, dt)
            self.outflow.update(P, self.piston.discharge(self.t + dt), dt)
        self._remove_escaped()
        self.t += dt
        self.step_no += 1
        self._health()
        return dt

    def _sps_stress(self, nb, args, vol, L, vel):
        """SPS stress tau/rho of eqs. (3)-(4) (its divergence, eq. 17, is summed in the
        predictor); stores nu_T. The strain rate is the corrected gradient of the
        velocities the particles present (the viscous term's); dummies take their wall
        partner's, ghosts their source's reflected (mirror bed)."""
        P, tc = self.parts, self.case.turbulence
        G = op.velocity_gradient(*args, nb.fij, vol, L, vel)
        dum = (P.kind == DUMMY) | (P.kind == INFLOW_DUMMY)
        G[dum] = G[P.partner[dum]]
        if self.mirror is not None:
            self.mirror.reflect_gradient(G)
        if tc.model == "mixing-length":
            c = self.case
            y = distance_to_polyline(P.pos, self.info["poly"])
            lm = turbulence.mixing_length(y, c.flow.depth, c.u_star, c.fluid.nu, KAPPA)
            lm[dum] = lm[P.partner[dum]]  # as their gradient: the wall's
            T, self.nu_t = turbulence.mixing_length_stress(G, lm)
        else:
            T, self.nu_t = turbulence.sps_stress(G, (tc.cs * self.dx) ** 2, tc.ci * self.dx ** 2)
        return T

    def point_fields(self):
        """Per-particle fields beyond the state, for the snapshots (N,)."""
        if not self.case.turbulent:
            return {}
        nu = np.zeros(self.parts.n)
        k = min(nu.size, self.nu_t.size)
        nu[:k] = self.nu_t[:k]
        return {"eddy_viscosity": nu}

    def _fatal(self, condition, mask):
        """Stop the run: the condition, the step, the time, and the first few particles."""
        P = self.parts
        idx = np.flatnonzero(mask)[:3]
        where = ", ".join(f"id {int(P.pid[i])} at ({P.pos[i, 0]:.4g}, {P.pos[i, 1]:.4g}) m"
                          for i in idx)
        raise SimulationError(f"{condition} at step {self.step_no}, t = {self.t:.6g} s: "
                              f"{int(mask.sum())} particle(s), {where}")

    def _remove_escaped(self):
        """Fluid that crossed the bed or a wall (a leak) or left the computational box
        (thrown over a wall, past the end of the bed) stops the run, or, with
        numerics.leak = 'count', is removed and counted as lost (so that it cannot
        stretch the cell grid)."""
        P, info = self.parts, self.info
        k = P.kind
        x, y = P.pos[:, 0], P.pos[:, 1]
        fl = (k == FLUID) | (k == OUTFLOW)
        top = info["surface"] + self.case.flume.height
        out = fl & ((x < info["x_min"] - 2 * self.h) | (x > info["x_max"] + 2 * self.h)
                    | (y > top) | (y < info["y_min"] - 2 * self.h))
        # through the bed: below the wall row's centre line (the bed line - dx/2)
        through = y < np.interp(x, info["poly"][:, 0], info["poly"][:, 1]) - 0.5 * self.dx
        if self.case.flume.type == "tank":
            through |= (x < -0.5 * self.dx) | (x > self.case.flume.length + 0.5 * self.dx)
        elif self.piston is not None:
            # behind the inflow (through the piston's wall column)
            xf = P.pos[self.piston.front[0], 0]
            through |= (x < xf - 0.5 * self.dx) & (y < info["surface"])
        leak = fl & ~out & through
        bad = out | leak
        if not bad.any():
            return
        if self.case.numerics.leak == "stop":
            if leak.any():
                self._fatal("leak: fluid crossed the bed or a wall", leak)
            self._fatal("fluid left the computational domain", out)
        P.remove(bad)
        self.lost += int(bad.sum())

    def _kernel_fill(self, nb, vol):
        """sum_b V_b W_ab + V_a W(0) with lattice volumes: 1 in a full kernel, 0.94 for a
        particle of the top row of a flat surface, 0.32 (h = 1.2 dx) for one alone."""
        return _kernel_sum(nb, vol)[:, 0] + vol * w(0.0, self.h)

    def _shift_normal(self, nb, surf, normal, near=None):
        """Directions removed from the shift: 'none' (no shifting at the surface, the
        rows below shift freely) or 'tangential' (Lind et al. 2012: within a kernel of
        the surface only the tangential part). `near`: _near_surface(nb, surf), if the
        caller has it."""
        if self.case.numerics.shifting_surface == "tangential":
            return self._surface_normal(nb, surf, normal, self.h, near)
        # the own grad C direction: its removal leaves no shift at all
        return np.where(surf[:, None], normal, 0.0)

    @staticmethod
    def _surface_normal(nb, surf, normal, h, near=None):
        """Unit surface normal at particles within a kernel of the free surface: the
        kernel-weighted mean of the free-surface particles' normals (0 elsewhere)."""
        s = np.where(surf, 1.0, 0.0)
        # 0 away from the surface: sum only where a surface particle is in reach
        if near is None:
            near = Simulation._near_surface(nb, surf)
        n = _kernel_sum(nb, s * normal[:, 0], s * normal[:, 1], where=near)
        n += (s * w(0.0, h))[:, None] * normal  # self term, same scale as the neighbours'
        g = np.sqrt((n ** 2).sum(1))
        return np.where(g[:, None] > 1e-12, n / np.maximum(g, 1e-300)[:, None], 0.0)

    def _filter_surface_v(self, nb, vel, sel, vol, beta, grad=None):
        """v <- v + beta (<v> - v) at `sel`, <v> the Shepard kernel mean of v over the
        flowing particles: removes the particle-scale part of v only (a smooth v, as in
        the developing zone, is its own kernel mean to O(h^2)). With `grad` (the
        velocity gradient, (N, 4)) also u <- u + beta (<u> - u - grad u . (<r> - r)):
        the linear correction keeps a sheared u below the truncated kernel of the
        surface, where the plain mean is biased by h du/dy."""
        P = self.parts
        k = P.kind
        fw = np.where((k == FLUID) | (k == OUTFLOW) | (k == INLET), vol, 0.0)
        fw0 = fw * w(0.0, self.h)  # the self term
        if grad is None:
            s = _kernel_sum(nb, fw, fw * vel[:, 1], where=sel)
            den = np.maximum(s[:, 0] + fw0, 1e-300)
            num = s[:, 1] + fw0 * vel[:, 1]
            vel[sel, 1] += beta * (num[sel] / den[sel] - vel[sel, 1])
            return
        s = _kernel_sum(nb, fw, fw * vel[:, 0], fw * vel[:, 1], fw * P.pos[:, 0], fw * P.pos[:, 1],
                        where=sel)
        den = np.maximum(s[:, 0] + fw0, 1e-300)
        # sums of f_b - f_a (the self term adds nothing to a difference)
        d = (s[:, 1:] - s[:, :1] * np.column_stack([vel, P.pos])) / den[:, None]
        du = d[:, 0] - grad[:, 0] * d[:, 2] - grad[:, 1] * d[:, 3]
        vel[sel, 0] += beta * du[sel]
        vel[sel, 1] += beta * d[sel, 1]

    @staticmethod
    def _near_surface(nb, surf):
        """Particles that are free surface or have a free-surface neighbour."""
        return op.any_neighbour(nb.indptr, nb.j, np.ascontiguousarray(surf, np.bool_))

    def hydrostatic_pressure(self):
        """P_h = rho0 |g_y| (eta_ref - y): the hydrostatic pressure below the flat
        reference level eta_ref (the initial water surface; the flume frame has the
        uniform-flow surface parallel to the bed). Linear, so the corrected gradient
        and the continuous Laplacian of it are exact; only P' = P - P_h is solved."""
        return self.rho0 * abs(self.gy) * (self.info["surface"] - self.parts.pos[:, 1])

    def surface_pressure(self, normal):
        """Pressure of free-surface particles: 0 (the paper), or the weight of the half
        spacing of fluid above the particle centre, rho0 max(-g.n, 0) dx/2."""
        if self.case.pressure.surface_pressure == "zero":
            return 0.0
        gn = -(self.gx * normal[:, 0] + self.gy * normal[:, 1])
        return self.rho0 * np.maximum(gn, 0.0) * 0.5 * self.dx

    def _health(self):
        """Every step: NaN/inf in the state, and the particle accounting (created by the
        inflow, deleted at the outflow, lost, in the domain) must balance exactly."""
        P = self.parts
        bad = ~np.isfinite(P.pos).all(1) | ~np.isfinite(P.vel).all(1) | ~np.isfinite(P.p)
        if bad.any():
            self._fatal("NaN/inf in the particle state", bad)
        acc = self.accounting()
        if acc["particle_balance"] != 0:
            raise SimulationError(
                f"particle accounting broken at step {self.step_no}, t = {self.t:.6g} s: "
                f"initial {acc['particles_initial']} + created {acc['particles_created']} - "
                f"deleted {acc['particles_deleted']} - lost {acc['particles_lost']} != "
                f"{acc['particles_now']} in the domain")

    # accounting -------------------------------------------------------
    def accounting(self):
        created = self.piston.created if self.piston else 0
        deleted = self.outflow.deleted if self.outflow else 0
        now = self.fluid_count()
        return dict(particles_initial=self.n_fluid0, particles_created=created,
                    particles_deleted=deleted, particles_lost=self.lost, particles_now=now,
                    particle_balance=self.n_fluid0 + created - deleted - self.lost - now,
                    mass_in_kg_per_m=created * self.m, mass_out_kg_per_m=deleted * self.m,
                    mass_change_kg_per_m=(now - self.n_fluid0) * self.m)
