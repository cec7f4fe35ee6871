"""advection: the particle update's shifting near the free surface."""

import numpy as np
import pytest

from sphflume import operators as op
from sphflume.free_surface import surface_normal
from sphflume.kernel import w


@pytest.mark.slow
def test_shifting_does_not_lift_the_rows_below_a_flat_surface(make_cloud):
    """Within a kernel of the free surface the shift runs along the surface only
    (Lind et al. 2012): neither the surface row nor the row below moves across it.
    Without that rule (only the surface particles' own normal removed) the truncated
    kernel shifts the second row across the surface layer (measured: 0.01 dx a step,
    towards the interior)."""
    dx, h = 0.01, 0.012
    cl = make_cloud(24, dx)
    pos, nb, normal = cl.pos, cl.nb, cl.normal
    n = len(pos)
    kind = np.zeros(n, np.int8)
    surf = cl.divr < 1.5
    vel = np.zeros((n, 2))
    vel[:, 0] = 0.2
    y, x = pos[:, 1], pos[:, 0]
    mid = (x > 0.06) & (x < 0.18)
    second = mid & (np.abs(y - (y.max() - dx)) < 1e-9)
    top = mid & (np.abs(y - y.max()) < 1e-9)

    def shift(surf_normal):
        return op.xsph_and_shift(*cl.args, nb.wij, nb.fij, cl.m, cl.rho, cl.vol, cl.L, vel, kind,
                                 surf_normal, 0.0, 2.0, h, dx, 2e-3, w(dx, h))[1]
    ds = shift(surface_normal(nb, surf, normal, h))
    assert np.abs(ds[top, 1]).max() < 1e-12
    assert np.abs(ds[second, 1]).max() < 1e-12
    own = shift(np.where(surf[:, None], normal, 0.0))
    assert np.abs(own[top, 1]).max() < 1e-12
    assert np.abs(own[second, 1]).min() > 0.005 * dx
