"""Whole steps of several commits of sphflume, alternated in one process.

This machine's shared cores change speed 1.5-2x from minute to minute, so two benchmark
runs made one after the other can differ by more than a change gains. Here every
commit's package is imported side by side (each exported once into a cache folder
under its own name, its numba cache kept there), one flume is built with each, and
chunks of steps run in turn: commit A, B, A, B, ... A slow minute then slows all of
them alike. Prints per commit the fastest, lower-quartile and median chunk (ms a step),
M particle-steps/s of the fastest, and the CG iterations a step.

    OPENBLAS_NUM_THREADS=1 python benchmarks/alternate.py ddf21b1 HEAD [--dx 0.005]
        [--case laminar-d010] [--rounds 12] [--chunk 20] [--warmup 50] [--threads 2]

A commit is any git revision; `.` is the working tree. The case is a shipped case's
name, its file (cases/NAME.toml) read from each commit.
"""

import argparse
import importlib
import os
import re
import shutil
import subprocess
import sys
import tarfile
import time
from io import BytesIO
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numba  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CACHE = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "sphflume-alternate"


def _git(*args):
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True).stdout


def export(rev):
    """The package of commit `rev` as an importable module name (cached by commit; the
    working tree is exported afresh every time)."""
    if rev == ".":
        name, src = "sphflume_worktree", None
    else:
        sha = _git("rev-parse", "--short=12", rev).decode().strip()
        name, src = f"sphflume_{sha}", sha
    dest = CACHE / name
    if src is None or not dest.exists():
        shutil.rmtree(dest, ignore_errors=True)
        tmp = CACHE / f".{name}"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        if src is None:
            shutil.copytree(ROOT / "sphflume", tmp / "sphflume",
                            ignore=shutil.ignore_patterns("__pycache__"))
        else:
            with tarfile.open(fileobj=BytesIO(_git("archive", src, "sphflume"))) as t:
                t.extractall(tmp, filter="data")
        for f in (tmp / "sphflume").rglob("*.py"):  # absolute imports of itself, if any
            text = f.read_text()
            f.write_text(re.sub(r"^(\s*)(from|import) sphflume\b", rf"\1\2 {name}", text,
                                flags=re.M))
        (tmp / "sphflume").rename(dest)
        tmp.rmdir()
    return name


def case_file(rev, case):
    """The shipped case's file as commit `rev` has it (sphflume/cases/NAME.toml, or
    cases/NAME.toml in commits before the cases moved into the package), in the cache."""
    if rev == ".":
        text = (ROOT / "sphflume" / "cases" / f"{case}.toml").read_bytes()
    else:
        try:
            text = _git("show", f"{rev}:sphflume/cases/{case}.toml")
        except subprocess.CalledProcessError:
            text = _git("show", f"{rev}:cases/{case}.toml")
    path = CACHE / f"{case}@{rev.replace('/', '_')}.toml"
    path.write_bytes(text)
    return path


def flume(module, path, dx, warmup):
    """A Simulation of the case file at dx from that commit's package, warmed up."""
    C = importlib.import_module(f"{module}.case")
    S = importlib.import_module(f"{module}.simulation")
    sim = S.Simulation(C.load(str(path), [f"numerics.dx={dx}"]))
    for _ in range(warmup):
        sim.step()
    return sim


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("revs", nargs="+", help="git revisions ('.' for the working tree)")
    ap.add_argument("--case", default="laminar-d010")
    ap.add_argument("--dx", type=float, default=0.005)
    ap.add_argument("--rounds", type=int, default=12)
    ap.add_argument("--chunk", type=int, default=20, help="steps a turn")
    ap.add_argument("--warmup", type=int, default=50)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    numba.set_num_threads(min(a.threads, numba.config.NUMBA_NUM_THREADS))
    CACHE.mkdir(parents=True, exist_ok=True)
    sys.path.insert(0, str(CACHE))
    sims = {rev: flume(export(rev), case_file(rev, a.case), a.dx, a.warmup) for rev in a.revs}
    times = {rev: [] for rev in a.revs}
    its = {rev: [0, 0] for rev in a.revs}
    with threadpool_limits(1):
        for _ in range(a.rounds):
            for rev, sim in sims.items():
                i0, s0 = sim.ppe.total_iterations, sim.ppe.solves
                t = time.perf_counter()
                for _ in range(a.chunk):
                    sim.step()
                times[rev].append((time.perf_counter() - t) / a.chunk)
                its[rev][0] += sim.ppe.total_iterations - i0
                its[rev][1] += sim.ppe.solves - s0
    for rev, sim in sims.items():
        t = sorted(times[rev])
        print(f"rev={rev} case={a.case}@dx={a.dx} particles={sim.n_active} threads={a.threads} "
              f"min_ms={t[0] * 1e3:.2f} q25_ms={t[len(t) // 4] * 1e3:.2f} "
              f"median_ms={t[len(t) // 2] * 1e3:.2f} "
              f"particle_steps_per_s={sim.n_active / t[0] / 1e6:.3f}M "
              f"ppe_iters={its[rev][0] / max(its[rev][1], 1):.2f}", flush=True)


if __name__ == "__main__":
    main()
