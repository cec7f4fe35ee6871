"""A short, coarse laminar flume: the piston melts, the outflow deletes, the bed
slows the flow, and every particle is accounted for."""

from pathlib import Path

import numpy as np
import pytest

from sphflume import case as C
from sphflume.runner import run

ROOT = Path(__file__).resolve().parents[1]



@pytest.fixture(scope="module")
def flume(tmp_path_factory):
    out = tmp_path_factory.mktemp("flume")
    c = C.load(ROOT / "cases" / "laminar-d010.toml",
               ["numerics.dx=0.0125", "flume.length=1.0", "output.section=0.6", "run.t_end=4.0",
                "output.average_window=1.0", "output.interval=1.0",
                "output.probes=[[0.6, 0.05], [0.3, 0.02]]"])
    return run(c, out, quiet=True), out, c


def test_flume_runs_and_accounts_for_every_particle(flume):
    s, out, c = flume
    assert s["status"] == "finished"
    assert s["particles_created"] > 0 and s["particles_deleted"] > 0
    # fed - removed = change in the domain, to the particle
    assert s["particle_balance"] == 0
    assert (s["particles_initial"] + s["particles_created"] - s["particles_deleted"]
            - s["particles_lost"] == s["particles_now"])
    assert s["mass_in_kg_per_m"] - s["mass_out_kg_per_m"] == pytest.approx(s["mass_change_kg_per_m"])


def test_flume_profile_shape(flume):
    s, out, c = flume
    d = np.genfromtxt(out / "profile.csv", delimiter=",", names=True)
    # the no-slip bed has begun to act: the bottom row is slower than the surface and
    # slower than the feed velocity; the profile grows with height
    assert d["u_m_per_s"][0] < 0.8 * d["u_m_per_s"][-1]
    assert d["u_m_per_s"][0] < c.flow.feed_velocity
    assert np.all(np.diff(d["u_m_per_s"]) > -0.01)
    # discharge through the section within 10% of the piston's
    q = np.sum(d["u_m_per_s"]) * c.numerics.dx
    assert q == pytest.approx(c.flow.feed_velocity * 0.1, rel=0.10)


def test_flume_writes_a_paraview_series(flume):
    s, out, c = flume
    import meshio
    pvd = (out / "particles.pvd").read_text()
    files = [line.split('file="')[1].split('"')[0] for line in pvd.splitlines() if "file=" in line]
    assert len(files) >= 4
    m = meshio.read(out / files[-1])
    assert {"velocity", "pressure", "density", "kind"} <= set(m.point_data)
    assert (out / "profile.png").stat().st_size > 1000


def test_probe_series_is_the_snapshot_it_was_sampled_from(flume):
    """probes.csv at an output time holds the MLS interpolation of that output's
    snapshot at the probe (to the CSV's 6 digits); water_level.csv carries the feed
    discharge U_feed d through the measured reach to 5% once the flow has settled."""
    import pandas as pd

    from sphflume.geometry import build
    from sphflume.post.sampler import ProfileSampler
    s, out, c = flume
    probes = pd.read_csv(out / "probes.csv")
    snap = np.load(out / "snapshots" / "step_00002.npz")
    t = float(snap["t"])
    rows = probes[np.isclose(probes["t_s"], t, rtol=0, atol=1e-9)].sort_values("probe")
    assert len(rows) == 2
    sampler = ProfileSampler(c, *build(c)[1:3])
    vals = sampler.interpolate(snap["kind"], snap["pos"], snap["rho"],
                               np.column_stack([snap["vel"], snap["p"]]),
                               rows[["x_m", "y_m"]].to_numpy())
    got = rows[["u_m_per_s", "v_m_per_s", "p_Pa"]].to_numpy()
    np.testing.assert_allclose(got, vals, rtol=1e-5, atol=1e-6 * np.abs(vals).max())
    levels = pd.read_csv(out / "water_level.csv")
    last = levels[levels["t_s"] == levels["t_s"].max()]
    reach = last[(last["x_m"] > 0.2) & (last["x_m"] < 0.9)]
    assert reach["q_m2_per_s"].mean() == pytest.approx(c.flow.feed_velocity * 0.1, rel=0.05)
    assert reach["eta_m"].mean() == pytest.approx(0.1, abs=0.01)


def test_windows_judge_the_development(flume, capsys):
    """`sphflume windows DIR`: the section profile of each time window from the
    snapshots (t = 1, 2, 3, 4 s here): the flume develops, so each window's error against
    eq. (20) falls (measured 1 s windows: L2 25.7%, 19.9%, 16.4%, 13.4%); bad input exits 2."""
    from sphflume.cli import main
    s, out, c = flume
    assert main(["windows", str(out), "--window", "1"]) == 0
    rows = np.genfromtxt(out / "profile_windows.csv", delimiter=",", names=True)
    assert list(rows["samples"]) == [1, 1, 1, 1]
    assert list(rows["t1_s"]) == [1, 2, 3, 4]
    assert np.all(np.diff(rows["l2"]) < 0), rows["l2"]
    assert rows["u_first_m_per_s"][-1] < rows["u_first_m_per_s"][0]  # the bed slows the first row
    assert np.isnan(rows["change"][0]) and np.all(rows["change"][1:] > 0.005), rows["change"]
    assert "L2" in capsys.readouterr().out
    assert main(["windows", str(out), "--window", "0"]) == 2
    assert main(["windows", str(out / "nothing")]) == 2


def test_budget_of_the_laminar_flume(flume, capsys):
    """`sphflume budget DIR`: the laminar flume's stress is nu0 dU/dy; the resolved
    fluctuations carry next to nothing; bad input exits 2."""
    from sphflume.cli import main
    s, out, c = flume
    assert main(["budget", str(out), "--reach", "0.4"]) == 0
    b = np.genfromtxt(out / "stress_budget.csv", delimiter=",", names=True)
    assert b.size == 8 and np.all(b["samples"] > 0)
    np.testing.assert_allclose(b["uniform_m2_per_s2"], c.gvec[0] * (0.1 - b["y_m"]))
    core = slice(2, -2)
    assert abs(b["reynolds_m2_per_s2"][core].sum()) < 0.05 * b["viscous_m2_per_s2"][core].sum()
    assert np.all(b["sps_m2_per_s2"] == 0)
    assert "uniform flow's shear" in capsys.readouterr().out
    # the summary's share is the default budget's (0.5 m reach, last window); developing
    # from the plug the flume carries less than a uniform flow (measured 41% at 4 s)
    from sphflume.post.run_folder import stress_budget
    assert s["shear_stress_carried"] == round(stress_budget(out)[1]["carried_fraction"], 4)
    assert 0.1 < s["shear_stress_carried"] < 0.9
    assert main(["budget", str(out), "--reach", "-1"]) == 2
    assert main(["budget", str(out), "--t0", "99"]) == 2
    assert main(["budget", str(out / "nothing")]) == 2
