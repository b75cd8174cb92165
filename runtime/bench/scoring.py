"""Scoring rules of the detection benchmark (pure numpy): detection windows, F90 with a confidence interval,
binomial intervals.

Detection of one contact (`score_window`): alarms are *events* (rising edges of the rule's condition, an edge
within the refractory time of the previous counted alarm merged into it; for sequential tests, the restarted
statistic's crossings), the same events that count false alarms in free motion. The contact [k_on, k_end)
is detected by the first event e with k_on <= e < k_end. An alarm already up at the onset has no edge there:
it is a false alarm (`premature`: an event between the previous window and k_on), never a 1 ms detection.

F90 (`f90`): logistic model of detection against log peak force and log pulse width,
    P(detected) = 1 / (1 + exp(-(b0 + b1 ln(F / 1 N) + b2 ln(w / w_ref))))
fitted by Newton's method (small ridge, so that a separable sample still has a finite fit), evaluated at
w_ref: F90 = exp((logit 0.9 - b0) / b1). Confidence interval: percentile bootstrap over the pulses.
Per-bin rates carry Clopper-Pearson intervals (`clopper_pearson`).
"""

from __future__ import annotations

import math

import numpy as np

LOGIT90 = math.log(9.0)


def first_event_in(events, k_on: int, k_end: int):
    """The first alarm event in [k_on, k_end), or None; events sorted step indices."""
    for e in events:
        if e >= k_end:
            return None
        if e >= k_on:
            return int(e)
    return None


def score_window(events, k_on: int, k_end: int, k_prev: int = 0) -> dict:
    """{'k_detect' (step or None), 'premature' (events in [k_prev, k_on): false alarms before the contact)}."""
    ev = np.asarray(events, int)
    return {"k_detect": first_event_in(ev, k_on, k_end),
            "premature": int(((ev >= k_prev) & (ev < k_on)).sum())}


def _fit(X, y, ridge=1e-3, iters=60):
    b = np.zeros(X.shape[1])
    R = ridge * np.eye(X.shape[1])
    R[0, 0] = 0.0
    for _ in range(iters):
        p = 1.0 / (1.0 + np.exp(-np.clip(X @ b, -30, 30)))
        g = X.T @ (y - p) - R @ b
        Hm = (X * (p * (1 - p))[:, None]).T @ X + R + 1e-9 * np.eye(X.shape[1])
        step = np.linalg.solve(Hm, g)
        b += step
        if np.abs(step).max() < 1e-8:
            break
    return b


def logistic_fit(force, detected, width=None, w_ref: float = 0.1) -> np.ndarray:
    """Coefficients (b0, b1[, b2]) of P(detected) against ln force (N) [and ln(width / w_ref), width s]."""
    f = np.log(np.maximum(np.asarray(force, float), 1e-6))
    cols = [np.ones_like(f), f]
    if width is not None:
        cols.append(np.log(np.asarray(width, float) / w_ref))
    return _fit(np.column_stack(cols), np.asarray(detected, float))


def f90_point(b, level: float = 0.9, f_max: float = math.inf) -> float | None:
    """Force (N) at which the logistic model reaches `level` (at the reference width); None if the fitted
    detection does not rise with force or the point lies beyond f_max (not resolved by the tested range)."""
    if len(b) < 2 or not np.all(np.isfinite(b)) or b[1] <= 1e-6:
        return None
    lf = (math.log(level / (1 - level)) - b[0]) / b[1]
    if lf > math.log(f_max) or lf > 50:
        return None
    return float(math.exp(lf))


def f90(force, detected, width=None, w_ref: float = 0.1, level: float = 0.9, boot: int = 200, seed: int = 0,
        extrapolate: float = 1.5) -> dict:
    """F90 at width w_ref with a 95 % percentile-bootstrap interval. Returns {'F90_N', 'ci_N' [lo, hi] (None where
    the resample does not reach 90 % within extrapolate x the largest tested force), 'n', 'coef',
    'resolved' (share of resamples that reach it)}."""
    force = np.asarray(force, float)
    det = np.asarray(detected, bool)
    n = len(force)
    out = {"n": int(n), "detected": int(det.sum()), "F90_N": None, "ci_N": [None, None], "coef": None,
           "resolved": 0.0, "w_ref_s": w_ref}
    if n < 5 or det.all() or not det.any():
        if n and det.all():
            out["note"] = "all detected: F90 below the smallest tested force"
            out["F90_N"] = None
        return out
    f_max = extrapolate * force.max()
    w = None if width is None else np.asarray(width, float)
    b = logistic_fit(force, det, w, w_ref)
    out["coef"] = b.tolist()
    out["F90_N"] = f90_point(b, level, f_max)
    rng = np.random.default_rng(seed)
    vals = []
    for _ in range(boot):
        i = rng.integers(0, n, n)
        if det[i].all() or not det[i].any():
            vals.append(math.inf if not det[i].any() else 0.0)
            continue
        v = f90_point(logistic_fit(force[i], det[i], None if w is None else w[i], w_ref), level, f_max)
        vals.append(math.inf if v is None else v)
    vals = np.array(vals)
    out["resolved"] = float(np.isfinite(vals).mean())
    lo, hi = np.percentile(vals, 2.5, method="lower"), np.percentile(vals, 97.5, method="higher")
    out["ci_N"] = [float(lo) if math.isfinite(lo) else None, float(hi) if math.isfinite(hi) else None]
    return out


def logistic_curve(b, forces, width=None, w_ref: float = 0.1) -> np.ndarray:
    """Model detection probability at forces (N) [and one width, s]."""
    x = b[0] + b[1] * np.log(np.asarray(forces, float))
    if len(b) > 2 and width is not None:
        x = x + b[2] * math.log(width / w_ref)
    return 1.0 / (1.0 + np.exp(-x))


def _binom_cdf(k: int, n: int, p: float) -> float:
    if p <= 0:
        return 1.0
    if p >= 1:
        return 0.0 if k < n else 1.0
    lp, lq = math.log(p), math.log1p(-p)
    return float(sum(math.exp(math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1) + i * lp
                              + (n - i) * lq) for i in range(k + 1)))


def clopper_pearson(k: int, n: int, conf: float = 0.95) -> tuple[float, float]:
    """Exact binomial interval of a rate k / n (bisection on the binomial CDF)."""
    if n == 0:
        return (0.0, 1.0)
    a = (1 - conf) / 2

    def solve(fn):
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if fn(mid) else (lo, mid)
        return 0.5 * (lo + hi)
    lower = 0.0 if k == 0 else solve(lambda p: 1 - _binom_cdf(k - 1, n, p) < a)
    upper = 1.0 if k == n else solve(lambda p: _binom_cdf(k, n, p) > a)
    return (lower, upper)


def binned_rates(force, detected, edges) -> dict:
    """Detection per force bin [edges[i], edges[i+1]): {'edges', 'n', 'rate', 'ci'} (Clopper-Pearson 95 %)."""
    force, det = np.asarray(force, float), np.asarray(detected, bool)
    n, rate, ci = [], [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (force >= lo) & (force < hi)
        n.append(int(m.sum()))
        rate.append(float(det[m].mean()) if m.any() else None)
        ci.append(list(clopper_pearson(int(det[m].sum()), int(m.sum()))) if m.any() else None)
    return {"edges": [float(e) for e in edges], "n": n, "rate": rate, "ci": ci}
