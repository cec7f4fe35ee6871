"""What a study's run folder holds: nothing yet, an interrupted run to resume, a
finished run to skip, or a run of another case (refused)."""

import json
from pathlib import Path

from ..case import CaseError, load
from ..case.compare import differences
from ..io import checkpoint
from ..io.run_lock import in_use
from .plan import StudyError

# a run that differs from the planned one only in these, with an earlier end, is run on
# (the last two are cut to a short run's t_end)
LONGER = {"run.t_end", "output.average_window", "output.interval"}


def _shown(v):
    return f"{v:.12g}" if isinstance(v, float) else repr(v)


def _difference(a, b):
    diff = differences(a, b)
    if not diff:
        return None
    key, va, vb = diff[0]
    return f"{key} = {_shown(va)} there, {_shown(vb)} here"


def summary_of(folder):
    """summary.json of a run folder as a dict ({} if none or unreadable)."""
    try:
        return json.loads((Path(folder) / "summary.json").read_text())
    except (OSError, ValueError):
        return {}


def state(folder, case):
    """'new', 'finished', 'failed', 'busy' (another process runs it now),
    'checkpointed' (to resume), 'extend' (the same run with an earlier end: to run on
    from its last checkpoint) or 'started' (no checkpoint yet: to start again); a
    folder holding another case raises StudyError."""
    d = Path(folder)
    if not (d / "case.toml").is_file():
        return "new"
    try:
        there = load(d / "case.toml")
    except CaseError as e:
        raise StudyError(f"{d}/: its case.toml cannot be used ({e}); move the folder away") from None
    status = summary_of(d).get("status")
    diff = differences(there, case)
    has_checkpoint = any((d / n).is_file() for n in (checkpoint.NAME, checkpoint.PREVIOUS))
    if diff and {k for k, _, _ in diff} <= LONGER and there.run.t_end < case.run.t_end \
            and has_checkpoint:
        return "busy" if status == "running" and in_use(d) else "extend"
    if diff:
        raise StudyError(f"{d}/ holds a run of another case ({_difference(there, case)}); "
                         "choose another --out or move the folder away")
    if status == "running" and in_use(d):
        return "busy"
    if status in ("finished", "failed"):  # a failed run fails again: it is reported, not redone
        return status
    return "checkpointed" if has_checkpoint else "started"
