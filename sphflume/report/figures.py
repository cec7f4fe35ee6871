"""The paper's figures drawn from a run's or a study's files, each returned as a
matplotlib Figure: velocity field (Figs. 2, 3, 5), section profile against its law
(Figs. 4, 6, 7, A1), convergence (Figs. 8-10), sections over a changed bed (Fig. A3)
and the inflow pressure (Fig. A4)."""

import io

import numpy as np

from ..io.figures import _pyplot, _save


def save(fig, path):
    _save(fig, path, dpi=110)


def png_bytes(fig):
    buf = io.BytesIO()
    fig.savefig(buf, dpi=100, format="png")
    _pyplot().close(fig)
    return buf.getvalue()


def velocity_field(field, title):
    """Figs. 2, 3, 5: contours of the time-averaged u with velocity vectors on the grid
    (flow_field.npz: x, y, u, v), the bed drawn."""
    plt = _pyplot()
    x, y, u, v = (np.asarray(field[k]) for k in ("x", "y", "u", "v"))
    fig, ax = plt.subplots(figsize=(10, 3.2))
    levels = np.linspace(np.nanmin(u), np.nanmax(u), 21)
    cs = ax.contourf(x, y, u, levels=levels, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="u (m/s)", pad=0.01, format="%.2f")
    sx, sy = max(1, x.size // 40), max(1, y.size // 12)
    X, Y = np.meshgrid(x[::sx], y[::sy])
    ax.quiver(X, Y, u[::sy, ::sx], v[::sy, ::sx], color="w", scale_units="xy",
              angles="xy", width=0.0015)
    bottom = float(np.nanmin(y))
    if "bed_x" in field:
        bx = np.clip(np.asarray(field["bed_x"], float), x[0], x[-1])
        by = np.asarray(field["bed_y"], float)
        bottom = min(bottom, float(by[(bx > x[0]) & (bx < x[-1])].min(initial=by.max())))
        ax.fill_between(bx, by, bottom - 0.02, color="0.4")
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(bottom - 0.02, float(np.nanmax(y)) + 0.01)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def section_profile(profile, title, law, fitted_m=None):
    """Figs. 4, 6, 7, A1: the time-averaged section profile (profile.csv) against its
    law, with the fitted power law and the log law of a turbulent run."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(4.8, 4.6))
    y = profile["y_m"]
    ax.plot(profile["u_ref_m_per_s"], y, "k-", label=law)
    if "u_power_fit_m_per_s" in profile:
        ax.plot(profile["u_power_fit_m_per_s"], y, "--", label=f"eq. (21), fitted m = {fitted_m:.2f}")
    if "u_log_law_m_per_s" in profile:
        ax.plot(profile["u_log_law_m_per_s"], y, ":", label="log law")
    ax.plot(profile["u_m_per_s"], y, "o", ms=3.5, label="sphflume")
    ax.set_xlabel("u (m/s)")
    ax.set_ylabel("y above the bed (m)")
    ax.set_ylim(0, 1.02 * float(y.max()))
    ax.set_xlim(left=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def convergence_figure(conv):
    """Figs. 8 and 9: the series' profiles on the 40 common points with the
    Richardson-extrapolated profile and the law, the differences between consecutive
    runs; Fig. 10: the same profiles near the bed."""
    plt = _pyplot()
    y = np.asarray(conv["y_m"])
    u = [np.asarray(x) for x in conv["u_m_per_s"]]
    sym = "dx" if conv["parameter"].endswith("dx") else "dt"
    unit = "m" if sym == "dx" else "s"
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.2))
    ax = axes[0]
    ax.plot(conv["u_law_m_per_s"], y, "k-", lw=1, label=conv.get("law", "law"))
    if conv.get("u_richardson_m_per_s"):
        ax.plot(conv["u_richardson_m_per_s"], y, "k:", label="Richardson extrapolation")
    for r, ui in zip(conv["runs"], u):
        ax.plot(ui, y, "o-", ms=3, lw=0.8, label=f"{sym} = {r['value']:g} {unit}")
    ax.set_xlabel("u (m/s)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"(a) profiles, CR = {conv['CR']:.2f}", fontsize=9)
    ax.legend(fontsize=7)
    ax = axes[1]
    for i in range(len(u) - 1):
        a, b = conv["runs"][i]["value"], conv["runs"][i + 1]["value"]
        ax.plot(u[i] - u[i + 1], y, "o-", ms=3, lw=0.8,
                label=f"{sym} {a:g} - {b:g}: E = {conv['E'][i]:.2e} m/s")
    ax.axvline(0, color="0.5", lw=0.8)
    from matplotlib.ticker import MaxNLocator
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 2))
    ax.set_xlabel("difference of consecutive runs (m/s)")
    ax.set_title("(b) differences E (eqs. 22-27)", fontsize=9)
    ax.legend(fontsize=7)
    ax = axes[2]
    near = y <= 0.2 * conv["depth_m"]
    ax.plot(np.asarray(conv["u_law_m_per_s"])[near], y[near], "k-", lw=1, label="law")
    for r, ui in zip(conv["runs"], u):
        ax.plot(ui[near], y[near], "o-", ms=3, lw=0.8, label=f"{sym} = {r['value']:g}")
    ax.set_xlabel("u (m/s)")
    ax.set_title("(c) near the bed (Fig. 10)", fontsize=9)
    for a in axes:
        a.grid(alpha=0.3)
    fig.suptitle(f"{conv.get('case', '')}: convergence in {sym}", fontsize=10)
    fig.tight_layout()
    return fig


def sections(tables, title):
    """Fig. A3: averaged u profiles at the sections (sections/x_*.csv) over the bed."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(tables), figsize=(3.2 * len(tables), 4), sharey=True,
                             squeeze=False)
    for ax, (x, t) in zip(axes[0], tables):
        ax.plot(t["u_m_per_s"], t["elevation_m"], "o-", ms=3)
        ax.axvline(0, color="0.5", lw=0.8)
        ax.set_title(f"x = {x:.2f} m", fontsize=9)
        ax.set_xlabel("u (m/s)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("elevation (m)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def inflow_pressure(table, title):
    """Fig. A4: the averaged pressure on the inflow line against hydrostatic, with its
    standard deviation in time."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(4.8, 4.6))
    y = table["y_m"]
    ax.plot(table["p_ref_Pa"], y, "k-", label="hydrostatic")
    ax.errorbar(table["p_Pa"], y, xerr=table["p_std_Pa"], fmt="o", ms=3, lw=0.8,
                label="sphflume (mean, std)")
    ax.set_xlabel("p (Pa)")
    ax.set_ylabel("y above the bed (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig
