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
    ("numerics.reorder_every=-1", "numerics.reorder_every"),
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
    assert any("bed.treatment = 'mirror'" in w for w in C.warnings_for(c))
    assert not any("mixing-length" in w for w in C.warnings_for(C.load(ROOT / "cases" / "loglaw-d010.toml")))
