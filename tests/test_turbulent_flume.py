"""A shortened turbulent flume (cases/turbulent-d010.toml, 1 m at dx = 0.0125, 0.5 s, from
the paper's plug):
the SPS term and the mirror bed each leave a mark that a switched-off model cannot."""

from pathlib import Path

import pytest

from sphflume import case as C
from sphflume.particles import FLUID
from sphflume.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]


U_FEED = 0.54
DX = 0.0125


def _near_bed_u(*over):
    c = C.load(ROOT / "cases" / "turbulent-d010.toml",
               [f"numerics.dx={DX}", "flume.length=1.0", f"flow.feed_velocity={U_FEED}",
                # the paper's plug from the piston: every bed's drag marks the same plug
                "inflow.treatment=piston", "flow.inflow_profile=uniform", "flow.start=plug",
                *over])
    sim = Simulation(c)
    while sim.t < 0.5 - 1e-9:
        sim.step()
    P = sim.parts
    f = (P.kind == FLUID) & (P.pos[:, 0] > 0.3) & (P.pos[:, 0] < 0.9)
    bed = f & (P.pos[:, 1] < DX)
    return float(P.vel[bed, 0].mean()), sim


@pytest.fixture(scope="module")
def runs():
    return {k: _near_bed_u(*v) for k, v in {
        "sps": ["turbulence.model=sps"], "none": ["turbulence.model=none"],
        "mirror": ["bed.treatment=mirror"],
        "wall-function": ["bed.treatment=mirror", "bed.wall_function=log-law"]}.items()}


@pytest.mark.slow
def test_sps_adds_the_bed_drag(runs):
    """Next to the fixed bed the SPS eddy viscosity ((Cs dx)^2 |S| ~ 4e-5 m^2/s, 40 nu0)
    slows the first row: measured 0.530 m/s with SPS, 0.542 m/s without, after 0.5 s."""
    u_sps, sim = runs["sps"]
    u_none, _ = runs["none"]
    assert u_none - u_sps > 0.006
    assert sim.turbulence.nu_t.max() > 20 * sim.case.fluid.nu


def test_free_slip_mirror_bed_has_no_drag(runs):
    """The free-slip mirror bed leaves the first row at the feed velocity (it gains
    g S0 t = 3 mm/s; measured 0.543 m/s), 2.4% faster than over the fixed bed with SPS."""
    u_mirror, sim = runs["mirror"]
    u_sps, _ = runs["sps"]
    assert u_mirror > U_FEED - 0.002
    assert u_mirror - u_sps > 0.006
    assert sim.bed.idx.size > 0


def test_wall_function_brakes_the_mirror_bed(runs):
    """bed.wall_function = 'log-law' puts the smooth-wall stress rho u*^2 on the free-slip
    mirror bed: the first row slows from the feed velocity (measured: 0.543 m/s free slip,
    0.512 m/s with the wall function after 0.5 s), which a switched-off wall function
    or a lost sign cannot give."""
    u_wf, sim = runs["wall-function"]
    u_mirror, _ = runs["mirror"]
    assert u_mirror - u_wf > 0.01
    assert sim.bed.wall_function


@pytest.fixture(scope="module")
def budgets(tmp_path_factory):
    """The log-law-fed mirror flume (cases/mirror-d010.toml) at dx = 0.0125, 1 m, 2 s,
    with the particle-scale SPS and with the mixing length; the shear-stress budget over
    0.3-0.8 m from the snapshots at 1-2 s."""
    from sphflume.post.run_folder import stress_budget
    from sphflume.runner import run
    out = {}
    for model in ("sps", "mixing-length"):
        d = tmp_path_factory.mktemp(model)
        c = C.load(ROOT / "cases" / "mirror-d010.toml",
                   [f"numerics.dx={DX}", "flume.length=1.0", "output.section=0.8", "run.t_end=2",
                    "output.average_window=1", "output.interval=0.5",
                    f"turbulence.model={model}"])
        run(c, d, quiet=True)
        out[model] = stress_budget(d, t0=1.0, reach=0.5)
    return out


@pytest.mark.slow
def test_mixing_length_carries_the_uniform_flow_stress(budgets):
    """A uniform flow carries g S0 (d - y) at every height. The SPS of eq. (4), whose
    length is the particle's Cs dx, carries a small share of it (dx = 0.005: 0.5%,
    `sphflume budget`), so the flow away from the bed feels no bed and accelerates;
    the mixing length carries most of it (measured: SPS 2.8%, mixing length 83%)."""
    f_sps = budgets["sps"][1]["carried_fraction"]
    f_ml = budgets["mixing-length"][1]["carried_fraction"]
    assert f_sps < 0.3, f_sps
    assert 0.6 < f_ml < 1.4, f_ml
    b = budgets["mixing-length"][0]
    # the eddy term carries it, not the resolved fluctuations or nu0
    core = slice(2, -2)
    assert b["sps"][core].sum() > 5 * abs(b["reynolds"][core].sum())
    assert b["sps"][core].sum() > 20 * b["viscous"][core].sum()


@pytest.fixture(scope="module")
def beds(tmp_path_factory):
    """cases/loglaw-d010.toml (mixing length, mirror bed, log-law wall function, the law
    of the wall fed and started) at dx = 0.0125, 1 m, 2 s, on a smooth bed and on a fully
    rough one (k_s = 5 mm, k_s+ = 124): (case, summary, y, u) each."""
    import numpy as np

    from sphflume.runner import run
    out = {}
    for ks in (0.0, 0.005):
        d = tmp_path_factory.mktemp(f"ks{ks}")
        c = C.load(ROOT / "cases" / "loglaw-d010.toml",
                   [f"numerics.dx={DX}", "flume.length=1.0", "output.section=0.8", "run.t_end=2",
                    "output.average_window=1", "output.interval=0.5", "output.vtu=false",
                    f"bed.roughness={ks}"])
        s = run(c, d, quiet=True)
        p = np.genfromtxt(d / "profile.csv", delimiter=",", names=True)
        out[ks] = (c, s, p["y_m"], p["u_m_per_s"])
    return out


@pytest.mark.slow
def test_a_rough_bed_holds_the_rough_law_of_the_wall(beds):
    """Over the rough bed the section (x = 0.8 m, 1-2 s) keeps the rough law
    u* ln(30 y/k_s)/kappa it was fed (measured L2 2.0%; 41% from the smooth law), the
    smooth bed the smooth law (1.4%; 63% from the rough law): the wall function's stress,
    the mixing length's undamped rough wall and the inflow all follow bed.roughness."""
    from sphflume.hydraulics import log_law_profile
    from sphflume.post.profiles import profile_errors
    for ks, other in ((0.005, 0.0), (0.0, 0.005)):
        c, s, y, u = beds[ks]
        assert s["particles_lost"] == 0 and s["particle_balance"] == 0
        assert s["profile_l2_error_log_law"] < 0.04
        assert profile_errors(u, log_law_profile(y, c.u_star, c.fluid.nu, other))[0] > 0.3
    assert beds[0.005][0].flow.feed_velocity < 0.65 * beds[0.0][0].flow.feed_velocity
