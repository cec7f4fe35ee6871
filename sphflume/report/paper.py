"""What Tan et al. (2015) state for each result, to stand beside a run's number."""

# fitted m of eq. (21) over the fixed (dummy-particle) wall, section 4.2
FITTED_M_FIXED_WALL = {0.1: 2.9, 0.4: 5.3}
FITTED_M_MIRROR = "much closer to m = 6 than over the fixed wall (Appendix I)"
# order of convergence, eqs. (24) and (27), "using 40 points from each subfigure"
CR = {("numerics.dx", False): 1.25, ("numerics.dx", True): 1.05,
      ("numerics.dt", False): 1.02, ("numerics.dt", True): 0.98}
LAMINAR = "\"very satisfactory\" agreement with eq. (20); larger near-bed error at d = 0.1 m"
INFLOW_PRESSURE = "almost hydrostatic (Fig. A4)"
TRENCH = ("reversed flow in the trench from flow separation and circulation, velocities "
          "in good agreement with Alfrink and van Rijn (1983) (Appendix II, Fig. A3)")


def fitted_m(case):
    """The paper's fitted m for this case's depth and bed, or its statement, or None."""
    if case.bed.treatment == "mirror":
        return FITTED_M_MIRROR
    for d, m in FITTED_M_FIXED_WALL.items():
        if abs(case.flow.depth - d) < 1e-9:
            return m
    return None


def order(parameter, turbulent):
    return CR.get((parameter, bool(turbulent)))
