"""The numba AMG-CG: its smoother against pyamg's Gauss-Seidel, its blocks' effect on
convergence, and the same bits on any thread count."""

import numba
import numpy as np
import pyamg
import pytest
import scipy.sparse as sp
from pyamg.amg_core.relaxation import gauss_seidel

from sphflume.pressure import amg_cg
from sphflume.pressure.solver import AMGConjugateGradient


def _poisson(nx, ny):
    A = pyamg.gallery.poisson((nx, ny)).tocsr()
    return A, np.random.default_rng(3).normal(size=A.shape[0])


@pytest.mark.parametrize("forward", [True, False])
def test_one_block_sweep_is_gauss_seidel(forward):
    A, b = _poisson(30, 20)
    n = A.shape[0]
    ip, ix, dat = amg_cg._csr(A)
    x = np.linspace(0, 1, n)
    ref = x.copy()
    gauss_seidel(A.indptr, A.indices, A.data, ref, b, *((0, n, 1) if forward else (n - 1, -1, -1)))
    amg_cg.hybrid_sweep(ip, ix, dat, x, np.empty(n), b, 1, forward)
    assert np.abs(x - ref).max() < 1e-13 * np.abs(ref).max()


@pytest.mark.slow
def test_blocks_keep_the_iterations_and_the_solution():
    """40,000 unknowns in 16 blocks: CG reaches 1e-8 in at most 2 iterations more than
    with one block (plain symmetric Gauss-Seidel), and solves the system."""
    A, b = _poisson(200, 200)
    assert amg_cg.n_blocks(A.shape[0]) == 16
    its = {}
    for blocks in (1, 16):
        s = AMGConjugateGradient(tol=1e-8)
        s._build(A)
        s._hierarchy.blocks[0] = blocks
        x = np.zeros_like(b)
        its[blocks], _ = s._hierarchy.solve(b, x, 1e-8, 200)
        assert np.linalg.norm(b - A @ x) <= 1.001e-8 * np.linalg.norm(b)
    assert its[16] <= its[1] + 2


def test_a_start_worse_than_zero_is_replaced_and_the_residual_is_the_true_one():
    """pcg starts from zero when |b - A x0| >= |b| (the same iterations as from zero),
    keeps a good start (fewer iterations), and returns |b - A x| / |b| of its answer."""
    A, b = _poisson(60, 40)
    s = AMGConjugateGradient(tol=1e-8)
    s._build(A)
    H = s._hierarchy
    x_ref = np.zeros_like(b)
    its_zero, _ = H.solve(b, x_ref, 1e-8, 200)
    bad = 10.0 * np.random.default_rng(5).normal(size=b.size)
    assert np.linalg.norm(b - A @ bad) > np.linalg.norm(b)
    x = bad.copy()
    its_bad, res = H.solve(b, x, 1e-8, 200)
    assert its_bad == its_zero and np.array_equal(x, x_ref)
    assert res == pytest.approx(np.linalg.norm(b - A @ x) / np.linalg.norm(b), rel=1e-6)
    near = x_ref + 1e-6 * np.random.default_rng(6).normal(size=b.size)
    its_near, _ = H.solve(b, near, 1e-8, 200)
    assert its_near < its_zero


def test_a_hierarchy_larger_than_a_cache_cycles_in_float32(monkeypatch):
    """Above COMPACT_NNZ the V-cycle reads float32 copies of every level's values, P and R
    (the finest one's kept current by set_finest) and CG still reaches its tolerance on
    the float64 matrix, in about as many iterations."""
    A, b = _poisson(80, 60)
    its = {}
    for compact in (False, True):
        monkeypatch.setattr(amg_cg, "COMPACT_NNZ", 0 if compact else 10 ** 9)
        s = AMGConjugateGradient(tol=1e-8)
        s._build(A)
        H = s._hierarchy
        H.set_finest(sp.csr_matrix(A * 1.5))
        want = np.float32 if compact else np.float64
        assert {d.dtype for d in H.V_dat + H.P_dat + H.R_dat} == {np.dtype(want)}
        assert H.A_dat[0].dtype == np.float64
        assert np.allclose(H.V_dat[0], 1.5 * A.data, rtol=1e-7)
        x = np.zeros_like(b)
        its[compact], res = H.solve(b, x, 1e-8, 200)
        assert res <= 1e-8 and np.linalg.norm(b - 1.5 * (A @ x)) <= 1.01e-8 * np.linalg.norm(b)
    assert its[True] <= its[False] + 1


def test_same_bits_on_one_and_two_threads():
    A, b = _poisson(150, 100)
    out = []
    for threads in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
        numba.set_num_threads(threads)
        s = AMGConjugateGradient(tol=1e-10)
        out.append(s.solve(A, b))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    assert np.array_equal(out[0], out[1])


def _flume(nx, ny, parked):
    """A Laplacian over nx x ny unknowns whose first `parked` columns are identity rows
    (parked slots: no coupling), as the PPE holds the slots the inflow will fill."""
    import scipy.sparse as sp
    A = pyamg.gallery.poisson((ny, nx)).tocsr()
    park = (np.arange(nx * ny) % nx) < parked
    D = sp.diags((~park).astype(float))
    A = sp.csr_matrix(D @ A @ D + sp.diags(park.astype(float)))
    A.eliminate_zeros()
    return A


def test_rows_the_inflow_fills_join_the_coarse_space_and_a_resume_joins_them_alike():
    """A hierarchy set up with 6 parked columns, solving after 3 of them were filled:
    kept as it was, CG takes 14 iterations to 1e-6 (a fresh set-up: 7); with the new
    rows joined to their neighbours' prolongator rows, 11. A solver resumed from its
    state joins the same rows the same way: the same bits."""
    A0, A1 = _flume(200, 40, 6), _flume(200, 40, 3)
    b = np.random.default_rng(1).normal(size=A1.shape[0])
    b[np.arange(b.size) % 200 < 3] = 0.0

    def iterations(build, join):
        s = AMGConjugateGradient(tol=1e-6)
        s._build(build)
        s._hierarchy.set_finest(A1)
        if join:
            s._join(A1)
        return s._hierarchy.solve(b, np.zeros_like(b), 1e-6, 500)[0], s

    fresh, _ = iterations(A1, False)
    kept, _ = iterations(A0, False)
    joined, s = iterations(A0, True)
    assert (fresh, kept, joined) == (7, 14, 11)
    assert s._joined[0].size == 3 * 40  # every filled row, some through a filled one
    resumed = AMGConjugateGradient(tol=1e-6)
    resumed.set_state(s.state())
    for name in ("P_ip", "P_ix", "P_dat", "R_ip", "R_ix", "R_dat"):
        for a, c in zip(getattr(s._hierarchy, name), getattr(resumed._hierarchy, name)):
            np.testing.assert_array_equal(a, c)
