"""Robust to change after calibration: identify and calibrate on the plant as it is, then evaluate on a plant
whose friction rose 30 % with a Stribeck effect (Fs = 1.5 Fc, vs = 0.05 rad/s) and which carries an unknown
1 kg payload; force pulses (60 N, 60 ms, on a random link every PULSE_EVERY s) measure detection alongside.

Usage: python scripts/changed_plant.py ROBOT EVAL_SECONDS OUT.json [IDENT_SECONDS]
An alarm episode (rising edge of the threshold rule) starting within [onset, onset + 0.25 s] of a pulse is a
detection; every other episode is a false alarm. Thresholds: the paper's k (4 sigma joint 1, 3 others),
persistence 5 ms, reversal band and inertia scaling as in scenarios/cup.toml; reaction none (the run goes on).
"""
import json
import sys
import time

import numpy as np

from armguard.runtime import load_model
from armguard.runtime.experiments.identify import identify_robot
from armguard.runtime.experiments.runs import calibrate_scenario
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate

PULSE_EVERY = 20.0
robot, dur, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
ident_s = float(sys.argv[4]) if len(sys.argv) > 4 else 60.0
m = load_model(robot)
t0 = time.time()
_, ident, _ = identify_robot(m, duration=ident_s)
a_hat = np.array(ident["a_hat"])
task = {"kind": "fourier", "period": 8.0, "amplitude": 0.4, "candidates": 1, "torque_margin": 0.5}
det = {"kind": "residual", "persistence_ms": 5.0, "reversal_band": True, "inertia_scaling": True}
ctrl = {"initial": "nominal", "forgetting": 0.05}
base = load_scenario("identify", robot_override=robot).replace(trajectory=task, detector=det, controller=ctrl,
                                                               reaction={"kind": "none"}, seed=11)
cal = calibrate_scenario(base.replace(duration=20.0), m, a_hat, repeats=2)
rng = np.random.default_rng(5)
starts = np.arange(10.0, dur - 1.0, PULSE_EVERY)
events = [{"shape": "pulse", "link": int(rng.integers(2, m.n + 1)), "magnitude": 60.0,
           "direction": rng.normal(size=3).round(3).tolist(), "point": [0.0, 0.0, 0.0], "start": float(s),
           "duration": 0.06} for s in starts]
changed = {"friction_scale_v": 1.3, "friction_scale_c": 1.3, "stribeck": 1.5,
           "payload": {"mass": 1.0, "com": [0.0, 0.0, 0.05], "attach_time": 0.0}}
ev = base.replace(duration=dur, plant=changed, events=tuple(events), seed=12)
r = simulate(ev, model=m, calibration=cal, a0=np.array(cal.a_hat), record=False)
alarm = r.log["alarm"].astype(int)
rise = np.flatnonzero(np.diff(np.r_[0, alarm]) == 1) * ev.control_dt
hit = np.zeros(len(starts), bool)
false = 0
for t in rise:
    k = np.flatnonzero((t >= starts) & (t <= starts + 0.25))
    if len(k):
        hit[k[0]] = True
    else:
        false += 1
res = {"robot": robot, "eval_s": dur, "ident_s": ident_s, "identification_converged": ident["converged"],
       "relative_error_vs_plant_at_identification": ident["relative_error_vs_plant"],
       "change": changed, "false_alarms": int(false), "false_alarms_per_hour": false / dur * 3600.0,
       "pulses": int(len(starts)), "detected": int(hit.sum()),
       "detection_rate": float(hit.mean()) if len(hit) else None,
       "sigma_Nm": list(cal.sigma), "wall_s": time.time() - t0}
print(json.dumps(res))
with open(out, "w") as fh:
    json.dump(res, fh, indent=1)
