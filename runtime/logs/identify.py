"""Base parameters from a log by weighted least squares on the compiled regressor (eq. 2: tau = Y(q, qd, qdd) a_b).

Steps (Gautier & Khalil's standard recipe):
  1. resample the log onto a uniform grid at its median step (irregular stamps, gaps), s;
  2. zero-phase low-pass q and tau with the same filter (|H|^2 = 1/(1 + (f/fc)^8), cutoff_hz), then
     qd, qdd by central differences of the filtered q (quantised positions are cleaner than noisy velocities);
  3. drop edge_s at both ends, keep every `decimate`-th sample; leave out the rows (sample, joint i) where
     |qd_i| < min_speed (Coulomb reversals);
  4. split in time: the last `holdout` fraction is validation, never fitted;
  5. ordinary least squares, then per-joint weights 1/sigma_i from its residual (two-step WLS), with a small
     ridge pull towards the nominal spec (ridge x mean diagonal of the weighted normal matrix) so that
     directions the log does not excite stay at their nominal values instead of wandering;
  6. report validation RMS per joint for the fit and for the nominal spec, and the condition number of the
     weighted regressor (columns scaled to unit norm).
Physical consistency (positive-definite link inertias) is not imposed.
Output JSON: base_params, base_param_names, validation_rms_Nm, nominal_rms_Nm, condition_number, ... ;
usable as `--params` for replay and as the initial estimate of a simulated run (`load_params`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from armguard.errors import InputError
from armguard.runtime.logs.io import lowpass_uniform, uniform_grid


def _stack(model, q, qd, qdd):
    return np.stack([model.regressor(q[k], qd[k], qdd[k]) for k in range(len(q))])


def identify_log(log, model, cutoff_hz: float = 20.0, decimate: int = 5, holdout: float = 0.25,
                 edge_s: float = 0.3, ridge: float = 1e-6, weighted: bool = True, min_speed: float = 0.1) -> dict:
    """Weighted least squares for the base parameters from a RobotLog; see the module docstring."""
    t = log.t
    tu, dt = uniform_grid(t)
    n = model.n
    qu = np.column_stack([np.interp(tu, t, log.q[:, i]) for i in range(n)])
    tauu = np.column_stack([np.interp(tu, t, log.tau[:, i]) for i in range(n)])
    qf = lowpass_uniform(qu, dt, cutoff_hz)
    tf = lowpass_uniform(tauu, dt, cutoff_hz)
    qdf = np.gradient(qf, dt, axis=0)
    qddf = np.gradient(qdf, dt, axis=0)
    inner = (tu >= tu[0] + edge_s) & (tu <= tu[-1] - edge_s)
    keep = np.flatnonzero(inner)[::max(int(decimate), 1)]
    if len(keep) < 4 * model.p_b // n + 10:
        raise InputError(log.path, "t", f"too short for identification ({len(keep)} samples after filtering)")
    split = int(len(keep) * (1.0 - holdout))
    fit, val = keep[:split], keep[split:]
    Yf, Yv = _stack(model, qf[fit], qdf[fit], qddf[fit]), _stack(model, qf[val], qdf[val], qddf[val])
    tf_fit, tf_val = tf[fit], tf[val]
    # near a velocity reversal of joint i its Coulomb torque jumps within ~ms: the low-pass of tau_i and the
    # regressor of the low-passed motion disagree there (measured on arm3, noise-free: 11 % parameter error at
    # 5 Hz, 4 % at 10 Hz, 1 % at 20 Hz with every row); the rows (sample, joint i) with |qd_i| < min_speed
    # are left out of the fit and of the validation (friction is per joint: only row i carries it)
    m_fit, m_val = np.abs(qdf[fit]) >= min_speed, np.abs(qdf[val]) >= min_speed
    a_nom = model.nominal_base_params.copy()          # the nominal spec's values (what the integrator believes)
    w = np.ones(n)
    a = a_nom
    for it in range(2 if weighted else 1):
        A = (Yf * w[None, :, None])[m_fit]
        b = (tf_fit * w)[m_fit]
        M = A.T @ A
        lam = ridge * np.trace(M) / model.p_b
        a = np.linalg.solve(M + lam * np.eye(model.p_b), A.T @ b + lam * a_nom)
        res = np.where(m_fit, tf_fit - np.einsum("kij,j->ki", Yf, a), np.nan)
        w = 1.0 / np.maximum(np.nanstd(res, axis=0), 1e-9)
    A = (Yf * w[None, :, None])[m_fit]
    cn = np.linalg.norm(A, axis=0)
    cond = float(np.linalg.cond(A / np.where(cn > 0, cn, 1.0)))

    def rms(aa):
        e = np.where(m_val, tf_val - np.einsum("kij,j->ki", Yv, aa), np.nan)
        return np.sqrt(np.nanmean(e**2, axis=0))

    return {"format": 1, "robot": model.name, "base_param_names": list(model.base_param_names),
            "base_params": a.tolist(), "validation_rms_Nm": rms(a).tolist(), "nominal_rms_Nm": rms(a_nom).tolist(),
            "condition_number": cond, "weights": w.tolist(), "samples_fit": int(len(fit)), "rows_fit": int(m_fit.sum()),
            "samples_validation": int(len(val)), "cutoff_hz": cutoff_hz, "median_step_ms": dt * 1e3,
            "ridge": ridge, "min_speed_rad_s": min_speed, "log": str(log.path)}


def load_params(path, model) -> np.ndarray:
    """base_params (p_b,) from an `identify` output (or a thresholds file's a_hat), checked against the model."""
    path = Path(path)
    try:
        d = json.loads(path.read_text())
    except OSError as e:
        raise InputError(path, "<file>", f"cannot read: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(path, "<file>", f"not valid JSON: {e}") from None
    if not isinstance(d, dict):
        raise InputError(path, "<file>", "must be a JSON object")
    key = "base_params" if "base_params" in d else "a_hat"
    if key not in d:
        raise InputError(path, "base_params", "missing")
    if d.get("robot", model.name) != model.name:
        raise InputError(path, "robot", f"is for {d.get('robot')!r}, not {model.name!r}")
    names = d.get("base_param_names")
    if names is not None and list(names) != list(model.base_param_names):
        raise InputError(path, "base_param_names", f"do not match {model.name}'s base parameters")
    a = d[key]
    if not isinstance(a, list) or len(a) != model.p_b:
        raise InputError(path, key, f"needs {model.p_b} numbers")
    a = np.asarray(a, float)
    if not np.all(np.isfinite(a)):
        raise InputError(path, key, "has non-finite values")
    return a
