"""How much of an impact pulse's joint torque each residual passes (offline, the detection benchmark's own cases).

    python studies/pulse_attenuation.py [ROBOT LINK N_IMPACT] -> bench/results/pulse_attenuation_ROBOT.json  (arm3 3 12)

For the benchmark's first N_IMPACT impact cases (runtime.bench.cases), one adaptive run each, as the benchmark
runs it (warm-up on the task from the identified a_id of bench/results/detection/results.json, then the run). For every
pulse on LINK with a width of 60-150 ms, on the joint where the true external torque peaks: the peak of
|r - mu| over the pulse and the 150 ms after it, divided by the true torque's peak. r is adaptive's residual
eps, the momentum observer or the monitor's "id" residual, each through the 8 ms prefilter. mu is the benchmark's
calibrated mean. A ratio under 1 is torque the residual never shows, so a detector with threshold T needs a
pulse of T / ratio or more. This is F90's other factor, beside the threshold (the "floor").
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from armguard.fileio import atomic_write_text
from armguard.runtime.bench import cases as BC
from armguard.runtime.bench import jobs as J
from armguard.runtime.simulation.loop import simulate

ROOT = Path(__file__).resolve().parents[1]


def main(argv) -> int:
    robot, link, n_imp = (argv + ["arm3", "3", "12"][len(argv):])[:3]
    link, n_imp = int(link), int(n_imp)
    res = json.loads((ROOT / "bench" / "detection" / "results.json").read_text())
    cal = res["calibration"][f"{robot}/full"]
    a_id = np.array(res["identification"][robot]["a_id"])
    model = J._model(robot)
    t0, rows = time.time(), []
    for i in range(n_imp):
        case = BC.make_case(robot, "impact", i)
        base = BC.scenario(case)
        a0 = J._warm(base, model, a_id, case.warmup)
        A = simulate(base.replace(detector=J._det_table(False, cal["adaptive"]["k"])), model=model, detector="none",
                     a0=a0, a_log_every=J.A_LOG_S, record_momentum=True, momentum_gain=J.OBSERVER_GAIN)
        resid = {"adaptive": A.log["r"], "momentum": A.log["r_mom"], "id": J.id_residual(A, model, a0)}
        te = A.log["tau_ext"]
        for p in case.truth["pulses"]:
            k0 = int(p["onset_s"] / A.dt)
            if p["link"] != link or not 0.06 <= p["width_s"] <= 0.15 or k0 >= len(A.t):
                continue
            k1 = min(k0 + int((p["width_s"] + 0.15) / A.dt), len(A.t))
            j = int(np.argmax(np.abs(te[k0:k1]).max(axis=0)))
            peak = float(np.abs(te[k0:k1, j]).max())
            row = {"case": case.id, "peak_N": p["peak_N"], "width_ms": round(p["width_s"] * 1e3, 1), "joint": j + 1,
                   "tau_ext_peak_Nm": peak}
            row.update({d: float(np.abs(r[k0:k1, j] - cal[d]["mu"][j]).max() / peak) for d, r in resid.items()})
            rows.append(row)
    med = {d: float(np.median([r[d] for r in rows])) if rows else None for d in ("adaptive", "momentum", "id")}
    strong = [r for r in rows if r["tau_ext_peak_Nm"] > 15.0]
    med_strong = {d: float(np.median([r[d] for r in strong])) if strong else None for d in med}
    out = {"robot": robot, "link": link, "impact_cases": n_imp, "pulses": len(rows), "median_ratio": med,
           "median_ratio_over_15Nm": med_strong, "pulses_over_15Nm": len(strong), "rows": rows,
           "how": __doc__.strip().splitlines()[0], "wall_s": time.time() - t0}
    path = ROOT / "bench" / f"pulse_attenuation_{robot}.json"
    atomic_write_text(path, json.dumps(out, indent=1))
    print(json.dumps({k: out[k] for k in ("pulses", "median_ratio", "median_ratio_over_15Nm", "pulses_over_15Nm")}))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
