"""Checkpoints: the full state of a run, so that `sphflume resume DIR` continues it
and finishes exactly as the uninterrupted run would (same machine, same threads).

One file, `checkpoint.npz`, written atomically (a kill leaves the previous complete
one). Every stateful component of the Simulation (Simulation.components: particles,
PPE solver, bed, inflow, outflow, turbulence model) gives its own state() and takes it
back by set_state(): arrays are stored as `component.key` entries, everything else,
with the Simulation's scalars and the runner's state, as one JSON string.
"""

import hashlib
import io
import json

import numpy as np

from . import output

FORMAT = 2


def _split(state):
    """(arrays, JSON-able rest) of one component's state dict."""
    arrays = {k: v for k, v in state.items() if isinstance(v, np.ndarray)}
    return arrays, {k: v for k, v in state.items() if k not in arrays}


def save(path, sim, runner_state):
    """Write the checkpoint atomically; runner_state must be JSON-serialisable."""
    meta = dict(format=FORMAT, sim=sim.state(), runner=runner_state, components={})
    arrays = {}
    for name, comp in sim.components().items():
        arr, rest = _split(comp.state())
        arrays.update({f"{name}.{k}": v for k, v in arr.items()})
        meta["components"][name] = rest

    def w(p):
        buf = io.BytesIO()
        np.savez(buf, meta=np.array(json.dumps(meta)), **arrays)
        with open(p, "wb") as fh:
            fh.write(buf.getvalue())
    output.atomic_write(path, w, ".npz")


def _meta(z):
    meta = json.loads(str(z["meta"]))
    if meta.get("format") != FORMAT:
        raise ValueError(f"checkpoint format {meta.get('format')} is not {FORMAT} (written by "
                         "another version of sphflume)")
    return meta


def time_of(path):
    """Simulated time (s) of the state a checkpoint holds."""
    with np.load(path, allow_pickle=False) as z:
        return float(_meta(z)["sim"]["t"])


def load(path, sim):
    """Restore a Simulation built from the same case; returns the runner state."""
    with np.load(path, allow_pickle=False) as z:
        meta = _meta(z)
        arrays = {k: z[k].copy() for k in z.files if k != "meta"}
    for name, comp in sim.components().items():
        s = dict(meta["components"][name])
        prefix = name + "."
        s.update({k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)})
        comp.set_state(s)
    sim.set_state(meta["sim"])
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
