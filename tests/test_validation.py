"""Long validation runs (pytest -m validation): the paper's laminar cases at dx = 0.005 m
run to a steady profile and compared with eq. (20). Each takes an hour or more on 2 cores."""

from pathlib import Path

import numpy as np
import pytest

from sphflume import case as C
from sphflume.runner import run

ROOT = Path(__file__).resolve().parents[1]


pytestmark = pytest.mark.validation


@pytest.mark.parametrize("name", ["laminar-d010", "laminar-d020"])
def test_laminar_profile_matches_eq20(name, tmp_path):
    c = C.load(ROOT / "cases" / f"{name}.toml", ["output.vtu=false"])
    s = run(c, tmp_path, quiet=True)
    assert s["status"] == "finished"
    assert s["particle_balance"] == 0
    # steadiness: the instantaneous error changed by less than 1% (absolute) over the last
    # quarter of the run
    h = np.genfromtxt(tmp_path / "history.csv", delimiter=",", names=True)
    late = h["l2_error"][h["t_s"] >= 0.75 * c.run.t_end]
    assert late.max() - late.min() < 0.01
    assert s["profile_l2_error"] <= 0.03


def test_still_water_meets_the_rest_criterion(tmp_path):
    c = C.load(ROOT / "cases" / "still-water.toml", ["output.vtu=false"])
    s = run(c, tmp_path, quiet=True)
    assert abs(s["bottom_pressure_ratio"] - 1) < 0.02
    assert s["speed_max_over_sqrt_gH"] < 0.01
