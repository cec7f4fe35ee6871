"""The PNG figures of a run: the section profile (velocity, or a tank's pressure), the
particles, the sections side by side and the averaged velocity field."""

import numpy as np

from ..particles import FLUID, INLET, OUTFLOW
from .output import atomic_write

FIELDS = {"speed": ("speed (m/s)", lambda P: np.hypot(*P.vel.T)),
          "u": ("u (m/s)", lambda P: P.vel[:, 0]), "v": ("v (m/s)", lambda P: P.vel[:, 1]),
          "pressure": ("pressure (Pa)", lambda P: P.p),
          "density": ("density (kg/m^3)", lambda P: P.rho)}  # output.plot_field


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path, dpi=120):
    atomic_write(path, lambda p: fig.savefig(p, dpi=dpi, format="png"), ".png")
    _pyplot().close(fig)


def plot_profile(path, y, u, u_ref, title, extra=None, ref_label="eq. (20)", depth=None,
                 xlabel="u (m/s)"):
    """A vertical profile against its reference, with the bed (y = 0) and, for a
    velocity, u = 0 in view; the water surface at `depth` if given."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(u_ref, y, "k-", label=ref_label)
    ax.plot(u, y, "o", ms=4, label="sphflume (time-averaged)")
    for name, vals in (extra or {}).items():
        ax.plot(vals, y, "--", label=name)
    top = depth if depth is not None else float(np.nanmax(y))
    ax.set_ylim(0.0, 1.05 * top)
    ax.set_xlim(left=min(0.0, float(np.nanmin(u))))
    ax.axhline(0.0, color="0.3", lw=2)
    if depth is not None:
        ax.axhline(depth, color="tab:blue", lw=0.8, ls=":", label="water surface (inflow depth)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("y above the bed (m)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def plot_particles(path, parts, title, field="speed", section=None, depth=None):
    """The particles coloured by `field`: the whole flume with vertical exaggeration
    (top) and, at true scale, a window of 4 depths around the measured section (bottom)."""
    plt = _pyplot()
    act = parts.physical()
    label, value = FIELDS[field]
    c = value(parts)[act]
    x, y = parts.pos[act, 0], parts.pos[act, 1]
    k = parts.kind[act]
    flow = (k == FLUID) | (k == OUTFLOW) | (k == INLET)
    depth = depth or max(float(np.ptp(y[flow])) if flow.any() else 1.0, 1e-9)
    section = float(np.median(x)) if section is None else section
    fig, (top, win) = plt.subplots(2, 1, figsize=(12, 7), height_ratios=[1, 1.4],
                                   layout="constrained")
    lo, hi = np.percentile(c[flow], [1, 99]) if flow.any() else (0.0, 1.0)
    kw = dict(c=c[flow], cmap="viridis", vmin=lo, vmax=hi, lw=0)
    for ax, s in ((top, 3.0), (win, 10.0)):
        ax.scatter(x[~flow], y[~flow], s=s, c="0.6", lw=0)
        sc = ax.scatter(x[flow], y[flow], s=s, **kw)
    top.set_title(f"{title} (whole flume, vertical scale exaggerated)", fontsize=9)
    top.axvspan(section - 2 * depth, section + 2 * depth, color="k", alpha=0.08)
    win.set_xlim(section - 2 * depth, section + 2 * depth)
    if flow.any():
        win.set_ylim(float(y[flow].min()) - 0.25 * depth, float(y[flow].max()) + 0.15 * depth)
    win.set_aspect("equal")
    win.axvline(section, color="k", lw=0.8, ls="--")
    win.set_title(f"around the measured section x = {section:.2f} m (true scale)", fontsize=9)
    for ax in (top, win):
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.colorbar(sc, ax=[top, win], label=label, fraction=0.03)
    _save(fig, path, dpi=110)


def plot_sections(path, profiles, title):
    """Each section's averaged u from the local bed to the averaged surface, side by
    side from upstream (the paper's Fig. A3), with its reference where the bed is the
    uniform one and the measured points of output.reference."""
    plt = _pyplot()
    n = max(len(profiles), 1)
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 4.5), sharey=True, squeeze=False)
    for ax, (cols, meta) in zip(axes[0], sorted(profiles, key=lambda p: p[1]["x_m"])):
        ax.plot(cols["u"], cols["elevation"], "o-", ms=3, label="sphflume")
        if "u_ref" in cols:
            ax.plot(cols["u_ref"], cols["elevation"], "k-", label=meta["reference"])
        if "measured" in meta:
            ax.plot(meta["measured"]["u"], meta["measured"]["elevation"], "ks", ms=4, mfc="none",
                    label=f"measured, L2 = {meta['l2_error_measured']:.3f}")
        ax.axhline(meta["bed_m"], color="0.3", lw=2)
        ax.axhline(meta["bed_m"] + meta["depth_m"], color="tab:blue", lw=0.8, ls=":",
                   label="averaged surface")
        ax.axvline(0.0, color="0.5", lw=0.6)
        ax.set_title(f"x = {meta['x_m']:.3f} m", fontsize=9)
        ax.set_xlabel("u (m/s)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("elevation (m)")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    _save(fig, path)


def plot_flow_field(path, x, y, u, v, poly, length, title, recirculation=None):
    """The averaged velocity on a grid (speed in colour, vectors, streamlines; the
    paper's Figs. 3 and 5b) over the whole flume (vertical scale exaggerated) and, at
    true scale, around the first change of the bed, with the reversed near-bed flow."""
    plt = _pyplot()
    fig, (whole, zoom) = plt.subplots(2, 1, figsize=(12, 7.5), height_ratios=[1, 1.3],
                                      layout="constrained")
    inside = (poly[:, 0] >= 0) & (poly[:, 0] <= length)
    bx = np.concatenate([[0.0], poly[inside, 0], [length]])
    by = np.interp(bx, poly[:, 0], poly[:, 1])
    changed = np.flatnonzero(np.abs(by - by[0]) > 1e-9)
    x0 = bx[max(changed[0] - 1, 0)] if changed.size else 0.5 * length
    lo, hi = max(x0 - 0.5, 0.0), min(x0 + 2.5, length)
    for ax, stride in ((whole, max(x.size // 60, 1)), (zoom, 2)):
        _velocity_panel(ax, x, y, u, v, bx, by, stride, recirculation)
    whole.set_xlim(0.0, length)
    whole.set_title(f"{title} (whole flume, vertical scale exaggerated)", fontsize=9)
    zoom.set_xlim(lo, hi)
    zoom.set_aspect("equal")
    zoom.set_title(f"x = {lo:.2f}-{hi:.2f} m, true scale", fontsize=9)
    _save(fig, path)


def _velocity_panel(ax, x, y, u, v, bx, by, stride, recirculation):
    speed = np.hypot(u, v)
    pc = ax.pcolormesh(x, y, np.ma.masked_invalid(speed), cmap="viridis", shading="nearest")
    ax.figure.colorbar(pc, ax=ax, label="|u| (m/s)")
    try:
        ax.streamplot(x, y, np.ma.masked_invalid(u), np.ma.masked_invalid(v), color="w",
                      linewidth=0.5, density=(4, 1), arrowsize=0.6)
    except ValueError:  # too few wet nodes for streamlines
        pass
    ax.quiver(x[::stride], y[::2], np.ma.masked_invalid(u[::2, ::stride]),
              np.ma.masked_invalid(v[::2, ::stride]), color="k", width=0.0015)
    ax.fill_between(bx, by, float(y.min()) - 0.05, color="0.5")
    if recirculation:
        ax.axvspan(recirculation["separation_x_m"], recirculation["reattachment_x_m"],
                   color="r", alpha=0.12, label=f"reversed near-bed flow, "
                   f"{recirculation['recirculation_length_m']:.2f} m")
        ax.legend(fontsize=8, loc="upper right")
    ax.set_ylim(float(y.min()) - 0.02, float(y.max()))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
