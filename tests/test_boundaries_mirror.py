"""boundaries.mirror and boundaries.wall_function: the mirror-particle bed (Cummins &
Rudman 1999; the paper's Appendix I) and its log-law wall function."""

from types import SimpleNamespace

import numpy as np
import pytest

from sphflume import operators as op
from sphflume.boundaries.mirror import MirrorBed, reflect_across_polyline
from sphflume.neighbour_search import find_neighbours
from sphflume.particles import FLUID, MIRROR, Particles
from sphflume.pressure.assembly import MIRRORED, UNKNOWN, assemble

DX = 0.01
H = 1.2 * DX


class _Case:  # the fields MirrorBed reads
    def __init__(self, treatment, wall_function="none"):
        self.h = H
        self.bed = type("Bed", (), {"treatment": treatment, "wall_function": wall_function,
                                    "roughness": 0.0})()
        self.fluid = type("Fluid", (), {"nu": 1e-6})()


def _fluid_over_line(theta, n=24, rows=12):
    """A lattice of `rows` rows above the line through the origin at angle theta,
    rotated with it (the bed line is the face of the lattice: first row dx/2 above)."""
    i, j = np.meshgrid(np.arange(n) - n / 2, np.arange(rows), indexing="ij")
    s, t = (i.ravel() + 0.5) * DX, (j.ravel() + 0.5) * DX
    c, si = np.cos(theta), np.sin(theta)
    pos = np.column_stack([s * c - t * si, s * si + t * c])
    poly = np.array([[-10 * c, -10 * si], [10 * c, 10 * si]])
    return pos, poly, t


def _particles(pos, vel):
    n = pos.shape[0]
    return Particles(pos=pos.copy(), vel=vel.copy(), p=np.zeros(n), rho=np.full(n, 1000.0),
                     kind=np.full(n, FLUID, np.int8), pid=np.arange(n),
                     partner=np.full(n, -1, np.int64), next_id=n,
                     park=(0.0, -100.0, 3 * H, 4))


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_mirrors_reproduce_the_reflection_across_a_sloping_line(theta):
    pos, poly, t = _fluid_over_line(theta)
    keep, mpos, nrm = reflect_across_polyline(pos, np.arange(pos.shape[0]), poly, 2 * H)
    n = np.array([-np.sin(theta), np.cos(theta)])
    np.testing.assert_allclose(nrm[keep], np.broadcast_to(n, nrm[keep].shape), atol=1e-14)
    # analytic reflection r - 2 (r . n) n, and only within 2h of the line
    ref = pos - 2 * (pos @ n)[:, None] * n
    np.testing.assert_allclose(mpos[keep], ref[keep], atol=1e-12)
    np.testing.assert_array_equal(keep, t < 2 * H)
    # mirrors lie below the line at the same distance
    np.testing.assert_allclose(mpos[keep] @ n, -(pos[keep] @ n), atol=1e-12)


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_mirrors_give_a_full_kernel_at_the_bed(theta):
    """Summation density (eq. 14) of the rows next to the bed, with the ghosts: within
    1% of rho0 (measured: 0.02%, as inside the lattice); without them the first row
    has 78% of a full kernel."""
    pos, poly, t = _fluid_over_line(theta)
    P = _particles(pos, np.zeros_like(pos))
    bed = MirrorBed(_Case("mirror"), SimpleNamespace(poly=poly))
    bed.update_ghosts(P)
    m = 1000.0 * DX ** 2
    nb = find_neighbours(P.pos, H)
    rho = op.summation_density(nb.indptr, nb.wij, m, H)
    s = pos @ np.array([np.cos(theta), np.sin(theta)])
    near = (P.kind == FLUID)[: pos.shape[0]] & (t < 2 * H) & (np.abs(s) < 0.06)
    assert np.abs(rho[: pos.shape[0]][near] / 1000.0 - 1).max() < 0.01
    nb0 = find_neighbours(pos, H)
    rho0 = op.summation_density(nb0.indptr, nb0.wij, m, H)
    assert (rho0[near & (t < DX)] / 1000.0).max() < 0.8


def test_mirror_velocity_is_free_slip():
    """A ghost's velocity is its source's reflected: normal part reversed, tangential
    kept (free slip)."""
    pos, poly, _ = _fluid_over_line(0.3)
    vel = np.tile([0.4, 0.1], (pos.shape[0], 1))
    n = np.array([-np.sin(0.3), np.cos(0.3)])
    tang = np.array([np.cos(0.3), np.sin(0.3)])
    P = _particles(pos, vel)
    bed = MirrorBed(_Case("mirror"), SimpleNamespace(poly=poly))
    bed.update_ghosts(P)
    vm, vs = P.vel[bed.idx], vel[bed.src]
    np.testing.assert_allclose(vm @ n, -(vs @ n), atol=1e-14)
    np.testing.assert_allclose(vm @ tang, vs @ tang, atol=1e-14)
    assert np.all(P.kind[bed.idx] == MIRROR) and np.all(P.pid[bed.idx] == -1)


def _ppe(pos, role, exact, src, partner=None):
    nb = find_neighbours(pos, H)
    n = pos.shape[0]
    A, b = assemble(nb, 1000.0 * DX ** 2, np.full(n, 1000.0), H, role, exact,
                    np.full(n, src), partner, np.zeros(n))
    import scipy.sparse.linalg as spla
    return A, spla.spsolve(A.tocsc(), b)


@pytest.mark.parametrize("theta", [0.0, 0.2])
def test_ppe_with_mirrors_is_the_symmetric_extension(theta):
    """The folded ghost couplings keep the PPE matrix symmetric on a sloping bed, and
    the pressure solved with the ghosts equals, to round-off, the solution on the
    lattice doubled across the bed with mirror-symmetric data (what dP/dn = 0 means
    for the discrete operator). Without the ghosts (the bed's kernel cut off) the
    same problem is off by 0.95% of the range of P (measured; 4e-15 with them)."""
    rows, n = 14, 30
    pos, poly, t = _fluid_over_line(theta, n=n, rows=rows)
    nf = pos.shape[0]
    tang = np.array([np.cos(theta), np.sin(theta)])
    nrm = np.array([-np.sin(theta), np.cos(theta)])

    def data(p, tt, ss):
        edge = (np.abs(tt) > rows * DX - 2 * H) | (np.abs(ss) > n * DX / 2 - 2 * H)
        return edge, 1e5 * tt ** 2 + 300 * ss  # dP/dn = 0 on the bed line

    src = 3.0  # lap P / rho of the PPE row, uniform
    # with the ghosts
    P = _particles(pos, np.zeros_like(pos))
    bed = MirrorBed(_Case("mirror"), SimpleNamespace(poly=poly))
    bed.update_ghosts(P)
    tt, ss = P.pos @ nrm, P.pos @ tang
    edge, exact = data(P.pos, tt, ss)
    role = np.where(edge, 1, UNKNOWN).astype(np.int8)
    role[bed.idx] = MIRRORED
    A, x = _ppe(P.pos, role, exact, src, P.partner)
    un = role == UNKNOWN
    Au = A[un][:, un]
    assert abs(Au - Au.T).max() < 1e-12 * abs(Au).max()
    # the doubled lattice, every particle its own unknown
    full = np.vstack([pos, pos - 2 * (pos @ nrm)[:, None] * nrm])
    edge2, exact2 = data(full, full @ nrm, full @ tang)
    _, x2 = _ppe(full, np.where(edge2, 1, UNKNOWN).astype(np.int8), exact2, src)
    inner = ~edge[:nf]
    scale = np.ptp(x2[:nf])
    assert np.abs(x[:nf][inner] - x2[:nf][inner]).max() < 1e-9 * scale
    # the ghosts matter: the cut kernel gives another pressure
    role[bed.idx] = 2
    _, x3 = _ppe(P.pos, role, exact, src, P.partner)
    assert np.abs(x3[:nf][inner] - x2[:nf][inner]).max() > 1e-3 * scale


def test_log_law_friction_velocity_solves_both_branches():
    from sphflume.boundaries.wall_function import log_law_u_star
    from sphflume.constants import KAPPA, LOG_B
    nu = 1e-6
    us = np.array([0.005, 0.02, 0.05, 0.01, 0.002])
    y = np.array([0.0025, 0.0025, 0.01, 1e-4, 1e-3])
    yp = y * us / nu  # 12.5, 50, 500, 1.0, 2.0
    u = np.where(yp > 11.06, us * (np.log(yp) / KAPPA + LOG_B), us * yp)
    assert np.allclose(log_law_u_star(u, y, nu), us, rtol=1e-10)


@pytest.mark.parametrize("ks", [1e-5, 1e-3, 0.025])
def test_rough_friction_velocity_inverts_the_rough_law(ks):
    """u* from the speed at y on a bed of roughness k_s, from hydraulically smooth
    (k_s+ < 1) to fully rough (k_s+ ~ 1000): the law of the wall it was made from; among
    the roughness elements (y < k_s/10) the u* of y = k_s/10."""
    from sphflume.boundaries.wall_function import log_law_u_star
    from sphflume.hydraulics import log_law_profile
    nu = 1e-6
    us = np.array([0.005, 0.02, 0.05, 0.01, 0.04])
    y = np.maximum(np.array([0.0025, 0.005, 0.01, 1e-4, 0.02]), 0.1 * ks)
    u = np.array([log_law_profile(yi, ui, nu, ks) for yi, ui in zip(y, us)])
    assert np.allclose(log_law_u_star(u, y, nu, ks), us, rtol=1e-10)
    low = y == 0.1 * ks
    assert np.allclose(log_law_u_star(u, 0.05 * y, nu, ks)[low], us[low], rtol=1e-10)


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_wall_function_stress_acts_on_the_bed_length_against_the_flow(theta):
    """tau_w = rho u*^2 over the bed: the weights 2 n . grad(gamma) from the ghosts sum
    (times V) to the bed length; the force is tangential, against the flow."""
    from sphflume.boundaries.wall_function import log_law_u_star
    pos, poly, t = _fluid_over_line(theta, n=60, rows=8)
    tang = np.array([np.cos(theta), np.sin(theta)])
    n = pos.shape[0]
    U = 0.4
    P = _particles(pos, np.tile(U * tang, (n, 1)))
    bed = MirrorBed(_Case("mirror", "log-law"), SimpleNamespace(poly=poly))
    bed.update_ghosts(P)
    nb = find_neighbours(P.pos, H)
    vol = np.full(P.n, DX * DX)
    acc = bed.shear_acceleration(P, nb, vol, 1e-6)
    s = P.pos[:n] @ tang
    mid = np.abs(s) < 20 * DX  # away from the lattice's ends
    us = log_law_u_star(np.full(n, U), t, 1e-6)
    weight = -(acc[:n] @ tang) / us ** 2
    length = (vol[:n] * weight)[mid].sum()
    print(f"sum 2 V n.grad(gamma) = {length:.4f} m over {40 * DX:.2f} m of bed")
    assert length == pytest.approx(40 * DX, rel=0.02)
    normal = np.array([-np.sin(theta), np.cos(theta)])
    assert np.abs(acc[:n] @ normal).max() < 1e-12 * np.abs(acc).max()
    assert (acc[:n] @ tang <= 0).all() and (acc[:n][t > 2 * H] == 0).all()


@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_a_particle_carried_through_the_mirror_bed_comes_back_as_its_image(theta):
    """keep_out: the mirror bed is impermeable. A particle 0.3 dx below the (sloping)
    bed line, moving into it, is put at its image 0.3 dx above with the normal velocity
    reversed; the rest are untouched."""
    pos, poly, t = _fluid_over_line(theta)
    c, s = np.cos(theta), np.sin(theta)
    n, tang = np.array([-s, c]), np.array([c, s])
    vel = np.tile(0.4 * tang - 0.1 * n, (pos.shape[0], 1))
    i = np.flatnonzero(np.isclose(t, 0.5 * DX))[12]  # a first-row particle mid-lattice
    pos[i] -= 0.8 * DX * n  # from 0.5 dx above the line to 0.3 dx below
    P = _particles(pos, vel)
    bed = MirrorBed(_Case("mirror"), SimpleNamespace(poly=poly))
    bed.keep_out(P)
    assert bed.reflections == 1
    np.testing.assert_allclose(P.pos[i] @ n, 0.3 * DX, atol=1e-14)
    np.testing.assert_allclose(P.pos[i] @ tang, pos[i] @ tang, atol=1e-14)
    np.testing.assert_allclose(P.vel[i] @ n, 0.1, atol=1e-14)
    np.testing.assert_allclose(P.vel[i] @ tang, 0.4, atol=1e-14)
    others = np.arange(pos.shape[0]) != i
    assert np.array_equal(P.pos[others], pos[others]) and np.array_equal(P.vel[others], vel[others])
    bed.keep_out(P)
    assert bed.reflections == 1  # nothing more put back
