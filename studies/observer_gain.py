"""What the momentum observer's gain K_O, and the inverse-dynamics residual's filter bandwidth, do to delay,
sensitivity and false alarms , measured on the detection
benchmark's own cases.

The observer r = K_O (p - p0 - integral(tau - beta + r)) follows the external torque through a first-order lag
of time constant 1/K_O (20 ms at the benchmark's K_O = 50). A larger gain shortens the lag and passes more
sensor noise. The "id" residual tau_f - Y(q, qd_f, qdd_f) a^ (the monitor's detector "id": a second-order
state-variable filter of bandwidth w on tau, qd and qdd) does not wait for any loop either, but its filter
lags by about 2 / w and double differentiation lets noise in as w grows. Which wins is measured here, per
residual and setting, with everything else fixed:
1. the benchmark's collision-free calibration runs and its impact and free runs of one robot (cases.make_case,
   calibration_cases; condition "full": noise, friction x1.2-1.6 with Stribeck, payload), each simulated once
   with the adaptive controller from the benchmark's identified start (bench/results/detection/results.json);
2. the observer re-run offline on each run's logged measurements (q_meas, qd_meas, tau_mon, the sample
   stamps) and its fixed estimate, at every gain (checked: at K_O = 50 it equals the in-loop r_mom); the id
   residual by the Monitor itself (detector "id", fault checks off) on the same samples and estimate; and
   adaptive's own eps as logged (the paper's detector, same runs);
3. per gain, the calibration pooled as the benchmark does (calibstats.pool_stats, k = 1.4 x the largest
   persistent deviation), then jobs.evaluate scores the impacts and the free runs (delay, strong impacts
   against adaptive's eps reference, false alarms).

Run: python studies/observer_gain.py [ROBOT] [N_IMPACT] [N_FREE] -> bench/results/observer_gain_ROBOT.json
"""

from __future__ import annotations

import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

GAINS = (25.0, 50.0, 100.0, 200.0, 400.0)               # K_O, 1/s
ID_BW = (30.0, 60.0, 120.0, 240.0)                      # rad/s, the id residual's filter bandwidth
KINDS = [("eps", 0.0)] + [("momentum", g) for g in GAINS] + [("id", w) for w in ID_BW]   # eps: adaptive's own
ROOT = Path(__file__).resolve().parents[1]


def _setup(robot):
    from armguard.runtime.bench import jobs as J

    d = json.loads((ROOT / "bench/results/detection/results.json").read_text())
    return J._model(robot), np.array(d["identification"][robot]["a_id"])


def _simulate(case):
    from armguard.runtime.bench import cases as BC
    from armguard.runtime.bench import jobs as J
    from armguard.runtime.simulation.loop import simulate

    model, a_id = _setup(case.robot)
    sc = BC.scenario(case).replace(detector=J._det_table(False))
    a0 = J._warm(sc, model, a_id, case.warmup)
    a0 = a_id if a0 is None else a0
    A = simulate(sc, model=model, a0=a0, detector="none", record_momentum=True, momentum_gain=J.OBSERVER_GAIN,
                 a_log_every=J.A_LOG_S)
    return model, sc, a0, A


def observer_offline(model, run, a0, gain) -> np.ndarray:
    """(N, n) the momentum residual re-run on the log at gain K_O (1/s), the estimate fixed at a0."""
    from armguard.runtime.control.detectors import MomentumObserver

    q, qd = np.asarray(run.log["q_meas"], float), np.asarray(run.log["qd_meas"], float)
    tau, t = np.asarray(run.log["tau_mon"], float), np.asarray(run.log["t_meas"], float)
    obs = MomentumObserver(model, gain, run.dt)
    p, beta = obs.terms_batch(q, qd, np.asarray(a0, float))
    out = np.zeros_like(q)                   # 0 where the monitor did not run (braking after a fault)
    for k in np.flatnonzero(np.isfinite(t)):
        dt = run.dt if k == 0 else float(t[k] - t[k - 1])
        out[k] = obs.update(None, None, tau[k], None, dt, terms=(p[k], beta[k]))
    return out


def id_offline(model, run, a0, bandwidth) -> np.ndarray:
    """(N, n) the monitor's inverse-dynamics residual (detector "id") on the log, the estimate fixed at a0
    (the benchmark's own `jobs.id_residual`)."""
    from armguard.runtime.bench.jobs import id_residual

    return id_residual(run, model, a0, bandwidth)


def residual(kind, model, run, a0) -> np.ndarray:
    name, x = kind
    if name == "eps":                              # the paper's residual tau_a - tau_d, as the loop logged it
        return np.asarray(run.log["eps"], float)
    return observer_offline(model, run, a0, x) if name == "momentum" else id_offline(model, run, a0, x)


def calib_part(case) -> dict:
    from armguard.runtime.bench import calibstats as CS
    from armguard.runtime.bench import jobs as J

    model, sc, a0, A = _simulate(case)
    extra = J._extra(A, model, J._qd_des(sc, model))
    keep = A.t > J.ARM_S
    p = int(round(J.PERSISTENCE_MS * 1e-3 / sc.control_dt))
    out = {"adaptive": CS.calib_stats(A.log["eps"], extra, keep, p),
           "check_max_abs_diff_at_50": float(np.max(np.abs(observer_offline(model, A, a0, 50.0) - A.log["r_mom"])))}
    for kd in KINDS:
        out[kd] = CS.calib_stats(residual(kd, model, A, a0), extra, keep, p)
    return out


def eval_part(args) -> dict:
    from armguard.runtime.bench import jobs as J

    case, cals = args
    model, sc, a0, A = _simulate(case)
    extra = J._extra(A, model, J._qd_des(sc, model))
    out = {}
    for kd in KINDS:
        r = residual(kd, model, A, a0)
        cal = {"adaptive": cals["adaptive"], "momentum": cals[kd]}
        A.log["r_mom"] = r                      # isolation reads the run's momentum residual (scored as such)
        recs = J.evaluate(case, "momentum", A, r, cal, extra, model)
        out[kd] = [{k: x.get(k) for k in ("case", "contact", "detected", "delay_ms", "strong", "peak_N", "alarms",
                                          "exposure_s", "premature", "oracle_delay_ms", "excluded")} for x in recs]
    return out


def summarise(recs) -> dict:
    from armguard.runtime.bench import metrics as M

    imp = [r for r in recs if r["contact"] and not r.get("excluded")]
    free = [r for r in recs if not r["contact"] and r.get("exposure_s")]
    strong = [r for r in imp if r["strong"]]
    return {"impacts": len(imp), "impacts_detected": sum(bool(r["detected"]) for r in imp),
            "strong": len(strong), "strong_detected": sum(bool(r["detected"]) for r in strong),
            "strong_delay_ms": M.percentiles([r["delay_ms"] for r in strong if r["detected"]]),
            "strong_oracle_delay_ms": M.percentiles([r["oracle_delay_ms"] for r in strong if r["detected"]]),
            "premature": sum(bool(r["premature"]) for r in imp),
            "false_alarms": sum(r["alarms"] or 0 for r in free),
            "free_hours": sum(r["exposure_s"] for r in free) / 3600.0}


def main(robot="arm3", n_impact=12, n_free=12, workers=2):
    from armguard.runtime.bench import calibstats as CS
    from armguard.runtime.bench import cases as BC
    from armguard.runtime.bench.jobs import MARGIN
    from armguard.runtime.scenarios.build import paper_k

    t0 = time.perf_counter()
    calib = BC.calibration_cases(robot, "full")
    evals = [BC.make_case(robot, "impact", i) for i in range(n_impact)] + \
            [BC.make_case(robot, "free", i) for i in range(n_free)]
    with ProcessPoolExecutor(workers) as ex:
        parts = list(ex.map(calib_part, calib))
        n = _setup(robot)[0].n
        cals = {"adaptive": CS.pool_stats([p["adaptive"] for p in parts], paper_k(n), MARGIN)}
        for kd in KINDS:
            cals[kd] = CS.pool_stats([p[kd] for p in parts], paper_k(n), MARGIN)
        outs = list(ex.map(eval_part, [(c, cals) for c in evals]))
    rows = []
    for kd in KINDS:
        recs = [x for o in outs for x in o[kd]]
        setting = ({"gain_per_s": kd[1], "time_constant_ms": 1e3 / kd[1]} if kd[0] == "momentum"
                   else {"bandwidth_rad_s": kd[1]} if kd[0] == "id" else {})
        rows.append({"residual": kd[0], **setting,
                     "sigma_N_m": cals[kd]["sigma"], "k": cals[kd]["k"], **summarise(recs)})
    res = {"robot": robot, "method": __doc__.split("\n\n")[1].strip(), "calibration_runs": len(calib),
           "impact_runs": n_impact, "free_runs": n_free, "offline_check_max_abs_diff_N_m_at_50":
               max(p["check_max_abs_diff_at_50"] for p in parts), "wall_s": time.perf_counter() - t0,
           "date": time.strftime("%Y-%m-%d %H:%M:%S"), "rows": rows}
    from armguard.fileio import atomic_write_text

    atomic_write_text(ROOT / f"bench/results/observer_gain_{robot}.json", json.dumps(res, indent=1) + "\n")
    for r in rows:
        keys = ("impacts_detected", "strong_detected", "strong", "false_alarms", "free_hours")
        print(r["residual"], r.get("gain_per_s", r.get("bandwidth_rad_s")), {k: r[k] for k in keys},
              r["strong_delay_ms"]["median"], flush=True)
    return res


if __name__ == "__main__":
    a = sys.argv[1:]
    main(a[0] if a else "arm3", int(a[1]) if len(a) > 1 else 12, int(a[2]) if len(a) > 2 else 12)
