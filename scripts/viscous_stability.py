"""The explicit viscous step's stability on the particle lattice: the eigenvalues mu of
the laminar viscous operator eq. (19) (Morris et al. 1997, as operators.py has it) for
Fourier modes exp(i k x) along a flat bed of rows of fluid over the bed's three rows,
whose velocity is zero or the Adami extrapolation -u~ (bed.wall_velocity). A step dt
amplifies a mode by 1 + mu dt: stable while that stays within [-1, 1].

    python scripts/viscous_stability.py [CASE] [--set K=V ...] [--dt 1.5e-3 7.5e-4]
"""

import argparse

import numpy as np

from sphflume import kernel
from sphflume.case import load, shipped
from sphflume.operators import ETA2

FLUID_ROWS, BED_ROWS = 30, 3


def _pair_sums(case, offs, dy, k):
    """(sum c e^{ik dx}, sum c) of the viscous coefficients c_ab, and (sum W e^{ik dx},
    sum W) of the kernel, over one row of neighbours dy away."""
    h, m, rho, nu = case.h, case.m, case.fluid.rho0, case.fluid.nu
    r = np.hypot(offs, dy)
    inside = (r > 0) & (r < kernel.SUPPORT * h)
    rr, ph = r[inside], np.exp(1j * k * offs[inside])
    f = np.array([kernel.dw(q, h) / q for q in rr])
    c = -4.0 * m * nu * rr ** 2 * f / (2.0 * rho * (rr ** 2 + ETA2 * h * h))
    w = np.array([kernel.w(q, h) for q in np.hypot(offs, dy)[r < kernel.SUPPORT * h]])
    phw = np.exp(1j * k * offs[r < kernel.SUPPORT * h])
    return np.sum(c * ph), np.sum(c), np.sum(w * phw), np.sum(w)


def operator(case, k, extrapolated):
    """The viscous operator on the fluid rows for the mode of wavenumber k."""
    dx = case.numerics.dx
    y = (np.arange(-BED_ROWS, FLUID_ROWS) + 0.5) * dx
    n = int(np.ceil(kernel.SUPPORT * case.h / dx)) + 1
    offs = np.arange(-n, n + 1) * dx
    bed = np.zeros((BED_ROWS, FLUID_ROWS), complex)  # bed velocity from the fluid's
    if extrapolated:
        for i in range(BED_ROWS):
            s = [_pair_sums(case, offs, y[BED_ROWS + j] - y[i], k) for j in range(FLUID_ROWS)]
            total = sum(v[3] for v in s)
            bed[i] = [-v[2] / total for v in s] if total > 0 else 0.0
    L = np.zeros((FLUID_ROWS, FLUID_ROWS), complex)
    for a in range(FLUID_ROWS):
        for b in range(FLUID_ROWS):
            ck, c0 = _pair_sums(case, offs, y[BED_ROWS + b] - y[BED_ROWS + a], k)[:2]
            L[a, b] += ck
            L[a, a] -= c0
        for i in range(BED_ROWS):
            ck, c0 = _pair_sums(case, offs, y[i] - y[BED_ROWS + a], k)[:2]
            L[a] += ck * bed[i]
            L[a, a] -= c0
    return L


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", nargs="?", default="laminar-d020-developed")
    ap.add_argument("--set", action="append", default=["numerics.dx=0.0025"])
    ap.add_argument("--dt", type=float, nargs="+", default=[1.5e-3, 7.5e-4])
    a = ap.parse_args(argv)
    path = shipped.path(a.case) if a.case in shipped.names() else a.case
    case = load(path, a.set)
    h, nu, dx = case.h, case.fluid.nu, case.numerics.dx
    print(f"{case.case.name}: dx = {dx:g} m, h = {h:.4g} m, nu = {nu:g} m^2/s; "
          f"the rule 0.125 h^2/nu = {0.125 * h * h / nu:.3e} s")
    for extrapolated in (True, False):
        mu = np.concatenate([np.linalg.eigvals(operator(case, k, extrapolated))
                             for k in np.linspace(0.0, np.pi / dx, 13)])
        worst = mu.real.min()
        print(f"bed velocity {'extrapolated' if extrapolated else 'zero'}: most negative mu = "
              f"{worst * h * h / nu:.2f} nu/h^2; the step is stable up to dt = "
              f"{-2.0 / worst:.3e} s ({-2.0 / (worst * h * h / nu):.3f} h^2/nu)")
        for dt in a.dt:
            g = 1.0 + dt * mu
            print(f"  dt = {dt:.2e} s (nu dt/h^2 = {nu * dt / h / h:.3f}): the worst mode's "
                  f"factor {g.real.min():.3f}, largest |factor| {np.abs(g).max():.3f}")


if __name__ == "__main__":
    main()
