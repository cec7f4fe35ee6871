"""What both ends of a flume answer, the inflow and the outflow alike."""

import numpy as np


class End:
    """An end of the flume: which particles are behind it, and its checkpoint state."""

    def behind(self, parts):
        """Mask of the particles behind this end (a leak if fluid)."""
        return np.zeros(parts.n, bool)

    def state(self):
        return {}

    def set_state(self, s):
        pass
