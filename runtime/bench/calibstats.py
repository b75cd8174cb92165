"""Calibration statistics of the detection benchmark and the reaction experiments: the reversal band's
threshold widening offline, sufficient statistics of collision-free residuals, their pooling into mu, sigma
and the calibrated k, and the excess z the offline rule compares with k. Pure numpy (split from metrics.py).
"""

from __future__ import annotations

import numpy as np


def reversal_extra(qd_des, fc_hat, v_w: float, qd_meas=None) -> np.ndarray:
    """(N, n) N m threshold widening of the friction band, exactly detectors.reversal_band with the monitor's
    defaults (MonitorOptions: stick_band, stick_velocity, stick_width, friction_margin): 2 |Fc^_i|
    exp(-(qd_d,i / v_w)^2) + the static-friction term on the measured velocity qd_meas (N, n) + the friction
    margin; fc_hat (n,) or (N, n) the estimated Coulomb levels."""
    from armguard.runtime.control.detectors import reversal_band
    from armguard.runtime.control.monitor import MonitorOptions

    o = MonitorOptions()
    return reversal_band(np.asarray(fc_hat, float), np.asarray(qd_des, float), v_w, qd_meas=qd_meas,
                         stick=o.stick_band, v_stick=o.stick_velocity, w_stick=o.stick_width,
                         margin=o.friction_margin)


def persistent_max(x, persistence: int) -> np.ndarray:
    """(n,) the largest T such that x (N, n) > T for `persistence` consecutive steps (window minima)."""
    from numpy.lib.stride_tricks import sliding_window_view

    x = np.asarray(x, float)
    p = max(int(persistence), 1)
    if len(x) < p:
        return np.full(x.shape[1], -np.inf)
    return sliding_window_view(x, p, axis=0).min(axis=-1).max(axis=0)


def calib_stats(r, extra, keep, persistence: int, dt: float = 1e-3) -> dict:
    """Sufficient statistics of one calibration residual r (N, n) over steps keep (N,) bool: count,
    sum, sum of squares, the persistent maximum of |r - mean| - extra (N m; mean of this run), and the block
    maxima (thresholds.BLOCK_S blocks at step dt) of that persistent excursion, N m (the tail fit's input)."""
    from armguard.runtime.control import tailfit as TF
    from armguard.runtime.control.thresholds import BLOCK_S

    x = np.asarray(r, float)[np.asarray(keep, bool)]
    e = np.broadcast_to(np.asarray(extra, float), np.shape(r))[np.asarray(keep, bool)]
    y = TF.persistent_excursion(np.abs(x - x.mean(axis=0)) - e, persistence)
    pm = y.max(axis=0) if len(y) else np.full(x.shape[1], -np.inf)
    return {"n": int(len(x)), "sum": x.sum(axis=0).tolist(), "sumsq": (x**2).sum(axis=0).tolist(),
            "pmax": pm.tolist(), "maxima": TF.block_maxima(y, int(round(BLOCK_S / dt))).tolist()}


def pool_stats(parts: list[dict], k_floor, margin: float | None = None, rate_per_h: float | None = None) -> dict:
    """Pool calib_stats of several runs: mu, sigma (ddof=1), the largest persistent deviation in sigma
    units and the calibrated k, all (n,). margin None (default): k = the runtime calibration's tail fit at
    rate_per_h (thresholds.DEFAULT_RATE_PER_H; `armguard calibrate` applies the same to the same block maxima),
    floored at k_floor; a number: the former rule k = max(k_floor, margin * the largest deviation)."""
    from armguard.runtime.control import tailfit as TF
    from armguard.runtime.control import thresholds as TH

    n = sum(p["n"] for p in parts)
    mu = np.sum([p["sum"] for p in parts], axis=0) / n
    ss = np.sum([p["sumsq"] for p in parts], axis=0)
    sd = np.maximum(np.sqrt(np.maximum(ss - n * mu**2, 0.0) / max(n - 1, 1)), 1e-9)
    dev = np.maximum(np.max([p["pmax"] for p in parts], axis=0), 0.0) / sd
    blocks = [np.asarray(p["maxima"], float) for p in parts if p.get("maxima")]
    if margin is None and blocks and sum(len(b) for b in blocks) >= 4:
        M = np.vstack(blocks) / sd
        nj = len(sd)
        pr = (TH.DEFAULT_RATE_PER_H if rate_per_h is None else rate_per_h) / nj * TH.BLOCK_S / 3600.0
        fit = np.array([TF.exceedance_level(M[:, i], pr, TH.TAIL_MODEL, TH.BOOT, TH.BOOT_LEVEL, seed=i)
                        for i in range(nj)])
        k = np.maximum(np.asarray(k_floor, float), fit)
        rule = "tail"
    else:
        k = np.maximum(np.asarray(k_floor, float), (1.4 if margin is None else margin) * dev)
        rule = "margin"
    return {"mu": mu.tolist(), "sigma": sd.tolist(), "max_dev": dev.tolist(), "k": k.tolist(), "samples": int(n),
            "margin": margin, "k_rule": rule}


def excess(r, mu, sigma, extra) -> np.ndarray:
    """(N, n) z = (|r - mu| - extra) / sigma: the rule fires when z > k for P steps."""
    return (np.abs(np.asarray(r, float) - np.asarray(mu, float)) - np.asarray(extra, float)) / np.asarray(sigma, float)
