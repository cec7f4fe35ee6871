import math

import numpy as np

from sphflume.kernel import dw, w


def test_kernel_integrates_to_one():
    h = 0.012
    r = np.linspace(0, 2 * h, 200001)
    vals = np.array([w(x, h) for x in r])
    integral = np.trapezoid(vals * 2 * math.pi * r, r)
    assert abs(integral - 1.0) < 1e-8


def test_kernel_normalisation_constant_and_support():
    h = 0.01
    assert math.isclose(w(0.0, h), 10 / (7 * math.pi * h * h))
    assert w(2 * h, h) == 0.0 and w(2.5 * h, h) == 0.0 and dw(2 * h, h) == 0.0


def test_derivative_matches_finite_difference():
    h = 0.012
    for q in (0.1, 0.5, 0.99, 1.01, 1.5, 1.9):
        r, e = q * h, 1e-7 * h
        fd = (w(r + e, h) - w(r - e, h)) / (2 * e)
        assert abs(dw(r, h) - fd) < 1e-6 * abs(fd) + 1e-3
        assert dw(r, h) < 0


def test_branch_free_form_is_the_two_piece_spline():
    """Monaghan's cubic spline as its two pieces, q < 1 and 1 <= q < 2."""
    h = 0.006
    s = 10.0 / (7.0 * math.pi * h * h)
    for q in np.linspace(0.0, 2.2, 221):
        if q < 1.0:
            ref, dref = s * (1 - 1.5 * q * q + 0.75 * q ** 3), s / h * (-3 * q + 2.25 * q * q)
        elif q < 2.0:
            ref, dref = s * 0.25 * (2 - q) ** 3, -s / h * 0.75 * (2 - q) ** 2
        else:
            ref = dref = 0.0
        assert abs(w(q * h, h) - ref) <= 1e-13 * s
        assert abs(dw(q * h, h) - dref) <= 1e-13 * s / h
