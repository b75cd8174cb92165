"""Desired trajectories q_d(t), qd_d(t), qdd_d(t), sampled on the control grid (numpy only).

- Fourier exciting trajectory (Swevers, Ganseman, Tukel, De Schutter & Van Brussel, "Optimal robot
  excitation and identification", IEEE T-RA 13(5), 1997, eq. 8):
      q_i(t) = q_i0 + sum_l a_il/(w_f l) sin(w_f l t) - b_il/(w_f l) cos(w_f l t)
  with random coefficients scaled into the joint position and velocity limits; of several seeds the one
  with the best-conditioned base regressor is kept (excitation for parameter convergence, eq. 6-9).
- Quintic point-to-point through waypoints (zero velocity and acceleration at each), optionally repeated
  back and forth ("repeated motion", as in the paper's experiments).
All arrays are (N, n): rad, rad/s, rad/s^2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Trajectory:
    t: np.ndarray      # (N,) s
    q: np.ndarray      # (N, n) rad
    qd: np.ndarray     # (N, n) rad/s
    qdd: np.ndarray    # (N, n) rad/s^2

    def check_limits(self, spec, margin: float = 0.0) -> list[str]:
        """Violations of the spec's position and velocity limits, as readable strings (empty if none)."""
        lim = spec.limits()
        bad = []
        for i in range(spec.n):
            lo, hi = self.q[:, i].min(), self.q[:, i].max()
            if lo < lim["q_min"][i] - margin or hi > lim["q_max"][i] + margin:
                bad.append(f"joint {i + 1} position [{lo:.3f}, {hi:.3f}] rad outside "
                           f"[{lim['q_min'][i]:.3f}, {lim['q_max'][i]:.3f}]")
            v = np.abs(self.qd[:, i]).max()
            if v > lim["qd_max"][i] + margin:
                bad.append(f"joint {i + 1} speed {v:.3f} rad/s above qd_max {lim['qd_max'][i]:.3f}")
        return bad


def fourier(t, q0, a, b, wf) -> Trajectory:
    """Swevers' finite Fourier series. q0 (n,), a, b (n, L), wf rad/s."""
    t = np.asarray(t, float)
    L = a.shape[1]
    h = np.arange(1, L + 1)                         # harmonic numbers
    ph = np.outer(t, h * wf)                        # (N, L)
    s, c = np.sin(ph), np.cos(ph)
    q = q0 + s @ (a / (wf * h)).T - c @ (b / (wf * h)).T
    qd = c @ a.T + s @ b.T
    qdd = -s @ (a * wf * h).T + c @ (b * wf * h).T
    return Trajectory(t, q, qd, qdd)


def exciting(spec, t, period=10.0, harmonics=5, amplitude=0.7, center=None, seed=0, candidates=8,
             model=None, torque_margin=None) -> Trajectory:
    """A Fourier exciting trajectory within `amplitude` of the limits (fraction of half-range / qd_max).

    With `model` given, the best of `candidates` random seeds by the condition number of the stacked base
    regressor is returned; otherwise the first. With `torque_margin` (fraction of tau_max) too, the chosen
    trajectory is shrunk (amplitude x 0.85 per try) until the nominal model's inverse dynamics, friction
    included, stays within torque_margin * tau_max on every joint (room left for feedback and the
    plant's difference from the nominal model).
    """
    if model is not None and torque_margin is not None:
        key = _design_key(spec, model, period, harmonics, amplitude, center, seed, candidates, torque_margin)
        amp = _SHRUNK.get(key)
        if amp is None:
            tau_max = spec.limits()["tau_max"]
            tt = np.linspace(0, period, 300, endpoint=False)
            amp = amplitude
            for _ in range(20):
                tr = exciting(spec, tt, period, harmonics, amp, center, seed, candidates, model)
                tau = model.inverse_dynamics(tr.q, tr.qd, tr.qdd)          # one C loop over the states
                if np.all(np.abs(tau).max(axis=0) <= torque_margin * tau_max):
                    break
                amp *= 0.85
            _SHRUNK[key] = amp
        return exciting(spec, t, period, harmonics, amp, center, seed, candidates, model)
    lim = spec.limits()
    n = spec.n
    q_mid = (lim["q_min"] + lim["q_max"]) / 2 if center is None else np.asarray(center, float)
    half = np.minimum(q_mid - lim["q_min"], lim["q_max"] - q_mid)
    wf = 2 * np.pi / period
    key = _design_key(spec, model, period, harmonics, amplitude, center, seed, candidates, None)
    if key in _BEST:
        return fourier(t, *_BEST[key], wf)
    best, best_cond = None, np.inf
    tt = np.linspace(0, period, 400, endpoint=False)
    for k in range(candidates if model is not None else 1):
        rng = np.random.default_rng([seed, k])
        a = rng.normal(size=(n, harmonics)) / np.arange(1, harmonics + 1)
        b = rng.normal(size=(n, harmonics)) / np.arange(1, harmonics + 1)
        tr = fourier(tt, np.zeros(n), a, b, wf)
        offset = (tr.q.max(0) + tr.q.min(0)) / 2
        span = (tr.q.max(0) - tr.q.min(0)) / 2
        sc = np.minimum(amplitude * half / span, amplitude * lim["qd_max"] / np.abs(tr.qd).max(0))
        a, b = a * sc[:, None], b * sc[:, None]
        q0 = q_mid - offset * sc
        if model is None:
            best = (q0, a, b)
            break
        tr = fourier(tt[::8], q0, a, b, wf)
        W = model.regressor(tr.q, tr.qd, tr.qdd).reshape(-1, model.p_b)     # one C loop, rows as vstack
        W = W / np.maximum(np.linalg.norm(W, axis=0), 1e-12)
        cond = np.linalg.cond(W)
        if cond < best_cond:
            best, best_cond = (q0, a, b), cond
    _BEST[key] = best
    return fourier(t, *best, wf)


# The design (the candidate chosen, the amplitude after shrinking) depends on the spec, the model and the
# arguments, not on the grid: a scenario's check and its run ask for the same design on two grids, so it is
# made once per process (measured: 35 ms of a 20 s arm3 run's set-up). Keys: the spec's and the model's content.
_BEST: dict = {}
_SHRUNK: dict = {}


def _design_key(spec, model, *args):
    def frozen(x):
        return None if x is None else tuple(np.asarray(x, float).ravel().tolist())
    mkey = None if model is None else (str(model.lib_path), frozen(model.nominal_base_params))
    lim = spec.limits()
    return (spec.sha256, mkey) + tuple(frozen(lim[k]) for k in ("q_min", "q_max", "qd_max", "tau_max")) + tuple(
        frozen(a) if isinstance(a, (list, tuple, np.ndarray)) else a for a in args)


def quintic_segment(t, qa, qb, T):
    """Rest-to-rest quintic from qa to qb over T seconds; t (N,) clipped into [0, T]."""
    tau = np.clip(np.asarray(t, float) / T, 0.0, 1.0)[:, None]
    d = (np.asarray(qb) - np.asarray(qa))[None, :]
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    sd = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / T
    sdd = (60 * tau - 180 * tau**2 + 120 * tau**3) / T**2
    return qa + d * s, d * sd, d * sdd


def waypoints(t, points, segment_time, dwell=0.0, repeat=False, start_delay=0.0) -> Trajectory:
    """Quintic moves through `points` (K, n), `segment_time` s each, `dwell` s at every point.

    repeat=True goes back and forth through the points until t ends (repeated motion).
    """
    t = np.asarray(t, float)
    P = np.asarray(points, float)
    seq = list(P) + (list(P[-2:0:-1]) if repeat else [])
    n = P.shape[1]
    q = np.tile(P[0], (len(t), 1))
    qd = np.zeros((len(t), n))
    qdd = np.zeros((len(t), n))
    t0 = start_delay
    k = 0
    while True:
        qa, qb = seq[k % len(seq)], seq[(k + 1) % len(seq)]
        m = t >= t0
        qq, vv, aa = quintic_segment(t[m] - t0, qa, qb, segment_time)
        q[m], qd[m], qdd[m] = qq, vv, aa
        t0 += segment_time + dwell
        k += 1
        if t0 >= t[-1] or (not repeat and k >= len(P) - 1):
            break
    return Trajectory(t, q, qd, qdd)
