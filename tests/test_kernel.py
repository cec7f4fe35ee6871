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
