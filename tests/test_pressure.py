"""The PPE against a manufactured solution, and the solver's failure report."""

import numpy as np
import pytest

from sphflume.pressure import DIRICHLET, UNKNOWN, PPEError, PressureSolver, assemble

from conftest import Cloud


def _solve(n):
    dx = 1.0 / n
    c = Cloud(n=n + 6, dx=dx)
    x, y = c.pos[:, 0] - 3 * dx, c.pos[:, 1] - 3 * dx  # unit square inside a 3-row band
    exact = np.sin(np.pi * x) * np.sin(np.pi * y)
    inside = (x > 0) & (x < 1) & (y > 0) & (y < 1)
    role = np.where(inside, UNKNOWN, DIRICHLET).astype(np.int8)
    src = -2 * np.pi ** 2 * exact / c.rho0  # lap(P)/rho = src
    A, b = assemble(c.nb, c.m, np.full(len(x), c.rho0), c.h, role, exact, src)
    p = PressureSolver("amg-cg", tol=1e-10).solve(A, b)
    return np.sqrt(np.mean((p - exact)[inside] ** 2)) / np.sqrt(np.mean(exact[inside] ** 2))


def test_ppe_manufactured_solution_converges():
    e1, e2 = _solve(20), _solve(40)
    order = np.log2(e1 / e2)
    print(f"PPE manufactured solution: L2 {e1:.3e} (dx=1/20), {e2:.3e} (dx=1/40), order {order:.2f}")
    # eq. (18) at fixed h/dx = 1.2 carries a resolution-independent quadrature bias of
    # about 2% (see test_ppe_laplacian_of_a_quadratic_on_a_lattice), so the error levels
    # off: measured 2.8% and 2.2%, observed order 0.33. Guard those numbers.
    assert e1 < 0.035 and e2 < 0.027
    assert order > 0.2


@pytest.mark.parametrize("amg", ["smoothed-aggregation", "ruge-stuben"])
def test_direct_and_amg_agree(amg):
    c = Cloud(n=20)
    n = len(c.pos)
    role = np.where(c.inner, UNKNOWN, DIRICHLET).astype(np.int8)
    rhs = np.random.default_rng(0).normal(size=n)
    A, b = assemble(c.nb, c.m, np.full(n, c.rho0), c.h, role, np.zeros(n), rhs)
    assert abs(A - A.T).max() < 1e-12 * abs(A).max()  # symmetric by construction
    p1 = PressureSolver("amg-cg", tol=1e-10, amg=amg).solve(A, b)
    p2 = PressureSolver("direct").solve(A, b)
    assert np.abs(p1 - p2).max() < 1e-7 * np.abs(p2).max()


def test_non_convergence_raises_a_named_error():
    c = Cloud(n=30)
    n = len(c.pos)
    role = np.where(c.inner, UNKNOWN, DIRICHLET).astype(np.int8)
    A, b = assemble(c.nb, c.m, np.full(n, c.rho0), c.h, role, np.zeros(n), np.ones(n))
    with pytest.raises(PPEError, match="step 17"):
        PressureSolver("amg-cg", tol=1e-12, maxiter=1).solve(A, b, step=17)
