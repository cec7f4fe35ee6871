"""One writer per run folder: `run` and `resume` hold an exclusive OS lock (flock) on
RUN/run.lock for the run's whole life. The kernel releases it when the process ends,
however it ends, so a lock left by a dead process is no obstacle; the file itself
only names the last holder (pid, host, start time) for the message a second writer
gets."""

import fcntl
import os
import socket
import time
from pathlib import Path

LOCK_NAME = "run.lock"


class FolderBusy(RuntimeError):
    """Another live process writes into the run folder."""


class FolderLock:
    """The exclusive lock of a run folder, taken on entry, released on exit."""

    def __init__(self, folder):
        self.path = Path(folder) / LOCK_NAME
        self.fd = None

    def __enter__(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 512).decode(errors="replace").strip() or "another process"
            os.close(fd)
            raise FolderBusy(f"{self.path.parent}/ is in use by {holder}: wait for that run "
                             "to end (or stop it), or choose another --out") from None
        started = time.strftime("%Y-%m-%dT%H:%M:%S")
        os.ftruncate(fd, 0)
        os.write(fd, f"pid {os.getpid()} on {socket.gethostname()} since {started}\n".encode())
        self.fd = fd
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)  # closing the descriptor releases the flock
            self.fd = None
        return False


def in_use(folder):
    """Whether another live process holds the folder's lock (taken and given back at
    once if not)."""
    try:
        with FolderLock(folder):
            return False
    except FolderBusy:
        return True
