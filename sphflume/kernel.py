"""2D cubic spline kernel (Monaghan 1992), normalisation 10/(7 pi h^2), support 2h.

Written as W = s (0.25 (2 - q)_+^3 - (1 - q)_+^3), (x)_+ = max(x, 0): the same spline as
its two pieces (q < 1 and 1 <= q < 2), without their branches. A pair's q falls on either
side of 1 at random, so the branches were mispredicted; without them the pair list's fill
took 0.51 ms instead of 0.92 (laminar-d010, dx = 0.005, 2 threads, docs/performance.md).
"""

import math

from numba import njit

SUPPORT = 2.0  # kernel radius in units of h


@njit(cache=True, inline="always")
def w(r, h):
    """Kernel value W(r, h)."""
    q = r / h
    far = max(2.0 - q, 0.0)
    near = max(1.0 - q, 0.0)
    return 10.0 / (7.0 * math.pi * h * h) * (0.25 * far * far * far - near * near * near)


@njit(cache=True, inline="always")
def dw(r, h):
    """Radial derivative dW/dr (<= 0); grad_a W_ab = (r_a - r_b) / r * dW/dr."""
    q = r / h
    far = max(2.0 - q, 0.0)
    near = max(1.0 - q, 0.0)
    return 10.0 / (7.0 * math.pi * h * h * h) * (3.0 * near * near - 0.75 * far * far)
