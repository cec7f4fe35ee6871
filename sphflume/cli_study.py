"""Command line of studies and reports:
`sphflume study convergence CASE --dx 0.01 0.005 0.0025 [--set K=V]... [--out DIR]`,
`sphflume study sweep CASE --vary flow.depth=0.1,0.2 [--vary ...] | --table CSV`,
`sphflume study resume DIR`, and `sphflume report RUN_OR_STUDY ... --out DIR`."""

import json
import os
import sys
from pathlib import Path

from .case import CaseError
from .post.convergence import cr_text
from .report.render import write_report
from .study import StudyError
from .study.engine import dask_missing
from .study.make import make_study


def add_parsers(sub):
    st = sub.add_parser("study", help="a set of runs on Dask: a convergence series or a sweep")
    kinds = st.add_subparsers(dest="kind", required=True)
    cv = kinds.add_parser("convergence", help="runs at three or more dx (one fixed dt) or dt "
                          "(one dx), and their order CR of eqs. (22)-(27)")
    cv.add_argument("case")
    cv.add_argument("--dx", type=float, nargs="+", default=None, metavar="M")
    cv.add_argument("--dt", type=float, nargs="+", default=None, metavar="S")
    cv.add_argument("--twins", action="store_true",
                    help="also run each value from a start displaced by 1%% of dx: the twins' "
                    "difference is the noise of E (a transient, such as a standing wave, has "
                    "no averaging window to take it from)")
    sw = kinds.add_parser("sweep", help="the Cartesian product of --vary lists, or the rows "
                          "of a --table CSV")
    sw.add_argument("case", nargs="?", default=None,
                    help="case file (with --table: optional, when the table has a case column)")
    sw.add_argument("--vary", action="append", default=[], metavar="KEY=V1,V2,...")
    sw.add_argument("--table", default=None, metavar="CSV",
                    help="one run per row; the header names case fields (section.key)")
    for p in (cv, sw):
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="override a field of every run (repeatable)")
        p.add_argument("--restart-from", default=None, metavar="CHECKPOINT",
                       help="start every run from this developed state (same geometry), "
                       "e.g. a dt series")
        p.add_argument("--out", default=None, help="study folder (default results/<case>-<kind>)")
    rs = kinds.add_parser("resume", help="make the rest of the study recorded in DIR/study.json")
    rs.add_argument("dir")
    for p in (cv, sw, rs):
        p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                       help="an existing Dask scheduler (default: a local cluster)")
        p.add_argument("--threads-per-run", type=int, default=1, metavar="N",
                       help="numba threads of each run (local cluster: cores / N runs at once)")
        p.add_argument("--workers", type=int, default=None, metavar="N",
                       help="local cluster size (default: cores / threads-per-run)")
    rp = sub.add_parser("report", help="one self-contained HTML page of runs and studies with "
                        "the paper's figures beside its numbers")
    rp.add_argument("folders", nargs="+", metavar="RUN_OR_STUDY")
    rp.add_argument("--out", required=True, help="folder of report.html")
    rp.add_argument("--markdown", default=None, metavar="FILE",
                    help="also a Markdown page (its figures in figures/<name>/ beside it)")
    rp.add_argument("--missing", nargs="*", default=[], metavar="PART",
                    help="parts expected but not made yet: named on the page as missing")


def _plan(args):
    if args.kind == "resume":
        p = Path(args.dir) / "study.json"
        try:
            plan = json.loads(p.read_text())["plan"]
        except (OSError, ValueError, KeyError) as e:
            raise ValueError(f"study resume = {args.dir!r}: no readable study.json ({e})") from None
        for key in ("case", "table", "restart_from"):  # as given, from where it was given
            given = plan.get(key)
            if given and not Path(given).is_absolute():
                there = Path(plan.get("cwd", ".")) / given
                # a shipped case's name stays a name (no such file where it was given)
                plan[key] = str(there) if there.exists() or key != "case" else given
        return plan, Path(args.dir)
    plan = dict(kind=args.kind, case=args.case, set=list(args.set),
                restart_from=args.restart_from, cwd=os.getcwd())
    if args.kind == "convergence":
        plan.update(dx=args.dx, dt=args.dt, twins=args.twins)
    else:
        if bool(args.vary) == bool(args.table):
            raise ValueError("study sweep: give --vary (repeatable) or --table, one of them")
        if args.case is None and not args.table:
            raise ValueError("study sweep: a case file is needed with --vary")
        plan.update(vary=list(args.vary), table=args.table)
    if args.restart_from and not Path(args.restart_from).is_file():
        raise ValueError(f"--restart-from = {args.restart_from!r}: no such file")
    name = (Path(args.case or args.table).stem
            + ("-" + ("dx" if args.dx else "dt") if args.kind == "convergence" else
               "-sweep" if args.case else ""))
    return plan, Path(args.out or Path("results") / name)


def study(args):
    missing = dask_missing()
    if missing:
        print(f"sphflume: {missing}", file=sys.stderr)
        return 2
    if args.threads_per_run < 1:
        print(f"sphflume: bad input: --threads-per-run = {args.threads_per_run}: allowed 1 or more",
              file=sys.stderr)
        return 2
    out = "DIR"
    try:
        plan, out = _plan(args)
        record = make_study(plan, out, args.scheduler, args.threads_per_run, args.workers,
                            echo=lambda s: print(f"sphflume {s}", flush=True))
    except (StudyError, CaseError, ValueError) as e:
        print(f"sphflume: bad input: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # an unreachable scheduler, a full disk
        print(f"sphflume: study failed: {type(e).__name__}: {e}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:  # the cluster is closed; each run keeps its last checkpoint
        print(f"sphflume: study interrupted; `sphflume study resume {out}` goes on from the "
              "runs' checkpoints", file=sys.stderr)
        return 130
    bad = [r for r in record["runs"] if r["status"] != "finished"]
    wall = record["wall_time_s"]
    wall = f"{wall:.1f} s" if wall is not None else "unknown (an invocation was interrupted)"
    print(f"sphflume study: {len(record['runs']) - len(bad)} of {len(record['runs'])} runs "
          f"finished, wall {wall} (the runs' own wall times add up to "
          f"{record['runs_wall_time_s']:.1f} s); {out}/study.json")
    for r in bad:
        print(f"sphflume study: {r['name']}: {r['status']} {r.get('error', '')}".rstrip(),
              file=sys.stderr)
    if "convergence" in record:
        c = record["convergence"]
        noise = ", ".join("?" if n is None else f"{n:.1e}" for n in c.get("noise", []))
        print(f"sphflume study: CR = {cr_text(c, 3)} in {c['parameter']} (eq. 22), E = "
              + ", ".join(f"{e:.3e}" for e in c["E"]) + f" {c.get('unit', 'm/s')} (noise {noise}); "
              f"{out}/convergence.json, convergence.png")
    return 3 if bad else 0


def report(args):
    for f in args.folders:
        d = Path(f)
        if not ((d / "study.json").is_file() or (d / "case.toml").is_file()):
            print(f"sphflume: bad input: report: {f!r} is neither a run folder (case.toml) nor "
                  "a study folder (study.json)", file=sys.stderr)
            return 2
    try:
        paths = write_report(args.folders, args.out, args.markdown,
                             command="sphflume report " + " ".join(sys.argv[2:]),
                             missing=args.missing)
    except (CaseError, ValueError, KeyError) as e:
        print(f"sphflume: bad input: report: {e}", file=sys.stderr)
        return 2
    print("sphflume: written " + ", ".join(map(str, paths)))
    return 0
