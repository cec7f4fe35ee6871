"""Checkpoints: the full state of a run, so that `sphflume resume DIR` continues it
and finishes exactly as the uninterrupted run would (same machine, same threads).

One file, `checkpoint.npz`, written atomically (a kill leaves the previous complete
one): every particle array of the Simulation, the scalars of the Simulation, the
piston, the outflow and the PPE solver, and the runner's own state (time-averaging
accumulators, history, .pvd index, output counters) as one JSON string. The AMG
hierarchy is stored as the matrix of its last full set-up: the set-up is a function of
that matrix alone, so the resumed run rebuilds the same prolongators and goes on
refreshing them exactly as the uninterrupted run does.
"""

import hashlib
import io
import json

import numpy as np
import scipy.sparse as sp

from . import output
from .particles import Particles

ARRAYS = Particles.ARRAYS
FORMAT = 1


def _scalars(sim):
    P, ppe = sim.parts, sim.ppe
    s = dict(t=sim.t, step_no=sim.step_no, dt=sim.dt, acc_max=sim.acc_max,
             n_fluid0=sim.n_fluid0, lost=sim.lost,
             parts=dict(n_boundary=P.n_boundary, next_id=P.next_id, park=list(P.park),
                        spot=P._spot),
             ppe=dict(last_iterations=ppe.last_iterations, last_residual=ppe.last_residual,
                      total_iterations=ppe.total_iterations, solves=ppe.solves,
                      rebuilds=ppe.rebuilds, iters_at_build=ppe._iters_at_build,
                      age=ppe._age))
    if sim.mirror is not None:
        s["mirror_reflections"] = sim.mirror.reflections
    if sim.piston is not None:
        s["piston_created"] = sim.piston.created
        s["outflow_deleted"] = sim.outflow.deleted
        s["outflow_eta"] = sim.outflow.eta
    return s


def save(path, sim, runner_state):
    """Write the checkpoint atomically; runner_state must be JSON-serialisable."""
    meta = dict(format=FORMAT, sim=_scalars(sim), runner=runner_state)
    arrays = {k: getattr(sim.parts, k) for k in ARRAYS}
    arrays["surface"] = sim.surface
    arrays["nu_t"] = sim.nu_t
    A = sim.ppe._A_build
    if A is not None:
        arrays.update(ppe_data=A.data, ppe_indices=A.indices, ppe_indptr=A.indptr)
        Ac = sim.ppe._A_coarse
        if Ac is not None and sim.ppe.refresh_every:
            # the coarse operators of a step between refreshes are those of this matrix
            arrays.update(ppe_coarse_data=Ac.data, ppe_coarse_indices=Ac.indices,
                          ppe_coarse_indptr=Ac.indptr)

    def w(p):
        buf = io.BytesIO()
        np.savez(buf, meta=np.array(json.dumps(meta)), **arrays)
        with open(p, "wb") as fh:
            fh.write(buf.getvalue())
    output.atomic_write(path, w, ".npz")


def _meta(z):
    meta = json.loads(str(z["meta"]))
    if meta.get("format") != FORMAT:
        raise ValueError(f"checkpoint format {meta.get('format')} is not {FORMAT}")
    return meta


def time_of(path):
    """Simulated time (s) of the state a checkpoint holds."""
    with np.load(path, allow_pickle=False) as z:
        return float(_meta(z)["sim"]["t"])


def load(path, sim):
    """Restore a Simulation built from the same case; returns the runner state."""
    with np.load(path, allow_pickle=False) as z:
        meta = _meta(z)
        P = sim.parts
        for k in ARRAYS:
            setattr(P, k, z[k].copy())
        sim.surface = z["surface"].copy()
        sim.nu_t = z["nu_t"].copy() if "nu_t" in z else np.zeros(P.n)
        A_build = None
        if "ppe_data" in z:
            n = z["ppe_indptr"].size - 1
            A_build = sp.csr_matrix((z["ppe_data"], z["ppe_indices"], z["ppe_indptr"]),
                                    shape=(n, n))
        A_coarse = None
        if "ppe_coarse_data" in z:
            n = z["ppe_coarse_indptr"].size - 1
            A_coarse = sp.csr_matrix((z["ppe_coarse_data"], z["ppe_coarse_indices"],
                                      z["ppe_coarse_indptr"]), shape=(n, n))
    s = meta["sim"]
    sim.t, sim.step_no, sim.dt, sim.acc_max = s["t"], s["step_no"], s["dt"], s["acc_max"]
    sim.n_fluid0, sim.lost = s["n_fluid0"], s["lost"]
    ps = s["parts"]
    P.n_boundary, P.next_id, P.park, P._spot = (ps["n_boundary"], ps["next_id"],
                                                tuple(ps["park"]), ps["spot"])
    q, ppe = s["ppe"], sim.ppe
    ppe._ml = None
    if A_build is not None:
        ppe._build(A_build)
        if A_coarse is not None and A_coarse.shape == A_build.shape:
            ppe._set_operators(A_coarse)
    ppe.last_iterations, ppe.last_residual = q["last_iterations"], q["last_residual"]
    ppe.total_iterations, ppe.solves, ppe.rebuilds = (q["total_iterations"], q["solves"],
                                                      q["rebuilds"])
    ppe._iters_at_build, ppe._age = q["iters_at_build"], q["age"]
    if sim.mirror is not None:
        sim.mirror.reflections = s.get("mirror_reflections", 0)
    if sim.piston is not None:
        sim.piston.created = s["piston_created"]
        sim.outflow.deleted = s["outflow_deleted"]
        sim.outflow.eta = s.get("outflow_eta")
    return meta["runner"]


def state_digest(parts):
    """SHA-256 of the particle state in a canonical order (ids sorted): positions,
    velocities, pressures, densities and kinds of every particle in the domain
    (mirror ghosts, remade every step, left out)."""
    a = parts.physical()
    order = np.argsort(parts.pid[a], kind="stable")
    h = hashlib.sha256()
    for arr in (parts.pid[a], parts.kind[a].astype(np.int64), parts.pos[a], parts.vel[a],
                parts.p[a], parts.rho[a]):
        h.update(np.ascontiguousarray(arr[order]).tobytes())
    return h.hexdigest()
