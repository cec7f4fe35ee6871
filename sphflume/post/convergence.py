"""The paper's convergence measure (eqs. 22-27): profiles of three runs at resolutions
h1 > h2 > h3 (particle spacings or time steps), their differences E at 40 points over
the depth, the order CR, and the Richardson-extrapolated profile."""

import numpy as np

POINTS = 40  # the paper's "40 points from each subfigure"


def on_common_points(y, u, depth, n=POINTS, bottom=0.0):
    """A profile resampled at n points bottom + (k + 1/2) (d - bottom) / n (linear
    between its samples, held at its end values beyond them); returns (y_common, u)."""
    yc = bottom + (np.arange(n) + 0.5) * (depth - bottom) / n
    y, u = np.asarray(y, float), np.asarray(u, float)
    ok = np.isfinite(u)
    return yc, np.interp(yc, y[ok], u[ok])


def order(h, u):
    """CR of eq. (22) from three profiles u[0..2] at resolutions h[0] > h[1] > h[2] on the
    same points: E_01 / E_12 = ((h0 - h1) / (h1 - h2))^CR, E the RMS difference of the
    consecutive profiles (eq. 24: 2^CR for halved steps). Returns (CR, E_01, E_12)."""
    h = np.asarray(h, float)
    u = [np.asarray(x, float) for x in u]
    e01 = float(np.sqrt(np.mean((u[0] - u[1]) ** 2)))
    e12 = float(np.sqrt(np.mean((u[1] - u[2]) ** 2)))
    ratio = (h[0] - h[1]) / (h[1] - h[2])
    if e12 == 0.0 or e01 == 0.0:
        return float("nan"), e01, e12
    return float(np.log(e01 / e12) / np.log(ratio)), e01, e12


def richardson(h, u, cr):
    """The profile extrapolated to h -> 0 from the two finest runs with order cr:
    u2 + (u2 - u1) / ((h1/h2)^cr - 1)."""
    r = float(h[1]) / float(h[2])
    u1, u2 = np.asarray(u[1], float), np.asarray(u[2], float)
    return u2 + (u2 - u1) / (r ** cr - 1.0)


def _relative_l2(u, ref):
    return float(np.sqrt(np.sum((u - ref) ** 2) / np.sum(ref ** 2)))


def study_order(parameter, values, profiles, depth, names):
    """convergence.json of a series: `profiles` the (y, u, u_ref) tables (pandas, the
    runs' profile.csv) at resolutions `values` (largest first). On the 40 common points:
    E and CR of each consecutive three (the last is the finest, the study's CR), the
    Richardson profile from the finest three, and each run's relative L2 error against
    it and against the analytical law. The points span the part of the depth every
    run samples (from the coarsest run's first row, dx/2 above the bed, to its top row),
    so that no profile is extrapolated."""
    lo = max(float(np.min(p["y_m"])) for p in profiles)
    hi = min(float(np.max(p["y_m"])) for p in profiles)
    on = [on_common_points(p["y_m"], p["u_m_per_s"], hi, bottom=lo) for p in profiles]
    y, u = on[0][0], [x[1] for x in on]
    law = on_common_points(profiles[-1]["y_m"], profiles[-1]["u_ref_m_per_s"], hi,
                           bottom=lo)[1]
    triples = []
    for i in range(len(values) - 2):
        cr, e01, e12 = order(values[i:i + 3], u[i:i + 3])
        triples.append(dict(values=list(map(float, values[i:i + 3])), CR=cr, E_coarse=e01,
                            E_fine=e12))
    cr = triples[-1]["CR"]
    extrapolated = richardson(values[-3:], u[-3:], cr) if np.isfinite(cr) and cr > 0 else None
    runs = [dict(name=n, value=float(h), l2_vs_law=_relative_l2(ui, law),
                 l2_vs_richardson=(_relative_l2(ui, extrapolated)
                                   if extrapolated is not None else None))
            for n, h, ui in zip(names, values, u)]
    return dict(parameter=parameter, points=int(y.size), depth_m=float(depth),
                y_range_m=[lo, hi], CR=cr,
                E=[t["E_coarse"] for t in triples] + [triples[-1]["E_fine"]],
                triples=triples, runs=runs, y_m=y.tolist(), u_m_per_s=[x.tolist() for x in u],
                u_law_m_per_s=law.tolist(),
                u_richardson_m_per_s=extrapolated.tolist() if extrapolated is not None else None)
