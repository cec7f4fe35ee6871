"""What a run says while it runs: run.log in its folder (warnings, progress lines every
30 s of wall time, the end) and, on a terminal, the progress bar."""

import sys
import time
from datetime import datetime
from pathlib import Path

LOG_EVERY = 30.0  # seconds of wall time between progress lines in run.log


def kernels_compiled():
    """Whether numba's on-disk cache holds the kernels (a first run compiles them)."""
    return any(Path(__file__).resolve().parents[1].rglob("*.nbi"))


class RunLog:
    """Lines appended to RUN/run.log, each stamped with the wall-clock time; warnings
    and notices also go to stderr."""

    def __init__(self, path):
        self.path = Path(path)

    def line(self, text, echo=False):
        stamp = datetime.now().isoformat(timespec="seconds")
        with open(self.path, "a") as fh:
            fh.write(f"{stamp} {text}\n")
        if echo:
            print(f"sphflume: {text}", file=sys.stderr, flush=True)


class Progress:
    """The progress of the time loop: a tqdm bar started after the first step (so that
    its ETA does not count the kernels' compilation) and a line in run.log every
    LOG_EVERY seconds."""

    def __init__(self, log, t_end, show):
        """Made before the simulation is built (building it compiles the first kernels)."""
        self.log, self.t_end, self.show = log, t_end, show
        self.bar, self.first, self.next_line = None, True, time.perf_counter() + LOG_EVERY
        if not kernels_compiled():
            self.log.line("compiling kernels (first run only, about a minute)", echo=self.show)

    def started(self, sim):
        self.t_wall0, self.t_sim0 = time.perf_counter(), sim.t

    def stepped(self, sim, dt):
        now = time.perf_counter()
        if self.first:
            self.first = False
            self.log.line(f"first step done in {now - self.t_wall0:.1f} s (compilation included)")
            self.t_wall0, self.t_sim0 = now, sim.t
            if self.show:
                from tqdm import tqdm
                self.bar = tqdm(total=self.t_end, initial=sim.t, unit="s", file=sys.stderr,
                                dynamic_ncols=True, mininterval=1.0 if sys.stderr.isatty() else 30.0,
                                bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s "
                                           "[{elapsed}<{remaining}] {postfix}")
        if self.bar is not None and sim.step_no % 10 == 0:
            self.bar.set_postfix_str(self.status(sim, dt), refresh=False)
            # update() redraws at most once a mininterval (30 s into a log file)
            self.bar.update(min(sim.t, self.t_end) - self.bar.n)
        if now >= self.next_line:
            self.next_line = now + LOG_EVERY
            rate = (sim.t - self.t_sim0) / max(now - self.t_wall0, 1e-9)
            eta = (self.t_end - sim.t) / rate if rate > 0 else float("inf")
            self.log.line(f"t = {sim.t:.3f} s of {self.t_end:g} s, step {sim.step_no}, "
                          f"{self.status(sim, dt)}, ETA {eta / 60:.1f} min")

    @staticmethod
    def status(sim, dt):
        a = sim.accounting()
        return (f"dt={dt:.2e} N={sim.n_active} ppe={sim.ppe.last_iterations} "
                f"in={a['particles_created']} out={a['particles_deleted']} "
                f"lost={a['particles_lost']}")

    def close(self, sim):
        if self.bar is not None:
            self.bar.n = min(sim.t, self.t_end)
            self.bar.close()
