"""Row-wise means over rows of height dx above the bed: what the open boundaries
prescribe from the fluid beside them."""

import numpy as np


def row_means(y, yb, dx, values):
    """Means of each array in `values` over rows of height dx above the bed level yb
    (row 0 is the first fluid row); an empty row takes the value of the row below
    (the first non-empty one for the lowest). Returns (mask of the rows that hold
    samples, list of per-row means)."""
    bins = np.floor((y - yb) / dx).astype(int)
    nbin = max(int(bins.max()), 0) + 1
    bins = np.clip(bins, 0, nbin - 1)
    cnt = np.bincount(bins, minlength=nbin).astype(float)
    ok = cnt > 0
    idx = np.where(ok, np.arange(nbin), 0)
    if not ok[0]:
        idx[0] = int(np.argmax(ok))
    np.maximum.accumulate(idx, out=idx)
    out = []
    for v in values:
        mean = np.bincount(bins, v, nbin)
        mean[ok] /= cnt[ok]
        out.append(mean[idx])
    return ok, out


def row_of(y, yb, dx, nbin):
    """Row index of heights y above the bed level yb, clipped to [0, nbin)."""
    return np.clip(np.floor((y - yb) / dx).astype(int), 0, nbin - 1)
