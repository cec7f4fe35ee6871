"""A study from start to end: plan the runs, check their folders, run what is not
finished on Dask with progress, record everything in study.json and, for a convergence
series, write convergence.json and convergence.png (Figs. 8-10)."""

import dataclasses
import json
import time
from datetime import datetime, timezone
from pathlib import Path

from ..io import output
from . import engine
from . import plan as planning
from .convergence import write_convergence
from .folders import state, summary_of

RECORD = "study.json"


def planned_runs(plan):
    """The PlannedRuns of a plan dict (kind, case, set, dx | dt | vary | table)."""
    base = plan.get("set", [])
    if plan["kind"] == "convergence":
        return planning.convergence_runs(plan["case"], plan.get("dx"), plan.get("dt"), base,
                                         plan.get("twins", False))
    if plan.get("table"):
        return planning.table_runs(plan["case"], plan["table"], base)
    return planning.sweep_runs(plan["case"], plan.get("vary", []), base)


def _with_threads(case, threads):
    return dataclasses.replace(case, run=dataclasses.replace(case.run, threads=threads))


def _entry(run, folder, result=None, status=None):
    s = result if isinstance(result, dict) else summary_of(folder)
    e = dict(name=run.name, folder=run.name, fields=run.fields,
             status=status or s.get("status", "waiting"))
    if isinstance(result, str):
        e.update(status="error", error=result)
    for key in ("t_end_s", "steps", "wall_time_s", "particles_total", "profile_l2_error",
                "resumed"):
        if key in s and e["status"] not in ("waiting", "running"):
            e[key] = s[key]
    return e


def make_study(plan, out, scheduler=None, threads_per_run=1, workers=None, echo=print):
    """Run the study `plan` into folder `out`; returns the study record (study.json)."""
    out = Path(out)
    runs = planned_runs(plan)
    states = {r.name: state(out / r.name, r.case) for r in runs}  # refuses foreign folders
    out.mkdir(parents=True, exist_ok=True)
    todo = [r for r in runs if states[r.name] not in ("finished", "failed")]
    inv = dict(started=datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
               runs_made=[r.name for r in todo])
    record = dict(kind=plan["kind"], plan=plan, out=str(out),
                  invocations=_previous(out).get("invocations", []) + [inv],
                  runs=[_entry(r, out / r.name, status=None if r not in todo else "waiting")
                        for r in runs])
    output.write_json(out / RECORD, record)
    skipped = len(runs) - len(todo)
    resumed = sum(states[r.name] in ("checkpointed", "extend") for r in todo)
    busy = sum(states[r.name] == "busy" for r in todo)
    echo(f"study: {_n(len(runs), 'run')} in {out}/: {skipped} finished before (skipped), "
         f"{resumed} to resume (or run on) from their checkpoints, {len(todo) - resumed - busy} to run"
         + (f", {busy} being made by another process (waited for)" if busy else ""))
    t0 = time.perf_counter()
    # the costliest first (a study of unequal runs ends sooner); runs another process
    # is making last (their tasks only wait)
    todo.sort(key=lambda r: (states[r.name] == "busy", -engine.cost(r.case)))
    results = _on_dask(record, inv, runs, todo, out, scheduler, threads_per_run, workers,
                       echo) if todo else {}
    inv["wall_time_s"] = round(time.perf_counter() - t0, 3)
    record["runs"] = [_entry(r, out / r.name, results.get(r.name)) for r in runs]
    # the study's own time, summed over the invocations that made runs, beside the
    # time the runs took each (their sum is what one after another would have cost
    # at the same threads a run)
    # (unknown when an invocation that made runs was interrupted: it left no time)
    made = [i for i in record["invocations"] if i["runs_made"]]
    record["wall_time_s"] = (round(sum(i["wall_time_s"] for i in made), 3)
                             if all("wall_time_s" in i for i in made) else None)
    record["runs_wall_time_s"] = round(sum(e.get("wall_time_s", 0.0) for e in record["runs"]), 3)
    if plan["kind"] == "convergence" and all(e["status"] == "finished" for e in record["runs"]):
        record["convergence"] = write_convergence(out, runs, plan)
    output.write_json(out / RECORD, record)
    return record


def _n(count, noun):
    return f"{count} {noun}{'' if count == 1 else 's'}"


def _previous(out):
    """The study.json already in the folder ({} if none or unreadable)."""
    try:
        return json.loads((Path(out) / RECORD).read_text())
    except (OSError, ValueError):
        return {}


def _on_dask(record, inv, runs, todo, out, scheduler, threads_per_run, workers, echo):
    jobs = [(r.name, _with_threads(r.case, threads_per_run), str(out / r.name),
             record["plan"].get("restart_from")) for r in todo]
    n = workers or engine.local_workers(threads_per_run, len(todo))
    t0 = time.perf_counter()
    with engine.client(scheduler, n) as c:
        info = c.scheduler_info()
        inv.update(scheduler=c.scheduler.address, dashboard=c.dashboard_link,
                   workers=len(info.get("workers", {})), threads_per_run=threads_per_run)
        echo(f"dask: scheduler {inv['scheduler']}, {_n(inv['workers'], 'worker')}, "
             f"{threads_per_run} thread(s) a run; dashboard {inv['dashboard']}")

        def progress(counts, results, running):
            echo(f"study: {counts['done']} done, {counts['running']} running, "
                 f"{counts['waiting']} waiting ({time.perf_counter() - t0:.0f} s)")
            now = {r.name: "running" if r.name in running else "waiting"
                   for r in todo if r.name not in results}
            record["runs"] = [_entry(r, out / r.name, results.get(r.name), now.get(r.name))
                              for r in runs]
            output.write_json(out / RECORD, record)

        return engine.execute(c, jobs, progress)
