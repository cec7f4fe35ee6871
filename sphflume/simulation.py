"""The run state and the ISPH time step (the projection method, eqs. 5-12)."""

import math

import numpy as np

from .advection import Advection
from .free_surface import FreeSurface
from .geometry import build, distance_to_polyline
from .hydraulic_jump import HydraulicJump, belanger_ratio
from .hydrostatic import SPLITS
from .momentum import Momentum
from .particles import FLUID, MIRROR, OUTFLOW, PARKED
from .pressure import Projection, make_solver
from .reductions import max_speed_change, non_finite
from .step_fields import step_fields
from .closures import MODELS


class SimulationError(RuntimeError):
    """A numerical failure: names the condition, the step and the time."""


class Simulation:
    """A case's particles, its boundaries and models, and the step that advances them."""

    def __init__(self, case):
        self.case = case
        (self.parts, self.geometry, self.flume, self.bed, self.inflow,
         self.outflow) = build(case)
        self.dx, self.h, self.rho0, self.m = case.numerics.dx, case.h, case.fluid.rho0, case.m
        self.t, self.step_no, self.dt = 0.0, 0, None
        self.acc_max = math.hypot(*case.gvec)
        self.turbulence = MODELS[case.turbulence.model](case, self.geometry)
        self.split = SPLITS[case.pressure.hydrostatic](case, self.geometry)
        self.free_surface = FreeSurface(case)
        self.momentum = Momentum(case, self.turbulence, self.bed, self.split)
        self.ppe = make_solver(case.pressure)
        self.projection = Projection(case, self.ppe, self.momentum.gradient, self.free_surface,
                                     self.bed, self.inflow, self.split)
        self.advection = Advection(case)
        self.time_step = self.adaptive_step if case.numerics.dt == "auto" else self.fixed_step
        self.escaped = {"stop": self.stop_at_escape, "count": self.count_escaped,
                        "reflect": self.reflect_leaks}[case.numerics.leak]
        self.n_fluid0 = self.fluid_count()
        self.lost = self.reflected = 0

    def step(self):
        """One step of the projection method; returns dt."""
        P, bed = self.parts, self.bed
        self.keep_in_cell_order()
        dt = self.dt = self.time_step()
        # 1. neighbours at r_t, density eq. (14), free surface
        bed.update_ghosts(P)
        f = step_fields(P, bed, self.free_surface, self.h, self.m, self.rho0,
                        self.flume.period)
        # 2. predictor eqs. (5)-(7)
        ustar = self.momentum.predictor(P, f, dt)
        # 3. PPE eq. (12)
        p = self.projection(P, f, ustar, dt, self.step_no)
        # 4. corrector eqs. (8)-(9)
        unew = self.momentum.corrector(P, f, ustar, p, dt)
        # 5. positions eq. (10), XSPH, shifting
        newpos = self.advection(P, f, unew, dt)
        self.inflow.damp(P, unew, dt)
        self.acc_max = max_speed_change(unew, P.vel, P.kind, FLUID) / dt
        P.vel, P.pos = unew, newpos
        self.flume.wrap(P)
        bed.keep_out(P)
        # 6. boundaries: feed, drain, and the particles that escaped
        self.inflow.advance(P, self.t, dt)
        self.outflow.update(P, self.inflow.discharge(self.t + dt), dt)
        self.remove_escaped()
        self.t += dt
        self.step_no += 1
        self.check_health()
        return dt

    def fixed_step(self):
        """numerics.dt in seconds."""
        return self.case.numerics.dt

    def adaptive_step(self):
        """numerics.dt = 'auto': the smallest of the CFL, viscous and force limits and
        numerics.dt_max."""
        num = self.case.numerics
        P = self.parts
        umax = max(max_speed_change(P.vel, None, P.kind, FLUID), self.case.flow.feed_velocity,
                   1e-6)
        nu_t = self.turbulence.nu_t
        nu = self.case.fluid.nu + (float(nu_t.max()) if nu_t.size else 0.0)
        dt = min(num.cfl * self.h / umax,
                 0.125 * self.h ** 2 / nu,
                 0.25 * math.sqrt(self.h / max(self.acc_max, 1e-9)),
                 num.dt_max)
        if dt < num.dt_min:
            raise SimulationError(f"dt = {dt:.3e} s fell below numerics.dt_min at step "
                                  f"{self.step_no}, t = {self.t:.4f} s")
        return dt

    def keep_in_cell_order(self):
        """Every numerics.reorder_every steps: reorder()."""
        k = self.case.numerics.reorder_every
        if k and self.step_no % k == 0 and self.step_no > 0:
            self.reorder()

    def reorder(self):
        """Sort the slots after the bed and piston by cell of size 2h (x-major, parked
        slots last): the flow shears and the inflow refills freed slots, so without it
        neighbours drift apart in memory and every pair loop and sparse product slows
        (laminar-d010 after 40 s: the AMG set-up took 6x its time at the start). The PPE
        ordering changes, so the next solve builds a new hierarchy."""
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
        self.turbulence.reorder(order, nb0)
        self.ppe.invalidate()

    # health ------------------------------------------------------------
    def remove_escaped(self):
        """Fluid that crossed the bed or a wall (a leak) or left the computational box
        (thrown over a wall, past the end of the bed) stops the run, or, with
        numerics.leak = 'count', is removed and counted as lost (so that it cannot
        stretch the cell grid)."""
        P, geo = self.parts, self.geometry
        x, y = P.pos[:, 0], P.pos[:, 1]
        fl = (P.kind == FLUID) | (P.kind == OUTFLOW)
        top = geo.surface + self.case.flume.height
        out = fl & ((x < geo.x_min - 2 * self.h) | (x > geo.x_max + 2 * self.h)
                    | (y > top) | (y < geo.y_min - 2 * self.h))
        # through the bed (below the wall row's centre line, the bed line - dx/2), or
        # through the upstream or downstream end
        through = self.below_bed(P)
        through |= self.inflow.behind(P) | self.outflow.behind(P)
        leak = fl & ~out & through
        if (out | leak).any():
            self.escaped(out, leak)

    def below_bed(self, P):
        """Below the bed's wall row centre line, dx/2 from the bed line along its normal
        (on a slope theta the vertical offset is dx/(2 cos theta): a particle resting on
        a 1:3 slope's wall row is not through it); fluid and outflow particles only."""
        flow = (P.kind == FLUID) | (P.kind == OUTFLOW)
        under = np.flatnonzero(flow & (P.pos[:, 1] < self.geometry.bed_height(P.pos[:, 0])))
        out = np.zeros(P.n, bool)
        out[under] = distance_to_polyline(P.pos[under], self.geometry.poly) > 0.5 * self.dx
        return out

    def stop_at_escape(self, out, leak):
        """numerics.leak = 'stop': a fatal health condition."""
        if (leak & self.inflow.behind(self.parts)).any():
            self._fatal("fluid pushed back through the inflow (the flow at the inlet runs "
                        f"upstream{self._drowned_jump()})", leak)
        if leak.any():
            self._fatal("leak: fluid crossed the bed or a wall", leak)
        self._fatal("fluid left the computational domain", out)

    def _drowned_jump(self):
        """Advice when a hydraulic jump reached the inlet: its tailwater against the fed
        stream's conjugate depth (Belanger's)."""
        if HydraulicJump.of(self.case, self.geometry) is None:
            return ""
        c = self.case
        y2 = c.flow.depth * belanger_ratio(c.flow.feed_velocity
                                           / math.sqrt(c.fluid.gravity * c.flow.depth))
        return (f": the hydraulic jump reached the inlet, drowned by a tailwater, outflow.level = "
                f"{c.outflow.level:g} m, too high for the fed stream, whose conjugate depth "
                f"is {y2:.3g} m and falls as the bed's friction deepens the stream; lower "
                "outflow.level")

    def count_escaped(self, out, leak):
        """numerics.leak = 'count': removed and counted as lost."""
        self.parts.remove(out | leak)
        self.lost += int((out | leak).sum())

    def reflect_leaks(self, out, leak):
        """numerics.leak = 'reflect': fluid that crossed the bed's or an end wall's wall
        row is put back, mirrored across that row's centre line, and its velocity
        towards the wall is stopped (an inelastic contact, as particle methods' collision
        models make it); counted as particles_reflected. Fluid thrown out of the domain
        (over a wall: a tank has no lid) is removed and counted as lost; through an inflow
        or an outflow the run stops."""
        P = self.parts
        bed = leak & self.below_bed(P)
        line = self.geometry.bed_height(P.pos[bed, 0]) - 0.5 * self.dx
        P.pos[bed, 1] = 2.0 * line - P.pos[bed, 1]
        P.vel[bed, 1] = np.maximum(P.vel[bed, 1], 0.0)
        rest = leak & ~bed
        for end in (self.inflow, self.outflow):
            hit = rest & end.behind(P)
            if hit.any() and end.reflect(P, hit):
                rest &= ~hit
        self.reflected += int(leak.sum() - rest.sum())
        if rest.any():
            self.stop_at_escape(out, rest)
        if out.any():
            self.count_escaped(out, rest)  # rest is empty here

    def check_health(self):
        """Every step: NaN/inf in the state, and the particle accounting (created by the
        inflow, deleted at the outflow, lost, in the domain) must balance exactly."""
        P = self.parts
        bad = non_finite(P.pos, P.vel, P.p)
        if bad.any():
            self._fatal("NaN/inf in the particle state", bad)
        acc = self.accounting()
        if acc["particle_balance"] != 0:
            raise SimulationError(
                f"particle accounting broken at step {self.step_no}, t = {self.t:.6g} s: "
                f"initial {acc['particles_initial']} + created {acc['particles_created']} - "
                f"deleted {acc['particles_deleted']} - lost {acc['particles_lost']} != "
                f"{acc['particles_now']} in the domain")

    def _fatal(self, condition, mask):
        """Stop the run: the condition, the step, the time, and the first few particles."""
        P = self.parts
        idx = np.flatnonzero(mask)[:3]
        where = ", ".join(f"id {int(P.pid[i])} at ({P.pos[i, 0]:.4g}, {P.pos[i, 1]:.4g}) m"
                          for i in idx)
        raise SimulationError(f"{condition} at step {self.step_no}, t = {self.t:.6g} s: "
                              f"{int(mask.sum())} particle(s), {where}")

    # what a run reports ----------------------------------------------------
    @property
    def n_active(self):
        """Particles of the flow and its boundaries (mirror ghosts not counted)."""
        return int(np.count_nonzero(self.parts.physical()))

    def fluid_count(self):
        k = self.parts.kind
        return int(np.count_nonzero((k == FLUID) | (k == OUTFLOW)))

    def point_fields(self):
        """Per-particle fields beyond the state, for the snapshots (N,)."""
        if not self.case.turbulent:
            return {}
        return self.turbulence.point_fields(self.parts.n)

    def accounting(self):
        created, deleted = self.inflow.created, self.outflow.deleted
        now = self.fluid_count()
        return dict(particles_initial=self.n_fluid0, particles_created=created,
                    particles_deleted=deleted, particles_lost=self.lost, particles_now=now,
                    particles_reflected=self.reflected,
                    particle_balance=self.n_fluid0 + created - deleted - self.lost - now,
                    mass_in_kg_per_m=created * self.m, mass_out_kg_per_m=deleted * self.m,
                    mass_change_kg_per_m=(now - self.n_fluid0) * self.m)

    # checkpoint state ------------------------------------------------------
    def components(self):
        """The stateful parts of a run, by name (each has state() and set_state())."""
        return dict(parts=self.parts, ppe=self.ppe, bed=self.bed, inflow=self.inflow,
                    outflow=self.outflow, turbulence=self.turbulence)

    def state(self):
        return dict(t=self.t, step_no=self.step_no, dt=self.dt, acc_max=self.acc_max,
                    n_fluid0=self.n_fluid0, lost=self.lost, reflected=self.reflected)

    def set_state(self, s):
        self.t, self.step_no, self.dt = float(s["t"]), int(s["step_no"]), s["dt"]
        self.acc_max, self.n_fluid0, self.lost = s["acc_max"], int(s["n_fluid0"]), int(s["lost"])
        self.reflected = int(s.get("reflected", 0))
