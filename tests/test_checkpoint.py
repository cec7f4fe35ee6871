"""Checkpoint and resume: a run killed with SIGKILL and resumed ends in the same state,
bit for bit, as the uninterrupted run; what a kill leaves is readable."""

import json
import os
import random
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]

CASE = ["cases/laminar-d010.toml", "--set", "numerics.dx=0.0125", "--set", "flume.length=1.0",
        "--set", "run.t_end=3.0", "--set", "output.interval=0.5", "--set",
        "output.checkpoint_interval=0.1", "--set", "output.average_window=0.5", "--quiet"]
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1")


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "sphflume.cli", *args], capture_output=True,
                          text=True, env=ENV, **kw)


def _ckpt_time(d):
    try:
        with np.load(d / "checkpoint.npz") as z:
            return json.loads(str(z["meta"]))["sim"]["t"]
    except (OSError, KeyError, ValueError):
        return -1.0


def _all_readable(d):
    import meshio
    json.loads((d / "summary.json").read_text())
    pvd = (d / "particles.pvd").read_text()
    files = re.findall(r'file="([^"]+)"', pvd)
    assert files, "the .pvd lists no file"
    for f in files:
        assert (d / f).is_file(), f"{f} listed in the .pvd but missing"
        meshio.read(d / f)
    for f in (d / "snapshots").glob("*.npz"):
        with np.load(f) as z:
            z["pos"]
    with np.load(d / "checkpoint.npz") as z:
        json.loads(str(z["meta"]))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    r = _cli("run", *CASE, "--out", str(d))
    assert r.returncode == 0, r.stderr
    return json.loads((d / "summary.json").read_text())


@pytest.mark.slow
def test_killed_run_resumes_to_the_same_state(reference, tmp_path):
    d = tmp_path / "killed"
    p = subprocess.Popen([sys.executable, "-m", "sphflume.cli", "run", *CASE, "--out", str(d)],
                         env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while _ckpt_time(d) <= 0.0 and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.2)
    time.sleep(random.Random().uniform(0.0, 2.0))
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert json.loads((d / "summary.json").read_text())["status"] == "running"
    _all_readable(d)
    r = _cli("resume", str(d))
    assert r.returncode == 0, r.stderr
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "finished" and s["resumed"] == 1
    assert s["state_digest"] == reference["state_digest"]
    assert s["steps"] == reference["steps"]
    _all_readable(d)


@pytest.mark.slow
def test_an_existing_run_is_not_overwritten(reference, tmp_path):
    d = tmp_path / "twice"
    assert _cli("run", *CASE, "--set", "run.t_end=0.05", "--set", "output.average_window=0.02", "--set", "output.interval=0.05", "--set", "output.checkpoint_interval=0.05", "--out", str(d)).returncode == 0
    before = (d / "summary.json").read_text()
    r = _cli("run", *CASE, "--set", "run.t_end=0.05", "--set", "output.average_window=0.02", "--set", "output.interval=0.05", "--set", "output.checkpoint_interval=0.05", "--out", str(d))
    assert r.returncode == 2 and "--force" in r.stderr and "Traceback" not in r.stderr
    assert (d / "summary.json").read_text() == before
    assert _cli("run", *CASE, "--set", "run.t_end=0.05", "--set", "output.average_window=0.02", "--set", "output.interval=0.05", "--set", "output.checkpoint_interval=0.05", "--out", str(d), "--force").returncode == 0


def test_resume_of_a_folder_without_checkpoint_is_bad_input(tmp_path):
    r = _cli("resume", str(tmp_path))
    assert r.returncode == 2 and "checkpoint" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signalled_run_stops_cleanly_and_resumes(reference, tmp_path, sig):
    """kill (SIGTERM) or kill -INT, also for a run started in the background (where the
    shell ignores SIGINT): status 'interrupted', exit 130, outputs written, resumable to the
    uninterrupted run's state."""
    d = tmp_path / "signalled"
    p = subprocess.Popen([sys.executable, "-m", "sphflume.cli", "run", *CASE, "--out", str(d)],
                         env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    t0 = time.time()
    while _ckpt_time(d) <= 0.0 and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.2)
    p.send_signal(sig)
    assert p.wait(timeout=120) == 130
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "interrupted" and s["reason"] == signal.Signals(sig).name
    assert s["t_end_s"] < 3.0
    _all_readable(d)
    r = _cli("resume", str(d))
    assert r.returncode == 0, r.stderr
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "finished" and s["state_digest"] == reference["state_digest"]


def test_an_unstable_run_stops_with_exit_3_and_a_good_checkpoint(tmp_path):
    d = tmp_path / "unstable"
    r = _cli("run", *CASE, "--set", "numerics.dt=0.05", "--set", "run.t_end=5.0", "--set",
             "output.average_window=0.1", "--set", "output.checkpoint_interval=0.05",
             "--out", str(d))
    assert r.returncode == 3, r.stderr
    assert "Traceback" not in r.stderr
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "failed" and "step" in s["reason"]
    with np.load(d / "checkpoint.npz") as z:
        meta = json.loads(str(z["meta"]))
        assert np.isfinite(z["parts.pos"]).all() and np.isfinite(z["parts.vel"]).all()
    assert meta["sim"]["t"] <= s["t_end_s"]  # the last good state, at or before the failing step
    assert (d / "vtu" / "failed.vtu").is_file()


def test_a_leak_through_the_bed_is_fatal_or_counted():
    from sphflume import case as C
    from sphflume.particles import FLUID
    from sphflume.simulation import Simulation, SimulationError

    over = [a for a in CASE[1:] if a != "--set" and a != "--quiet"]
    c = C.load(CASE[0], over)
    sim = Simulation(c)
    f = np.flatnonzero(sim.parts.kind == FLUID)
    i = f[np.argmin(sim.parts.pos[f, 1])]  # a bed-row particle
    sim.parts.pos[i, 1] = -0.02  # below the wall row: through the bed
    pid = int(sim.parts.pid[i])
    with pytest.raises(SimulationError, match=rf"leak.*step 0.*id {pid} at"):
        sim.remove_escaped()
    c2 = C.load(CASE[0], over + ["numerics.leak=count"])
    sim = Simulation(c2)
    sim.parts.pos[i, 1] = -0.02
    sim.step()
    acc = sim.accounting()
    assert acc["particles_lost"] == 1 and acc["particle_balance"] == 0


def test_a_kill_while_writing_leaves_only_complete_files(tmp_path):
    """Output at every step, so that the kill most likely lands inside a write."""
    d = tmp_path / "writing"
    args = [*CASE, "--set", "output.interval=0.002", "--set", "run.t_end=2.0", "--set",
            "output.average_window=0.1", "--out", str(d)]
    p = subprocess.Popen([sys.executable, "-m", "sphflume.cli", "run", *args], env=ENV,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while len(list((d / "vtu").glob("*.vtu"))) < 5 and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.1)
    time.sleep(random.Random().uniform(0.0, 1.0))
    p.send_signal(signal.SIGKILL)
    p.wait()
    _all_readable(d)
    # temporaries of the interrupted write may remain; they are hidden and never listed
    listed = set(re.findall(r'file="([^"]+)"', (d / "particles.pvd").read_text()))
    assert all(not f.startswith(".") for f in listed)


@pytest.mark.slow
def test_restart_from_another_runs_checkpoint(reference, tmp_path):
    """--restart-from starts a new run from a finished run's flow state with other
    settings (here the paper's fixed dt); another geometry is bad input (exit 2)."""
    ck = os.path.join(reference["output_dir"], "checkpoint.npz")
    d = tmp_path / "fixed"
    r = _cli("run", *CASE, "--set", "run.t_end=3.1", "--set", "numerics.dt=1e-3",
             "--set", "output.average_window=0.05", "--restart-from", ck, "--out", str(d))
    assert r.returncode == 0, r.stderr
    s = json.loads((d / "summary.json").read_text())
    with np.load(ck) as z:
        t0 = json.loads(str(z["meta"]))["sim"]["t"]
    assert s["status"] == "finished" and s["t_end_s"] == pytest.approx(3.1)
    assert s["dt_last_s"] == 1e-3 and t0 < 3.1
    assert s["particle_balance"] == 0
    r = _cli("run", *CASE, "--set", "numerics.dx=0.01", "--restart-from", ck,
             "--out", str(tmp_path / "other"))
    assert r.returncode == 2 and "geometry" in r.stderr and "Traceback" not in r.stderr


def test_checkpoint_between_amg_set_ups_resumes_exactly(tmp_path):
    """A checkpoint taken between two AMG set-ups holds the matrix of the last one, so
    the restored solver continues with the same hierarchy, bit for bit, on a mirror bed
    with the inlet buffer and SPS (every stateful component: particles, PPE, bed,
    inflow, outflow, turbulence)."""
    from sphflume import case as C
    from sphflume.io import checkpoint
    from sphflume.simulation import Simulation
    over = ["numerics.dx=0.0125", "flume.length=0.6", "output.section=0.3"]
    c = C.load(ROOT / "cases" / "mirror-d010.toml", over)
    a = Simulation(c)
    for _ in range(8):  # age 8 after the set-up at step 0
        a.step()
    path = tmp_path / "checkpoint.npz"
    checkpoint.save(path, a, {})
    b = Simulation(c)
    checkpoint.load(path, b)
    assert b.ppe._age == 8 and b.inflow.created == a.inflow.created
    for _ in range(15):  # past the next set-up (rebuild_every = 20)
        a.step()
        b.step()
        assert a.ppe.last_iterations == b.ppe.last_iterations
    assert checkpoint.state_digest(a.parts) == checkpoint.state_digest(b.parts)
    assert np.array_equal(a.turbulence.nu_t, b.turbulence.nu_t)
    assert b.bed.reflections == a.bed.reflections


def test_a_checkpoint_of_another_format_is_refused(tmp_path):
    """A checkpoint of another format is named, not misread."""
    import json as js

    from sphflume.io import checkpoint
    path = tmp_path / "checkpoint.npz"
    np.savez(path, meta=np.array(js.dumps(dict(format=1, sim={"t": 1.0}))))
    with pytest.raises(ValueError, match="format 1 is not 3"):
        checkpoint.time_of(path)


@pytest.mark.slow
def test_a_finished_run_goes_on_with_t_end(reference, tmp_path):
    """`resume DIR --t-end T` runs a finished run on: the state at T is the uninterrupted
    run's, and the profile is averaged over the window before the new end (not mixed with
    the old window's samples); an earlier T is bad input."""
    d = tmp_path / "short"
    args = list(CASE)
    args[args.index("run.t_end=3.0")] = "run.t_end=1.5"
    assert _cli("run", *args, "--out", str(d)).returncode == 0
    r = _cli("resume", str(d), "--t-end", "1.0")
    assert r.returncode == 2 and "--t-end = 1.0 s" in r.stderr and "Traceback" not in r.stderr
    r = _cli("resume", str(d), "--t-end", "3.0", "--quiet")
    assert r.returncode == 0, r.stderr
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "finished" and s["t_end_s"] > 3.0 - 1e-6
    assert s["state_digest"] == reference["state_digest"]
    assert s["profile_l2_error"] == reference["profile_l2_error"]
    assert "t_end = 3.0" in (d / "case.toml").read_text()


@pytest.mark.slow
def test_progress_into_a_log_file_is_a_line_every_30_s_not_every_10_steps(tmp_path):
    """Redirected to a file (a batch job's log), the progress bar redraws at most once in
    its 30-s interval: a 1.5-s run of a few hundred steps writes its opening and closing
    frames only (it wrote one every 10 steps, 445 kB an hour of run)."""
    args = [a for a in CASE if a != "--quiet"]
    args[args.index("run.t_end=3.0")] = "run.t_end=1.5"
    r = _cli("run", *args, "--out", str(tmp_path / "p"))
    assert r.returncode == 0, r.stderr
    frames = r.stderr.count("%|")  # text mode reads tqdm's \r as a line end
    assert frames <= 3, (frames, r.stderr[-400:])
    assert "1.500/1.500 s" in r.stderr


def test_resume_threads_override_the_folder_case(tmp_path):
    """`resume DIR --threads N` runs the folder's case with run.threads = N; without it,
    the folder's case as it is."""
    from argparse import Namespace

    from sphflume.case import shipped
    from sphflume.cli import _prepare_resume
    (tmp_path / "case.toml").write_text(shipped.path("tutorial").read_text())
    (tmp_path / "checkpoint.npz").write_bytes(b"")
    for threads, expected in ((2, ["run.threads=2"]), (None, [])):
        args = Namespace(dir=str(tmp_path), t_end=None, threads=threads)
        assert _prepare_resume(args) is None
        assert args.set == expected and args.case == str(tmp_path / "case.toml")
