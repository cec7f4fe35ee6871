"""Post-processing of a finished (or running) channel run's folder from its
snapshots: the profile over time windows (`sphflume windows`) and the shear-stress
budget (`sphflume budget`)."""

from pathlib import Path

import numpy as np

from ..case import load
from ..flume import FLUMES
from ..geometry import frame
from ..io import output
from ..particles import FLUID
from .budget import carried_fraction, shear_stress_budget
from .profiles import fit_power_law, profile_errors
from .sampler import ProfileSampler, reference_profile


def _channel_run(run_dir, option, value, unit):
    """(folder, case, geometry, flume kind) of a channel run's folder; `option` = value
    must be > 0 (a ValueError naming it otherwise)."""
    d = Path(run_dir)
    case = load(d / "case.toml")
    flume = FLUMES[case.flume.type](case)
    if not flume.flowing:
        raise ValueError(f"{d}: a {case.flume.type} has no channel profile")
    if not value > 0:
        raise ValueError(f"{option} = {value!r}: must be > 0 {unit}")
    return d, case, frame(case, flume), flume


def window_profiles(run_dir, window):
    """The section profile averaged over consecutive time windows of `window` seconds,
    from a run's snapshots (the runner's MLS interpolation at the same points), each
    against the case's references: how a user judges that a run has become steady.
    Returns the rows (dicts) and writes them to RUN/profile_windows.csv."""
    d, case, geo, flume = _channel_run(run_dir, "--window", window, "s")
    sampler = ProfileSampler(case, geo, flume)
    y, depth = sampler.y, geo.depth
    bins = {}
    tol = min(0.01 * window, 0.5 * case.output.interval)
    for f in sorted((d / "snapshots").glob("step_*.npz")):
        with np.load(f) as s:
            t = float(s["t"])
            if t <= 0:
                continue  # the start state is no sample of the flow
            u = sampler.interpolate(s["kind"], s["pos"], s["rho"], s["vel"])[:, 0]
        # a snapshot lands up to a step after its output time: bin by the output time
        k = int(np.floor((t - tol) / window))
        acc = bins.setdefault(k, [np.zeros(y.size), 0])
        acc[0] += u
        acc[1] += 1
    rows, prev = [], None
    uniform = flume.uniform_at(geo, case.output.section)
    for k in sorted(bins):
        u = bins[k][0] / bins[k][1]
        ref = reference_profile(case, y, depth, u)
        row = dict(t0=k * window, t1=(k + 1) * window, samples=bins[k][1])
        # the profile's change from the window before, relative: 0 when steady (up to the
        # windows' sampling noise)
        both = np.isfinite(u) & (np.isfinite(prev) if prev is not None else True)
        row["change"] = (float(np.linalg.norm((u - prev)[both]) / np.linalg.norm(u[both]))
                         if prev is not None else float("nan"))
        prev = u
        wet = np.flatnonzero(np.isfinite(u))
        row.update(u_first=float(u[wet[0]]), u_top=float(u[wet[-1]]))
        if not uniform:  # over a changed bed the uniform flow is no reference
            rows.append(row)
            continue
        if case.u_max > 0:
            l2, linf = profile_errors(u, ref)
            row.update(l2=l2, max_error=linf)
        row.update(u_first_ref=float(ref[0]), u_top_ref=float(ref[-1]))
        if case.turbulent and case.u_max > 0:
            row["fitted_m"] = fit_power_law(y, u, depth)[0]
            u_log = case.law_of_the_wall(y)
            row["l2_log_law"] = profile_errors(u, u_log)[0]
        rows.append(row)
    if rows:
        output.write_rows(d / "profile_windows.csv", rows)
    return rows


def stress_budget(run_dir, t0=None, reach=0.5, case=None, geometry=None):
    """The shear-stress budget (shear_stress_budget) of a channel run from its
    snapshots at t >= t0 (default: the averaging window before the last snapshot), over
    the fluid particles of the reach [section - reach, section] (a locally flat bed is
    assumed there; heights are taken above the bed line). Writes RUN/stress_budget.csv;
    returns (budget dict, meta dict with the window, the sample count and the carried
    fraction). A finished simulation passes its own case and geometry, so that the
    folder's case.toml is not reloaded and the geometry not rebuilt."""
    if case is None or geometry is None:
        d, case, geometry, _ = _channel_run(run_dir, "--reach", reach, "m")
    else:
        d = Path(run_dir)
    x1 = case.output.section
    x0 = max(x1 - reach, 0.0)
    if not geometry.level_up_to(x1 + 2 * case.h):
        raise ValueError(f"{d}: the bed from the inflow to the section x = {x1:g} m is not the "
                         "uniform channel's flat bed, and the budget measures a uniform flow's "
                         "g S0 (d - y)")
    files = []
    for f in sorted((d / "snapshots").glob("step_*.npz")):
        with np.load(f) as s:
            files.append((float(s["t"]), f))
    files = [(t, f) for t, f in files if t > 0]
    if not files:
        raise ValueError(f"{d}/snapshots holds no snapshot after t = 0")
    t_last = files[-1][0]
    if t0 is None:
        t0 = t_last - case.output.average_window - 0.5 * case.output.interval
    files = [(t, f) for t, f in files if t >= t0 - 1e-9]
    if not files:
        raise ValueError(f"--t0 = {t0}: no snapshot at or after it (last at t = {t_last:.4g} s)")
    poly = geometry.poly
    ys, us, vs, nts = [], [], [], []
    for _, f in files:
        with np.load(f) as s:
            pos, vel, kind = s["pos"], s["vel"], s["kind"]
            nut = s["eddy_viscosity"] if "eddy_viscosity" in s.files else np.zeros(len(kind))
        sel = (kind == FLUID) & (pos[:, 0] >= x0) & (pos[:, 0] <= x1)
        ys.append(pos[sel, 1] - np.interp(pos[sel, 0], poly[:, 0], poly[:, 1]))
        us.append(vel[sel, 0])
        vs.append(vel[sel, 1])
        nts.append(nut[sel])
    depth, dx = geometry.depth, case.numerics.dx
    b = shear_stress_budget(np.concatenate(ys), np.concatenate(us), np.concatenate(vs),
                                     np.concatenate(nts), depth, dx, case.fluid.nu, case.gvec[0])
    keys = ["y", "samples", "u", "nu_t", "reynolds", "sps", "viscous", "total", "uniform"]
    output.write_csv(d / "stress_budget.csv", {k: b[k] for k in keys})
    meta = dict(t0=files[0][0], t1=files[-1][0], snapshots=len(files), x0=x0, x1=x1,
                carried_fraction=carried_fraction(b, case.h, depth))
    return b, meta
