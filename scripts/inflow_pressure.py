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

from sphflume import figures


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args(argv)
    curves = []
    for run in a.runs:
        try:
            table = pd.read_csv(run / "inflow_pressure.csv")
            s = json.loads((run / "summary.json").read_text())["inflow_pressure"]
            case = tomllib.loads((run / "case.toml").read_text())
        except (OSError, KeyError, ValueError) as e:
            print(f"inflow_pressure.py: {run}: not a finished channel run ({e})", file=sys.stderr)
            return 2
        if not curves:
            reference = (table["p_ref_Pa"], table["y_m"], "hydrostatic")
        xsph = case["numerics"].get("xsph", 0.2)
        curves.append((table["p_Pa"], table["y_m"],
                       f"{case['case']['name']}, XSPH {xsph:g}: L2 {100 * s['l2_error']:.2f}%, "
                       f"noise {100 * s['noise']:.2f}%"))
    figures.save(figures.comparison_figure(
        reference, curves, "p (Pa)", f"y above the bed (m), x = {s['x_m']:.3f} m",
        "pressure in the inflow region, time-averaged (Fig. A4)"), a.out)
    print(f"inflow_pressure.py: written {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
