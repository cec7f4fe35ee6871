"""What the time averages of a channel run (post.averages) say: each section's profile
from the local bed to the averaged surface, the separation and reattachment of the flow
along the bed, and the inflow region's pressure against hydrostatic (Fig. A4)."""

import numpy as np

from ..case import measured_profiles
from ..hydraulics import hydrostatic
from .profiles import profile_errors
from .sampler import reference_profile

MIN_RECIRCULATION = 2.0  # a reversed near-bed flow shorter than this many h is noise


def section_profiles(case, geometry, averages):
    """Per section: its table (heights above the local bed up to the averaged surface,
    u, v, p, p's standard deviation over time, wet fraction and, over the uniform
    channel's bed, the reference) and its summary numbers."""
    out = []
    measured = measured_profiles(case.output.reference) if case.output.reference else None
    for x, bed, y, avg in averages.sections:
        m = avg.mean()
        depth = averages.eta_at(x) - bed
        keep = np.isfinite(m["u"]) & (y < depth)
        n = int(keep.sum())
        cols = dict(x=np.full(n, x), bed=np.full(n, bed), depth=np.full(n, depth), y=y[keep],
                    elevation=bed + y[keep],
                    **{k: m[k][keep] for k in ("u", "v", "p", "p_std", "wet_fraction")})
        s = dict(x_m=x, bed_m=round(bed, 6), depth_m=round(depth, 5), samples=avg.samples,
                 u_mean_m_per_s=round(float(np.mean(cols["u"])), 5) if keep.any() else None,
                 reference=None)
        if keep.any() and geometry.level_up_to(x + 2 * case.h) and case.u_max > 0:
            ref = reference_profile(case, cols["y"], geometry.depth, cols["u"])
            cols["u_ref"] = ref
            s["reference"] = "eq. (21), m = 6" if case.turbulent else "eq. (20)"
            s["l2_error"] = round(profile_errors(cols["u"], ref)[0], 5)
        if measured is not None and keep.any():
            s.update(_against_measured(measured, x, case.numerics.dx, cols))
        out.append((cols, s))
    return out


def _against_measured(measured, x, dx, cols):
    """The measured points within dx of the section, and the computed profile's relative
    L2 error at their elevations (linear interpolation between the reported heights)."""
    rows = measured[np.abs(measured["x_m"] - x) <= dx]
    if rows.empty:
        return {}
    z, u = rows["elevation_m"].to_numpy(float), rows["u_m_per_s"].to_numpy(float)
    inside = (z >= cols["elevation"][0]) & (z <= cols["elevation"][-1])
    if not inside.any():
        return dict(measured_points=int(len(rows)), measured_points_inside=0)
    u_c = np.interp(z[inside], cols["elevation"], cols["u"])
    return dict(measured=dict(elevation=z.tolist(), u=u.tolist()),
                measured_points=int(len(rows)), measured_points_inside=int(inside.sum()),
                l2_error_measured=round(float(np.sqrt(((u_c - u[inside]) ** 2).sum()
                                                      / (u[inside] ** 2).sum())), 5))


def separation(case, averages):
    """The reversed near-bed flow: the longest stretch of the line dx above the bed on
    which the averaged u < 0 (at least MIN_RECIRCULATION h long); its upstream end is
    the separation point, its downstream end the reattachment point. None if the flow
    stays attached."""
    u = averages.bed.mean()["u"]
    x = averages.x_bed
    neg = np.isfinite(u) & (u < 0)
    best, start = None, None
    for i in range(neg.size + 1):
        if i < neg.size and neg[i]:
            start = i if start is None else start
        elif start is not None:
            if best is None or i - start > best[1] - best[0]:
                best = (start, i)
            start = None
    if best is None or x[best[1] - 1] - x[best[0]] < MIN_RECIRCULATION * case.h:
        return None
    x0, x1 = float(x[best[0]]), float(x[best[1] - 1])
    return dict(separation_x_m=round(x0, 4), reattachment_x_m=round(x1, 4),
                recirculation_length_m=round(x1 - x0, 4),
                min_near_bed_u_m_per_s=round(float(np.nanmin(u[best[0]:best[1]])), 5))


def inflow_pressure(case, averages):
    """The inflow region's averaged pressure on its vertical line against hydrostatic
    below the averaged surface there: relative L2 error, and the noise (the standard
    deviation over time, depth-averaged) relative to the bed's hydrostatic pressure."""
    m = averages.inflow.mean()
    x = averages.x_inflow
    bed = float(averages.inflow.points[0, 1] - averages.y_inflow[0])
    eta = averages.eta_at(x)
    keep = np.isfinite(m["p"]) & (averages.inflow.points[:, 1] < eta)
    if not keep.any():
        return None, None
    z = averages.inflow.points[keep, 1]
    g = abs(case.gvec[1])
    p_ref = hydrostatic(z, eta, case.fluid.rho0, g)
    l2, _ = profile_errors(m["p"][keep], p_ref)
    p_bed = case.fluid.rho0 * g * (eta - bed)
    s = dict(x_m=round(x, 5), depth_m=round(eta - bed, 5), l2_error=round(l2, 5),
             noise=round(float(np.mean(m["p_std"][keep]) / p_bed), 5))
    return s, dict(y=z - bed, p=m["p"][keep], p_ref=p_ref, p_std=m["p_std"][keep])
