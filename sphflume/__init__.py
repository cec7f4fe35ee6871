"""sphflume: an Incompressible SPH numerical flume (Tan, Cheng, Xie & Shao 2015).

The Python interface: load_case, run, open_run (sphflume.api); the command line:
`sphflume --help` (sphflume.cli)."""

from .api import Run, load_case, open_run, run

__version__ = "0.2.0"
__all__ = ["Run", "load_case", "open_run", "run", "__version__"]
