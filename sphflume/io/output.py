"""Files a person opens: VTU series + .pvd (ParaView), npz snapshots, CSV, JSON. Every file is written to a temporary name in the same folder and renamed,
so an interrupted run never leaves a half-written file."""

import json
import os
import tempfile
from pathlib import Path

import numpy as np

from ..particles import KIND_NAMES


def _file_mode():
    """The mode a new file gets from the user's umask (mkstemp's temporaries are 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


FILE_MODE = _file_mode()


def atomic_write(path, writer, suffix=""):
    """Call writer(tmp_path), then rename tmp_path onto path (with the umask's mode)."""
    path = Path(path)
    # hidden and ending in .tmp: a temporary left by a kill never looks like an output
    # (readers, globs for *.npz / *.vtu); the writers are given their format explicitly
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix="." + path.name, suffix=suffix + ".tmp")
    os.close(fd)
    try:
        writer(tmp)
        os.chmod(tmp, FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text(path, text):
    atomic_write(path, lambda p: Path(p).write_text(text))


def write_json(path, data):
    write_text(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def write_vtu(path, parts, extra=None):
    """Particles as VTK vertex cells with velocity, pressure, density, kind, id (and
    the extra per-particle fields, e.g. eddy_viscosity); mirror ghosts are left out."""
    import meshio
    a = parts.physical()
    n = int(a.sum())
    pts = np.zeros((n, 3))
    pts[:, :2] = parts.pos[a]
    vel = np.zeros((n, 3))
    vel[:, :2] = parts.vel[a]
    data = {"velocity": vel, "pressure": parts.p[a].astype(float),
            "density": parts.rho[a].astype(float), "kind": parts.kind[a].astype(np.int32),
            "id": parts.pid[a].astype(np.int64), "speed": np.hypot(vel[:, 0], vel[:, 1])}
    for k, v in (extra or {}).items():
        data[k] = np.asarray(v)[a]
    mesh = meshio.Mesh(pts, [("vertex", np.arange(n).reshape(-1, 1))], point_data=data)
    atomic_write(path, lambda p: meshio.write(p, mesh, file_format="vtu", binary=True), ".vtu")


def write_pvd(path, entries):
    """ParaView collection of (time, file name) pairs."""
    rows = "\n".join(f'    <DataSet timestep="{t:.6g}" part="0" file="{f}"/>' for t, f in entries)
    write_text(path, '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
               f'  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n')


def write_npz(path, parts, t, step, extra=None):
    def w(p):
        with open(p, "wb") as fh:
            a = parts.physical()
            more = {k: np.asarray(v)[a] for k, v in (extra or {}).items()}
            np.savez_compressed(fh, pos=parts.pos[a], vel=parts.vel[a], p=parts.p[a],
                                rho=parts.rho[a], kind=parts.kind[a], id=parts.pid[a], t=t,
                                step=step, **more,
                                kind_names=np.array([KIND_NAMES[k] for k in sorted(KIND_NAMES)]))
    atomic_write(path, w, ".npz")


def write_profile_csv(path, y, u, u_ref, extra=None):
    cols = {"y": y, "u": u, "u_ref": u_ref, **(extra or {})}
    lines = [",".join(cols)]
    for row in zip(*cols.values()):
        lines.append(",".join(f"{v:.6g}" for v in row))
    write_text(path, "\n".join(lines) + "\n")
