"""The bed interface, and the fixed wall + dummy bed (Koshizuka et al. 1998).

Every bed kind answers the same calls from the time step; a bed made of particles
(the fixed wall and its two dummy rows, laid once with the flume) needs none of them,
so it is the interface's plain form: hooks that do nothing and contributions that are
zero. The mirror bed (boundaries.mirror) makes ghosts every step and answers each call."""

import numpy as np


class Bed:
    """What the time step asks of a bed, stage by stage. The defaults do nothing: a bed
    of WALL and DUMMY particles takes part in every operator as particles do."""

    def rows(self, near_solid, side_walls):
        """Which of the lattice points within 3 dx of the solid boundary become WALL and
        DUMMY particles (near_solid), given those of a tank's end walls (side_walls)."""
        return near_solid

    def update_ghosts(self, parts):
        """Before the neighbour search: remake ghost particles from the flow."""

    def copy_density(self, rho):
        """After the summation density: ghosts take their source's density."""

    def reflect_velocity(self, vel):
        """Ghost velocities from their sources' (after each velocity update)."""

    def present_velocity(self, vb, parts, nb):
        """The velocities the wall particles present to the viscous term, vb (N, 2), set
        by bed.wall_velocity's rule: changed in place by a bed with a rule of its own."""

    def reflect_gradient(self, G, parts, nb):
        """Ghost (or slipping wall) velocity gradients from the fluid's, for the eddy
        stress's strain rate."""

    def shear_acceleration(self, parts, nb, vol, nu):
        """Acceleration of the fluid by a modelled bed shear stress (N, 2): none here."""
        return np.zeros((parts.n, 2))

    def ppe_roles(self, parts, role, rho0, gx, gy):
        """Mark ghost rows of the PPE; returns the ghosts' pressure offsets (Pa, N)."""
        return np.zeros(parts.n)

    def keep_out(self, parts):
        """After the position update: put back fluid that crossed the bed line."""

    def state(self):
        return {}

    def set_state(self, s):
        pass

    def summary(self):
        """Counters for summary.json."""
        return {}


class FixedWallBed(Bed):
    """bed.treatment = 'dummy': one WALL row on the bed line and two DUMMY rows below,
    at rest (no-slip). The wall row's pressure is solved by the PPE; the dummies copy
    it with the hydrostatic increment (operators.boundary_pressure)."""

    def __init__(self, case, geometry):
        pass
