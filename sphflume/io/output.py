"""Files a person opens: VTU series + .pvd (ParaView), npz snapshots, CSV, JSON. Every file is written to a temporary name in the same folder and renamed,
so an interrupted run never leaves a half-written file."""

import json
import os
import shutil
import tempfile
from pathlib import Path

import meshio
import numpy as np

from ..particles import KIND_NAMES


def _file_mode():
    """The mode a new file gets from the user's umask (mkstemp's temporaries are 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


FILE_MODE = _file_mode()


def atomic_write(path, writer, suffix="", keep_previous=None):
    """Call writer(tmp_path), then rename tmp_path onto path (with the umask's mode);
    keep_previous: a path that takes the file being replaced first. The file at path is
    there at every moment: the previous one is hard-linked (or copied) to a temporary
    that is renamed onto keep_previous, and only then is the new one renamed onto path
    (renaming the old file away first left a moment without one, and a kill in it a
    folder with checkpoint.prev.npz alone)."""
    path = Path(path)
    # hidden and ending in .tmp: a temporary left by a kill never looks like an output
    # (readers, globs for *.npz / *.vtu); the writers are given their format explicitly
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix="." + path.name, suffix=suffix + ".tmp")
    os.close(fd)
    try:
        writer(tmp)
        os.chmod(tmp, FILE_MODE)
        if keep_previous is not None and path.exists():
            _keep(path, Path(keep_previous))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _keep(path, previous):
    """previous becomes a copy of path (a hard link where the file system has them),
    renamed into place whole."""
    link = previous.with_name("." + previous.name + ".tmp")
    link.unlink(missing_ok=True)
    try:
        os.link(path, link)
    except OSError:
        shutil.copy2(path, link)
    os.replace(link, previous)


def write_text(path, text):
    atomic_write(path, lambda p: Path(p).write_text(text))


def write_json(path, data):
    write_text(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def write_vtu(path, parts, extra=None):
    """Particles as VTK vertex cells with velocity, pressure, density, kind, id (and
    the extra per-particle fields, e.g. eddy_viscosity); mirror ghosts are left out."""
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


def write_npz_arrays(path, **arrays):
    """Named arrays as one .npz (numpy.load reads it)."""
    def w(p):
        with open(p, "wb") as fh:
            np.savez_compressed(fh, **arrays)
    atomic_write(path, w, ".npz")


# the unit of every column a run's CSV files hold, written into the header as name_unit
UNITS = {"y": "m", "u": "m_per_s", "u_ref": "m_per_s", "u_noise": "m_per_s", "u_log_law": "m_per_s",
         "u_power_fit": "m_per_s", "p": "Pa", "p_ref": "Pa", "t": "s", "t0": "s", "t1": "s",
         "dt": "s", "u_bed": "m_per_s", "u_top": "m_per_s", "u_first": "m_per_s",
         "u_first_ref": "m_per_s", "u_top_ref": "m_per_s", "nu_t": "m2_per_s",
         "reynolds": "m2_per_s2", "sps": "m2_per_s2", "viscous": "m2_per_s2",
         "total": "m2_per_s2", "uniform": "m2_per_s2", "elevation": "m", "v": "m_per_s",
         "p_std": "Pa", "x": "m", "eta": "m", "q": "m2_per_s", "bed": "m", "depth": "m",
         "amplitude": "m", "linear": "m", "front_x": "m"}


def header(name):
    """A column's CSV name: name_unit (e.g. u_m_per_s), or the name if dimensionless."""
    return f"{name}_{UNITS[name]}" if name in UNITS else name


def write_csv(path, columns):
    """A table of equal-length columns {name: values}, units in the header."""
    lines = [",".join(header(k) for k in columns)]
    for row in zip(*columns.values()):
        lines.append(",".join(f"{v:.6g}" for v in row))
    write_text(path, "\n".join(lines) + "\n")


def write_rows(path, rows):
    """A table of rows (dicts with the same keys), units in the header."""
    write_csv(path, {k: [r[k] for r in rows] for k in rows[0]})


def write_profile_csv(path, y, u, u_ref, extra=None):
    write_csv(path, {"y": y, "u": u, "u_ref": u_ref, **(extra or {})})
