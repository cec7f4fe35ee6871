"""What a new user meets first: shipped cases by name, a quiet Python run that is
quiet, errors in the words of the interface used, a pipe closed early, a probe in
the air, the wall time without the compilation, one error per section, and a study
asked for without Dask."""

import subprocess
import sys

import numba
import numpy as np
import pandas as pd
import pytest

import sphflume
from sphflume import case as C
from sphflume import cli, cli_study
from sphflume.case import shipped
from sphflume.runner import CompileClock, OutputExists
from sphflume.study import engine

SHORT = {"run.t_end": 0.05, "output.vtu": False, "numerics.dx": 0.0125}


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "sphflume.cli", *args], capture_output=True,
                          text=True, **kw)


def test_every_shipped_case_is_listed_and_loads_by_name(capsys):
    assert cli.main(["cases"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert [ln.split()[0] for ln in lines] == shipped.names() and len(lines) >= 16
    for name in shipped.names():
        assert C.load(name).case.name == name
        assert C.load(f"{name}.toml").case.name == name


def test_a_case_is_copied_out_to_edit(tmp_path, capsys):
    assert cli.main(["cases", "copy", "tutorial", str(tmp_path)]) == 0
    assert (tmp_path / "tutorial.toml").read_text() == shipped.path("tutorial").read_text()
    assert cli.main(["cases", "copy", "tutorial", str(tmp_path)]) == 2  # no overwrite
    assert cli.main(["cases", "copy", "no-such-case"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "tutorial" in err[1]


def test_a_quiet_python_run_says_nothing_and_keeps_its_warnings(tmp_path, capfd):
    run = sphflume.run("tutorial", out=tmp_path / "r", overrides=SHORT, quiet=True)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert any("average_window" in w for w in run.summary["warnings"])
    assert "warning: output.average_window" in (tmp_path / "r" / "run.log").read_text()


def test_errors_speak_the_interface_they_came_through(tmp_path):
    sphflume.run("tutorial", out=tmp_path / "r", overrides=SHORT, quiet=True)
    with pytest.raises(OutputExists, match=r"force=True") as e:
        sphflume.run("tutorial", out=tmp_path / "r", overrides=SHORT, quiet=True)
    assert "--" not in str(e.value)
    r = _cli("run", "tutorial", "--out", str(tmp_path / "r"), "--set", "run.t_end=0.05")
    assert r.returncode == 2 and "--force" in r.stderr and "force=True" not in r.stderr
    assert r.stderr.count("\n") == 1


def test_a_pipe_closed_early_ends_without_a_traceback():
    p = subprocess.Popen([sys.executable, "-m", "sphflume.cli", "fields"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.close()  # as `| head` does once it has its lines
    err = p.stderr.read().decode()
    assert p.wait() == 0 and "Traceback" not in err


def test_a_probe_in_the_air_is_named(channel_case):
    c = channel_case(output={"probes": [[0.5, 0.3], [0.5, 0.05]]})
    said = [w for w in C.warnings_for(c) if "output.probes" in w]
    assert len(said) == 1 and "[0.5, 0.3]" in said[0] and "elevation" in said[0]


def test_the_compile_clock_counts_compilation_once():
    clock = CompileClock()
    with numba.core.event.install_listener("numba:compile", clock):
        @numba.njit
        def inner(x):
            return x + 1.0

        @numba.njit
        def outer(x):
            return inner(x) * 2.0

        assert outer(1.0) == 4.0
    assert clock.depth == 0 and 0 < clock.seconds < 60


def test_wall_time_leaves_out_the_compilation_and_one_section_has_one_error(tmp_path):
    s = sphflume.run("tutorial", out=tmp_path / "r", overrides=SHORT, quiet=True).summary
    assert s["compile_time_s"] >= 0 and s["wall_time_s"] > 0
    assert s["sections"][0]["x_m"] == s["profile_section_x_m"]
    assert s["sections"][0]["l2_error"] == s["profile_l2_error"]


def test_a_study_without_dask_names_the_extra(monkeypatch, capsys):
    monkeypatch.setattr(cli_study, "dask_missing", lambda: engine.STUDIES_EXTRA)
    assert cli.main(["study", "sweep", "tutorial", "--vary", "flow.depth=0.1,0.12"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sphflume[studies]" in err[0]


def test_a_probe_above_the_water_reads_nan(tmp_path):
    over = dict(SHORT, **{"output.probes": [[1.0, 0.3], [1.0, 0.05]]})
    run = sphflume.run("tutorial", out=tmp_path / "r", overrides=over, quiet=True)
    p = pd.read_csv(run.dir / "probes.csv")
    assert np.isnan(p[p.probe == 0]["u_m_per_s"]).all()
    assert np.isfinite(p[p.probe == 1]["u_m_per_s"]).all()
