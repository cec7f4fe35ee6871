"""Case files: validation, overrides, derived defaults, and the CLI's bad-input path."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sphflume import case as C
from sphflume.free_surface import FreeSurface
from sphflume.hydraulics import development_length

ROOT = Path(__file__).resolve().parents[1]


def test_shipped_cases_validate():
    for f in sorted((ROOT / "cases").glob("*.toml")):
        c = C.load(f)
        assert c.case.name == f.stem


def test_laminar_defaults_are_derived():
    c = C.load(ROOT / "cases" / "laminar-d010.toml")
    assert c.u_max == pytest.approx(9.81 * 4e-4 * 0.01 / 2e-4)
    assert c.flow.feed_velocity == pytest.approx(2 / 3 * c.u_max)
    ldev = development_length(0.1, c.flow.feed_velocity, 1e-4)
    assert ldev == pytest.approx(2.33, abs=0.01)  # Durst et al. (2005): about 2.3 m
    assert c.flume.length == pytest.approx(ldev + 1.2, abs=0.005)
    assert c.output.section == pytest.approx(c.flume.length - 0.6)


def test_overrides():
    c = C.load(ROOT / "cases" / "laminar-d010.toml",
               ["flow.depth=0.15", "numerics.dt=auto", "numerics.dt=2e-4", "case.name=x"])
    assert c.flow.depth == 0.15 and c.numerics.dt == 2e-4 and c.case.name == "x"


@pytest.mark.parametrize("override, key", [
    ("flow.depth=-1", "flow.depth"),
    ("flow.depth=0.6", "flow.depth"),
    ("numerics.dx=0.05", "numerics.dx"),
    ("numerics.dt=fast", "numerics.dt"),
    ("numerics.xsph=yes", "numerics.xsph"),
    ("pressure.solver=gmres", "pressure.solver"),
    ("flow.colour=1", "flow.colour"),
    ("nosuch.key=1", "nosuch"),
    ("flow.depth", "--set"),
    ("output.section=99", "output.section"),
    ("bed.wall_function=log-law", "bed.wall_function"),  # needs the free-slip mirror
    ("bed.roughness=0.01", "bed.roughness"),  # needs the log-law wall function
    ("bed.roughness=-0.01", "bed.roughness"),
    ("numerics.reorder_every=-1", "numerics.reorder_every"),
    ("output.sections=[1.0, 9.0]", "output.sections"),  # past the outflow
    ("output.sections=1.0", "output.sections"),  # not a list
    ("output.probes=[[1.0, -0.01]]", "output.probes"),  # below the bed
    ("output.probes=[[-1.0, 0.05]]", "output.probes"),  # upstream of the inflow
])
def test_bad_values_name_the_field(override, key):
    with pytest.raises(C.CaseError) as e:
        C.load(ROOT / "cases" / "laminar-d010.toml", [override])
    assert e.value.key == key
    assert "\n" not in str(e.value)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "sphflume.cli", *args], capture_output=True,
                          text=True, cwd=ROOT)


def test_cli_bad_input_is_one_line_exit_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[flow\ndepth = ")
    for args in (["run", str(bad)], ["run", "no/such/file.toml"],
                 ["run", "cases/laminar-d010.toml", "--set", "flow.depth=-3"],
                 ["run", "cases/laminar-d010.toml", "--bogus"]):
        r = _cli(*args)
        assert r.returncode == 2, (args, r.stderr)
        assert "Traceback" not in r.stderr
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_docs_list_every_field():
    page = (ROOT / "docs" / "fields.md").read_text()
    assert C.field_table() in page, "docs/fields.md is stale: paste `sphflume fields`"


def test_development_warning_only_for_a_uniform_inflow():
    short = ["output.section=1.0", "flume.length=2.0"]
    c = C.load(ROOT / "cases" / "laminar-d010.toml", short)
    assert any("development zone" in w for w in C.warnings_for(c))
    c = C.load(ROOT / "cases" / "laminar-d010-developed.toml", short)
    assert not C.warnings_for(c)


def test_a_window_before_the_inflow_reaches_the_section_warns():
    """A deeper laminar case gets a longer flume (Re grows as d^3): with the shipped
    t_end the profile window would average the initial fill."""
    c = C.load(ROOT / "cases" / "laminar-d010.toml", ["flow.depth=0.15", "run.t_end=15"])
    assert any("before the inflow's fluid reaches the section" in w for w in C.warnings_for(c))
    for f in sorted((ROOT / "cases").glob("*.toml")):
        assert not any("reaches the section" in w for w in C.warnings_for(C.load(f))), f.name


def test_full_kernel_exception_is_the_mirror_beds_only():
    """The density half of the 'divergence' surface test skips full kernels (div r >= 1.8)
    only with a mirror bed (near-bed voids there); elsewhere the plain rule, since at a
    laminar free surface the exception roughened the surface (measured at dt = 2e-4)."""
    lam = C.load(ROOT / "cases" / "laminar-d010.toml")
    mir = C.load(ROOT / "cases" / "mirror-d010.toml")
    assert lam.pressure.fs_interior_divergence == 3.0
    assert mir.pressure.fs_interior_divergence == 1.8
    over = C.load(ROOT / "cases" / "laminar-d010.toml", ["pressure.fs_interior_divergence=1.9"])
    assert over.pressure.fs_interior_divergence == 1.9
    divr = np.array([1.4, 1.7, 1.85, 1.95, 1.95])
    rho = np.array([990.0, 940.0, 940.0, 940.0, 990.0])
    fluid, solved = np.zeros(5, np.int8), np.ones(5, bool)
    assert FreeSurface(lam).flags(divr, rho, fluid, solved).tolist() == [1, 1, 1, 1, 0]
    assert FreeSurface(mir).flags(divr, rho, fluid, solved).tolist() == [1, 1, 0, 0, 0]


def test_mixing_length_over_the_fixed_wall_warns():
    """The mixing length's first-row stress over a no-slip wall over-drags the flow
    (measured): a warning names the combination and the remedy; the shipped mirror case gets none."""
    c = C.load(ROOT / "cases" / "turbulent-d010.toml", ["turbulence.model=mixing-length"])
    assert any("bed.wall_velocity = 'slip'" in w for w in C.warnings_for(c))
    assert not any("mixing-length" in w for w in C.warnings_for(C.load(ROOT / "cases" / "loglaw-d010.toml")))
    slip = C.load(ROOT / "cases" / "loglaw-d010.toml", ["bed.treatment=dummy",
                                                       "bed.wall_velocity=slip"])
    assert not any("mixing-length" in w for w in C.warnings_for(slip))


@pytest.mark.parametrize("sets, key", [
    (["bed.wall_velocity=slip"], "bed.wall_velocity"),  # the mirror bed slips already
    (["bed.treatment=dummy", "bed.wall_velocity=zero"], "bed.wall_function"),  # no-slip
])
def test_the_wall_function_needs_a_slipping_bed(sets, key):
    with pytest.raises(C.CaseError) as e:
        C.load(ROOT / "cases" / "loglaw-d010.toml", sets)
    assert e.value.key == key and "slip" in str(e.value)


def test_k_epsilon_needs_the_wall_function():
    with pytest.raises(C.CaseError) as e:
        C.load(ROOT / "cases" / "turbulent-d010.toml", ["turbulence.model=k-epsilon"])
    assert e.value.key == "turbulence.model" and "log-law" in str(e.value)
    C.load(ROOT / "cases" / "loglaw-d010.toml", ["turbulence.model=k-epsilon"])


@pytest.mark.parametrize("bed, says", [
    ([[0.1, 0.0], [3.53, 0.0]], "must start at the inflow"),
    ([[0.0, 0.0], [1.0, -0.05], [3.53, 0.0]], "must be flat at the inflow"),
    ([[0.0, 0.0], [1.0, 0.0], [2.0, 0.12], [3.53, 0.0]], "inside the walls"),
    ([[0.0, 0.0], [1.0, 0.0], [2.0, -0.6], [3.53, 0.0]], "inside the walls"),
    ([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], "must end at the outflow"),
])
def test_bed_polyline_checks(bed, says):
    with pytest.raises(C.CaseError, match=says) as e:
        C.load(ROOT / "cases" / "laminar-d010.toml", {"flume.bed": bed, "flume.length": 3.53})
    assert e.value.key == "flume.bed" and "\n" not in str(e.value)


def test_a_bed_polyline_gives_the_length():
    c = C.load(ROOT / "cases" / "laminar-d010.toml",
               {"flume.bed": [[0.0, 0.0], [1.0, 0.0], [1.5, -0.1], [2.5, 0.0]]})
    assert c.flume.length == 2.5


def test_derived_values_meet_the_limits_of_given_ones():
    """A slope that derives a 100+ m flume is refused as a given length would be."""
    with pytest.raises(C.CaseError, match="derived from the development length") as e:
        C.load(ROOT / "cases" / "laminar-d010.toml", {"flume.slope": 0.02})
    assert e.value.key == "flume.length" and "<= 100 m" in str(e.value)


def test_intervals_longer_than_the_run_are_clamped_with_a_warning():
    c = C.load(ROOT / "cases" / "laminar-d010.toml", {"run.t_end": 0.5})
    assert c.output.interval == 0.5
    assert any("output.interval = 1 s is longer than run.t_end" in w for w in C.warnings_for(c))


def test_regime_warnings():
    """A laminar case made turbulent and supercritical by its slope (Re ~ 3,300,
    Fr ~ 3.3) is warned about; the shipped laminar cases are not."""
    c = C.load(ROOT / "cases" / "laminar-d010.toml", {"flume.slope": 0.01, "flume.length": 3.0})
    w = " ".join(C.warnings_for(c))
    assert "above the laminar range" in w and "supercritical" in w
    for name in ("laminar-d010", "laminar-d020", "tutorial"):
        assert not any("laminar range" in x or "supercritical" in x
                       for x in C.warnings_for(C.load(ROOT / "cases" / f"{name}.toml")))


def test_check_is_a_pre_flight(capsys):
    """`sphflume check`: the resolved case with rounded floats, and what it implies."""
    from sphflume.cli import main
    assert main(["check", str(ROOT / "cases" / "laminar-d010.toml")]) == 0
    out = capsys.readouterr().out
    assert "length = 3.53\n" in out and "3.5300000000000002" not in out
    rows = {k.strip(): v for k, v in (line[2:].rsplit("  ", 1) for line in out.splitlines()
                                      if line.startswith("# ") and "  " in line)}
    assert float(rows["Reynolds number U_feed d / nu"].split()[0]) == pytest.approx(130.8, abs=0.1)
    assert int(rows["particles (fluid and boundary)"].split()[0]) > 16000
    # laminar-d010 took 13,427 steps at the default dt_max (2026-12-17)
    assert int(rows["steps"]) == pytest.approx(13427, rel=0.02)
    assert "estimated wall time on 2 cores" in rows


def test_overrides_as_a_dict():
    c = C.load(ROOT / "cases" / "laminar-d010.toml", {"flow": {"depth": 0.15}, "case.name": "x"})
    assert c.flow.depth == 0.15 and c.case.name == "x"
