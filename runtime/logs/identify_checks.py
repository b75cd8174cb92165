"""Checks around a log identification: signs of a unit or sign mistake, and the optional inertia floor.

unit_warnings(log): per joint that moves, the least-squares ratio of the logged velocity to dq/dt (q
differentiated per segment, zero-phase low-passed at 20 Hz):
  ~57.3     the velocity is in deg/s (or q in rad and qd in degrees)
  ~1/57.3   the position is in degrees
  ~-1       the velocity's sign is reversed
(within RATIO_TOL), and positions beyond the spec's limits by more than a radian that fit them once divided
by 57.3 (the position in degrees).
friction_sign_warnings(model, a, ex): an excited friction parameter (Fv_i or Fc_i) fitted negative, which a
reversed torque sign on joint i produces (a motor's friction always opposes its motion).
torque_sign_warnings(Y, tau, a_nom): joint i's logged torque is explained far better by the nominal spec
with its sign flipped: RMS(-tau_i - Y_i a_nom) < FLIP_RATIO x RMS(tau_i - Y_i a_nom). The nominal spec is
not fitted to the log, so a flipped joint cannot hide in the fit (its rows only get a large noise sigma).
inertia_floor(model, a, q, P): H(q, a) >= rho H_nom(q) at the poses q (`control.consistency.InertiaFloor`).
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.logs.signals import derivative

DEG = 180.0 / np.pi
RATIO_TOL = 0.15
FLIP_RATIO = 0.5


def velocity_ratio(log) -> np.ndarray:
    """(n,) the least-squares ratio qd_logged / (dq/dt) per joint (NaN where the joint hardly moves or qd was
    estimated from q)."""
    n = log.n
    out = np.full(n, np.nan)
    if log.qd is None or log.qd_estimated:
        return out
    d = derivative(log.t, log.q, 20.0)
    v = log.qd
    for i in range(n):
        den = float(np.sum(d[:, i] ** 2))
        if np.sqrt(den / len(d)) > 1e-3:
            out[i] = float(np.sum(v[:, i] * d[:, i]) / den)
    return out


def unit_warnings(log, limits=None) -> list[str]:
    """Warnings (text) about units or signs of the logged q and qd; see the module docstring."""
    out = []
    for i, r in enumerate(velocity_ratio(log)):
        if not np.isfinite(r):
            continue
        for target, what in ((DEG, "qd is in deg/s while q is in rad (or q in rad, qd in degrees)"),
                             (1.0 / DEG, "q is in degrees while qd is in rad/s"),
                             (-1.0, "the velocity's sign is reversed against the position's")):
            if abs(r / target - 1.0) < RATIO_TOL:
                out.append(f"joint {i + 1}: the logged velocity is {r:.4g} x dq/dt: {what}? (expected 1)")
    if limits is not None:
        lo, hi = np.asarray(limits["q_min"]), np.asarray(limits["q_max"])
        for i in range(log.n):
            qmin, qmax = float(log.q[:, i].min()), float(log.q[:, i].max())
            if (qmax > hi[i] + 1.0 or qmin < lo[i] - 1.0) and lo[i] <= qmin / DEG and qmax / DEG <= hi[i]:
                out.append(f"joint {i + 1}: q spans [{qmin:.4g}, {qmax:.4g}], beyond the limits [{lo[i]:.4g}, "
                           f"{hi[i]:.4g}] rad but within them in degrees: is q in degrees?")
    return out


def friction_sign_warnings(model, a, ex) -> list[str]:
    """Warnings for the excited friction parameters fitted negative (a reversed torque sign)."""
    out = []
    names = list(model.base_param_names)
    excited = {p["name"]: p["excited"] for p in ex["params"]}
    for i in range(model.n):
        bad = [f"{k}{i + 1} = {a[names.index(f'{k}{i + 1}')]:.4g}" for k in ("Fv", "Fc")
               if a[names.index(f"{k}{i + 1}")] < 0 and excited[f"{k}{i + 1}"]]
        if bad:
            out.append(f"joint {i + 1}: friction fitted negative ({', '.join(bad)}): is the torque sign of joint "
                       f"{i + 1} reversed in the log?")
    return out


def torque_sign_warnings(Y, tau, a_nom) -> list[str]:
    """Warnings for joints whose torque the nominal spec explains much better with the sign flipped. Y (M, n,
    p), tau (M, n), a_nom (p,)."""
    pred = np.einsum("kip,p->ki", Y, a_nom)
    keep = np.sqrt(np.mean((tau - pred) ** 2, axis=0))
    flip = np.sqrt(np.mean((-tau - pred) ** 2, axis=0))
    return [f"joint {i + 1}: the nominal spec explains the torque with its sign flipped (RMS {flip[i]:.4g} against "
            f"{keep[i]:.4g} N m): is the torque sign of joint {i + 1} reversed in the log?"
            for i in range(tau.shape[1]) if flip[i] < FLIP_RATIO * keep[i]]


def inertia_floor(model, a, q, P, rho=None, poses: int = 200, passes: int = 3):
    """(a, steps): a (p_b,) projected so that H(q, a) >= rho H_nom(q) at up to `poses` of the poses q (M, n),
    in the metric P (p_b, p_b) (the posterior covariance: the poorly determined directions move most)."""
    from armguard.runtime.control.consistency import DEFAULT_FLOOR, InertiaFloor

    fl = InertiaFloor(model, DEFAULT_FLOOR if rho is None else rho)
    a = np.array(a, float)
    idx = np.unique(np.linspace(0, len(q) - 1, min(poses, len(q))).astype(int))
    steps = 0
    for _ in range(passes):
        taken = sum(fl.project(a, q[k], P) for k in idx)
        steps += taken
        if not taken:
            break
    return a, steps
