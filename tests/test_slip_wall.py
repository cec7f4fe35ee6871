"""boundaries.slip_wall: the fixed wall and dummy rows presenting a mirror ghost's
velocity and velocity gradient, with the log-law wall function's stress on them."""

from types import SimpleNamespace

import numpy as np
import pytest

from sphflume import operators as op
from sphflume.boundaries.slip_wall import SlipWallBed
from sphflume.boundaries.wall_function import log_law_u_star
from sphflume.neighbour_search import find_neighbours
from sphflume.particles import DUMMY, FLUID, WALL, Particles

DX = 0.01
H = 1.2 * DX
NU = 1e-6


def _case(wall_function="log-law"):
    bed = SimpleNamespace(treatment="dummy", wall_velocity="slip",
                          wall_function=wall_function, roughness=0.0)
    return SimpleNamespace(h=H, bed=bed, fluid=SimpleNamespace(nu=NU))


def _wall_and_fluid(theta, vel_of, n=60, rows=8):
    """A lattice rotated by theta: one WALL row dx/2 under the bed line through the
    origin, two DUMMY rows under it (each partnered with its column's wall particle), and
    `rows` rows of fluid above, moving at vel_of(s, t) (s along the bed, t above it)."""
    i, j = np.meshgrid(np.arange(n) - n / 2, np.arange(-3, rows), indexing="ij")
    s, t = (i.ravel() + 0.5) * DX, (j.ravel() + 0.5) * DX
    order = np.argsort(j.ravel() >= 0, kind="stable")  # boundary particles first
    s, t, j = s[order], t[order], j.ravel()[order]
    c, si = np.cos(theta), np.sin(theta)
    tang, nrm = np.array([c, si]), np.array([-si, c])
    pos = s[:, None] * tang + t[:, None] * nrm
    kind = np.where(j == -1, WALL, np.where(j < -1, DUMMY, FLUID)).astype(np.int8)
    nb_ = int((j < 0).sum())
    walls = np.flatnonzero(kind == WALL)
    column = {round(si_, 9): w for si_, w in zip(s[walls], walls)}
    partner = np.array([column[round(x, 9)] if k == DUMMY else -1 for x, k in zip(s, kind)])
    vel = np.zeros_like(pos)
    fl = kind == FLUID
    vs, vt = vel_of(s[fl], t[fl])
    vel[fl] = vs[:, None] * tang + vt[:, None] * nrm
    P = Particles(pos=pos, vel=vel, p=np.zeros(pos.shape[0]),
                  rho=np.full(pos.shape[0], 1000.0), kind=kind, pid=np.arange(pos.shape[0]),
                  partner=partner.astype(np.int64), n_boundary=nb_, next_id=pos.shape[0],
                  park=(0.0, -100.0, 3 * H, 4))
    poly = np.array([[-10 * c, -10 * si], [10 * c, 10 * si]])
    bed = SlipWallBed(_case(), SimpleNamespace(boundary=poly))
    return P, bed, s, t, tang, nrm


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_the_wall_rows_present_the_fluid_velocity_reflected(theta):
    """A uniform flow (U along the bed, V into it): every wall and dummy particle presents
    (U, -V) in the bed's frame, a mirror ghost's velocity; so a uniform flow along the bed
    feels no viscous drag along it from them (eq. 19), where the paper's stagnant wall
    drags it."""
    U, V = 0.4, -0.05
    P, bed, s, t, tang, nrm = _wall_and_fluid(theta, lambda s, t: (U + 0 * s, V + 0 * s))
    nb = find_neighbours(P.pos, H)
    vb = P.vel.copy()
    bed.present_velocity(vb, P, nb)
    solid = P.kind != FLUID
    np.testing.assert_allclose(vb[solid] @ tang, U, rtol=1e-12)
    np.testing.assert_allclose(vb[solid] @ nrm, -V, rtol=1e-12)
    args = (nb.indptr, nb.j, nb.rx, nb.ry, nb.r, nb.fij, DX * DX * 1000.0, P.rho)
    mid = (P.kind == FLUID) & (np.abs(s) < 20 * DX) & (t < 2 * H)
    slip = op.predictor_acceleration(*args, vb, P.kind, 1e-3, H, 0.0, 0.0)
    stagnant = vb.copy()
    stagnant[solid] = 0.0
    drag = op.predictor_acceleration(*args, stagnant, P.kind, 1e-3, H, 0.0, 0.0)
    assert np.abs(slip[mid] @ tang).max() < 1e-9 * np.abs(drag[mid] @ tang).max()
    assert (drag[mid] @ tang < -0.1).all()


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_the_wall_rows_present_the_reflected_strain(theta):
    """A shear flow u_s = a t: the wall rows' gradient is R G R, whose shear is the
    fluid's reversed (a mirror ghost's), and the dummies take their wall's."""
    a = 5.0
    P, bed, s, t, tang, nrm = _wall_and_fluid(theta, lambda s, t: (a * t, 0 * s))
    nb = find_neighbours(P.pos, H)
    G = np.zeros((P.n, 4))
    Rt = np.column_stack([tang, nrm])  # bed frame -> flume frame
    fluid_G = (Rt @ np.array([[0.0, a], [0.0, 0.0]]) @ Rt.T).ravel()
    G[P.kind == FLUID] = fluid_G
    bed.reflect_gradient(G, P, nb)
    solid = P.kind != FLUID
    local = np.einsum("ji,njk,kl->nil", Rt, G[solid].reshape(-1, 2, 2), Rt)
    np.testing.assert_allclose(local[:, 0, 1], -a, rtol=1e-12)
    np.testing.assert_allclose(local[:, [0, 1, 1], [0, 0, 1]], 0.0, atol=1e-12)


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_wall_function_on_the_slip_wall_acts_on_the_bed_length(theta):
    """tau_w = rho u*^2 over the bed, as on the mirror bed: the weights 2 n . grad(gamma)
    from the wall and dummy rows' volumes sum (times V) to the bed length; the force is
    tangential and against the flow, and none beyond 2h from the bed."""
    U = 0.4
    P, bed, s, t, tang, nrm = _wall_and_fluid(theta, lambda s, t: (U + 0 * s, 0 * s))
    nb = find_neighbours(P.pos, H)
    vol = np.full(P.n, DX * DX)
    acc = bed.shear_acceleration(P, nb, vol, NU)
    fl = P.kind == FLUID
    mid = fl & (np.abs(s) < 20 * DX)
    us = log_law_u_star(np.full(mid.sum(), U), t[mid], NU)
    length = (vol[mid] * -(acc[mid] @ tang) / us ** 2).sum()
    print(f"sum 2 V n.grad(gamma) = {length:.4f} m over {40 * DX:.2f} m of bed")
    assert length == pytest.approx(40 * DX, rel=0.02)
    assert np.abs(acc @ nrm).max() < 1e-12 * np.abs(acc).max()
    assert (acc[fl] @ tang <= 0).all() and (acc[fl & (t > 2 * H)] == 0).all()
    assert (acc[~fl] == 0).all()
