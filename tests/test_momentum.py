"""momentum: the pressure gradients of the corrector (eq. 15 and the corrected form)."""

from types import SimpleNamespace

import numpy as np

from sphflume import case as C
from sphflume.momentum import CorrectedGradient, Momentum, SymmetricGradient


def _fields(cl):
    return SimpleNamespace(args=cl.args, nb=cl.nb, vol=cl.vol, L=cl.L, rho=cl.rho,
                           fluid=np.ones(len(cl.pos), bool))


def _case(gradient):
    return C.from_dict({"flume": {"slope": 4e-4, "length": 1.0}, "fluid": {"nu": 1e-4},
                        "numerics": {"dx": 0.01}, "pressure": {"gradient": gradient}})


def test_corrected_gradient_is_exact_and_blind_to_the_background_pressure(jittered):
    """L sum V (P_b - P_a) grad W / rho0 is exact for a linear P on a jittered lattice and
    gives no force for a uniform P; eq. (15) gives a force that grows with the uniform
    pressure (the zeroth-order error that drags the bed row)."""
    f, x, y = _fields(jittered), jittered.pos[:, 0], jittered.pos[:, 1]
    i = jittered.inner
    corr, sym = CorrectedGradient(_case("corrected")), SymmetricGradient(_case("symmetric"))
    g = corr.acceleration(f, 1000.0 * (3.0 * x - 9.81 * y))
    np.testing.assert_allclose(g[i], np.tile([3.0, -9.81], (i.sum(), 1)), atol=1e-9)
    assert np.abs(corr.acceleration(f, np.full(x.size, 1000.0))[i]).max() < 1e-9
    e1 = np.abs(sym.acceleration(f, np.full(x.size, 1000.0))[i]).max()
    e2 = np.abs(sym.acceleration(f, np.full(x.size, 2000.0))[i]).max()
    assert e1 > 1e-3 and abs(e2 / e1 - 2) < 1e-9


def test_corrector_removes_the_gradient_from_the_fluid_only(jittered):
    f, x = _fields(jittered), jittered.pos[:, 0]
    f.fluid = x < 0.15
    bed = SimpleNamespace(reflect_velocity=lambda v: None)
    m = Momentum(_case("corrected"), turbulence=None, bed=bed, split=None)
    parts = SimpleNamespace(vel=np.full((x.size, 2), 0.3))
    ustar = np.full((x.size, 2), 0.5)
    unew = m.corrector(parts, f, ustar, 1000.0 * 2.0 * x, 0.01)
    i = jittered.inner & f.fluid
    np.testing.assert_allclose(unew[i, 0], 0.5 - 0.01 * 2.0, atol=1e-9)
    assert np.all(unew[~f.fluid] == 0.3)
