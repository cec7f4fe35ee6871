"""The dam break (cases/dam-break.toml at dx = 0.01 m): the surge front against the
experiments of Martin & Moyce (1952) and Koshizuka & Oka (1996), the front's rule, the
case's rules, and the wall contact (numerics.leak = 'reflect') it runs with."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
import scipy.sparse as sp

from sphflume import case as C
from sphflume.dam_break import DamBreak
from sphflume.particles import FLUID, WALL
from sphflume.pressure.assembly import DIRICHLET, UNKNOWN, untied
from sphflume.runner import run
from sphflume.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "dam-break.toml"
KO, MM = "koshizuka_oka_1996", "martin_moyce_1952"


@pytest.fixture(scope="module")
def collapse(tmp_path_factory):
    out = tmp_path_factory.mktemp("dam")
    s = run(C.load(CASE, ["numerics.dx=0.01", "output.vtu=false"]), out, quiet=True)
    return s, pd.read_csv(out / "front.csv")


def test_front_runs_ahead_of_the_experiments_as_particle_methods_do(collapse):
    s, _ = collapse
    assert s["status"] == "finished" and s["particles_lost"] == 0
    ex = s["dam_break"]["references"]
    # measured at dx = 0.01: +7.5% (K&O, 7 points), +10.5% (M&M, 4 points) on average;
    # K&O's own MPS runs about as far ahead (Z = 3.00 at T = 2.28 against 2.62 measured)
    assert ex[KO]["points"] >= 6 and ex[MM]["points"] >= 3
    for name in (KO, MM):
        assert 0.0 < ex[name]["mean_relative_difference"] < 0.15
        assert abs(ex[name]["max_relative_difference"]) < 0.25
    # the front meets the far wall (4a away) at T = 3.0 (measured 3.04)
    assert 2.7 < s["dam_break"]["front_at_wall_T"] < 3.3


def test_front_starts_at_the_column_and_advances(collapse):
    _, front = collapse
    assert front["t_s"].iloc[0] == 0.0
    assert abs(front["Z"].iloc[0] - 1.0) < 0.05  # the column's face, a = 0.146 m
    # the surge only advances until it meets the wall (by less than dx back at most)
    free = front[front["Z"] < front["Z"].max()]
    assert np.diff(free["front_x_m"]).min() > -0.01
    assert list(front.columns) == ["t_s", "front_x_m", "T", "Z"]


def _case(**flow):
    sets = [f"flow.{k}={v}" for k, v in flow.items()]
    return C.load(CASE, sets)


def test_front_rule_ignores_a_droplet_beyond_a_gap():
    c = _case()
    geo = SimpleNamespace(depth=0.29, bed_height=lambda x: np.zeros_like(x))
    dam = DamBreak(c, geo)
    x = np.r_[np.arange(0.0025, 0.30, 0.005), 0.40, 0.1]  # a droplet at 0.40, one up high
    y = np.r_[np.full(60, 0.0025), 0.0025, 0.2]
    parts = SimpleNamespace(kind=np.full(x.size, FLUID), pos=np.column_stack([x, y]))
    assert dam.front(parts) == pytest.approx(0.2975 + 0.0025)


@pytest.mark.parametrize("sets, says", [
    (["flume.type=channel", "flume.length=1.0"], "needs flume.type = 'tank'"),
    (["flow.column_width=0.6"], "below flume.length"),
    (["flow.column_width=0.01"], "at least 4 dx"),
    (["flow.wave_amplitude=0.01"], "flow.wave_amplitude = 0"),
])
def test_bad_columns_are_refused_by_name(sets, says):
    with pytest.raises(C.CaseError, match=says) as e:
        C.load(CASE, sets)
    assert e.value.key.startswith("flow.column_width")


def test_column_height_replaces_the_depth_and_needs_a_column():
    assert C.load(CASE, ["flow.column_height=0.2"]).flow.depth == 0.2
    with pytest.raises(C.CaseError, match="needs flow.column_width"):
        C.load(ROOT / "cases" / "still-water.toml", ["flow.column_height=0.2"])


def test_reflect_puts_a_leaked_particle_back_across_the_wall_row():
    sim = Simulation(C.load(ROOT / "cases" / "still-water.toml",
                            ["numerics.dx=0.02", "numerics.leak=reflect"]))
    P = sim.parts
    f = np.flatnonzero(P.kind == FLUID)
    a, b = f[0], f[1]
    P.pos[a] = [0.2, -0.013]  # 3 mm below the bed's wall row (its centre at -0.01)
    P.vel[a] = [0.1, -0.5]
    P.pos[b] = [0.4 + 0.013, 0.1]  # 3 mm behind the downstream wall row (x = 0.41)
    P.vel[b] = [0.7, 0.2]
    sim.remove_escaped()
    assert P.pos[a] == pytest.approx([0.2, -0.007])
    assert P.vel[a] == pytest.approx([0.1, 0.0])  # its velocity into the bed stopped
    assert P.pos[b] == pytest.approx([0.407, 0.1])
    assert P.vel[b] == pytest.approx([0.0, 0.2])
    assert sim.reflected == 2 and sim.lost == 0


def test_untied_finds_a_group_with_no_known_neighbour():
    # rows 0-1: row 0 tied to a Dirichlet row (2), whose column the assembly moved to the
    # right-hand side (its coupling stays in the diagonal); rows 3-4 coupled only to each
    # other, so they sum to zero
    A = sp.csr_matrix(np.array([[2.0, -1, 0, 0, 0], [-1, 1, 0, 0, 0], [0, 0, 1, 0, 0],
                                [0, 0, 0, 1, -1], [0, 0, 0, -1, 1]]))
    role = np.array([UNKNOWN, UNKNOWN, DIRICHLET, UNKNOWN, UNKNOWN], np.int8)
    assert untied(A, role).tolist() == [3, 4]
    assert WALL != FLUID
