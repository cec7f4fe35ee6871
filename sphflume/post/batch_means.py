"""The sampling noise of a time average: batch means. The averaging window is cut into
BLOCKS consecutive blocks; the scatter of their means about a straight line in time,
over sqrt(BLOCKS), is the standard error of the window's mean. Blocks long against the
flow's correlation time count as independent; the line keeps a flow that still develops
(as after a start) from counting its own change as noise."""

import numpy as np

BLOCKS = 8


class BatchMeans:
    """Running block sums of `size` values over the window [t_start, t_start + window]."""

    def __init__(self, t_start, window, size):
        self.t_start, self.length = t_start, window / BLOCKS
        self.sum = np.zeros((BLOCKS, size))
        self.n = np.zeros((BLOCKS, size))

    def add(self, t, values, ok=None):
        """One sample of the values at time t (where `ok`, if given)."""
        k = (min(max(int((t - self.t_start) / self.length), 0), BLOCKS - 1)
             if self.length > 0 else 0)
        ok = np.ones(self.sum.shape[1], bool) if ok is None else ok
        self.sum[k, ok] += np.asarray(values)[ok]
        self.n[k, ok] += 1

    def mean(self):
        """The window's mean of each value (NaN where never sampled)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.sum.sum(axis=0) / self.n.sum(axis=0)

    def noise(self):
        """The standard error of each mean: the block means' scatter about their
        least-squares line (BLOCKS - 2 degrees of freedom) over sqrt(BLOCKS). NaN where
        a block holds no sample (a window of fewer than BLOCKS samples, or one resumed
        from a checkpoint that kept no blocks)."""
        full = np.all(self.n > 0, axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            means = np.where(full, self.sum / self.n, 0.0)
        t = np.arange(BLOCKS, dtype=float)
        c = np.polynomial.polynomial.polyfit(t, means, 1)
        scatter = np.sqrt(np.sum((means - c[0] - np.outer(t, c[1])) ** 2, axis=0) / (BLOCKS - 2))
        return np.where(full, scatter / np.sqrt(BLOCKS), np.nan)

    def state(self):
        return dict(sum=self.sum.tolist(), n=self.n.tolist(), length=self.length)

    def restore(self, s):
        """The sums of a checkpoint. A window lengthened k times (k whole, the same start:
        a run extended to beat its noise) merges each k old blocks into one; a checkpoint
        without sums, of another size or another block length leaves the noise unknown."""
        if s is None or np.shape(s.get("n")) != self.n.shape:
            self.n[:] = np.nan
            return
        k = self.length / s.get("length", self.length)
        if not (k >= 1 and abs(k - round(k)) < 1e-9):
            self.n[:] = np.nan
            return
        k = round(k)
        old_sum, old_n = np.array(s["sum"]), np.array(s["n"])
        self.sum[:], self.n[:] = 0.0, 0.0
        for i in range(BLOCKS):  # old block i spans part of new block i // k
            self.sum[i // k] += old_sum[i]
            self.n[i // k] += old_n[i]
