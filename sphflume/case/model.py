"""The validated case: its sections and the quantities derived from them."""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .. import hydraulics
from .fields import (
    SECTIONS,
    BedSection,
    CaseSection,
    FlowSection,
    FluidSection,
    FlumeSection,
    InflowSection,
    NumericsSection,
    OutflowSection,
    OutputSection,
    PressureSection,
    RunSection,
    TurbulenceSection,
)


@dataclass(frozen=True)
class Case:
    case: CaseSection
    flume: FlumeSection
    fluid: FluidSection
    flow: FlowSection
    numerics: NumericsSection
    pressure: PressureSection
    bed: BedSection
    turbulence: TurbulenceSection
    inflow: InflowSection
    outflow: OutflowSection
    run: RunSection
    output: OutputSection
    remarks: tuple = ()  # what validation changed, said as warnings (e.g. a clamped interval)

    # derived quantities -------------------------------------------------
    @property
    def h(self):
        return 1.2 * self.numerics.dx

    @property
    def m(self):
        """The particle mass rho0 dx^2 (per unit width), the same for every particle."""
        return self.fluid.rho0 * self.numerics.dx ** 2

    @property
    def theta(self):
        return math.atan(self.flume.slope)

    @property
    def gvec(self):
        g = self.fluid.gravity
        return (g * math.sin(self.theta), -g * math.cos(self.theta))

    @property
    def u_max(self):
        """U_max = g S0 d^2 / (2 nu0) of eq. (20)."""
        return self.fluid.gravity * self.flume.slope * self.flow.depth ** 2 / (2 * self.fluid.nu)

    @property
    def turbulent(self):
        return self.turbulence.model != "none"

    @property
    def u_star(self):
        """Shear velocity of uniform flow, u* = sqrt(g d S0)."""
        return math.sqrt(max(self.fluid.gravity * self.flow.depth * self.flume.slope, 0.0))

    def law_of_the_wall(self, y):
        """The uniform flow's law of the wall at heights y above the bed: smooth, or of
        bed.roughness (hydraulics.log_law_profile), u* = sqrt(g d S0)."""
        return hydraulics.log_law_profile(y, self.u_star, self.fluid.nu, self.bed.roughness)

    def uniform_discharge(self, depth):
        """q of the uniform flow at a depth D (m^2/s), the case's own law: eq. (20)'s
        g S0 D^3 / (3 nu0), or with a turbulence model the law of the wall's depth mean
        times D, u* = sqrt(g D S0)."""
        g, s0, nu = self.fluid.gravity, self.flume.slope, self.fluid.nu
        if not self.turbulent:
            return g * s0 * depth ** 3 / (3 * nu)
        u_star = math.sqrt(max(g * depth * s0, 0.0))
        return depth * hydraulics.log_law_mean(depth, u_star, nu, self.bed.roughness)

    def kinematic_celerity(self, depth):
        """The kinematic wave's celerity dq/dD of the uniform flow at a depth D (m/s):
        3 U for eq. (20)."""
        e = 1e-4 * depth
        return (self.uniform_discharge(depth + e) - self.uniform_discharge(depth - e)) / (2 * e)

    def developed_shape(self, eta):
        """u / U_mean of the developed flow at eta = y/d, for the 'developed' inflow and
        start: eq. (20) (laminar) or, with a turbulence model, the law of the wall
        of the bed's roughness (u+ = y+ in the viscous sublayer) with u* = sqrt(g d S0),
        over its depth mean."""
        if not self.turbulent:
            return hydraulics.laminar_shape(eta)
        d = self.flow.depth
        u = self.law_of_the_wall(np.clip(eta, 0.0, 1.0) * d)
        return u / hydraulics.log_law_mean(d, self.u_star, self.fluid.nu, self.bed.roughness)

    def development_length(self, u_mean):
        """Estimated development length from a uniform inflow: laminar (Durst et al.
        2005) or, with a turbulence model, turbulent (see turbulent_development_length)."""
        if self.turbulent:
            return hydraulics.turbulent_development_length(self.flow.depth, u_mean,
                                                           self.fluid.nu)
        return hydraulics.development_length(self.flow.depth, u_mean, self.fluid.nu)

    def to_dict(self):
        return {k: {f.name: getattr(getattr(self, k), f.name)
                    for f in dataclasses.fields(SECTIONS[k])
                    if getattr(getattr(self, k), f.name) is not None}
                for k in SECTIONS}
