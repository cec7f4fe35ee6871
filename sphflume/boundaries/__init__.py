"""The boundaries of the flume, one interface per role: the bed (fixed wall + dummy,
mirror), the inflow (melting piston, inlet buffer), the outflow (frozen, extrapolated,
radiating) and a tank's end walls. Each is chosen once, by name, from its registry; a
new kind is one class and one line here."""

from .bed import Bed, FixedWallBed
from .end_wall import EndWall
from .inflow import Inflow, InletBuffer, MeltingPiston
from .mirror import MirrorBed
from .outflow import ExtrapolatedOutflow, FrozenOutflow, Outflow, RadiatingOutflow
from .slip_wall import SlipWallBed

BEDS = {"dummy": FixedWallBed, "mirror": MirrorBed}  # bed.treatment
INFLOWS = {"piston": MeltingPiston, "buffer": InletBuffer}  # inflow.treatment
OUTFLOWS = {"frozen": FrozenOutflow, "extrapolated": ExtrapolatedOutflow,  # outflow.velocity
            "radiating": RadiatingOutflow}



def make_bed(case, geometry):
    """The bed of bed.treatment; the fixed wall slips where bed.wall_velocity = 'slip'."""
    if case.bed.treatment == "dummy" and case.bed.wall_velocity == "slip":
        return SlipWallBed(case, geometry)
    return BEDS[case.bed.treatment](case, geometry)


__all__ = ["BEDS", "INFLOWS", "OUTFLOWS", "Bed", "EndWall", "Inflow", "Outflow", "make_bed"]
