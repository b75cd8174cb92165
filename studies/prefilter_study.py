"""Which residual, through which prefilter, on the detection benchmark's own cases (offline).

    python studies/prefilter_study.py ROBOT [N_CALIB N_IMPACT N_FREE] -> bench/results/prefilter_study_ROBOT.json

For N_CALIB calibration cases ("full" condition) and N_IMPACT impact + N_FREE free evaluation cases of the
benchmark (runtime.bench.cases), one adaptive run each (as the benchmark's warm-up and run). On its log, offline:
adaptive's raw eps, De Luca's observer at each K_O of KOS and the monitor's "id" residual at each bandwidth of
WS (both re-run on the logged measurements with the run's starting estimate, as jobs.id_residual does), each
through the causal moving average of each length in MS (prefilter.moving_average; 1 = none). Each variant gets its
own calibration as the benchmark's (mu, sigma; k = max(paper k, 1.4 x the largest 5 ms deviation beyond the
reversal band)) and its k sigma + band rule with 5 ms persistence, armed at 0.2 s; scored per pulse against the
benchmark's strong-impact reference (adaptive's raw eps). Uses bench/results/detection/results.json's identified a_id.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from armguard.fileio import write_json
from armguard.runtime.bench import calibstats as CS
from armguard.runtime.bench import cases as BC
from armguard.runtime.bench import evaluate as EV
from armguard.runtime.bench import jobs as J
from armguard.runtime.bench import metrics as M
from armguard.runtime.bench.residuals import logged_residual
from armguard.runtime.control.prefilter import moving_average
from armguard.runtime.scenarios.build import paper_k
from armguard.runtime.simulation.loop import simulate

MS = (1, 4, 8, 16)               # samples (ms at 1 kHz)
KOS = (50.0, 100.0, 200.0, 400.0)  # 1/s
WS = (120.0, 240.0, 480.0)       # rad/s
P = int(round(J.PERSISTENCE_MS))


def run_case(case, model, a_id):
    sc = BC.scenario(case).replace(detector=J._det_table(False))
    a0 = J._warm(sc, model, a_id, case.warmup)
    A = simulate(sc, model=model, a0=a0, detector="none", a_log_every=J.A_LOG_S)
    af = A.a_log[0] if a0 is None else a0
    r = {"adaptive": A.log["eps"]}
    for K in KOS:
        r[f"momentum K_O={K:g}"] = logged_residual(A, model, af, detector="momentum", observer_gain=K)
    for w in WS:
        r[f"id w={w:g}"] = J.id_residual(A, model, af, bandwidth=w, prefilter_ms=0.0)
    return sc, A, r


def main(robot, n_cal=6, n_imp=10, n_free=4):
    t0 = time.perf_counter()
    model = J._model(robot)
    results = json.loads(Path("bench/results/detection/results.json").read_text())   # a run of `make bench`
    a_id = np.array(results["identification"][robot]["a_id"])
    parts = {}
    for c in BC.calibration_cases(robot, "full")[:n_cal]:
        sc, A, r = run_case(c, model, a_id)
        ex = J._extra(A, model, J._qd_des(sc, model))
        for name, x in r.items():
            for m in MS:
                parts.setdefault((name, m), []).append(CS.calib_stats(moving_average(x, m), ex, A.t > J.ARM_S, P))
    cal = {key: CS.pool_stats(v, paper_k(model.n), J.MARGIN) for key, v in parts.items()}
    ref_sigma = np.asarray(cal[("adaptive", 1)]["sigma"])
    arm, refr = int(round(J.ARM_S / 1e-3)), int(round(J.REFRACTORY_S / 1e-3))
    stats = {key: {"false_alarms": 0, "pulses": 0, "detected": 0, "strong": 0, "strong_detected": 0,
                   "strong_delays_ms": []} for key in cal}
    hours = 0.0
    for case in BC.make_cases(robots=[robot], counts={robot: {"impact": n_imp, "free": n_free}}):
        sc, A, r = run_case(case, model, a_id)
        ex = J._extra(A, model, J._qd_des(sc, model))
        ev = {key: np.array(EV.RuleSource(CS.excess(moving_average(r[key[0]], key[1]), c["mu"], c["sigma"], ex),
                                          c["k"], P, arm, refr).events(), int) for key, c in cal.items()}
        if case.family == "free":
            hours += len(A.t) * A.dt / 3600.0
            for key in cal:
                stats[key]["false_alarms"] += len(ev[key])
            continue
        force = np.asarray(A.log["contact_force"]).sum(axis=1)
        tau_ext = np.asarray(A.log["tau_ext"])
        for w in EV.contact_windows(case, A, J.GRACE_S):
            k_on, k_end, tr = w["k_on"], w["k_end"], w["truth"]
            peak = float(tr.get("peak_N") or force[k_on:k_end].max(initial=0.0))
            ref = M.strength(tau_ext[k_on:k_end], paper_k(model.n) * ref_sigma)
            strong = peak >= EV.STRONG_N and ref >= EV.STRONG_REF
            for key in cal:
                e = ev[key]
                hit = e[(e >= k_on) & (e < k_end)]
                st = stats[key]
                st["pulses"] += 1
                st["detected"] += int(hit.size > 0)
                st["strong"] += int(strong)
                if strong and hit.size:
                    st["strong_detected"] += 1
                    st["strong_delays_ms"].append(float(hit[0] + 1 - k_on))
    rows = []
    for (name, m), c in sorted(cal.items()):
        st = stats[(name, m)]
        d = st.pop("strong_delays_ms")
        rows.append({"residual": name, "prefilter_samples": m, "sigma_Nm": np.round(c["sigma"], 4).tolist(),
                     "k": np.round(c["k"], 3).tolist(),
                     "threshold_Nm": np.round(np.asarray(c["k"]) * np.asarray(c["sigma"]), 4).tolist(), **st,
                     "strong_delay_ms_median": float(np.median(d)) if d else None})
    out = {"robot": robot, "free_hours": hours, "calibration_cases": n_cal, "impact_cases": n_imp,
           "free_cases": n_free, "wall_s": time.perf_counter() - t0, "how": __doc__.strip().splitlines()[0],
           "rows": rows}
    write_json(Path(f"bench/results/prefilter_study_{robot}.json"), out)
    for x in rows:
        print(f"{x['residual']:22s} MA {x['prefilter_samples']:2d}: FA {x['false_alarms']}, {x['detected']}/"
              f"{x['pulses']} pulses, strong {x['strong_detected']}/{x['strong']} at {x['strong_delay_ms_median']} ms; "
              f"thr {x['threshold_Nm']}")
    return out


if __name__ == "__main__":
    a = sys.argv[1:]
    main(a[0], *(int(x) for x in a[1:4]))
