"""The paper's Fig. A4 from runs: the averaged pressure on the inflow region's line of
each run against hydrostatic, labelled with the run's XSPH coefficient, L2 and noise.

    python scripts/inflow_pressure.py RUN [RUN ...] --out fig_a4.png
"""

import argparse
import json
import sys
import tomllib
from pathlib import Path

import pandas as pd

from sphflume.io.figures import _pyplot, _save


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args(argv)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 5))
    styles = iter(["--", ":", "-.", (0, (3, 1, 1, 1))])
    for i, run in enumerate(a.runs):
        try:
            table = pd.read_csv(run / "inflow_pressure.csv")
            s = json.loads((run / "summary.json").read_text())["inflow_pressure"]
            case = tomllib.loads((run / "case.toml").read_text())
        except (OSError, KeyError, ValueError) as e:
            print(f"inflow_pressure.py: {run}: not a finished channel run ({e})", file=sys.stderr)
            return 2
        if i == 0:
            ax.plot(table["p_ref_Pa"], table["y_m"], "k-", label="hydrostatic")
        xsph = case["numerics"].get("xsph", 0.2)
        ax.plot(table["p_Pa"], table["y_m"], linestyle=next(styles), lw=1.5,
                label=f"{case['case']['name']}, XSPH {xsph:g}: L2 {100 * s['l2_error']:.2f}%, "
                      f"noise {100 * s['noise']:.2f}%")
    ax.set_xlabel("p (Pa)")
    ax.set_ylabel(f"y above the bed (m), x = {s['x_m']:.3f} m")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("pressure in the inflow region, time-averaged (Fig. A4)", fontsize=9)
    fig.tight_layout()
    _save(fig, a.out)
    print(f"inflow_pressure.py: written {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
