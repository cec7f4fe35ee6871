"""Run folders that no fault can spoil: one writer at a time, checkpoints verified and
kept in pairs, a full disk during a snapshot or a checkpoint, a kill during a checkpoint
write, damaged files named in one line; every fault ends in the uninterrupted run's
state."""

import errno
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sphflume import case as C
from sphflume.io import checkpoint, output
from sphflume.runner import run

ROOT = Path(__file__).resolve().parents[1]
OVER = ["numerics.dx=0.0125", "flume.length=1.0", "output.interval=0.25",
        "output.checkpoint_interval=0.1", "output.average_window=0.25", "output.vtu=true"]
ARGS = ["cases/laminar-d010.toml"] + [a for o in OVER for a in ("--set", o)] + ["--quiet"]
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1")


def _case(t_end):
    return C.load(ROOT / "cases" / "laminar-d010.toml", OVER + [f"run.t_end={t_end}"])


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "sphflume.cli", *args], capture_output=True,
                          text=True, env=ENV, cwd=ROOT, **kw)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted runs to 0.6 s and 1.0 s (in this process, as the faulted runs)."""
    return {t: run(_case(t), tmp_path_factory.mktemp(f"ref{t}"), quiet=True)["state_digest"]
            for t in (0.6, 1.0)}


@pytest.mark.slow
def test_two_writers_race_for_one_folder(tmp_path):
    """Two `run`s started at once into one new folder: exactly one runs (exit 0), the
    other is refused with exit 2 and one line naming the holder's pid and host."""
    d = tmp_path / "race"
    cmd = [sys.executable, "-m", "sphflume.cli", "run", *ARGS, "--set", "run.t_end=0.5",
           "--out", str(d)]
    ps = [subprocess.Popen(cmd, env=ENV, cwd=ROOT, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True) for _ in range(2)]
    res = [(p.wait(), p.stderr.read()) for p in ps]
    codes = sorted(r for r, _ in res)
    assert codes == [0, 2], res
    err = next(e for r, e in res if r == 2).strip()
    assert "is in use by pid" in err and "\n" not in err and "Traceback" not in err
    assert json.loads((d / "summary.json").read_text())["status"] == "finished"


@pytest.mark.slow
def test_a_lock_left_by_a_dead_process_is_no_obstacle(tmp_path):
    """A run killed with SIGKILL leaves run.lock behind; `resume` takes the folder."""
    d = tmp_path / "dead"
    p = subprocess.Popen([sys.executable, "-m", "sphflume.cli", "run", *ARGS, "--set",
                          "run.t_end=0.6", "--out", str(d)], env=ENV, cwd=ROOT,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while not (d / "checkpoint.npz").exists() and time.time() - t0 < 300:
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert (d / "run.lock").exists()
    r = _cli("resume", str(d), "--quiet")
    assert r.returncode == 0, r.stderr


def _damage(path, how):
    data = bytearray(path.read_bytes())
    if how == "truncated":
        path.write_bytes(bytes(data[: len(data) // 2]))
    else:  # one bit flipped in the middle of the particle arrays
        k = len(data) // 2
        data[k] ^= 0x10
        path.write_bytes(bytes(data))


@pytest.mark.slow
@pytest.mark.parametrize("how", ["truncated", "bit-flipped"])
def test_a_damaged_checkpoint_falls_back_to_the_previous_one(reference, tmp_path, how):
    """The newest checkpoint damaged: `resume --t-end` names it in one line, goes on from
    checkpoint.prev.npz and ends in the uninterrupted run's state; both damaged: exit 2,
    one line."""
    d = tmp_path / how
    assert _cli("run", *ARGS, "--set", "run.t_end=0.6", "--out", str(d)).returncode == 0
    assert (d / "checkpoint.prev.npz").is_file()
    _damage(d / "checkpoint.npz", how)
    with pytest.raises(checkpoint.CheckpointError, match="checkpoint.npz: damaged"):
        checkpoint.time_of(d / "checkpoint.npz")
    r = _cli("resume", str(d), "--t-end", "1.0", "--quiet")
    assert r.returncode == 0, r.stderr
    warn = [line for line in (r.stdout + r.stderr).splitlines() if "checkpoint.npz: damaged" in line]
    assert len(warn) == 1 and "resuming from checkpoint.prev.npz" in warn[0]
    s = json.loads((d / "summary.json").read_text())
    assert s["state_digest"] == reference[1.0]
    for name in ("checkpoint.npz", "checkpoint.prev.npz"):
        _damage(d / name, how)
    r = _cli("resume", str(d), "--t-end", "1.5")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "checkpoint.prev.npz" in r.stderr


def test_a_damaged_case_file_is_named_in_one_line(tmp_path):
    d = tmp_path / "case"
    assert _cli("run", *ARGS, "--set", "run.t_end=0.3", "--out", str(d)).returncode == 0
    (d / "case.toml").write_text("[flow\ndepth = ")
    (d / "summary.json").write_text("{not json")
    r = _cli("resume", str(d), "--t-end", "0.5")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "case.toml" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def _full_disk(monkeypatch, pattern, at):
    """atomic_write raises ENOSPC on the at-th write of a file whose name holds pattern
    (as a full disk does inside the writer, before the rename)."""
    real, seen = output.atomic_write, [0]

    def write(path, writer, *a, **kw):
        if pattern in Path(path).name:
            seen[0] += 1
            if seen[0] == at:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(path, writer, *a, **kw)
    monkeypatch.setattr(output, "atomic_write", write)


@pytest.mark.parametrize("pattern", ["step_", "checkpoint"])
def test_a_full_disk_stops_the_run_and_resume_finishes_it(reference, tmp_path, monkeypatch,
                                                          pattern):
    """No space left during a snapshot or a checkpoint write: the run fails (the CLI's
    exit 3) naming the error, the last good checkpoint is intact, the end message lists
    only files this run wrote, and `resume` (space freed) ends in the uninterrupted run's
    state."""
    d = tmp_path / pattern
    _full_disk(monkeypatch, pattern, 3)
    s = run(_case(0.6), d, quiet=True)
    assert s["status"] == "failed" and "No space left on device" in s["reason"]
    assert all((d / f).exists() for f in s["files_written"])
    path, t, problems = checkpoint.latest(d)
    assert problems == [] and 0 < t < 0.6
    monkeypatch.undo()
    s = run(_case(0.6), d, quiet=True, resume=True)
    assert s["status"] == "finished" and s["state_digest"] == reference[0.6]


@pytest.mark.slow
def test_a_kill_during_a_checkpoint_write_leaves_a_good_checkpoint(reference, tmp_path):
    """A checkpoint every step, killed at a random moment: a verified checkpoint
    remains (the newest, or the previous one), and resume ends in the uninterrupted
    run's state."""
    d = tmp_path / "kill"
    p = subprocess.Popen([sys.executable, "-m", "sphflume.cli", "run", *ARGS, "--set",
                          "run.t_end=0.6", "--set", "output.checkpoint_interval=0.0005",
                          "--out", str(d)], env=ENV, cwd=ROOT,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while not (d / "checkpoint.prev.npz").exists() and time.time() - t0 < 300:
        time.sleep(0.05)
    time.sleep(random.Random().uniform(0.0, 1.0))
    p.send_signal(signal.SIGKILL)
    p.wait()
    checkpoint.latest(d)  # raises if neither checkpoint is good
    r = _cli("resume", str(d), "--quiet")
    assert r.returncode == 0, r.stderr
    assert json.loads((d / "summary.json").read_text())["state_digest"] == reference[0.6]


@pytest.mark.slow
def test_a_checkpoint_of_another_case_is_named(tmp_path):
    """A checkpoint copied in from a run of another flume (here 1.2 m instead of 1 m) is
    refused on load with one line naming the file and the field that differs; `resume`
    falls back to the folder's own previous checkpoint."""
    a, b = tmp_path / "a", tmp_path / "b"
    assert _cli("run", *ARGS, "--set", "run.t_end=0.3", "--out", str(a)).returncode == 0
    assert _cli("run", *ARGS, "--set", "run.t_end=0.3", "--set", "flume.length=1.2",
                "--out", str(b)).returncode == 0
    (a / "checkpoint.npz").write_bytes((b / "checkpoint.npz").read_bytes())
    r = _cli("resume", str(a), "--t-end", "0.4", "--quiet")
    assert r.returncode == 0, r.stderr
    warn = [line for line in (r.stdout + r.stderr).splitlines() if "another case" in line]
    assert len(warn) == 1 and "checkpoint.npz" in warn[0] and "length" in warn[0]
    assert "resuming from checkpoint.prev.npz" in warn[0]
