"""The monitor's prefilter: a causal moving average of the residual, streaming (`MovingAverage`, with a C twin in
native/monitor.py's armguard_ma) and offline (`moving_average`). Units: the residual's, N m.
"""

from __future__ import annotations

import numpy as np


class MovingAverage:
    """Causal moving average of a residual over the last m samples (the monitor's prefilter).

    y_k = (1 / m_k) sum_{j = k - m_k + 1}^{k} x_j, m_k = min(k + 1, m): (n,) N m in, (n,) N m out.
    The residual's noise from finite-difference velocities of quantized encoders is a differenced (high-pass)
    sequence: the average of m of its samples telescopes, so its variance falls about as 1 / m^2, while a
    step in the mean passes in full after m samples (group delay (m - 1) / 2 samples). The running sum is
    recomputed from the ring every m samples, so round-off cannot accumulate. `out` is updated in place.
    """

    def __init__(self, n: int, m: int):
        if int(m) < 1:
            raise ValueError(f"moving average length must be >= 1 sample, got {m}")
        self.m = int(m)
        self.ring = np.zeros((self.m, n))
        self.sum = np.zeros(n)
        self.out = np.zeros(n)
        self.reset()

    def reset(self) -> None:
        self.k = 0
        self.ring[:] = 0.0
        self.sum[:] = 0.0
        self.out[:] = 0.0

    def take(self, other: "MovingAverage") -> None:
        """Continue from another average's window (the same m and n): its ring, sum, output and count, in place."""
        self.ring[:] = other.ring
        self.sum[:] = other.sum
        self.out[:] = other.out
        self.k = other.k

    def update(self, x) -> np.ndarray:
        m, k = self.m, self.k
        i = k % m
        row = self.ring[i]
        if i == m - 1:                       # every m samples: the exact sum of the ring (no drift)
            row[:] = x
            np.add.reduce(self.ring, axis=0, out=self.sum)
        else:
            self.sum -= row
            row[:] = x
            self.sum += row
        self.k = k + 1
        np.divide(self.sum, min(k + 1, m), out=self.out)
        return self.out


def moving_average(r, m: int) -> np.ndarray:
    """(N, n) the causal moving average of r (N, n) over m samples, as MovingAverage streams it (the first
    m - 1 outputs average the samples so far; equal to round-off). Offline form for logged residuals."""
    r = np.asarray(r, float)
    m = int(m)
    if m < 1:
        raise ValueError(f"moving average length must be >= 1 sample, got {m}")
    if m == 1 or len(r) == 0:
        return r.copy()
    from numpy.lib.stride_tricks import sliding_window_view

    pad = np.vstack([np.zeros((m - 1,) + r.shape[1:]), r])          # window sums, no long running sum
    s = sliding_window_view(pad, m, axis=0).sum(axis=-1)
    return s / np.minimum(np.arange(1, len(r) + 1), m)[:, None]
