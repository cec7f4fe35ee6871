"""The weirs (cases/weir.toml, broad-crested; a thin plate, sharp-crested): the crest read
from the bed, the gauges and the discharge coefficients of q = C_d (2/3)^(3/2) g^(1/2)
H1^(3/2) and, over a thin plate, q = C_e (2/3) (2g)^(1/2) h^(3/2)."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from sphflume import case as C
from sphflume.runner import run
from sphflume.weir import Weir, crest, rehbock

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "weir.toml"
BLOCK = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.1], [1.5, 0.1], [1.5, 0.0], [2.5, 0.0]]


def test_the_crest_is_the_raised_flat_segment():
    assert crest(BLOCK) == (1.0, 1.5, 0.1)
    ramp = [[0.0, 0.0], [0.5, 0.0], [0.7, 0.05], [0.9, 0.05], [1.2, 0.0], [2.0, 0.0]]
    assert crest(ramp) == (0.7, 0.9, 0.05)
    trench = [[0.0, 0.0], [1.0, 0.0], [1.5, -0.1], [2.0, -0.1], [2.5, 0.0], [3.0, 0.0]]
    assert crest(trench) is None and crest([[0.0, 0.0], [1.0, 0.0]]) is None


def _levels(eta_up, q, eta_crest):
    xs = np.arange(0.02, 2.5, 0.04)
    eta = np.where(xs < 1.0, eta_up, np.where(xs < 1.5, eta_crest, 0.08))
    return pd.DataFrame({"t_s": 10.0, "x_m": xs, "eta_m": eta, "q_m2_per_s": q})


def test_an_ideal_weir_has_a_coefficient_of_one():
    """Critical flow over the crest without losses: q = (2/3)^(3/2) g^(1/2) H1^(3/2) with
    H1 the approach's energy head over the crest."""
    geo = SimpleNamespace(poly=np.array(BLOCK), bed_height=lambda x: np.zeros_like(x))
    weir = Weir(SimpleNamespace(fluid=SimpleNamespace(gravity=9.81)), geo)
    assert weir.x_approach == pytest.approx(0.6)
    h1, q_ideal = 0.162, 0.0226
    for _ in range(50):  # the q whose own approach velocity head gives it
        H1 = (h1 - 0.1) + (q_ideal / h1) ** 2 / (2 * 9.81)
        q_ideal = (2 / 3) ** 1.5 * np.sqrt(9.81) * H1 ** 1.5
    s = weir.summary(_levels(h1, q_ideal, 0.1 + 2 / 3 * H1))
    assert s["discharge_coefficient"] == pytest.approx(1.0, rel=1e-9)
    assert s["crest_depth_m"] == pytest.approx(s["critical_depth_m"], rel=1e-9)
    assert s["bos_1989"]["discharge_coefficient"] == 0.848  # H1 / L = 0.13: in its range
    assert s["bos_1989"]["ratio"] == pytest.approx(1 / 0.848)


PLATE = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.1], [1.02, 0.1], [1.02, 0.0], [2.0, 0.0]]


def test_a_thin_plate_is_measured_as_a_sharp_crested_weir():
    """H1 / L > 1.5: q = C_e (2/3) (2g)^(1/2) h^(3/2) beside Rehbock's 0.611 + 0.08 h / P;
    a broad crest (H1 / L = 0.13 above) gets no such entry."""
    geo = SimpleNamespace(poly=np.array(PLATE), bed_height=lambda x: np.zeros_like(x))
    weir = Weir(SimpleNamespace(fluid=SimpleNamespace(gravity=9.81)), geo)
    h, P = 0.05, 0.1
    q = rehbock(h, P) * (2 / 3) * np.sqrt(2 * 9.81) * h ** 1.5
    xs = np.arange(0.01, 2.0, 0.02)
    table = pd.DataFrame({"t_s": 10.0, "x_m": xs, "eta_m": np.where(xs < 1.0, P + h, 0.05),
                          "q_m2_per_s": q})
    s = weir.summary(table)
    assert rehbock(h, P) == pytest.approx(0.651)
    assert s["head_m"] == pytest.approx(h) and s["head_over_crest_length"] > 1.5
    assert s["sharp_crested"]["discharge_coefficient"] == pytest.approx(0.651, rel=1e-9)
    assert s["sharp_crested"]["ratio"] == pytest.approx(1.0, rel=1e-9)
    assert s["bos_1989"]["discharge_coefficient"] is None
    block = Weir(SimpleNamespace(fluid=SimpleNamespace(gravity=9.81)),
                 SimpleNamespace(poly=np.array(BLOCK), bed_height=lambda x: np.zeros_like(x)))
    assert block.summary(_levels(0.162, 0.0226, 0.137))["sharp_crested"] is None


def test_no_weir_in_a_flat_channel():
    c = C.load(ROOT / "cases" / "laminar-d010.toml")
    assert Weir.of(c, SimpleNamespace(poly=np.array([[0.0, 0.0], [4.0, 0.0]]))) is None


@pytest.mark.slow
def test_the_weir_passes_its_flow_through_critical_depth(tmp_path):
    """The shipped weir (dx = 0.01, 20 s, the window 12-20 s), measured 2026-12-25 at
    4b04a2a: C_d = 0.795 (Bos's 0.848), q over the crest 1.015 of the feed, the crest's
    middle 1.23 y_c deep (above critical: the critical section lies towards the crest's
    downstream end)."""
    s = run(C.load(CASE, ["output.vtu=false"]), tmp_path, quiet=True)
    assert s["status"] == "finished" and s["particles_lost"] == 0
    w = s["weir"]
    assert w["crest_height_m"] == 0.1 and w["crest_length_m"] == 0.5
    assert 0.72 < w["discharge_coefficient"] < 0.86
    assert abs(w["discharge_m2_per_s"] / 0.02256 - 1) < 0.05
    assert 1.0 < w["crest_depth_m"] / w["critical_depth_m"] < 1.5
