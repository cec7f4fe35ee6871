"""Checkpoints: the full state of a run, so that `sphflume resume DIR` continues it
and finishes exactly as the uninterrupted run would (same machine, same threads).

Every stateful component of the Simulation (Simulation.components: particles, PPE
solver, bed, inflow, outflow, turbulence model) gives its own state() and takes it back
by set_state(): arrays are stored as `component.key` entries, everything else, with the
Simulation's scalars and the runner's state, as one JSON string.

A checkpoint carries the SHA-256 of its own contents (`digest`), checked on load, and
the key of the case it belongs to. They are kept in pairs: `checkpoint.npz` is written
to a temporary and, once complete, the one it replaces becomes `checkpoint.prev.npz`;
a damaged newest checkpoint is named and the previous one used (load_latest).
"""

import hashlib
import io
import json
import zipfile
import zlib
from pathlib import Path

import numpy as np

from . import output

FORMAT = 3
NAME, PREVIOUS = "checkpoint.npz", "checkpoint.prev.npz"


class CheckpointError(ValueError):
    """A checkpoint that cannot be used: damaged, of another format or of another case;
    the message is one line naming the file."""


def _split(state):
    """(arrays, JSON-able rest) of one component's state dict."""
    arrays = {k: v for k, v in state.items() if isinstance(v, np.ndarray)}
    return arrays, {k: v for k, v in state.items() if k not in arrays}


def _digest(meta_text, arrays):
    """SHA-256 over the JSON text and every array's name, dtype, shape and bytes."""
    h = hashlib.sha256(meta_text.encode())
    for k in sorted(arrays):
        a = np.ascontiguousarray(arrays[k])
        h.update(f"{k}|{a.dtype.str}|{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def case_key(case, sim):
    """What a checkpoint must share with the case that resumes it: the flume, the bed,
    the depth, the resolution, and the particles that build them."""
    fl = case.flume
    return dict(name=case.case.name, type=fl.type, length=fl.length, bed=fl.bed,
                bed_treatment=case.bed.treatment, depth=case.flow.depth, dx=case.numerics.dx,
                n_boundary=int(sim.parts.n_boundary))


def save(path, sim, runner_state, key=None):
    """Write the checkpoint (with its digest and case key) to a temporary; once complete,
    the checkpoint it replaces is kept as checkpoint.prev.npz beside it."""
    meta = dict(format=FORMAT, sim=sim.state(), runner=runner_state, components={}, case=key)
    arrays = {}
    for name, comp in sim.components().items():
        arr, rest = _split(comp.state())
        arrays.update({f"{name}.{k}": v for k, v in arr.items()})
        meta["components"][name] = rest
    text = json.dumps(meta)

    def w(p):
        buf = io.BytesIO()
        np.savez(buf, meta=np.array(text), digest=np.array(_digest(text, arrays)), **arrays)
        with open(p, "wb") as fh:
            fh.write(buf.getvalue())
    path = Path(path)
    output.atomic_write(path, w, ".npz", keep_previous=path.with_name(PREVIOUS))


def _read(path):
    """(meta, arrays) of a checkpoint file, verified; CheckpointError otherwise."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            files = set(z.files)
            if "meta" not in files:
                raise CheckpointError(f"{path}: not a sphflume checkpoint (no meta entry)")
            text = str(z["meta"])
            arrays = {k: z[k].copy() for k in files - {"meta", "digest"}}
            digest = str(z["digest"]) if "digest" in files else None
    except CheckpointError:
        raise
    except FileNotFoundError:
        raise CheckpointError(f"{path}: no such file") from None
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as e:
        raise CheckpointError(f"{path}: damaged, cannot be read ({type(e).__name__}: {e})") from None
    try:
        meta = json.loads(text)
    except ValueError:
        raise CheckpointError(f"{path}: damaged (its meta entry is not JSON)") from None
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: checkpoint format {meta.get('format')} is not {FORMAT} "
                              "(written by another version of sphflume)")
    if digest != _digest(text, arrays):
        raise CheckpointError(f"{path}: damaged (its contents do not match its digest)")
    return meta, arrays


def time_of(path):
    """Simulated time (s) of the state a checkpoint holds (verified)."""
    return float(_read(path)[0]["sim"]["t"])


def load(path, sim, key=None):
    """Restore a Simulation built from the same case; returns the runner state. With
    key (case_key of the resuming case), a checkpoint of another case is refused."""
    meta, arrays = _read(path)
    if key is not None and meta.get("case") is not None:
        diff = [k for k in key if k != "name" and meta["case"].get(k) != key[k]]
        if diff:
            k = diff[0]
            raise CheckpointError(f"{path}: a checkpoint of another case ({k} = "
                                  f"{meta['case'].get(k)!r} there, {key[k]!r} here)")
    for name, comp in sim.components().items():
        s = dict(meta["components"][name])
        prefix = name + "."
        s.update({k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)})
        comp.set_state(s)
    sim.set_state(meta["sim"])
    return meta["runner"]


def _newest_usable(folder, use):
    """(path, use(path), [problems with the newer one]) for the first of checkpoint.npz,
    checkpoint.prev.npz that use() takes; CheckpointError naming both if neither."""
    folder, problems = Path(folder), []
    for name in (NAME, PREVIOUS):
        try:
            return folder / name, use(folder / name), problems
        except CheckpointError as e:
            problems.append(str(e))
    raise CheckpointError("; ".join(problems))


def load_latest(folder, sim, key):
    """Restore sim from the newest usable checkpoint of a run folder, verified and of
    this case. Returns (path, runner state, [problems with the newer one])."""
    return _newest_usable(folder, lambda path: load(path, sim, key))


def latest(folder):
    """(path, time, [problems]) of the newest verified checkpoint in a run folder."""
    return _newest_usable(folder, time_of)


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
