"""The payload watch's bounded least squares: min 1/2 x'Qx - c'x over the load's truncated second-order cone
||x[1:4]|| <= x[0] <= smax (x = (R m, m c), payload_watch.py), times the friction drift's box |x[4:]| <= 1.

Solver: the unconstrained least-squares point when it is feasible, else accelerated projected gradient (FISTA)
with step 1 / L, L the largest eigenvalue of Q, warm started from x0. An approximate optimum only errs towards a
detection (the fit explains less). Units as the caller's (x in kg m, kg m).
"""

from __future__ import annotations

import numpy as np

ITERATIONS = 60          # projected-gradient steps per call (warm started)


def solve_cone(Q, c, x0, smax) -> np.ndarray:
    """min 1/2 x'Qx - c'x over ||x[1:4]|| <= x[0] <= smax and |x[4:]| <= 1 (x (d,)), from x0."""
    try:
        x = np.linalg.lstsq(Q, c, rcond=1e-10)[0]
    except np.linalg.LinAlgError:
        x = None
    if x is not None and _feasible(x, smax):
        return x
    L = float(np.linalg.eigvalsh(Q)[-1])
    if not L > 0:
        return np.zeros(len(c))
    x = _project(np.array(x0, float), smax)
    y, tk = x.copy(), 1.0
    for _ in range(ITERATIONS):
        xn = _project(y - (Q @ y - c) / L, smax)
        tn = 0.5 * (1.0 + (1.0 + 4.0 * tk * tk) ** 0.5)
        y = xn + ((tk - 1.0) / tn) * (xn - x)
        if float(np.abs(xn - x).max()) < 1e-9 * (1.0 + smax):
            x = xn
            break
        x, tk = xn, tn
    return x


def _feasible(x, smax) -> bool:
    return (0.0 <= x[0] <= smax * (1 + 1e-12) and float(np.linalg.norm(x[1:4])) <= x[0] * (1 + 1e-12)
            and bool(np.all(np.abs(x[4:]) <= 1 + 1e-12)))


def _project(x, smax) -> np.ndarray:
    """Onto {||x[1:4]|| <= x[0] <= smax} x [-1, 1]^(d - 4): the cone's projection, then the cap's when above it;
    the friction box's clip (the set is their product)."""
    out = np.empty(len(x))
    out[4:] = np.clip(x[4:], -1.0, 1.0)
    s, v = x[0], x[1:4]
    nv = float(np.linalg.norm(v))
    if nv > abs(s) or s < 0:
        if nv <= -s:
            out[:4] = 0.0
            return out
        a = 0.5 * (s + nv)
        s, v = a, (v * (a / nv) if nv > 0 else v)
    if s > smax:
        nv = float(np.linalg.norm(v))
        s, v = smax, (v * (smax / nv) if nv > smax else v)
    out[0], out[1:4] = s, v
    return out
