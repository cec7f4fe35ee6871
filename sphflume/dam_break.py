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

from .particles import FLUID, WALL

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

# Buchner, B. (2002), Green water on ship-type offshore structures, PhD thesis, TU Delft:
# MARIN's 2D dam break (Zhou et al. 1999, the set-up of Colagrossi & Landrini 2003 and of
# Marrone et al. 2011), a column 2H wide and H = 0.6 m high in a tank 5.366 H long; the
# pressure on the far wall at y = 0.16 m (0.267 H), as (t sqrt(g / H), p / (rho g H)),
# digitised by the TrixiParticles.jl project (validation/dam_break_2d).
BUCHNER = np.array([
    [2.025, -0.018], [2.063, 0.021], [2.124, -0.022], [2.168, 0.011], [2.250, -0.020],
    [2.272, 0.010], [2.426, -0.015], [2.473, 0.077], [2.491, 0.154], [2.553, 0.265], [2.616,
    0.371], [2.623, 0.463], [2.650, 0.562], [2.672, 0.605], [2.689, 0.662], [2.774, 0.687],
    [2.835, 0.672], [2.903, 0.661], [2.961, 0.646], [3.022, 0.643], [3.025, 0.601], [3.132,
    0.579], [3.193, 0.564], [3.231, 0.546], [3.368, 0.541], [3.520, 0.545], [3.679, 0.541],
    [3.905, 0.544], [4.060, 0.556], [4.223, 0.558], [4.355, 0.555], [4.453, 0.551], [4.570,
    0.543], [4.720, 0.538], [4.817, 0.517], [4.917, 0.513], [5.038, 0.514], [5.159, 0.514],
    [5.304, 0.526], [5.341, 0.543], [5.445, 0.549], [5.535, 0.569], [5.586, 0.588], [5.615,
    0.607], [5.692, 0.633], [5.750, 0.656], [5.781, 0.675], [5.787, 0.691], [5.806, 0.716],
    [5.814, 0.832], [5.816, 0.742], [5.825, 0.765], [5.833, 0.877], [5.836, 0.860], [5.869,
    0.839], [5.882, 0.798], [5.904, 0.765], [5.921, 0.724], [5.937, 0.679], [5.968, 0.648],
    [6.042, 0.609], [6.051, 0.579], [6.103, 0.557], [6.150, 0.543], [6.222, 0.556], [6.280,
    0.581], [6.315, 0.606], [6.320, 0.618], [6.360, 0.562], [6.370, 0.594], [6.389, 0.546],
    [6.411, 0.519], [6.423, 0.497], [6.518, 0.485], [6.561, 0.468], [6.623, 0.492], [6.654,
    0.502], [6.707, 0.522], [6.742, 0.539], [6.758, 0.476], [6.772, 0.548], [6.794, 0.511],
    [6.813, 0.473], [6.880, 0.417], [6.888, 0.458], [6.912, 0.432], [6.935, 0.405], [7.001,
    0.438], [7.025, 0.448], [7.061, 0.468], [7.109, 0.493], [7.127, 0.505], [7.147, 0.452],
    [7.158, 0.476], [7.183, 0.440], [7.232, 0.437], [7.257, 0.416], [7.299, 0.416]])
BUCHNER_SET_UP = dict(width_over_height=2.0, tank_over_height=5.366, probe_over_height=0.2667)

# summary.json's keys, the figure's labels and the data
REFERENCES = {"martin_moyce_1952": ("Martin & Moyce (1952), n^2 = 2", MARTIN_MOYCE),
               "koshizuka_oka_1996": ("Koshizuka & Oka (1996)", KOSHIZUKA_OKA),
               "koshizuka_oka_1996_mps": ("Koshizuka & Oka (1996), their MPS",
                                          KOSHIZUKA_OKA_MPS)}


def references_apply(height, width):
    """Whether the front's references (all of a column H = 2a) are this column's."""
    return abs(height / width - 2.0) < 0.04


def wall_column(y):
    """front.csv's column of the wall sensor at height y (m)."""
    return f"p_wall_{y:g}m_Pa"


def smoothed(T, P, width):
    """(bin centres, bin means) of P over bins of T `width` wide: a sensor's area and
    sampling average over a wall's single-particle pressures, as this does."""
    edges = np.arange(T[0], T[-1] + width, width)
    k = np.digitize(T, edges) - 1
    n = np.bincount(k, minlength=edges.size)
    keep = n > 0
    mean = np.bincount(k, weights=P, minlength=edges.size)[keep] / n[keep]
    return edges[keep] + 0.5 * width, mean


def wall_records(table, probes, g, H, rho_g_H):
    """{sensor label: (T', p', smoothed T', smoothed p')} of front.csv's sensors at heights
    `probes`, T' = t sqrt(g / H), p' = p / (rho g H), smoothed over bins of 0.05."""
    T = table["t_s"].to_numpy() * np.sqrt(g / H)
    out = {}
    for y in probes:
        P = table[wall_column(y)].to_numpy() / rho_g_H
        out[f"y = {y:g} m"] = (T, P, *smoothed(T, P, 0.05))
    return out


def pressure_measures(T, P):
    """The classic measures of a wall pressure record in (t sqrt(g/H), p / (rho g H)):
    the impact (the first P above 0.1), the first peak (T < 4.5), the plateau's mean
    (3.5 <= T <= 5) and the second peak, of the returning plunger (5.3 <= T <= 6.5)."""
    def peak(lo, hi):
        m = (T >= lo) & (T <= hi)
        return float(P[m].max()) if m.any() else None
    hit = np.flatnonzero(P > 0.1)
    plateau = (T >= 3.5) & (T <= 5.0)
    return dict(impact_T=float(T[hit[0]]) if hit.size else None, first_peak=peak(0, 4.5),
                plateau_mean=float(P[plateau].mean()) if plateau.any() else None,
                second_peak=peak(5.3, 6.5))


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
        self.wall_probes = [float(y) for y in case.output.wall_probes]
        # the far wall's first row, and the sensors' elevations in the flume frame
        self.x_wall_row = self.length + 0.5 * self.dx
        bed = float(geometry.bed_height(np.array([self.length]))[0])
        self.probe_elevations = np.asarray(self.wall_probes) + bed
        self.rho_g_H = float(case.fluid.rho0) * self.g * self.height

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

    def wall_pressure(self, parts):
        """The pressure (Pa) of the downstream wall's first row at output.wall_probes,
        linear in y between its particles: the row the PPE solves, whose pressure holds
        the wall's Neumann condition."""
        row = (parts.kind == WALL) & (np.abs(parts.pos[:, 0] - self.x_wall_row) < 0.25 * self.dx)
        y, p = parts.pos[row, 1], parts.p[row]
        order = np.argsort(y)
        return np.interp(self.probe_elevations, y[order], p[order])

    def rows(self, t, parts):
        """This instant's row of front.csv: the front, and the wall sensors' pressure."""
        z = min(self.front(parts), self.length)
        row = dict(t=t, front_x=z, T=float(self.scale_time(t)), Z=z / self.a)
        if self.wall_probes:
            row.update({wall_column(y): float(p) for y, p in
                        zip(self.wall_probes, self.wall_pressure(parts))})
        return [row]

    def at_wall(self, Z):
        """The first row whose front Z is within 2 dx of the far wall, or None."""
        hit = np.flatnonzero(Z >= (self.length - 2.0 * self.dx) / self.a)
        return int(hit[0]) if hit.size else None

    def compare(self, table):
        """The front against each experiment: at the experiment's times T within the run
        and before the front nears the far wall, the run's Z interpolated in time; the
        mean and largest relative difference (run / experiment - 1) and the points used.
        All three are of a column twice as high as wide: another column has none."""
        if not references_apply(self.height, self.a):
            return {key: None for key in REFERENCES}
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

    def buchner_probe(self):
        """The wall sensor at Buchner's height if the set-up is his (within 2%), or None."""
        H, ref = self.height, BUCHNER_SET_UP
        same = (abs(self.a / H / ref["width_over_height"] - 1) < 0.02
                and abs(self.length / H / ref["tank_over_height"] - 1) < 0.02)
        near = [y for y in self.wall_probes if abs(y - ref["probe_over_height"] * H) < self.dx]
        return near[0] if same and near else None

    def wall_records(self, table):
        """{sensor label: (T', p', smoothed T', smoothed p')} of front.csv's wall sensors."""
        return wall_records(table, self.wall_probes, self.g, self.height, self.rho_g_H)

    def wall_pressure_summary(self, table):
        """Each wall sensor's measures in (t sqrt(g/H), p / (rho g H)), smoothed over
        bins of 0.05, and at Buchner's sensor in his set-up the same measures of his
        record and the RMS difference at his times."""
        out, buchner = [], self.buchner_probe()
        for y, (_, _, Ts, Ps) in zip(self.wall_probes, self.wall_records(table).values()):
            row = dict(y_m=y, smoothing_T=0.05, **pressure_measures(Ts, Ps))
            if y == buchner:
                ref = BUCHNER[BUCHNER[:, 0] <= Ts[-1]]
                rms = np.sqrt(np.mean((np.interp(ref[:, 0], Ts, Ps) - ref[:, 1]) ** 2))
                row["buchner_2002"] = dict(
                    source="Buchner (2002), MARIN's dam break, y = 0.16 m of H = 0.6 m",
                    points=int(ref.shape[0]), rms_difference=float(rms),
                    **pressure_measures(BUCHNER[:, 0], BUCHNER[:, 1]))
            out.append(row)
        return out

    def summary(self, table):
        """summary.json's `dam_break`: the column, when the front met the far wall, the
        front against the experiments and Koshizuka & Oka's MPS, and the wall sensors."""
        hit = self.at_wall(table["Z"].to_numpy())
        return dict(column_width_m=self.a, column_height_m=self.height,
                    height_over_width=self.height / self.a,
                    front_at_wall_t_s=None if hit is None else float(table["t_s"].iloc[hit]),
                    front_at_wall_T=None if hit is None else float(table["T"].iloc[hit]),
                    front_rule="edge of the fluid within 2 dx of the bed (ended by a gap over 4 dx), + dx/2",
                    references=self.compare(table),
                    wall_pressure=self.wall_pressure_summary(table))
