"""What both ends of a flume answer, the inflow and the outflow alike."""

import numpy as np


class End:
    """An end of the flume: which particles are behind it, and its checkpoint state."""

    def behind(self, parts):
        """Mask of the particles behind this end (a leak if fluid)."""
        return np.zeros(parts.n, bool)

    def reflect(self, parts, mask):
        """numerics.leak = 'reflect': put the particles `mask` that crossed this end back;
        False where the end is open (an inflow, an outflow) and cannot."""
        return False

    def state(self):
        return {}

    def set_state(self, s):
        pass
