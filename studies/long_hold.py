"""Does the estimate hold with coarse, noisy encoders? 2^17 counts/rev, 2 quanta noise, fd velocity, one-step
delay: identification from the nominal model, then keep running; error vs the PyBullet read-back over time.

Usage: python studies/long_hold.py ROBOT SECONDS OUT.json
"""
import json
import sys
import time

import numpy as np

from armguard.runtime import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate

robot, dur, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
m = load_model(robot)
sc = load_scenario("identify", robot_override=robot).replace(
    duration=dur, plant={"sensors": {"counts_per_rev": 2**17, "q_noise_quanta": 2.0, "velocity": "fd",
                                     "delay_steps": 1}})
t0 = time.time()
r = simulate(sc, model=m, record=False, a_log_every=0.5)
err = np.linalg.norm(r.a_log - r.a_true, axis=1) / np.linalg.norm(r.a_true)
t = r.a_log_t
conv = np.flatnonzero(err <= 0.02)
t_conv = float(t[conv[0]]) if len(conv) else None
after = t >= 60.0
res = {"robot": robot, "sensors": "2^17 counts/rev, 2 quanta noise, fd velocity, 1-step delay", "duration_s": dur,
       "first_time_below_2pct_s": t_conv, "error_at_60s": float(err[np.searchsorted(t, 60.0)]),
       "max_error_60s_to_end": float(err[after].max()) if after.any() else None,
       "error_end": float(err[-1]), "wall_s": time.time() - t0,
       "error_every_30s": [[float(a), float(b)] for a, b in zip(t[::60], err[::60])]}
print(json.dumps({k: v for k, v in res.items() if k != "error_every_30s"}))
with open(out, "w") as fh:
    json.dump(res, fh, indent=1)
