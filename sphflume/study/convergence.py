"""A convergence series' result: the order CR of eqs. (22)-(27) from its runs' section
profiles, written to convergence.json and drawn as convergence.png (Figs. 8-10)."""

import pandas as pd

from ..figures import convergence_figure, save
from ..io import output
from ..post.convergence import normalised_order, study_order


def write_convergence(out, runs, plan):
    """convergence.json and convergence.png of the finished series `runs` in `out`;
    returns the record's short form (parameter, values, CR, E and its noise)."""
    key = "numerics.dx" if plan.get("dx") else "numerics.dt"
    profiles = [pd.read_csv(out / r.name / "profile.csv") for r in runs]
    values = [r.fields[key] for r in runs]
    case = runs[-1].case
    result = study_order(key, values, profiles, case.flow.depth, [r.name for r in runs])
    result.update(case=case.case.name, turbulent=bool(case.turbulent),
                  law="eq. (21) with m = 6" if case.turbulent else "eq. (20)")
    if case.turbulent:  # the paper's turbulent figures compare U/U_max
        result["normalised"] = normalised_order(values, profiles)
    output.write_json(out / "convergence.json", result)
    save(convergence_figure(result), out / "convergence.png")
    return dict(parameter=key, values=values, CR=result["CR"], CR_measured=result["CR_measured"],
                E=result["E"], noise=result["noise"])
