"""Per-parameter identification error at the end of a run (development diagnostic)."""
import json
import sys

import numpy as np

from armguard.runtime import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate

robot, dur = sys.argv[1], float(sys.argv[2])
ctrl = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
plant = json.loads(sys.argv[4]) if len(sys.argv) > 4 else {}
m = load_model(robot)
sc = load_scenario("converge", robot_override=robot).replace(duration=dur, controller=ctrl, plant=plant)
r = simulate(sc, model=m, record=False)
err = np.linalg.norm(r.a_hat - r.a_true) / np.linalg.norm(r.a_true)
print(robot, ctrl, plant, "rel err %.4f" % err)
d = r.a_hat - r.a_true
for k in np.argsort(-np.abs(d))[:8]:
    print(f"  {m.base_param_names[k]:>6s} hat {r.a_hat[k]:+.4f} true {r.a_true[k]:+.4f} "
          f"nominal {m.nominal_base_params[k]:+.4f}")
