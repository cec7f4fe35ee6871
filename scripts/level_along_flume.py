"""The water level and discharge along a channel run, to see where its level goes: from
water_level.csv (the top-particle level in 4-dx columns and q per column) the means over
three reaches at each output time, and from checkpoint.npz the last state's depth as the
water's area over each reach (dx^2 a fluid particle) beside the top-particle level.

    python scripts/level_along_flume.py RUN [--reaches 0.3,0.5 0.7,0.9 1.1,1.2]
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from sphflume.case import load


def area_depth(pos, dx, x0, x1):
    """The water's area between x0 and x1 over the reach's length."""
    n = np.count_nonzero((pos[:, 0] > x0) & (pos[:, 0] <= x1))
    return n * dx * dx / (x1 - x0)


def top_depth(pos, dx, x0, x1):
    """The mean over columns of width dx of the highest particle's centre, plus dx/2."""
    sel = (pos[:, 0] > x0) & (pos[:, 0] <= x1)
    col = np.floor((pos[sel, 0] - x0) / dx).astype(int)
    top = np.full(col.max() + 1, -np.inf)
    np.maximum.at(top, col, pos[sel, 1])
    return float(top[np.isfinite(top)].mean() + dx / 2)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--reaches", nargs="+", default=["0.3,0.5", "0.7,0.9", "1.1,1.2"])
    a = ap.parse_args(argv)
    case = load(a.run / "case.toml")
    d, dx = case.flow.depth, case.numerics.dx
    q_in = case.flow.feed_velocity * d
    reaches = [tuple(map(float, r.split(","))) for r in a.reaches]
    w = pd.read_csv(a.run / "water_level.csv")
    print("t (s)  " + "  ".join(f"eta-d [{x0:g},{x1:g}] (mm), q/q_in" for x0, x1 in reaches))
    for t, g in w[w.t_s > 0].groupby("t_s"):
        cells = []
        for x0, x1 in reaches:
            r = g[(g.x_m > x0) & (g.x_m <= x1)]
            cells.append(f"{1e3 * (r.eta_m.mean() - d):+6.2f}, {r.q_m2_per_s.mean() / q_in:.4f}")
        print(f"{t:5.2f}  " + "  ".join(cells))
    with np.load(a.run / "checkpoint.npz") as z:
        meta = json.loads(str(z["meta"]))
        pos = z["parts.pos"][z["parts.kind"] == 0]
    print(f"t = {meta['sim']['t']:.2f} s, depth - d (mm), as area / top particle: " + "  ".join(
        f"[{x0:g},{x1:g}] {1e3 * (area_depth(pos, dx, x0, x1) - d):+.2f} / "
        f"{1e3 * (top_depth(pos, dx, x0, x1) - d):+.2f}" for x0, x1 in reaches))
    h = pd.read_csv(a.run / "history.csv")
    lost = int(h.particles.iloc[0] - h.particles.iloc[-1])
    print(f"particles {h.particles.iloc[0]} -> {h.particles.iloc[-1]} by t = {h.t_s.iloc[-1]:g} s: "
          f"{lost * dx * dx * 1e3 / (case.flume.length + case.outflow.buffer):+.2f} mm of mean "
          "level lost")
    return 0


if __name__ == "__main__":
    sys.exit(main())
