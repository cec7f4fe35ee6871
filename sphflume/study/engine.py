"""The runs of a study as tasks on dask.distributed: a LocalCluster sized to this
machine's cores by default, or an existing scheduler. Dask does the scheduling, the
retries and the rescheduling of a dead worker's task; the task itself makes a rerun
cheap: it skips a finished run and resumes an interrupted one from its checkpoint.

Dask is an extra (`pip install 'sphflume[studies]'`): it is imported where a cluster is
made, on purpose, so that a run and everything else work without it."""

import contextlib
import logging
import os
import time
import warnings
from pathlib import Path

import tomli_w

from ..api import run
from ..case.preflight import adaptive_dt_estimate
from ..io import output
from ..io.run_lock import FolderBusy
from .folders import state, summary_of

STUDIES_EXTRA = ("a study runs on Dask, which is not installed: "
                 "pip install 'sphflume[studies]'")


def dask_missing():
    """None if dask.distributed can be imported, else the one line that says how."""
    try:
        import dask.distributed  # noqa: F401 - the extra's presence is the question
    except ImportError:
        return STUDIES_EXTRA
    return None


def run_task(case, folder, restart_from=None, wait_s=10.0):
    """One run of a study, in a Dask worker: skipped if finished there, resumed from
    its checkpoint if interrupted (a worker that died), else run; a run that another
    process is making is waited for. Returns its summary."""
    while True:
        st = state(folder, case)
        if st in ("finished", "failed"):
            return summary_of(folder)
        if st == "extend":  # the planned, longer case takes the folder's place
            output.write_text(Path(folder) / "case.toml", tomli_w.dumps(case.to_dict()))
            st = "checkpointed"
        if st != "busy":
            resume = st == "checkpointed"
            try:
                return run(case, folder, quiet=True, resume=resume, force=st == "started",
                           restart_from=None if resume else restart_from).summary
            except FolderBusy:  # taken between the look and the run
                pass
        time.sleep(wait_s)


def local_workers(threads_per_run, runs):
    """Workers of a LocalCluster: as many runs at once as the cores hold."""
    return max(1, min(runs, (os.cpu_count() or 1) // max(threads_per_run, 1)))


@contextlib.contextmanager
def client(scheduler=None, workers=1):
    """A dask.distributed Client: of the scheduler at `scheduler` (tcp://HOST:PORT), or
    of a LocalCluster of `workers` worker processes taking one run at a time."""
    from dask.distributed import Client, LocalCluster
    if scheduler:
        with Client(scheduler, timeout="20s") as c:
            yield c
        return
    import dask
    # a worker is given a run only when it is free: at Dask's default saturation (1.1) a
    # one-thread worker holds two long runs while another worker idles
    with warnings.catch_warnings(), \
            dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
        warnings.filterwarnings("ignore", message="Port .* is already in use")  # printed
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               silence_logs=logging.CRITICAL)
    with cluster, Client(cluster) as c:
        yield c


def execute(dask_client, jobs, on_progress, poll_s=2.0):
    """Run jobs [(key, case, folder, restart_from)] on the client, submitted and
    prioritised in the order given; on_progress(counts,
    results, running) is called whenever a run starts or ends, with counts of done,
    running and waiting runs, the results so far {key: summary or an error string} and
    the keys running now. Returns the results."""
    from dask.distributed import wait
    futures = {dask_client.submit(run_task, case, folder, restart, key=key, pure=False,
                                  retries=1, priority=-rank): key
               for rank, (key, case, folder, restart) in enumerate(jobs)}
    folders = {key: folder for key, _, folder, _ in jobs}
    results, last = {}, None
    pending = set(futures)
    while True:
        for f in [f for f in pending if f.done()]:
            pending.discard(f)
            results[futures[f]] = _result(f)
        held = {k for keys in dask_client.processing().values() for k in keys}
        running = {futures[f] for f in pending if _running(futures[f], folders, held)}
        counts = dict(done=len(results), running=len(running))
        counts["waiting"] = len(pending) - counts["running"]
        if counts != last:
            on_progress(counts, results, running)
            last = counts
        if not pending:
            return results
        try:
            wait(list(pending), timeout=poll_s, return_when="FIRST_COMPLETED")
        except TimeoutError:  # none ended within poll_s: look again who runs
            pass


def _running(key, folders, held):
    """A task a worker holds whose run says it is running (a worker also holds tasks
    queued behind the one it executes)."""
    return key in held and summary_of(folders[key]).get("status") == "running"


def cost(case):
    """Particle-steps of a run, roughly (to start the longest runs first)."""
    dt = case.numerics.dt if case.numerics.dt != "auto" else adaptive_dt_estimate(case)
    return case.run.t_end / dt * case.flow.depth / case.numerics.dx ** 2


def _result(future):
    """The run's summary, or a one-line error (a worker that died too often, an
    exception in the run)."""
    try:
        return future.result()
    except Exception as e:  # noqa: BLE001 - reported per run; the study goes on
        return f"{type(e).__name__}: {e}"
