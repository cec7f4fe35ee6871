"""2D cubic spline kernel (Monaghan 1992), normalisation 10/(7 pi h^2), support 2h."""

import math

from numba import njit

SUPPORT = 2.0  # kernel radius in units of h


@njit(cache=True, inline="always")
def w(r, h):
    """Kernel value W(r, h)."""
    q = r / h
    s = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return s * 0.25 * t * t * t
    return 0.0


@njit(cache=True, inline="always")
def dw(r, h):
    """Radial derivative dW/dr (<= 0); grad_a W_ab = (r_a - r_b) / r * dW/dr."""
    q = r / h
    s = 10.0 / (7.0 * math.pi * h * h * h)
    if q < 1.0:
        return s * (-3.0 * q + 2.25 * q * q)
    if q < 2.0:
        t = 2.0 - q
        return -s * 0.75 * t * t
    return 0.0
