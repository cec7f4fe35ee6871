"""Running a case: the time loop with progress, snapshots and checkpoints on a cadence,
the time-averaged profile, and the summary. Ctrl-C (SIGINT) and SIGTERM stop the run
cleanly after the step, writing what it has."""

import contextlib
import signal
import threading
import time
from pathlib import Path

import numba
import numpy as np
import tomli_w
from numba.core import event as numba_event
from threadpoolctl import threadpool_limits

from . import __version__
from .case import warnings_for
from .io import checkpoint, output
from .io.provenance import commit, provenance
from .io.run_lock import FolderLock
from .io.run_log import Progress, RunLog
from .post.profiles import profile_errors
from .post.sampler import ProfileSampler, reference_profile
from .post.series import Series
from .post.summary import summarise
from .simulation import Simulation


def _threads(n):
    threadpool_limits(1)  # BLAS threads would fight numba's for the same cores
    if n:
        numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))


def _threads_in_use():
    return numba.get_num_threads()


class OutputExists(RuntimeError):
    """The output folder holds another run (the message speaks the Python interface's
    words; the command line says its own)."""

    def __init__(self, folder):
        self.folder = folder
        super().__init__(f"{folder}/ holds the results of another run: pass another out=, "
                         "resume=True to continue it, or force=True to replace it")


class RestartError(ValueError):
    """A --restart-from checkpoint that does not fit the case."""


OUTPUTS = ("summary.json", "checkpoint.npz", "checkpoint.prev.npz", "history.csv", "particles.pvd",
           "profile.csv", "run.log", "profile.png", "particles.png", "probes.csv",
           "water_level.csv", "sections.png", "flow_field.png", "flow_field.npz",
           "inflow_pressure.csv", "inflow_pressure.png", "stress_budget.csv", "wave.csv", "wave.png",
           "front.csv", "front.png")


def prepare_folder(case, out, resume, force):
    """The run's folder: made (or, resume, reused); another run's folder is refused
    unless force (then its files are cleared); temporaries of a killed write removed."""
    out = Path(out)
    if not resume:
        if any((out / n).exists() for n in ("summary.json", checkpoint.NAME, checkpoint.PREVIOUS)):
            if not force:
                raise OutputExists(out)
            for sub in ("vtu", "snapshots", "sections"):
                for f in (out / sub).glob("*"):
                    f.unlink()
            for name in OUTPUTS:
                (out / name).unlink(missing_ok=True)
        out.mkdir(parents=True, exist_ok=True)
    for folder in (out, out / "vtu", out / "snapshots"):
        folder.mkdir(exist_ok=True)
        for f in folder.glob(".*"):
            if f.is_file():
                f.unlink()
    if not resume:
        output.write_text(out / "case.toml", tomli_w.dumps(case.to_dict()))
    return out


@contextlib.contextmanager
def stop_signals():
    """SIGINT and SIGTERM (kill, a batch system's time limit) set a flag, also when the
    run was started in the background, where the shell ignores SIGINT; yields a list
    whose first item is the signal's name once one came."""
    stop = [None]

    def on_signal(signum, frame):
        # only a flag: an exception raised from a handler can land inside a numba or
        # scipy call and come out as a SystemError; the loop stops after the step
        stop[0] = signal.Signals(signum).name

    handlers = {}
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            handlers[sig] = signal.signal(sig, on_signal)
    try:
        yield stop
    finally:
        for sig, old in handlers.items():
            signal.signal(sig, old)


class Runner:
    """One run of a case into its folder: the simulation, the section sampler, and the
    runner's own state (history, .pvd index, output counters, wall time), which goes
    into every checkpoint."""

    def __init__(self, case, out, clock, warnings=()):
        """clock: the CompileClock of this start (or resume); warnings: what is said of the case."""
        self.case, self.out, self.clock, self.warnings = case, out, clock, list(warnings)
        self.sim = Simulation(case)
        sim = self.sim
        self.sampler = ProfileSampler(case, sim.geometry, sim.flume)
        self.uniform = sim.flume.uniform_at(sim.geometry, case.output.section)
        self.series = Series(case, sim.geometry, self.sampler)
        self.st = dict(pvd=[], history=[], probes=[], levels=[], next_out=0.0, n_out=0, particle_steps=0,
                       wall_before=0.0, next_ckpt=0.0, resumed=0)
        self.t0 = time.perf_counter()
        self.key = checkpoint.case_key(case, self.sim)
        self.started = time.time()  # files older than this were not written by this run
        self.commit = commit()  # the code that runs, should the checkout change meanwhile

    def start(self, resume, restart, log):
        if resume:
            path, self.st, problems = checkpoint.load_latest(self.out, self.sim, self.key)
            for p in problems:
                log.line(f"warning: {p}; resuming from {path.name} (t = {self.sim.t:.6g} s)",
                         echo=True)
            self.st["resumed"] += 1
            # compilation before this resume; this start's comes from the clock
            self.st["compile_before"] = self.st.get("compile_s", 0.0)
            self.sampler.restore(self.st["sampler"])
        elif restart is not None:
            _restart(self.sim, restart, self.case, self.st)
        if not resume and self.series.transient:
            self.sample_transient()  # its t = 0
        self.summary = dict(case=self.case.case.name, status="running", output_dir=str(self.out))
        output.write_json(self.out / "summary.json", self.summary)

    def wall(self):
        return self.st["wall_before"] + time.perf_counter() - self.t0

    def compiled(self):
        """Seconds of the run's wall time that numba spent compiling (every start and resume of it)."""
        return self.st.get("compile_before", 0.0) + self.clock.seconds

    def record(self):
        """One line of history.csv: the instantaneous profile against the reference."""
        sim, case, history = self.sim, self.case, self.st["history"]
        res = self.sampler.profile(sim)
        wet = np.flatnonzero(np.isfinite(res[:, 0]))
        row = dict(t=sim.t, step=sim.step_no, particles=sim.n_active, dt=sim.dt or 0.0,
                   u_bed=float(res[wet[0], 0]) if wet.size else float("nan"),
                   u_top=float(res[wet[-1], 0]) if wet.size else float("nan"))
        if self.uniform and case.u_max > 0:
            ref = reference_profile(case, self.sampler.y, sim.geometry.depth, res[:, 0])
            row["l2_error"] = float(profile_errors(res[:, 0], ref)[0])
        history.append(row)
        output.write_rows(self.out / "history.csv", history)
        self.record_series()

    def record_series(self):
        """probes.csv and water_level.csv: this instant's rows added."""
        st, sim, se = self.st, self.sim, self.series
        for key, rows, name in (("probes", se.probe_rows(sim.t, sim.parts), "probes.csv"),
                                ("levels", se.level_rows(sim.t, sim.parts), "water_level.csv")):
            st.setdefault(key, []).extend(rows)
            if st[key]:
                output.write_rows(self.out / name, st[key])
        self.write_transient()

    def sample_transient(self):
        """A transient's record at every step (a standing wave's amplitude, whose phase
        error in dt is what a time-step series measures; a dam break's front), not left
        to the output interval."""
        tr = self.series.transient
        self.st.setdefault(tr.key, []).extend(self.series.transient_rows(self.sim.t, self.sim.parts))

    def write_transient(self):
        tr = self.series.transient
        if tr and self.st.get(tr.key):
            output.write_rows(self.out / tr.file, self.st[tr.key])

    def snapshot(self):
        """history.csv, and the state as VTU (ParaView) and npz (numpy)."""
        self.record()
        sim, st, out = self.sim, self.st, self.out
        name = f"step_{st['n_out']:05d}"
        extra = sim.point_fields()
        output.write_vtu(out / "vtu" / f"{name}.vtu", sim.parts, extra)
        output.write_npz(out / "snapshots" / f"{name}.npz", sim.parts, sim.t, sim.step_no, extra)
        st["pvd"].append((sim.t, f"vtu/{name}.vtu"))
        output.write_pvd(out / "particles.pvd", st["pvd"])
        st["n_out"] += 1

    def save_checkpoint(self):
        self.st["sampler"] = self.sampler.state()
        self.st["compile_s"] = self.compiled()
        wall = self.wall()
        self.st["wall_before"] = wall
        self.t0 = time.perf_counter()
        checkpoint.save(self.out / checkpoint.NAME, self.sim, self.st, self.key)

    def outputs_due(self):
        """Snapshot (or history line) and checkpoint on their cadences of simulated time."""
        sim, st, o = self.sim, self.st, self.case.output
        if sim.t + 1e-12 >= st["next_out"]:
            self.snapshot() if o.vtu else self.record()
            st["next_out"] += o.interval
        if sim.t + 1e-12 >= st["next_ckpt"]:
            st["next_ckpt"] += o.checkpoint_interval or o.interval
            self.save_checkpoint()

    def loop(self, progress):
        """Step to run.t_end; returns (status, reason)."""
        sim, t_end = self.sim, self.case.run.t_end
        progress.started(sim)
        with stop_signals() as stop:
            try:
                while sim.t < t_end - 1e-12:
                    if stop[0]:
                        raise KeyboardInterrupt
                    self.outputs_due()
                    dt = sim.step()
                    self.st["particle_steps"] += sim.n_active
                    self.sampler.maybe_sample(sim)
                    if self.series.transient:
                        self.sample_transient()
                    progress.stepped(sim, dt)
            except KeyboardInterrupt:
                return "interrupted", stop[0] or "Ctrl-C"
            except Exception as e:  # numerical failure: keep what we have, report it
                return "failed", f"{type(e).__name__}: {e} (t = {sim.t:.6g} s)"
        return "finished", None

    def finish(self, status, reason):
        """The end state (checkpoint and snapshot, or the failing state for ParaView
        beside the last good checkpoint) and summary.json."""
        sim = self.sim
        self.write_transient()
        if status != "failed":
            self.save_checkpoint()  # the end state, so `resume --t-end` goes on from here
            if self.case.output.vtu:
                self.snapshot()
        else:
            try:
                output.write_vtu(self.out / "vtu" / "failed.vtu", sim.parts)
            except Exception:  # a state that cannot be written is reported anyway
                pass
        s = self.summary
        try:
            s.update(summarise(self.case, sim, self.sampler, self.out,
                               self.st["wall_before"] - self.compiled(),
                               self.st["particle_steps"]))
            s["compile_time_s"] = round(self.compiled(), 3)
        except OSError as e:  # a full disk: the summary says what could not be written
            status, reason = "failed", "; ".join(filter(None, [reason, f"outputs: {e}"]))
        s.update(status=status, state_digest=checkpoint.state_digest(sim.parts),
                 resumed=self.st["resumed"], warnings=list(self.warnings))
        if reason:
            s["reason"] = reason
        s.update({k: float(f"{v:.10g}") for k, v in s.items() if isinstance(v, float)})
        s["provenance"] = provenance(_threads_in_use(), self.commit)
        s["files_written"] = self.files_written()
        output.write_json(self.out / "summary.json", s)
        return s

    def files_written(self):
        """The run folder's result files that this run (or resume) wrote, complete (each
        is renamed into place whole), with summary.json, written last."""
        def fresh(f):
            return f.is_file() and f.stat().st_mtime >= self.started - 0.01
        have = [n for n in OUTPUTS if n != "summary.json" and fresh(self.out / n)]
        have += [f"{d}/" for d in ("sections", "vtu", "snapshots")
                 if any(fresh(f) for f in (self.out / d).glob("*"))]
        return ["summary.json"] + have


def run(case, out_dir=None, quiet=False, progress=True, resume=False, force=False,
        restart=None):
    """Run a case into out_dir (or, resume=True, continue the run checkpointed there;
    or, restart = a checkpoint.npz of another run, start from that run's flow state with
    this case's settings, e.g. another dt); returns the summary dict."""
    _threads(case.run.threads)
    out = Path(out_dir or Path("results") / case.case.name)
    with FolderLock(out):
        return _run_locked(case, out, quiet, progress, resume, force, restart)


class CompileClock(numba_event.Listener):
    """The wall time numba spends compiling (or loading from its cache), outermost
    events only: a first run compiles for about a minute, which is not the time loop's."""

    def __init__(self):
        self.seconds, self.depth = 0.0, 0

    def on_start(self, event):
        if self.depth == 0:
            self.t0 = time.perf_counter()
        self.depth += 1

    def on_end(self, event):
        self.depth -= 1
        if self.depth == 0:
            self.seconds += time.perf_counter() - self.t0


def _run_locked(case, out, quiet, progress, resume, force, restart):
    out = prepare_folder(case, out, resume, force)
    log = RunLog(out / "run.log")
    log.line(f"sphflume {__version__}: {'resume' if resume else 'run'} of {case.case.name} "
             f"to t = {case.run.t_end:g} s into {out}/")
    warnings = warnings_for(case)
    for w in warnings:  # in run.log and summary.json; on the terminal unless quiet
        log.line(f"warning: {w}", echo=not quiet)
    progress = Progress(log, case.run.t_end, progress and not quiet)
    clock = CompileClock()
    with numba_event.install_listener("numba:compile", clock):
        runner = Runner(case, out, clock, warnings)
        runner.start(resume, restart, log)
        try:
            status, reason = runner.loop(progress)
        finally:
            progress.close(runner.sim)
    runner.st["wall_before"] = runner.wall()
    runner.t0 = time.perf_counter()
    summary = runner.finish(status, reason)
    log.line(f"{status} at t = {runner.sim.t:.4g} s after {runner.sim.step_no} steps"
             + (f": {reason}" if reason else ""))
    return summary


def _restart(sim, path, case, st):
    """Load another run's flow state into sim (a fresh run from there: new history,
    profile average and outputs; simulated time goes on from the checkpoint's)."""
    n_boundary = sim.parts.n_boundary
    try:
        checkpoint.load(path, sim)
    except (OSError, ValueError, KeyError) as e:
        raise RestartError(f"--restart-from = {str(path)!r}: not a usable checkpoint ({e})") from None
    if sim.parts.n_boundary != n_boundary:
        raise RestartError(f"--restart-from = {str(path)!r}: its geometry ({sim.parts.n_boundary} "
                           f"boundary particles) is not this case's ({n_boundary}): flume, bed, "
                           "depth and dx must be the same")
    if sim.t >= case.run.t_end:
        raise RestartError(f"--restart-from = {str(path)!r}: it is at t = {sim.t:g} s, not before "
                           f"run.t_end = {case.run.t_end:g} s")
    sim.ppe.reset_counters()
    sim.dt = None
    st.update(next_out=sim.t, next_ckpt=sim.t)
