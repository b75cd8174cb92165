"""Extreme-value extrapolation of a residual's persistent excursion: the threshold k (in sigma) at which a
stated false-alarm rate is expected, from collision-free data much shorter than the period the rate refers to.

The rule fires on joint i when z_i(t) = (|r_i - mu_i| - b_i(t)) / sigma_i stays above k_i for the persistence
time (P samples; b the friction band, N m). Equivalently when the *persistent excursion*
    y_i(t) = min(z_i(t - P + 1), ..., z_i(t))
exceeds k_i. Over blocks of `block_s` seconds the block maxima M of y are fitted by an extreme-value law and
k_i is its quantile at the per-block exceedance probability p = rate_i * block_s / 3600, rate_i = the joint's
share of the stated rate per hour (`rate / n`: any joint alarms).

Fits (numpy only; L-moments, Hosking 1990, robust on tens of blocks):
  gumbel   F(x) = exp(-exp(-(x - m) / s)), s = l2 / ln 2, m = l1 - 0.5772 s;  x_p = m - s ln(-ln(1 - p))
  gev      F(x) = exp(-(1 - c (x - m) / s)^(1/c)), Hosking's approximation c = 7.8590 g + 2.9554 g^2,
           g = 2 / (3 + t3) - ln 2 / ln 3;  x_p = m + s / c (1 - (-ln(1 - p))^c)  (c < 0: heavy tail)
  upper    exponential upper tail above the (1 - q) quantile u of the block maxima (the Gumbel's own upper
           tail, fitted to the top q = UPPER_Q of the blocks only, so that the many blocks in which the band
           keeps y far below 0 do not widen it):
           P(M > x) = q exp(-(x - u) / beta), beta = mean(M - u | M > u);  x_p = u + beta ln(q / p)
  margin   k = 1.4 x the largest y seen (the detection benchmark's former rule; no stated rate)
and `bootstrap`: the upper `level` quantile of the fitted x_p over resampled block maxima (the fit's own
uncertainty on a short calibration). Which of them holds on held-out data is measured by
`studies/tail_models.py` (docs/calibration.md).
"""

from __future__ import annotations

import math

import numpy as np

EULER = 0.5772156649015329
UPPER_Q = 0.25


def persistent_excursion(z: np.ndarray, p: int) -> np.ndarray:
    """(N - p + 1, n) the minimum of z (N, n) over every window of p consecutive samples."""
    from numpy.lib.stride_tricks import sliding_window_view

    z = np.asarray(z, float)
    p = max(int(p), 1)
    if len(z) < p:
        return np.zeros((0,) + z.shape[1:])
    if p == 1:
        return z.copy()
    return sliding_window_view(z, p, axis=0).min(axis=-1)


def block_maxima(y: np.ndarray, block: int) -> np.ndarray:
    """(B, n) maxima of y (N, n) over consecutive blocks of `block` samples (an incomplete last block dropped)."""
    y = np.asarray(y, float)
    b = len(y) // max(int(block), 1)
    if b == 0:
        return np.zeros((0,) + y.shape[1:])
    return y[:b * block].reshape((b, block) + y.shape[1:]).max(axis=1)


def _lmoments(x: np.ndarray):
    """(l1, l2, t3) sample L-moments of a 1-D sample (unbiased probability-weighted moments)."""
    x = np.sort(np.asarray(x, float))
    m = len(x)
    i = np.arange(m)
    b0 = x.mean()
    b1 = np.sum(i / (m - 1) * x) / m
    b2 = np.sum(i * (i - 1) / ((m - 1) * (m - 2)) * x) / m
    l1, l2, l3 = b0, 2 * b1 - b0, 6 * b2 - 6 * b1 + b0
    return l1, l2, (l3 / l2 if l2 > 0 else 0.0)


def gumbel_fit(x) -> tuple[float, float]:
    """(location m, scale s) of a Gumbel law fitted to block maxima x (1-D) by L-moments."""
    l1, l2, _ = _lmoments(x)
    s = max(l2 / math.log(2.0), 1e-12)
    return l1 - EULER * s, s


def gumbel_quantile(m, s, p) -> float:
    """x with P(M > x) = p under Gumbel(m, s)."""
    return float(m - s * math.log(-math.log1p(-p)))


def gev_fit(x) -> tuple[float, float, float]:
    """(location m, scale s, shape c) of a GEV law (Hosking's sign: c < 0 heavy tail) by L-moments; the shape
    is clipped to [-0.5, 0.5] (beyond, 30-block L-moment estimates are not meaningful)."""
    l1, l2, t3 = _lmoments(x)
    g = 2.0 / (3.0 + t3) - math.log(2.0) / math.log(3.0)
    c = float(np.clip(7.8590 * g + 2.9554 * g * g, -0.5, 0.5))
    if abs(c) < 1e-6:
        m, s = gumbel_fit(x)
        return m, s, 0.0
    s = max(l2 * c / ((1 - 2.0 ** (-c)) * math.gamma(1 + c)), 1e-12)
    m = l1 - s * (1 - math.gamma(1 + c)) / c
    return m, s, c


def gev_quantile(m, s, c, p) -> float:
    """x with P(M > x) = p under GEV(m, s, c)."""
    y = -math.log1p(-p)
    if abs(c) < 1e-6:
        return float(m - s * math.log(y))
    return float(m + s / c * (1 - y ** c))


def upper_fit(x, q: float = UPPER_Q) -> tuple[float, float]:
    """(u, beta) of the exponential upper tail of block maxima x (1-D) above their (1 - q) quantile u."""
    x = np.asarray(x, float)
    u = float(np.quantile(x, 1 - q))
    up = x[x > u]
    return u, (max(float(np.mean(up - u)), 1e-12) if len(up) else 1e-12)


def upper_quantile(u, beta, p, q: float = UPPER_Q) -> float:
    """x with P(M > x) = p under the upper-tail law (p < q)."""
    return float(u + beta * math.log(q / min(p, q)))


def exceedance_level(maxima, p: float, model: str = "gumbel", boot: int = 0, level: float = 0.9,
                     seed: int = 0) -> float:
    """The level a block maximum exceeds with probability p, from the block maxima (1-D) of one joint.
    model: gumbel | gev | upper. boot > 0: the `level` upper quantile of that estimate over `boot` resamples."""
    x = np.asarray(maxima, float)
    if len(x) < 4:
        raise ValueError(f"an extreme-value fit needs at least 4 blocks, got {len(x)}")

    def one(v):
        if model == "gev":
            return gev_quantile(*gev_fit(v), p)
        if model == "upper":
            return upper_quantile(*upper_fit(v), p)
        return gumbel_quantile(*gumbel_fit(v), p)

    est = one(x)
    if boot <= 0:
        return est
    rng = np.random.default_rng(seed)
    reps = [one(x[rng.integers(0, len(x), len(x))]) for _ in range(int(boot))]
    return float(max(est, np.quantile(reps, level)))


def exceedance_rate(maxima, k: float, block_s: float, model: str = "gumbel") -> float:
    """Expected exceedances per hour of level k by the fitted law (per joint): P(M > k) * 3600 / block_s."""
    x = np.asarray(maxima, float)
    if model == "upper":
        u, beta = upper_fit(x)
        pe = 1.0 if k <= u else UPPER_Q * math.exp(-(k - u) / beta)
        return float(pe * 3600.0 / block_s)
    if model == "gev":
        m, s, c = gev_fit(x)
        if abs(c) < 1e-6:
            pe = -math.expm1(-math.exp(-(k - m) / s))
        else:
            arg = 1 - c * (k - m) / s
            pe = 0.0 if (arg <= 0 and c > 0) else (1.0 if arg <= 0 else -math.expm1(-arg ** (1 / c)))
    else:
        m, s = gumbel_fit(x)
        pe = -math.expm1(-math.exp(-(k - m) / s))
    return float(pe * 3600.0 / block_s)


def count_episodes(y: np.ndarray, k) -> np.ndarray:
    """(n,) rising edges of y (N, n) > k (n,): the alarms a rule at k would raise (each joint counted alone)."""
    over = np.asarray(y, float) > np.asarray(k, float)
    if not len(over):
        return np.zeros(over.shape[1:], int)
    return over[0].astype(int) + (over[1:] & ~over[:-1]).sum(axis=0)
