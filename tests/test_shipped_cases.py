"""Every shipped case, run short and coarse (8 particles over the depth, a 1-m flume,
0.3 s), asserting a number that its distinguishing option decides: with that option
switched off the number falls on the other side of the bound (measured values in each
check's docstring, on and off)."""

from pathlib import Path

import numpy as np
import pytest

from sphflume import case as C
from sphflume.particles import FLUID
from sphflume.simulation import Simulation
from sphflume.standing_wave import StandingWave
from sphflume.step_fields import step_fields

CASES = Path(__file__).resolve().parents[1] / "cases"
T = 0.3


def short_run(name, *over):
    c = C.load(CASES / f"{name}.toml")
    coarse = [f"numerics.dx={c.flow.depth / 8}", "output.vtu=false"]
    if c.flume.type != "tank" and not c.flume.bed:  # a bed polyline keeps its flume
        coarse += ["flume.length=1.0", "output.section=0.6"]
    sim = Simulation(C.load(CASES / f"{name}.toml", coarse + list(over)))
    while sim.t < T - 1e-9:
        sim.step()
    return sim


def first_row_over_feed(sim):
    """Mean u of the first fluid row over 0.3-0.9 m, over U_feed."""
    P, c = sim.parts, sim.case
    sel = ((P.kind == FLUID) & (P.pos[:, 0] > 0.3) & (P.pos[:, 0] < 0.9)
           & (P.pos[:, 1] < c.numerics.dx))
    return float(P.vel[sel, 0].mean() / c.flow.feed_velocity)


def no_slip_bed(sim):
    """The fixed no-slip bed slows the plug's first row (laminar-d010 0.735, laminar-d020
    0.637 of U_feed; over a free-slip mirror bed 1.008, 1.010)."""
    assert first_row_over_feed(sim) < 0.85


def developed_inflow(sim):
    """The developed inflow and start put eq. (20) at the bed: 0.18 of U_feed in the first
    row (1.5 (2 eta - eta^2) at eta = 1/16), against 0.74 from the uniform plug."""
    assert first_row_over_feed(sim) < 0.3


def periodic_box(sim):
    """The periodic flume keeps its water in [0, L), and the density within h of its ends
    is the middle's: 1.0000 of it (pairs found without the period: 0.80)."""
    P, L, h = sim.parts, sim.case.flume.length, sim.h
    f = P.kind == FLUID
    x = P.pos[f, 0]
    assert x.min() >= 0 and x.max() < L
    ends = (x < h) | (x > L - h)
    middle = np.abs(x - L / 2) < h
    assert P.rho[f][ends].mean() / P.rho[f][middle].mean() > 0.99


def still_tank(sim):
    """Still water with hydrostatic splitting stays at rest: max speed 0.0004 sqrt(gH)
    (0.038 with the PPE solving the whole pressure)."""
    f = sim.parts.kind == FLUID
    speed = np.hypot(*sim.parts.vel[f].T).max()
    assert speed < 0.005 * np.sqrt(9.81 * sim.case.flow.depth)


def standing_wave(sim):
    """The first mode rises at the start as linear theory says: A(t) within 10% of
    a sin(omega t) (measured at dx = H/8, t = 0.3 s, a quarter period on: 0.983 of it;
    0 with flow.wave_amplitude = 0)."""
    w = StandingWave(sim.case)
    assert w.amplitude(sim.parts) == pytest.approx(float(w.linear(sim.t)), rel=0.1)


def sps(sim):
    """The SPS eddy viscosity (Cs dx)^2 |S| of the sheared log-law flow at its largest:
    34, 52, 70 nu0 over the fixed wall at d = 0.1, 0.2, 0.4, 6.6-10 nu0 over the mirror
    bed (0 without a turbulence model)."""
    assert sim.turbulence.nu_t.max() > 3 * sim.case.fluid.nu


def mixing_length(sim):
    """The mixing length's nu_T = (kappa y)^2 |S| is the uniform flow's: 272 nu0 at its
    largest (the particle-scale SPS: 6.6 nu0)."""
    assert sim.turbulence.nu_t.max() > 100 * sim.case.fluid.nu


def k_epsilon(sim):
    """k-epsilon's nu_T = C_mu k^2/eps, started from Nezu & Nakagawa's profiles, is the
    uniform flow's (kappa u* D/4 = 1,620 nu0 over the trench's approach): 2,063 nu0 at its
    largest after 0.3 s (the SPS on the same bed: 79 nu0)."""
    assert sim.turbulence.nu_t.max() > 500 * sim.case.fluid.nu


def wall_function(sim):
    """The log-law wall function exerts the smooth-wall stress on the mirror bed: the
    shear force over 0.2-0.8 m is 0.95, 0.97, 0.98 rho u*^2 per metre of bed at d = 0.1,
    0.2, 0.4 (0 on the free-slip mirror)."""
    P = sim.parts
    sim.bed.update_ghosts(P)
    f = step_fields(P, sim.bed, sim.free_surface, sim.h, sim.m, sim.rho0)
    acc = sim.bed.shear_acceleration(P, f.nb, f.vol, sim.case.fluid.nu)
    assert acc is not None
    sel = (P.kind == FLUID) & (P.pos[:, 0] > 0.2) & (P.pos[:, 0] < 0.8)
    stress = (sim.m * np.abs(acc[sel, 0])).sum() / 0.6
    assert stress == pytest.approx(sim.rho0 * sim.case.u_star ** 2, rel=0.15)


def rough_inflow(sim):
    """The rough bed's law of the wall feeds the first row (y = dx/2 = 0.014 m) at
    ln(30 y/k_s)/kappa over its depth mean, 0.62 of U_feed (the smooth law: 0.83); the
    first row holds 0.65 over 0.3-0.9 m after 0.3 s (0.84 with bed.roughness = 0)."""
    assert first_row_over_feed(sim) < 0.72


def dam_break(sim):
    """The released column's surge: after 0.3 s the fastest particle at 1.35 sqrt(g H) and
    the water's mean x at 0.224 m, from 0.073 (with flow.column_width unset the tank is
    full of still water: at rest, its mean x the tank's middle, 0.292 m, from the start)."""
    P, c = sim.parts, sim.case
    f = P.kind == FLUID
    assert np.hypot(*P.vel[f].T).max() > 0.8 * np.sqrt(c.fluid.gravity * c.flow.depth)
    assert 1.2 * c.flow.column_width < P.pos[f, 0].mean() < 0.4 * c.flume.length


def flood_wave(sim):
    """The hydrograph feeds 1.125 q0 at t = 3 s, half way up its rise (1.0 with none), and
    the normal-depth outflow takes the uniform law's discharge at its gauged depth
    (1.0002 q0 after 0.3 s; the level outflow has no rating)."""
    q0 = sim.case.flow.feed_velocity * sim.case.flow.depth
    assert sim.inflow.discharge(3.0) / q0 == pytest.approx(1.125, abs=1e-3)
    rating = sim.case.uniform_discharge(sim.outflow.eta)
    assert sim.outflow.rating is not None and rating / q0 == pytest.approx(1.0, abs=0.02)


def wall_sensor(sim):
    """MARIN's dam break after 0.3 s: the surge (front at 2.0 m, from 1.2) has not met the
    far wall, whose sensor, dry from the start, reads 0 (rho g (H - y) = 4.3 kPa if the
    far wall were started as the column's)."""
    from sphflume.dam_break import DamBreak
    dam = DamBreak(sim.case, sim.geometry)
    assert 1.5 < dam.front(sim.parts) < sim.case.flume.length - 0.3
    assert dam.wall_pressure(sim.parts)[0] == 0.0


def weir_crest(sim):
    """The weir's crest read from the bed (1.0-1.5 m, 0.1 m high), and the water over it
    flowing downstream (after 0.3 s its mean u 0.28 m/s, twice the feed)."""
    from sphflume.weir import Weir
    w = Weir.of(sim.case, sim.geometry)
    assert (w.x0, w.x1, w.P) == (1.0, 1.5, 0.1)
    P = sim.parts
    over = (P.kind == FLUID) & (P.pos[:, 0] > 1.1) & (P.pos[:, 0] < 1.4)
    assert P.vel[over, 0].mean() > 1.5 * sim.case.flow.feed_velocity


def jump_tailwater(sim):
    """The jump's case is recognised (a supercritical feed under a tailwater), and the
    tailgate holds the water back: after 0.3 s the outflow has deleted 8 of the 864
    particles the piston fed (829 with outflow.level at the fed depth)."""
    from sphflume.hydraulic_jump import HydraulicJump
    assert HydraulicJump.of(sim.case, sim.geometry) is not None
    acc = sim.accounting()
    assert acc["particles_deleted"] < 0.5 * acc["particles_created"]


CHECKS = {
    "laminar-d010": [no_slip_bed], "laminar-d020": [no_slip_bed],
    "laminar-d010-developed": [developed_inflow], "tutorial": [developed_inflow],
    "laminar-d020-developed": [developed_inflow], "laminar-d020-periodic": [periodic_box],
    "still-water": [still_tank], "standing-wave": [standing_wave],
    "turbulent-d010": [sps], "turbulent-d020": [sps], "turbulent-d040": [sps],
    "mirror-d010": [sps, wall_function], "mirror-d020": [sps, wall_function],
    "mirror-d040": [sps, wall_function], "loglaw-d010": [mixing_length, wall_function],
    "trench": [k_epsilon, rough_inflow], "trench-1in3": [rough_inflow],
    "trench-1in10": [rough_inflow], "trench-paper": [sps], "dam-break": [dam_break],
    "flood-wave": [flood_wave], "dam-break-pressure": [wall_sensor], "weir": [weir_crest],
    "hydraulic-jump": [jump_tailwater],
}


def test_every_shipped_case_has_a_check():
    assert sorted(CHECKS) == sorted(p.stem for p in CASES.glob("*.toml"))


@pytest.mark.parametrize("name", sorted(CHECKS))
def test_shipped_case_short(name):
    sim = short_run(name)
    acc = sim.accounting()
    assert acc["particle_balance"] == 0 and acc["particles_lost"] == 0
    for check in CHECKS[name]:
        check(sim)


@pytest.mark.parametrize("name, off, check", [
    ("laminar-d010", "bed.treatment=mirror", no_slip_bed),
    ("laminar-d010-developed", "flow.inflow_profile=uniform", developed_inflow),
    ("still-water", "pressure.hydrostatic=false", still_tank),
    ("mirror-d010", "bed.wall_function=none", wall_function),
    ("loglaw-d010", "turbulence.model=sps", mixing_length),
    ("trench", "bed.roughness=0", rough_inflow),
    ("trench", "turbulence.model=sps", k_epsilon),
    ("hydraulic-jump", "outflow.level=0.04", jump_tailwater),
])
def test_the_checks_fail_with_the_option_off(name, off, check):
    over = [off, "flow.start=plug"] if "inflow_profile" in off else [off]
    with pytest.raises(AssertionError):
        check(short_run(name, *over))
