"""The PNG figures of a run: the section profile and the particles."""

import numpy as np

from .output import atomic_write


def plot_profile(path, y, u, u_ref, title, extra=None, ref_label="eq. (20)"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(u_ref, y, "k-", label=ref_label)
    ax.plot(u, y, "o", ms=4, label="sphflume (time-averaged)")
    for name, vals in (extra or {}).items():
        ax.plot(vals, y, "--", label=name)
    ax.set_xlabel("u (m/s)")
    ax.set_ylabel("y above the bed (m)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    atomic_write(path, lambda p: fig.savefig(p, dpi=120, format="png"), ".png")
    plt.close(fig)


def plot_particles(path, parts, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    act = parts.physical()
    x, y = parts.pos[act, 0], parts.pos[act, 1]
    span = max(x.max() - x.min(), 1e-9) / max(y.max() - y.min(), 1e-9)
    fig, ax = plt.subplots(figsize=(min(4 + 2.5 * span, 24), 4))
    b = (np.arange(parts.n) < parts.n_boundary)[act]
    speed = np.hypot(*parts.vel[act].T)
    ax.scatter(x[b], y[b], s=1, c="0.6", lw=0)
    sc = ax.scatter(x[~b], y[~b], s=2, c=speed[~b], cmap="viridis", lw=0)
    fig.colorbar(sc, ax=ax, label="speed (m/s)", fraction=0.03)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    atomic_write(path, lambda p: fig.savefig(p, dpi=110, format="png"), ".png")
    plt.close(fig)
