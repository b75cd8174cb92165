"""Worker jobs of the detection benchmark (runtime.bench.detection): identification, calibration,
evaluation of one case (all four detectors), compute time. Each is a pure function of its arguments
(a Case and the shared context: identified a_hat, calibration), so records do not depend on where a job
runs. Runs use runtime.simulation.loop.simulate; the shared rule is applied offline (runtime.bench.evaluate
scores each run) as detectors.ThresholdRule does in the loop: |r_i - mu_i| > k_i sigma_i + reversal band, for
P steps. The benchmark's settings live in runtime.bench.settings (re-exported here).
"""

from __future__ import annotations

import functools
import math
import time

import numpy as np

from armguard.runtime.bench import calibrated as CB
from armguard.runtime.bench import calibstats as CS
from armguard.runtime.bench import cases as BC
from armguard.runtime.bench import metrics as M
from armguard.runtime.bench.evaluate import evaluate
from armguard.runtime.bench.residuals import logged_residual
from armguard.runtime.bench.seqdet import SEQ
from armguard.runtime.bench.settings import (  # noqa: F401  (re-exported: the studies read them from here)
    A_LOG_S,
    ADAPTIVE_PLUS,
    ALL_DETECTORS,
    ARM_S,
    DETECTORS,
    FORCE_EDGES,
    GRACE_S,
    ID_BANDWIDTH,
    KS,
    MARGIN,
    OBSERVER_GAIN,
    OFFLINE,
    PERSISTENCE_MS,
    PREFILTER_MS,
    PS,
    REFRACTORY_S,
    REV_V,
)


@functools.lru_cache(maxsize=None)
def _model(robot):
    from armguard.runtime.model import load_model

    return load_model(robot)


def _det_table(plus: bool, k=None, ctx=None) -> dict:
    """The scenario detector table of the shared rule (k sigma + reversal band, 5 ms), adaptive+ extras
    (ADAPTIVE_PLUS, or ctx["adaptive_plus"] for an ablation)."""
    d = {"kind": "residual", "persistence_ms": PERSISTENCE_MS, "observer_gain": OBSERVER_GAIN,
         "reversal_band": True, "reversal_velocity": REV_V, "prefilter_ms": PREFILTER_MS}
    if k is not None:
        d["k"] = [float(x) for x in k]
    return {**d, **((ctx or {}).get("adaptive_plus") or ADAPTIVE_PLUS)} if plus else d


def _cal(robot, det, entry):
    """A runtime Calibration (mu, sigma; with the rule calibration chose, when the entry has one: the monitor then
    applies it as it is, k, band, arming) from a calibration entry of detection.pool_calibration."""
    from armguard.runtime.control.calibration import Calibration

    kind = det if det in ("momentum", "id") else "residual"      # adaptive, adaptive+, pdff: the paper's residual
    return Calibration(robot=robot, detector=kind, mu=tuple(entry["mu"]), sigma=tuple(entry["sigma"]), a_hat=None,
                       base_param_names=(), samples=int(entry["samples"]), skip_s=ARM_S, rule=entry.get("rule"),
                       format=2 if entry.get("rule") else 1)


def _extra(run, model, qd_des) -> np.ndarray:
    """(N, n) the reversal band of a run, from its Fc^ log (zero-order hold) and the desired velocity."""
    fc_idx = [model.base_param_names.index(f"Fc{i + 1}") for i in range(model.n)]
    N = len(run.t)
    k = np.minimum(np.arange(N) // max(int(round(A_LOG_S / run.dt)), 1), len(run.a_log) - 1)
    qd_meas = run.log.get("qd_meas")
    return CS.reversal_extra(np.asarray(qd_des)[:N], run.a_log[k][:, fc_idx], REV_V,
                            qd_meas=None if qd_meas is None else np.asarray(qd_meas)[:N])


def id_residual(run, model, a_fix, bandwidth: float = ID_BANDWIDTH, prefilter_ms: float = PREFILTER_MS
                ) -> np.ndarray:
    """(N, n) N m the monitor's "id" residual on a run's log (`logged_residual`), through the prefilter."""
    return logged_residual(run, model, a_fix, detector="id", id_bandwidth=bandwidth,
                           prefilter_s=prefilter_ms * 1e-3 or None)


# --- jobs (run in workers) -------------------------------------------------------------------------

def identify_job(robot: str, duration: float) -> dict:
    """The 'identify' scenario (as experiments.runs.identify runs it); if it has not converged (error > 0.3), a
    fallback on the benchmark's task motion from a 10 %-off estimate (measured: panda's identification
    trajectory saturates its torques)."""
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    model = _model(robot)
    sc = load_scenario("identify", robot_override=robot).replace(duration=duration, seed=0)
    r = simulate(sc, model=model, record=False)
    err = M.param_error(r.a_log, r.a_true)
    out = {"robot": robot, "duration_s": duration, "method": "experiments.adaptive_identification (converge, 50 % off)",
           "t": r.a_log_t[::10].tolist(), "error": np.nan_to_num(err[::10], nan=1e9).tolist()}
    final = float(err[-1]) if np.isfinite(err[-1]) else math.inf
    out["converge_error_final"] = final
    if final > 0.3:
        case = BC.Case("ident", robot, "free", 0, "calib", duration, 0.0, {}, BC.task(robot),
                       {"initial": "offset", "initial_error": 0.1})
        r = simulate(BC.scenario(case), model=model, detector="none", record=False)
        err = M.param_error(r.a_log, r.a_true)
        out.update({"method": "fallback: task trajectory, 10 % off", "t": r.a_log_t[::10].tolist(),
                    "error": np.nan_to_num(err[::10], nan=1e9).tolist()})
    out.update({"a_id": r.a_hat.tolist(), "error_final": float(err[-1]),
                "t_conv_s": M.convergence_time(r.a_log_t, err, 0.1)})
    return out


def _warm(sc, model, a_id, warm):
    from armguard.runtime.simulation.loop import simulate

    if warm <= 0:
        return None
    w = simulate(sc.replace(duration=warm, events=(), obstacles=()), model=model, a0=a_id, detector="none",
                 record=False)
    return w.a_hat


def _qd_des(sc, model):
    from armguard.runtime.scenarios.build import trajectory_for

    return trajectory_for(sc, model.spec).qd


def calib_job(case, ctx) -> dict:
    """Stage 1 of calibration: residual statistics of adaptive, momentum and pdff on one collision-free run."""
    from armguard.runtime.simulation.loop import simulate

    model = _model(case.robot)
    a_id = np.array(ctx["a_id"][case.robot])
    sc = BC.scenario(case).replace(detector=_det_table(False))
    a0 = _warm(sc, model, a_id, case.warmup)
    A = simulate(sc, model=model, a0=a0, detector="none", record_momentum=True, momentum_gain=OBSERVER_GAIN,
                 a_log_every=A_LOG_S)
    P = simulate(sc, model=model, a0=a_id, detector="none", controller="pdff", a_log_every=A_LOG_S)
    qd = _qd_des(sc, model)
    p = int(round(PERSISTENCE_MS * 1e-3 / sc.control_dt))
    r_id = id_residual(A, model, A.a_log[0] if a0 is None else a0)
    # log "r" is the monitor's residual (eps through the prefilter, detector none), "r_mom" the observer's
    # through it; "eps" itself is unfiltered: the shared strength reference ("reference") stays on it
    out = {det: CS.calib_stats(r, _extra(run, model, qd), run.t > ARM_S, p)
           for det, run, r in (("adaptive", A, A.log["r"]), ("momentum", A, A.log["r_mom"]),
                               ("id", A, r_id), ("pdff", P, P.log["r"]), ("reference", A, A.log["eps"]))}
    keep = A.t > ARM_S          # the streams of the sequential tests (whitening, threshold; seqdet.design)
    out["_raw"] = {"adaptive": A.log["r"][keep].astype(np.float32), "momentum": A.log["r_mom"][keep].astype(
        np.float32)}
    out["_seg"] = {det: CB.segment(run, r, _extra(run, model, qd))
                   for det, run, r in (("adaptive", A, A.log["r"]), ("momentum", A, A.log["r_mom"]),
                                       ("id", A, r_id), ("pdff", P, P.log["r"]))}
    return out


def calib_plus_job(case, ctx) -> dict:
    """Stage 2: adaptive+ on the same runs (suspicion band on adaptive's sigma; never latching: a
    collision-free run), so that adaptive+ gets thresholds of its own residual."""
    from armguard.runtime.simulation.loop import simulate

    model = _model(case.robot)
    a_id = np.array(ctx["a_id"][case.robot])
    cal = ctx["calibration"][f"{case.robot}/{case.condition}"]["adaptive"]
    sc = BC.scenario(case).replace(detector=_det_table(True, [1e6] * model.n, ctx))
    a0 = _warm(sc, model, a_id, case.warmup)
    A = simulate(sc, model=model, a0=a0, detector="residual", calibration=_cal(case.robot, "adaptive", cal),
                 a_log_every=A_LOG_S)
    p = int(round(PERSISTENCE_MS * 1e-3 / sc.control_dt))
    band = _extra(A, model, _qd_des(sc, model))
    return {"adaptive+": CS.calib_stats(A.log["r"], band, A.t > ARM_S, p),
            "_seg": {"adaptive+": CB.segment(A, A.log["r"], band)}}


def eval_job(case, ctx) -> list[dict]:
    """All detector records of one evaluation case (see the module docstring)."""
    from armguard.runtime.simulation.loop import simulate

    model = _model(case.robot)
    a_id = np.array(ctx["a_id"][case.robot])
    cal = ctx["calibration"][f"{case.robot}/{case.condition}"]
    base = BC.scenario(case)
    # in-loop rules: each detector's calibrated k; adaptive+ keeps adaptive's sigma for its suspicion band
    # (as in its calibration), its own thresholds expressed on that sigma
    kplus = np.asarray(cal["adaptive+"]["k"]) * np.asarray(cal["adaptive+"]["sigma"]) / np.asarray(
        cal["adaptive"]["sigma"])
    cals = {d: _cal(case.robot, d, cal[d]) for d in DETECTORS}
    cals["adaptive+"] = _cal(case.robot, "adaptive+", {**cal["adaptive+"], "sigma": cal["adaptive"]["sigma"],
                                                       "rule": CB.on_sigma(cal["adaptive+"], cal["adaptive"]["sigma"])})
    sc = {d: base.replace(detector=_det_table(d == "adaptive+", kplus if d == "adaptive+" else cal[d]["k"], ctx))
          for d in DETECTORS}
    kw = {"model": model, "a_log_every": A_LOG_S, "record_momentum": True, "momentum_gain": OBSERVER_GAIN}
    t0 = time.perf_counter()
    a0 = _warm(base, model, a_id, case.warmup)
    runs = {}
    A = simulate(sc["adaptive"], calibration=cals["adaptive"], detector="residual", a0=a0, **kw)
    runs["adaptive"] = (A, A.log["r"])
    Ap = simulate(sc["adaptive+"], calibration=cals["adaptive+"], detector="residual", a0=a0, **kw)
    runs["adaptive+"] = (Ap, Ap.log["r"])
    if case.family != "cold":
        P = simulate(sc["pdff"], calibration=cals["pdff"], detector="residual", a0=a_id, controller="pdff", **kw)
        runs["pdff"] = (P, P.log["r"])
    baseline = None
    if case.closed_loop:
        kwm = {k: v for k, v in kw.items() if k != "record_momentum"}
        Mo = simulate(sc["momentum"], calibration=cals["momentum"], detector="momentum", a0=a0, **kwm)
        runs["momentum"] = (Mo, Mo.log["r"])
        baseline = simulate(base, detector="none", a0=a0, **kwm)
    else:
        runs["momentum"] = (A, A.log["r_mom"])
        runs["id"] = (A, id_residual(A, model, A.a_log[0] if a0 is None else a0))   # cold: the first logged a^
    wall = time.perf_counter() - t0
    qd = _qd_des(base, model)
    recs = []
    for det, (run, r) in runs.items():
        recs += evaluate(case, det, run, r, cal, _extra(run, model, qd), model, baseline)
    if not case.closed_loop:                   # sequential tests on the logged residuals of the adaptive run
        for det, (res, _test) in SEQ.items():
            if det in cal:
                recs += evaluate(case, det, A, A.log["r" if res == "adaptive" else "r_mom"], cal, None, model)
    for rec in recs:
        rec["timing"]["case_wall_s"] = wall
    return recs



def timing_job(robot: str, ctx) -> dict:
    """Controller + detector compute time per control step (µs), replaying 3000 logged steps."""
    from armguard.runtime.scenarios.build import build_detector, controller_for, trajectory_for
    from armguard.runtime.simulation.loop import simulate

    model = _model(robot)
    case = BC.make_case(robot, "free", 0, quick=True, role="calib", duration=3.0)
    sc = BC.scenario(case).replace(detector=_det_table(False))
    run = simulate(sc, model=model, a0=np.array(ctx["a_id"][robot]), detector="none")
    tr = trajectory_for(sc, model.spec, model=model)
    entry = ctx["calibration"].get(f"{robot}/full") or next(v for k, v in ctx["calibration"].items()
                                                            if k.startswith(robot + "/"))
    cal = _cal(robot, "adaptive", entry["adaptive"])
    from armguard.runtime.control.detectors import reversal_band
    from armguard.runtime.control.monitor import MonitorOptions

    mo = MonitorOptions()                          # the band's defaults, as the monitor applies them
    q, qd = run.log["q"], run.log["qd"]
    fc_idx = np.array([model.base_param_names.index(f"Fc{i + 1}") for i in range(model.n)])
    out = {}
    for det in DETECTORS:
        ctrl = controller_for(sc, model, tr, kind="pdff" if det == "pdff" else "adaptive",
                              a0=np.array(ctx["a_id"][robot]))
        rule, obs = build_detector(sc.replace(detector=_det_table(det == "adaptive+")).detector, model, sc.control_dt,
                                   kind="momentum" if det == "momentum" else "residual", calibration=cal)
        best = math.inf
        for _ in range(3):
            t0 = time.perf_counter()
            for k in range(len(q)):
                tau_a, tau_d, _ = ctrl.step(q[k], qd[k], tr.q[k], tr.qd[k], tr.qdd[k], True)
                r = obs.update(q[k], qd[k], tau_a, ctrl.a_hat) if obs is not None else tau_a - tau_d
                rule.update(r, reversal_band(ctrl.a_hat[fc_idx], tr.qd[k], REV_V, qd_meas=qd[k],
                                             stick=mo.stick_band, v_stick=mo.stick_velocity,
                                             w_stick=mo.stick_width, margin=mo.friction_margin))
            best = min(best, (time.perf_counter() - t0) / len(q) * 1e6)
        out[det] = best
    return {"robot": robot, "us_per_step": out, "steps": int(len(q))}


def job(kind: str, item, ctx):
    """Dispatch one job: kind in identify (item = (robot, duration)), calib, calib+, eval (item = Case),
    timing (item = robot)."""
    return {"identify": lambda: identify_job(*item), "calib": lambda: calib_job(item, ctx),
            "calib+": lambda: calib_plus_job(item, ctx),
            "eval": lambda: eval_job(item, ctx), "timing": lambda: timing_job(item, ctx)}[kind]()
