"""Base parameters from a log, with a prior: a Bayesian (ridge) fit on the compiled regressor, eq. 2:
tau = Y(q, qd, qdd) a_b, that keeps at the nominal spec what the log does not excite, and says so.

Rows (`rows`, per segment: `signals.segments`, nothing interpolated across a gap):
  1. each segment is resampled at the log's median step (small holes only: a gap ends the segment), q and
     tau are zero-phase low-passed with the same filter (|H|^2 = 1/(1 + (f/fc)^8), cutoff_hz), qd, qdd are
     central differences of the filtered q; edge_s is dropped at both ends of every segment (filter edges);
  2. every sample is kept, the still ones too (gravity is information). Coulomb friction's column, sign(qd_i)
     (the regressor's tanh(qd_i / 1 mm/s)), is replaced by a smooth sign tanh(qd_f,i / V_SIGN) of the
     filtered velocity, V_SIGN = 0.01 rad/s: the low-passed torque has no sharp step at a reversal
     (tests/test_log_identify.py compares it with the regressor's own sign on a noise-free arm3 run);
  3. samples are kept every `decimate` (default: a quarter of the cutoff's period); the last `holdout`
     fraction of them in time is held out, never fitted.
Fit (`fit`): a ~ N(a_nom, S) a priori, S = diag(s_j^2), s_j = prior_rel max(|a_nom_j|, a_scale_j) where
a_scale_j is the value whose column would carry 10 % of the log's RMS torque (so a nominal zero has room).
Noise: two classes per joint. Row k of joint i is slow when the filtered |qd_i| < V_SLOW = 0.05 rad/s
(`slow_rows`): there stiction holds the friction torque anywhere in [-Fc_i, Fc_i], which no smooth friction
law predicts, so these rows' residual is several times the moving rows' (the study's Puma 560 log at 1 kHz:
9.7 against 0.36 N m RMS on joint 1, 0.60 against 0.088 N m on joint 5: docs/identification.md). Row k of
joint i has noise N(0, c_i sigma_i,k^2), with sigma_i,k the fit's RMS residual over the rows of its class
(`class_sigma`; a class of fewer than MIN_CLASS_ROWS rows takes the joint's overall RMS) and c_i the rows per
independent sample of joint i (the integrated autocorrelation time of the residual divided by its class
sigma: model error and colored torque noise are not white), all re-estimated from the fit's residual (3
passes). With w_ki = 1 / (c_i sigma_i,k^2):
  Lambda = sum_k,i w_ki Y_ki^T Y_ki + S^-1,  a = Lambda^-1 (sum_k,i w_ki Y_ki^T b_ki + S^-1 a_nom)
standard error sqrt(diag Lambda^-1). The prior's weight is thus S^-1 against the data's, both in the same
units, scaled to the measured noise. A joint that moves less than MIN_RANGE rad in the fitted part holds
its parameters (names ending in its number) at the nominal values outright: the fixed pose of a still joint
lets the other joints' rows pin combinations of them that do not hold at other poses (fitted on arm3 with
its last joint still, they predict that joint several times worse than the nominal spec:
tests/test_log_identify.py). Excitation: the singular values of the whitened regressor
[Y_ki sqrt(w_ki)] S^(1/2) (a value > 1: the data outweigh the prior along that direction) and,
per parameter, shrink_j = posterior std / prior std; a parameter is excited when shrink_j < 0.5 (the data
at least tripled its precision). A joint is unexcited when it moved less than MIN_RANGE rad in the fitted
part or none of its own parameters (names ending in its number) is excited.
Optional (consistent=True): the inertia floor H(q, a) >= rho H_nom(q) at the fitted poses
(`control.consistency.InertiaFloor`, in the posterior covariance's metric).
Output JSON: base_params, base_param_names, validation_rms_Nm, nominal_rms_Nm, excitation, verdict, warnings,
...; usable as `--params` for replay and as the initial estimate of a simulated run (`load_params`).
Units: s, rad, rad/s, rad/s^2, N m.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from armguard.errors import InputError
from armguard.runtime.logs.identify_checks import friction_sign_warnings, torque_sign_warnings, unit_warnings
from armguard.runtime.logs.signals import lowpass_uniform, median_step, segments, uniform_grid

PRIOR_REL = 0.3      # prior std as a fraction of a parameter's scale
SHRINK_EXCITED = 0.5  # posterior / prior std below this: the log excites the parameter
MIN_RANGE = 0.05     # rad: a joint moving less in the fitted part is unexcited
V_SIGN = 0.01       # rad/s, the smooth sign of Coulomb friction in the fit: tanh(qd / V_SIGN)
V_SLOW = 0.05       # rad/s: a joint's rows below this filtered speed form its slow noise class (stiction)
MIN_CLASS_ROWS = 10  # a noise class with fewer rows takes the joint's overall RMS residual
WORSE_TOL = 0.02     # the fit is "worse" on a joint when its held-out RMS exceeds the nominal's by > 2 %


def _interp(tu, t, x):
    return np.column_stack([np.interp(tu, t, x[:, i]) for i in range(x.shape[1])])


def check_options(log, cutoff_hz, holdout):
    """InputError (exit 2) for a held-out fraction outside (0, 1) or a cutoff outside (0, Nyquist)."""
    if not (np.isfinite(holdout) and 0.0 < holdout < 1.0):
        raise InputError(log.path, "--holdout", f"must be a fraction in (0, 1) (the held-out part judges the fit "
                                                f"against the nominal spec), got {holdout}")
    nyq = 0.5 / median_step(log.t)
    if not (np.isfinite(cutoff_hz) and 0.0 < cutoff_hz < nyq):
        raise InputError(log.path, "--cutoff", f"must be in (0, {nyq:.4g}) Hz (the Nyquist frequency of the "
                                               f"log's median step {median_step(log.t) * 1e3:.4g} ms), got {cutoff_hz}")


def rows(log, model, cutoff_hz=20.0, edge_s=0.3, decimate=None) -> dict:
    """The regression rows of a log (see the module docstring): t (M,) s, q, qd, qdd, tau (M, n), sgn (M, n)
    (the smooth friction sign), segment (M,), dt_row (s between kept rows), segments_used/skipped."""
    t = log.t
    dt = median_step(t)
    step = max(int(decimate), 1) if decimate else max(int(round(1.0 / (4.0 * cutoff_hz * dt))), 1)
    out = {k: [] for k in ("t", "q", "qd", "qdd", "tau", "sgn", "segment")}
    used = skipped = 0
    for j, (a, b) in enumerate(segments(t)):
        ts = t[a:b]
        if ts[-1] - ts[0] < 2 * edge_s + 10 * step * dt:
            skipped += 1
            continue
        tu, _ = uniform_grid(ts, dt)
        qf = lowpass_uniform(_interp(tu, ts, log.q[a:b]), dt, cutoff_hz)
        tf = lowpass_uniform(_interp(tu, ts, log.tau[a:b]), dt, cutoff_hz)
        qdf = np.gradient(qf, dt, axis=0)
        qddf = np.gradient(qdf, dt, axis=0)
        sgn = np.tanh(qdf / V_SIGN)
        keep = np.flatnonzero((tu >= tu[0] + edge_s) & (tu <= tu[-1] - edge_s))[::step]
        for k, x in (("t", tu), ("q", qf), ("qd", qdf), ("qdd", qddf), ("tau", tf), ("sgn", sgn)):
            out[k].append(x[keep])
        out["segment"].append(np.full(len(keep), j))
        used += 1
    if not used:
        raise InputError(log.path, "t", f"no segment longer than {2 * edge_s + 10 * step * dt:.2f} s between gaps")
    r = {k: np.concatenate(v) for k, v in out.items()}
    r.update(dt_row=step * dt, segments_used=used, segments_skipped=skipped, step=step)
    return r


def regressor_rows(model, r) -> np.ndarray:
    """Y (M, n, p_b) of the rows, with Coulomb's columns Fc_i replaced by the smooth sign on row i."""
    Y = np.ascontiguousarray(model.regressor(r["q"], r["qd"], r["qdd"]))
    for i in range(model.n):
        j = model.base_param_names.index(f"Fc{i + 1}")
        Y[:, i, j] = r["sgn"][:, i]
    return Y


def param_joint(name: str) -> int:
    """1-based joint of a base parameter from its name's trailing number (ZZ2 -> 2)."""
    m = re.search(r"(\d+)$", name)
    return int(m.group(1)) if m else 0


def correlation_rows(e, max_lag: int = 400) -> np.ndarray:
    """(n,) rows per independent sample of the residuals e (M, n): the integrated autocorrelation time
    1 + 2 sum_k rho_k, summed up to the first lag where rho_k < 0.05 (at least 1)."""
    M, n = e.shape
    out = np.ones(n)
    for i in range(n):
        x = e[:, i] - e[:, i].mean()
        v = float(x @ x)
        if v <= 0 or M < 4:
            continue
        f = np.fft.rfft(x, 2 * M)
        ac = np.fft.irfft(f * np.conj(f))[:min(max_lag, M - 1) + 1] / v
        stop = np.flatnonzero(ac[1:] < 0.05)
        k = int(stop[0]) + 1 if len(stop) else len(ac)
        out[i] = max(1.0, 1.0 + 2.0 * float(ac[1:k].sum()))
    return out


def parameter_scale(Y, tau, a_nom) -> np.ndarray:
    """(p,) a_scale_j = 0.1 RMS(tau) / RMS(Y_j): the value at which parameter j's column would carry 10 % of the
    log's RMS torque (both pooled over all joints). Y (M, n, p), tau (M, n) N m, a_nom (p,); a column of zeros
    gets |a_nom_j| + 1."""
    rms_tau = float(np.sqrt(np.mean(tau**2))) or 1.0
    col = np.sqrt(np.mean(Y**2, axis=(0, 1)))
    return np.where(col > 0, 0.1 * rms_tau / np.where(col > 0, col, 1.0), np.abs(a_nom) + 1.0)


def prior_std(Y, tau, a_nom, prior_rel=PRIOR_REL) -> np.ndarray:
    """(p,) the prior std s_j = prior_rel max(|a_nom_j|, a_scale_j) (`parameter_scale`), in each parameter's
    unit."""
    return prior_rel * np.maximum(np.abs(np.asarray(a_nom, float)), parameter_scale(Y, tau, a_nom))


def slow_rows(qd, v_slow=None) -> np.ndarray:
    """(M, n) bool: the rows where joint i's filtered speed |qd_i| < v_slow rad/s (default V_SLOW): the slow
    noise class."""
    return np.abs(np.asarray(qd)) < (V_SLOW if v_slow is None else v_slow)


def class_sigma(e, slow, min_rows=MIN_CLASS_ROWS):
    """(sd (M, n), sigma (2, n)): the RMS residual of each joint's moving rows (sigma[0]) and slow rows
    (sigma[1]) of e (M, n) N m, and each row's value of it. A class with fewer than min_rows rows takes the
    joint's overall RMS (its sigma entry is NaN when empty)."""
    M, n = e.shape
    sd = np.empty((M, n))
    sig = np.full((2, n), np.nan)
    for i in range(n):
        whole = max(float(np.sqrt(np.mean(e[:, i] ** 2))), 1e-9)
        for k, cls in enumerate((~slow[:, i], slow[:, i])):
            m = int(cls.sum())
            if m:
                v = max(float(np.sqrt(np.mean(e[cls, i] ** 2))), 1e-9) if m >= min_rows else whole
                sd[cls, i] = v
                sig[k, i] = v
    return sd, sig


def fit(Y, tau, a_nom, fixed=None, prior_rel=PRIOR_REL, iters=3, slow=None):
    """The posterior mean (p,), covariance (p, p), prior std s (p,), each row's noise std sd (M, n) (sqrt(c_i)
    sigma_i,class), the classes' RMS residuals sigma (2, n) (moving, slow) and rows per independent sample c
    (n,) (see the module docstring). Y (M, n, p), tau (M, n) N m; fixed (p,) bool: parameters held at a_nom (not
    fitted; their posterior is their prior); slow (M, n) bool: the slow class (`slow_rows`; None: one class)."""
    M, n, p = Y.shape
    fixed = np.zeros(p, bool) if fixed is None else np.asarray(fixed, bool)
    slow = np.zeros((M, n), bool) if slow is None else np.asarray(slow, bool)
    s = prior_std(Y, tau, a_nom, prior_rel)
    free = ~fixed
    Yf, sf, af = Y[:, :, free], s[free], a_nom[free]
    b = tau - np.einsum("kip,p->ki", Y[:, :, fixed], a_nom[fixed])
    sd, sig = class_sigma(b - b.mean(axis=0), slow)
    c = np.ones(n)
    a = a_nom.copy()
    for it in range(iters + 1):
        w = 1.0 / (c[None, :] * sd**2)
        L = np.einsum("kip,kiq,ki->pq", Yf, Yf, w) + np.diag(1.0 / sf**2)
        if it == iters:
            break
        rhs = np.einsum("kip,ki,ki->p", Yf, b, w) + af / sf**2
        a[free] = np.linalg.solve(L, rhs)
        e = b - np.einsum("kip,p->ki", Yf, a[free])
        sd, sig = class_sigma(e, slow)
        c = correlation_rows(e / sd)
    cov = np.diag(s**2)
    Lf = np.linalg.inv(L)
    cov[np.ix_(free, free)] = 0.5 * (Lf + Lf.T)
    return a, cov, s, np.sqrt(c)[None, :] * sd, sig, c


def excitation(model, Y, sd, s, cov, q_fit, fixed) -> dict:
    """The excitation report: singular values of the whitened regressor [Y_ki / sd_ki] S^(1/2) (sd (M, n): each
    row's noise std, from `fit`), per-parameter shrink, per joint."""
    n = model.n
    A = (Y / sd[:, :, None]).reshape(-1, Y.shape[2]) * s[None, :]
    A = A[:, ~fixed]
    sv = np.linalg.svd(A, compute_uv=False)
    se = np.sqrt(np.diag(cov))
    shrink = se / s
    names = list(model.base_param_names)
    params = [{"name": nm, "joint": param_joint(nm), "std_error": float(se[j]), "prior_std": float(s[j]),
               "shrink": float(shrink[j]), "excited": bool(shrink[j] < SHRINK_EXCITED and not fixed[j]),
               "held_at_nominal": bool(fixed[j])}
              for j, nm in enumerate(names)]
    rng = q_fit.max(axis=0) - q_fit.min(axis=0) if len(q_fit) else np.zeros(n)
    joints = []
    for i in range(n):
        own = [p for p in params if p["joint"] == i + 1]
        ok = bool(rng[i] >= MIN_RANGE and any(p["excited"] for p in own))
        joints.append({"joint": i + 1, "range_rad": float(rng[i]), "excited": ok,
                       "excited_params": [p["name"] for p in own if p["excited"]]})
    return {"singular_values": sv.tolist(), "directions_excited": int(np.sum(sv > 1.0)),
            "params": params, "joints": joints,
            "unexcited_joints": [j["joint"] for j in joints if not j["excited"]]}


def identify_log(log, model, cutoff_hz: float = 20.0, decimate: int | None = None, holdout: float = 0.25,
                 edge_s: float = 0.3, prior_rel: float = PRIOR_REL, consistent: bool = False,
                 hold_still: bool = True) -> dict:
    """The fit and its report for a RobotLog (see the module docstring). InputError on bad options or a log
    too short; never returns a non-finite figure. hold_still=False fits the still joints' parameters too (for
    comparison only: tests/test_log_identify.py)."""
    check_options(log, cutoff_hz, holdout)
    if not (np.all(np.isfinite(log.q)) and np.all(np.isfinite(log.tau))):
        raise InputError(log.path, "q/tau", "non-finite samples; cut them out before identification")
    r = rows(log, model, cutoff_hz, edge_s, decimate)
    M = len(r["t"])
    split = int(round(M * (1.0 - holdout)))
    if split < max(model.p_b // model.n + 5, 10) or M - split < 10:
        raise InputError(log.path, "t", f"too short for identification ({M} rows after filtering, {split} to fit)")
    Y = regressor_rows(model, r)
    fi, va = slice(0, split), slice(split, M)
    a_nom = np.array(model.nominal_base_params, float)
    q_fit = r["q"][fi]
    still = np.flatnonzero(q_fit.max(axis=0) - q_fit.min(axis=0) < MIN_RANGE) + 1
    fixed = np.array([hold_still and param_joint(nm) in still for nm in model.base_param_names])
    slow = slow_rows(r["qd"][fi])
    a, cov, s, sd, sig, c = fit(Y[fi], r["tau"][fi], a_nom, fixed, prior_rel, slow=slow)
    floor_steps = 0
    if consistent:
        from armguard.runtime.logs.identify_checks import inertia_floor

        a, floor_steps = inertia_floor(model, a, r["q"][fi], cov)
    ex = excitation(model, Y[fi], sd, s, cov, q_fit, fixed)

    def rms(aa, sl):
        return np.sqrt(np.mean((r["tau"][sl] - np.einsum("kip,p->ki", Y[sl], aa)) ** 2, axis=0))

    val, nom = rms(a, va), rms(a_nom, va)
    sigma = rms(a, fi)
    figures = np.concatenate([a, val, nom, sigma, ex["singular_values"]])
    if not np.all(np.isfinite(figures)):
        raise InputError(log.path, "q/tau", "the fit produced non-finite figures (degenerate log)")
    worse = [i + 1 for i in range(model.n) if val[i] > nom[i] * (1.0 + WORSE_TOL)]
    warnings = (unit_warnings(log, model.spec.limits()) + torque_sign_warnings(Y, r["tau"], a_nom)
                + friction_sign_warnings(model, a, ex))
    return {"format": 2, "robot": model.name, "base_param_names": list(model.base_param_names),
            "base_params": a.tolist(), "validation_rms_Nm": val.tolist(), "nominal_rms_Nm": nom.tolist(),
            "fit_rms_Nm": sigma.tolist(), "noise_sigma_Nm": sigma.tolist(),
            "noise_sigma_moving_Nm": _finite_or_none(sig[0]), "noise_sigma_slow_Nm": _finite_or_none(sig[1]),
            "slow_fraction": slow.mean(axis=0).tolist(),
            "verdict": "worse_than_nominal" if worse else "ok", "worse_joints": worse,
            "excitation": ex, "warnings": warnings,
            "prior": {"kind": "gaussian", "rel": prior_rel, "std": s.tolist(),
                      "rows_per_independent_sample": c.tolist(),
                      "held_at_nominal": [nm for nm, f in zip(model.base_param_names, fixed) if f]},
            "consistent": bool(consistent), "inertia_floor_steps": int(floor_steps),
            "samples_fit": int(split), "samples_validation": int(M - split), "t_split_s": float(r["t"][split]),
            "segments_used": r["segments_used"], "segments_skipped": r["segments_skipped"],
            "cutoff_hz": cutoff_hz, "median_step_ms": median_step(log.t) * 1e3, "row_step_ms": r["dt_row"] * 1e3,
            "log": str(log.path)}


def _finite_or_none(x) -> list:
    """The values of x as floats, None for a non-finite one (an empty noise class), for JSON."""
    return [float(v) if np.isfinite(v) else None for v in x]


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
