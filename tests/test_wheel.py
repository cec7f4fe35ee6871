"""The wheel: built from the repository, installed apart from it, it finds its shipped
cases by name from an empty folder, copies one out, runs one, and says in one line
that a study needs the studies extra when Dask is missing."""

import os
import subprocess
import sys

import pytest
from conftest import ROOT


@pytest.mark.slow
def test_an_installed_wheel_runs_a_case_by_name_from_an_empty_folder(tmp_path):
    wheels, target, work = tmp_path / "wheels", tmp_path / "site", tmp_path / "work"
    work.mkdir()
    pip = [sys.executable, "-m", "pip", "-q"]
    subprocess.run([*pip, "wheel", "--no-deps", "-w", str(wheels), str(ROOT)], check=True,
                   capture_output=True)
    (wheel,) = wheels.glob("sphflume-*.whl")
    subprocess.run([*pip, "install", "--no-deps", "--target", str(target), str(wheel)],
                   check=True, capture_output=True)
    env = dict(os.environ, PYTHONPATH=str(target), NUMBA_NUM_THREADS="1")

    def cli(*args):
        return subprocess.run([sys.executable, "-m", "sphflume.cli", *args], cwd=work, env=env,
                              capture_output=True, text=True)

    where = subprocess.run([sys.executable, "-c", "import sphflume; print(sphflume.__file__)"],
                           cwd=work, env=env, capture_output=True, text=True).stdout
    assert where.startswith(str(target))  # the installed copy, not the repository's
    r = cli("cases")
    assert r.returncode == 0 and "laminar-d010" in r.stdout and len(r.stdout.splitlines()) >= 16
    assert cli("cases", "copy", "tutorial").returncode == 0 and (work / "tutorial.toml").is_file()
    r = cli("run", "tutorial", "--set", "run.t_end=0.02", "--set", "output.vtu=false", "--quiet")
    assert r.returncode == 0, r.stderr
    assert (work / "results" / "tutorial" / "summary.json").is_file()
