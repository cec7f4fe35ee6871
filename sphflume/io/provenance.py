"""Where and with what a run was made: the code's version and commit, the machine and
the threads, so that a result in a report can be traced and re-measured."""

import os
import platform
import subprocess
import sys
from datetime import datetime, timezone
from pathlib import Path

from .. import __version__


def commit():
    """The git commit of the sphflume source ("+dirty" with uncommitted changes to
    tracked files), or None when it is not a git checkout (an installed wheel)."""
    src = Path(__file__).resolve().parents[2]
    try:
        rev = subprocess.run(["git", "-C", str(src), "rev-parse", "--short=10", "HEAD"],
                             capture_output=True, text=True, timeout=10)
        if rev.returncode != 0:
            return None
        dirty = subprocess.run(["git", "-C", str(src), "status", "--porcelain",
                                "--untracked-files=no", "--", "sphflume"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return rev.stdout.strip() + ("+dirty" if dirty else "")


def _cpu():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def provenance(threads, source_commit=None):
    """summary.json's `provenance`: version, commit (`source_commit`, taken when the run
    started, or now), host, CPU, cores, threads, Python, and when the record was made
    (UTC)."""
    return dict(sphflume=__version__, commit=source_commit or commit(), host=platform.node(),
                cpu=_cpu(), cores=os.cpu_count(), threads=int(threads),
                python=sys.version.split()[0],
                date=datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"))
