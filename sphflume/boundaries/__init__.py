"""The boundaries of the flume, one interface per role: the bed (fixed wall + dummy,
mirror), the inflow (melting piston, inlet buffer) and the outflow. Each is built once
from the case, by name, here; a new kind is one class and one line in its registry."""

from .bed import Bed, FixedWallBed
from .inflow import InletBuffer, Inflow, MeltingPiston
from .mirror import MirrorBed
from .outflow import OpenOutflow, Outflow

BEDS = {"dummy": FixedWallBed, "mirror": MirrorBed}  # bed.treatment
INFLOWS = {"piston": MeltingPiston, "buffer": InletBuffer}  # inflow.treatment


def make_bed(case, geometry) -> Bed:
    return BEDS[case.bed.treatment](case, geometry)


def make_inflow(case, geometry) -> Inflow:
    """The channel's inflow, or a tank's upstream wall."""
    if case.flume.type == "tank":
        return Inflow(case, geometry)
    return INFLOWS[case.inflow.treatment](case, geometry)


def make_outflow(case, geometry) -> Outflow:
    """The channel's open outflow, or a tank's downstream wall."""
    if case.flume.type == "tank":
        return Outflow(case, geometry)
    return OpenOutflow(case, geometry)
