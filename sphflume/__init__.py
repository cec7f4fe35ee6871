"""sphflume: an Incompressible SPH numerical flume (Tan, Cheng, Xie & Shao 2015).

The Python interface: load_case, run, open_run (sphflume.api); the command line:
`sphflume --help` (sphflume.cli)."""

__version__ = "0.2.0"  # before the imports: the runner's provenance reads it

from .api import Run, load_case, open_run, run  # noqa: E402

__all__ = ["Run", "load_case", "open_run", "run", "__version__"]
