"""Identification of a robot from its nominal model, judged by observable signals only.

`identify_robot(model)` runs the `identify` scenario (an exciting trajectory designed from the nominal
model and limits, composite adaptation from the nominal base parameters) against the plant -- by default
the nominal spec perturbed (sim/perturb.py), or `plant_spec` -- and then a held-out run on a different
exciting trajectory with a_hat frozen. Convergence is decided from what a real integrator sees:

- held-out torque-prediction residual: RMS(W a_hat - tau_f) / RMS(tau_f) on the held-out run, with W and
  tau_f the filtered regressor and torque (runtime/control/composite.py), <= MAX_HELDOUT_RESIDUAL;
- drift rate of a_hat over the last DRIFT_WINDOW_S: ||a(T) - a(T - w)|| / ||a(T)|| / w <= MAX_DRIFT_PER_S;
- saturation fraction: share of control steps with a joint at its torque limit <= MAX_SATURATION;
- everything finite.

`relative_error_vs_plant` (||a_hat - a_b|| / ||a_b|| against the PyBullet read-back) is recorded for the
report only; the decision never reads it.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate

MAX_HELDOUT_RESIDUAL = 0.05
MAX_DRIFT_PER_S = 2e-3
MAX_SATURATION = 0.01
DRIFT_WINDOW_S = 10.0
HELDOUT_S = 8.0


PLANT_KEYS = ("spec", "seed", "perturb")   # the [plant] entries that say which plant it is


def plant_of(sc) -> dict:
    """The [plant] entries of scenario `sc` that name its plant (spec, seed, perturb): what identification and
    calibration must run on to look at the same plant."""
    return {k: sc.plant[k] for k in PLANT_KEYS if k in sc.plant}


def describe_plant(plant: dict | None) -> str:
    """A plant table (plant_of) in words."""
    from armguard.sim.perturb import DEFAULT_PLANT_SEED

    pl = plant or {}
    if pl.get("spec"):
        return f"spec {pl['spec']}"
    if not pl.get("perturb", True):
        return "the nominal spec (unperturbed)"
    return f"nominal perturbed (sim/perturb.py, seed {pl.get('seed', DEFAULT_PLANT_SEED)})"


def identification_scenario(robot, duration=60.0, seed=0, plant_spec=None, overrides=None, plant=None):
    """The `identify` scenario of `robot`; plant: [plant] entries naming the plant (plant_of), plant_spec: a
    spec path (overrides plant's)."""
    sc = load_scenario("identify", robot_override=robot).replace(duration=duration, seed=seed)
    if plant:
        sc = sc.replace(plant=dict(plant))
    if plant_spec:
        sc = sc.replace(plant={"spec": str(plant_spec)})
    for key, val in (overrides or {}).items():
        sc = sc.replace(**{key: val})
    return sc


def _saturation(log, tau_max) -> float:
    tau = log.get("tau_a")
    if tau is None or not len(tau):
        return 0.0
    return float(np.mean(np.any(np.abs(tau) >= tau_max * (1 - 1e-9), axis=1)))


def heldout_residual(model, sc, a_hat, seed=1000, duration=HELDOUT_S) -> float:
    """RMS prediction residual / RMS filtered torque on a held-out exciting trajectory, a_hat frozen."""
    ho = sc.replace(duration=duration, seed=seed, controller={"adapt": False, "initial": "nominal"})
    r = simulate(ho, model=model, a0=np.array(a_hat, float), record=False)
    e2, t2, k = r.pred_stats
    if k == 0 or not np.isfinite(e2) or t2 <= 0 or not np.all(np.isfinite(r.a_hat)):
        return float("inf")
    return float(np.sqrt(e2 / t2))


def time_to(err_t, err, level) -> float | None:
    """First time after which err stays <= level (None if it never does)."""
    above = np.flatnonzero(np.asarray(err) > level)
    if not len(above):
        return float(err_t[0])
    if above[-1] == len(err) - 1:
        return None
    return float(err_t[above[-1] + 1])


def identify_robot(model, duration=60.0, seed=0, plant_spec=None, overrides=None, progress=False, plant=None):
    """(RunResult, identification dict, setup dict). See the module docstring for `converged`. plant: the
    [plant] entries naming the plant to identify on (plant_of(scenario)); plant_spec overrides its spec."""
    sc = identification_scenario(model.name, duration, seed, plant_spec, overrides, plant)
    res = simulate(sc, model=model, record=True, progress=progress)
    setup = res.setup
    tau_max = model.spec.limits()["tau_max"]
    sat = _saturation(res.log, tau_max)
    a = res.a_log
    finite = bool(np.all(np.isfinite(a)) and np.all(np.isfinite(res.a_hat)))
    w = int(round(DRIFT_WINDOW_S / max(res.a_log_t[1] - res.a_log_t[0], 1e-9))) if len(a) > 1 else 0
    if finite and 0 < w < len(a):
        drift = float(np.linalg.norm(a[-1] - a[-1 - w]) / max(np.linalg.norm(a[-1]), 1e-12) / DRIFT_WINDOW_S)
    else:
        drift = float("inf")
    resid = heldout_residual(model, sc, res.a_hat) if finite else float("inf")
    reasons = []
    if not finite:
        reasons.append("the estimate is not finite")
    if resid > MAX_HELDOUT_RESIDUAL:
        reasons.append(f"held-out torque-prediction residual {resid:.3g} > {MAX_HELDOUT_RESIDUAL}")
    if not np.isfinite(drift) and finite:
        reasons.append(f"the run is shorter than the {DRIFT_WINDOW_S:g} s drift window")
    elif drift > MAX_DRIFT_PER_S:
        reasons.append(f"a_hat still drifts {drift:.3g}/s > {MAX_DRIFT_PER_S}/s over the last {DRIFT_WINDOW_S:g} s")
    if sat > MAX_SATURATION:
        reasons.append(f"torque saturated on {sat:.1%} of steps > {MAX_SATURATION:.0%}")
    err = np.linalg.norm(a - res.a_true, axis=1) / np.linalg.norm(res.a_true) if finite else np.array([np.inf])
    ident = {
        "converged": not reasons,
        "reasons": reasons,
        "duration_s": float(duration),
        "heldout_prediction_residual": resid,
        "drift_rate_per_s": drift,
        "saturation_fraction": sat,
        "criteria": {"max_heldout_residual": MAX_HELDOUT_RESIDUAL, "max_drift_per_s": MAX_DRIFT_PER_S,
                     "max_saturation": MAX_SATURATION, "drift_window_s": DRIFT_WINDOW_S, "heldout_s": HELDOUT_S},
        "plant": describe_plant(plant_of(sc)),
        "relative_error_vs_plant": float(err[-1]),
        "relative_error_vs_plant_note": "||a_hat - a_b|| / ||a_b||, a_b read back from PyBullet: for the report, "
                                        "never used by the method",
        "time_to_2pct_s": time_to(res.a_log_t, err, 0.02) if finite else None,
        "a_hat": res.a_hat.tolist(),
    }
    return res, ident, setup
