"""Stage 3 of the step, the pressure: the PPE's source (source.py), the roles of its
rows and the solve's place in the step (projection.py), the matrix of eq. (18)
(assembly.py), and the solvers (solver.py; the numba AMG-CG in amg_cg.py)."""

from .assembly import DIRICHLET, EXCLUDED, MIRRORED, UNKNOWN, assemble
from .projection import Projection
from .solver import SOLVERS, PPEError, make_solver
from .source import SOURCES

__all__ = ["DIRICHLET", "EXCLUDED", "MIRRORED", "SOLVERS", "SOURCES", "UNKNOWN", "PPEError",
           "Projection", "assemble", "make_solver"]
