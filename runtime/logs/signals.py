"""Signals of a recorded log: segments between gaps, zero-phase filtering and differentiation per segment.

Segment rule: a step t_(k+1) - t_k > max(GAP_FACTOR x the log's median step, GAP_MIN_S) is a gap. The samples on either
side belong to different segments. Nothing is interpolated across a gap. Filters and differences restart
in each segment, and so do the monitor's observer, its filters and its arming delay (`replay`). A shorter
step, e.g. one or two dropped rows, stays inside its segment: the consumers take dt from the stamps (the
momentum observer's Euler step over a 9 ms hole of a 1 kHz log moves its residual by about one sigma,
tests/test_replay.py; GAP_MIN_S keeps such holes, and two missed rows of a 100 Hz log, inside a segment).
Units: s, rad, rad/s, rad/s^2. numpy only.
"""

from __future__ import annotations

import numpy as np

GAP_FACTOR = 3.0      # a step longer than this many median steps ...
GAP_MIN_S = 0.01      # ... and longer than this (s) is a segment boundary


def median_step(t) -> float:
    """The log's median sample period, s."""
    return float(np.median(np.diff(np.asarray(t, float))))


def gap_limit(t, factor: float = GAP_FACTOR) -> float:
    """The longest step (s) inside a segment: max(factor x median step, GAP_MIN_S)."""
    return max(factor * median_step(t), GAP_MIN_S)


def segments(t, factor: float = GAP_FACTOR) -> list[tuple[int, int]]:
    """[(start, stop), ...] index ranges (stop exclusive) of the runs of t (N,) s without a gap, i.e. no step
    longer than `gap_limit(t, factor)`."""
    t = np.asarray(t, float)
    if len(t) < 2:
        return [(0, len(t))]
    cut = np.flatnonzero(np.diff(t) > gap_limit(t, factor)) + 1
    edges = np.r_[0, cut, len(t)]
    return [(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:])]


def slow_weights(log, N: int, v_slow: float, hold_s: float) -> np.ndarray:
    """(N, n) the slow class's weight (detectors.SlowClass.weights) of the first N samples of `log`, restarted in
    each segment as the monitor restarts there (`replay.run_monitor`)."""
    from armguard.runtime.control.detectors import SlowClass

    W = np.zeros((N, log.qd.shape[1]))
    for a, b in segments(log.t):
        b = min(b, N)
        if a < b:
            W[a:b] = SlowClass.weights(log.t[a:b], log.qd[a:b], v_slow, hold_s)
    return W


def segment_ids(t, factor: float = GAP_FACTOR) -> np.ndarray:
    """(N,) int: the segment number of every sample (0, 1, ...)."""
    ids = np.zeros(len(t), int)
    for j, (a, b) in enumerate(segments(t, factor)):
        ids[a:b] = j
    return ids


def uniform_grid(t, dt=None):
    """A uniform grid over [t0, t_end] at dt (default: the median step), s."""
    dt = float(np.median(np.diff(t))) if dt is None else float(dt)
    return np.arange(t[0], t[-1] + 0.5 * dt, dt), dt


def lowpass_uniform(x, dt, cutoff_hz, order: int = 4):
    """Zero-phase low-pass of x (N, ...) sampled at dt: |H(f)|^2 = 1 / (1 + (f / fc)^(2 order)) applied in
    the frequency domain (the magnitude of a forward-backward Butterworth, no phase), with odd-reflection
    padding against edge effects."""
    x = np.asarray(x, float)
    N = x.shape[0]
    if N < 3:
        return x.copy()
    pad = min(N - 1, max(int(3.0 / (cutoff_hz * dt)), 8))
    head = 2 * x[0] - x[pad:0:-1]
    tail = 2 * x[-1] - x[-2:-pad - 2:-1]
    y = np.concatenate([head, x, tail], axis=0)
    f = np.fft.rfftfreq(y.shape[0], dt)
    H = 1.0 / (1.0 + (f / cutoff_hz) ** (2 * order))
    Y = np.fft.rfft(y, axis=0) * H.reshape((-1,) + (1,) * (y.ndim - 1))
    return np.fft.irfft(Y, n=y.shape[0], axis=0)[pad:pad + N]


def _columns_interp(tu, t, x):
    return np.column_stack([np.interp(tu, t, x[:, i]) for i in range(x.shape[1])])


def derivative(t, x, cutoff_hz: float | None = None, factor: float = GAP_FACTOR) -> np.ndarray:
    """dx/dt (N, n) of x (N, n) at stamps t (N,) s, per segment: resampled to the median step inside the
    segment, zero-phase low-passed at cutoff_hz (None: not filtered), central differences, back to t. A
    segment of one sample gets 0."""
    t, x = np.asarray(t, float), np.asarray(x, float)
    out = np.zeros_like(x)
    dt = median_step(t)
    for a, b in segments(t, factor):
        if b - a < 2:
            continue
        ts, xs = t[a:b], x[a:b]
        tu, _ = uniform_grid(ts, dt)
        xu = _columns_interp(tu, ts, xs)
        if cutoff_hz is not None:
            xu = lowpass_uniform(xu, dt, cutoff_hz)
        vu = np.gradient(xu, dt, axis=0) if len(tu) > 1 else np.zeros_like(xu)
        out[a:b] = _columns_interp(ts, tu, vu)
    return out


def estimate_velocity(t, q, cutoff_hz: float = 50.0):
    """qd (N, n) rad/s from positions q (N, n) rad at stamps t (N,) s, per segment (`derivative`)."""
    return derivative(t, q, cutoff_hz)
