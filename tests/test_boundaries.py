"""boundaries: the registries that build a bed, an inflow and an outflow by name from
the case, and the one interface each kind answers."""

from sphflume import boundaries
from sphflume.boundaries import Bed, Inflow, Outflow


def test_every_registered_class_answers_its_roles_interface():
    """(The registries against the case's choices: tests/test_strategies.py.)"""
    assert all(issubclass(k, Bed) for k in boundaries.BEDS.values())
    assert all(issubclass(k, Inflow) for k in boundaries.INFLOWS.values())
    assert all(issubclass(k, Outflow) for k in boundaries.OUTFLOWS.values())
    assert issubclass(boundaries.EndWall, Inflow) and issubclass(boundaries.EndWall, Outflow)


def test_each_role_is_built_by_name(channel_case):
    from sphflume.geometry import build
    for bed, inflow, velocity in (("dummy", "piston", "frozen"), ("mirror", "buffer", "radiating")):
        c = channel_case(bed={"treatment": bed}, inflow={"treatment": inflow},
                         outflow={"velocity": velocity})
        _, _, _, b, i, o = build(c)
        assert type(b) is boundaries.BEDS[bed] and type(i) is boundaries.INFLOWS[inflow]
        assert type(o) is boundaries.OUTFLOWS[velocity]


def test_a_tank_is_closed_at_both_ends():
    from sphflume import case as C
    from sphflume.geometry import build
    c = C.from_dict({"flume": {"type": "tank", "length": 0.4, "height": 0.3},
                     "flow": {"depth": 0.2}, "numerics": {"dx": 0.01}})
    parts, _, _, _, inflow, outflow = build(c)
    assert type(inflow) is boundaries.EndWall and type(outflow) is boundaries.EndWall
    n = parts.n
    outflow.update(parts, 0.0, 1e-3)
    assert inflow.discharge(1.0) == 0.0 and outflow.deleted == 0 and parts.n == n
    parts.pos[-1, 0], parts.pos[-2, 0] = -0.01, 0.41  # through the end walls
    assert inflow.behind(parts)[-1] and outflow.behind(parts)[-2]
    fluid = parts.kind[:-2] == 0
    assert not (inflow.behind(parts)[:-2] | outflow.behind(parts)[:-2])[fluid].any()
