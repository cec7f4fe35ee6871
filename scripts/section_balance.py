"""The time-averaged depth and discharge at a channel run's section from its snapshots
in the averaging window, as the run's own sampler counts them (ProfileSampler:
particles of volume m / rho0 in a slab as wide as the flow is deep), against the case's
depth and the feed; for runs made before summary.json held them, or at other times.

    python scripts/section_balance.py RUN [RUN ...] [--t0 T]
"""

import argparse
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from sphflume.case import load
from sphflume.flume import FLUMES
from sphflume.geometry import frame
from sphflume.post.sampler import ProfileSampler


def balance(run, t0=None):
    """(times, depths, discharges) at the section from RUN's snapshots at t >= t0
    (default: the case's averaging window)."""
    case = load(run / "case.toml")
    flume = FLUMES[case.flume.type](case)
    sampler = ProfileSampler(case, frame(case, flume), flume)
    t0 = sampler.t_start if t0 is None else t0
    rows = []
    for f in sorted((run / "snapshots").glob("step_*.npz")):
        with np.load(f) as s:
            t = float(s["t"])
            if t < t0 - 1e-9:
                continue
            parts = SimpleNamespace(kind=s["kind"], pos=s["pos"], vel=s["vel"], rho=s["rho"])
            rows.append((t, *sampler.depth_and_discharge(parts)))
    return case, np.array(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="+")
    ap.add_argument("--t0", type=float, default=None)
    a = ap.parse_args(argv)
    for run in a.runs:
        case, r = balance(run, a.t0)
        if not len(r):
            print(f"{run}: no snapshot in the window")
            continue
        d, q_feed = case.flow.depth, case.flow.feed_velocity * case.flow.depth
        se = lambda v: np.std(v, ddof=1) / np.sqrt(len(v)) if len(v) > 1 else float("nan")  # noqa: E731
        print(f"{run}: dx = {case.numerics.dx:g}, {len(r)} snapshots at t = {r[0, 0]:.2f}-"
              f"{r[-1, 0]:.2f} s: depth - d = {1e3 * (r[:, 1].mean() - d):+.2f} mm "
              f"(+- {1e3 * se(r[:, 1]):.2f}), q / q_feed = {r[:, 2].mean() / q_feed:.4f} "
              f"(+- {se(r[:, 2]) / q_feed:.4f})")


if __name__ == "__main__":
    main()
