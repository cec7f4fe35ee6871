"""The cases shipped with sphflume, packaged as data (sphflume/cases/*.toml): found by
name wherever the package is installed, listed, and copied out to be edited."""

import tomllib
from importlib import resources
from pathlib import Path


def _folder():
    return resources.files("sphflume") / "cases"


def names():
    """The shipped cases' names, sorted."""
    return sorted(p.name[:-5] for p in _folder().iterdir() if p.name.endswith(".toml"))


def path(name):
    """The file of the shipped case `name` (a Path), or None."""
    p = _folder() / f"{name}.toml"
    return Path(str(p)) if p.is_file() else None


def paper_cases():
    """The names of the shipped cases that are the paper's own runs (cases/paper.csv), and
    of the flume its convergence series are run in."""
    rows = (_folder() / "paper.csv").read_text().splitlines()[1:]
    return {r.split(",")[1].strip() for r in rows if r.strip()} | {"laminar-d020-developed"}


def description(name):
    """The case's [case] description, or ''."""
    data = tomllib.loads(path(name).read_text())
    return data.get("case", {}).get("description", "")


def resolve(case):
    """A case argument as a file: the path if it is a file, else the shipped case of
    that name (`laminar-d010` or `laminar-d010.toml`), else the path as given."""
    p = Path(case)
    if p.is_file():
        return p
    name = p.name[:-5] if p.name.endswith(".toml") else p.name
    if str(p.parent) == "." and path(name) is not None:
        return path(name)
    return p
