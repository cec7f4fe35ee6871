"""A dam break: a water column a wide and H high at the upstream wall of a dry tank,
released at t = 0. Its surge front along the bed, z(t), is the classic measure of the
collapse, compared in the variables of Martin & Moyce (1952), Z = z / a against
T = t sqrt(2 g / a), with their experiment for a column of H = 2a (n^2 = 2), with
Koshizuka & Oka (1996)'s for the same ratio, and with the front of Koshizuka & Oka's own
particle (MPS) computation.

The front is the edge of the fluid whose particle centres lie within 2 dx of the bed:
from the upstream wall, the last such particle before a gap wider than 4 dx along x (two kernel radii; a
droplet thrown ahead of the surge is not the surge), plus dx / 2 (the particle's volume
reaches that far). After the front reaches the downstream wall it stays there, so the
comparison ends where the front comes within 2 dx of that wall."""

import numpy as np

from .particles import FLUID

# Martin, J. C. & Moyce, W. J. (1952), Phil. Trans. R. Soc. Lond. A 244, 312-324, Fig. 3:
# n^2 = 2, a = 2.25 in; (T = t sqrt(2 g / a), Z = z / a), as digitised by the PySPH project
# (pysph/examples/db_exp_data.py).
MARTIN_MOYCE = np.array([
    [0.832, 1.217], [1.219, 1.474], [1.997, 2.292], [2.547, 2.995], [3.345, 4.134],
    [4.034, 4.944], [4.418, 5.881], [5.091, 6.980], [5.685, 7.945], [6.306, 8.966],
    [6.822, 9.986], [7.439, 10.963], [8.031, 11.977], [8.633, 13.005], [9.237, 13.970]])

# Koshizuka, S. & Oka, Y. (1996), Nucl. Sci. Eng. 123, 421-434: the experiment of their
# Fig. 8 (a = 0.146 m, H = 2a), in the same variables and digitisation.
KOSHIZUKA_OKA = np.array([
    [0.0, 1.000], [0.381, 1.111], [0.769, 1.252], [1.153, 1.505], [1.537, 1.892],
    [1.935, 2.241], [2.323, 2.615], [2.719, 3.003], [3.096, 3.624]])

# Their own MPS computation of the same collapse (Fig. 8), the same digitisation: a
# particle method's front beside the experiments
KOSHIZUKA_OKA_MPS = np.array([
    [0.0, 1.002], [0.227, 1.019], [0.416, 1.091], [0.591, 1.205], [0.778, 1.351],
    [0.958, 1.512], [1.095, 1.637], [1.226, 1.771], [1.381, 1.931], [1.536, 2.100],
    [1.684, 2.268], [1.858, 2.480], [2.043, 2.707], [2.278, 3.004], [2.451, 3.251],
    [2.604, 3.481], [2.752, 3.700], [2.943, 3.997]])

# summary.json's keys, the figure's labels and the data
REFERENCES = {"martin_moyce_1952": ("Martin & Moyce (1952), n^2 = 2", MARTIN_MOYCE),
               "koshizuka_oka_1996": ("Koshizuka & Oka (1996)", KOSHIZUKA_OKA),
               "koshizuka_oka_1996_mps": ("Koshizuka & Oka (1996), their MPS",
                                          KOSHIZUKA_OKA_MPS)}


class DamBreak:
    """The collapse of a column a = flow.column_width wide, H = flow.depth high, in a
    tank of length L = flume.length."""

    key, file = "front", "front.csv"  # the runner's per-step record and its table

    def __init__(self, case, geometry):
        self.a = float(case.flow.column_width)
        self.height = float(geometry.depth)
        self.length = float(case.flume.length)
        self.dx = float(case.numerics.dx)
        self.g = float(case.fluid.gravity)
        self.geometry = geometry

    def scale_time(self, t):
        """T = t sqrt(2 g / a)."""
        return np.asarray(t, float) * np.sqrt(2.0 * self.g / self.a)

    def front(self, parts):
        """The surge front z (m): the edge of the fluid within 2 dx of the bed, plus dx / 2."""
        f = parts.kind == FLUID
        x, y = parts.pos[f, 0], parts.pos[f, 1]
        xs = np.sort(x[y - self.geometry.bed_height(x) < 2.0 * self.dx])
        if not xs.size:
            return float("nan")
        # the surge's edge: the first gap wider than 4 dx ends it (droplets beyond)
        gap = np.flatnonzero(np.diff(xs) > 4.0 * self.dx)
        return float((xs[gap[0]] if gap.size else xs[-1]) + 0.5 * self.dx)

    def rows(self, t, parts):
        """This instant's row of front.csv."""
        z = min(self.front(parts), self.length)
        return [dict(t=t, front_x=z, T=float(self.scale_time(t)), Z=z / self.a)]

    def at_wall(self, Z):
        """The first row whose front Z is within 2 dx of the far wall, or None."""
        hit = np.flatnonzero(Z >= (self.length - 2.0 * self.dx) / self.a)
        return int(hit[0]) if hit.size else None

    def compare(self, table):
        """The front against each experiment: at the experiment's times T within the run
        and before the front nears the far wall, the run's Z interpolated in time; the
        mean and largest relative difference (run / experiment - 1) and the points used."""
        T, Z = table["T"].to_numpy(), table["Z"].to_numpy()
        hit = self.at_wall(Z)
        T_free = T[-1] if hit is None else T[hit]  # the surge runs free until then
        out = {}
        for key, (label, data) in REFERENCES.items():
            use = data[(data[:, 0] > 0) & (data[:, 0] <= T_free)]
            if not use.size:
                out[key] = None
                continue
            rel = np.interp(use[:, 0], T, Z) / use[:, 1] - 1.0
            out[key] = dict(source=label, points=int(use.shape[0]),
                             mean_relative_difference=float(rel.mean()),
                             max_relative_difference=float(rel[np.argmax(np.abs(rel))]),
                             T_max=float(use[-1, 0]))
        return out

    def summary(self, table):
        """summary.json's `dam_break`: the column, when the front met the far wall, and
        the front against the experiments and Koshizuka & Oka's MPS."""
        hit = self.at_wall(table["Z"].to_numpy())
        return dict(column_width_m=self.a, column_height_m=self.height,
                    height_over_width=self.height / self.a,
                    front_at_wall_t_s=None if hit is None else float(table["t_s"].iloc[hit]),
                    front_at_wall_T=None if hit is None else float(table["T"].iloc[hit]),
                    front_rule="edge of the fluid within 2 dx of the bed (ended by a gap over 4 dx), + dx/2",
                    references=self.compare(table))
