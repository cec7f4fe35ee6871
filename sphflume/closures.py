"""turbulence.model -> its closure: the algebraic eddy viscosities (turbulence) and the
k-epsilon transport model (k_epsilon)."""

from .k_epsilon import KEpsilon
from .turbulence import SPS, Laminar, MixingLength

MODELS = {"none": Laminar, "sps": SPS, "mixing-length": MixingLength, "k-epsilon": KEpsilon}
