"""Diagnostic: relative torque-prediction error with a_hat frozen at the plant's own parameters (ablation)."""
import json
import sys

import numpy as np

from armguard.runtime import load_model
from armguard.runtime.scenarios import build
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate
from armguard.sim.perturb import perturbed_spec

robot = sys.argv[1]
sens = json.loads(sys.argv[2])
ctrl = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
m = load_model(robot)
a_true = m.base_params(perturbed_spec(m.spec).true_params())
sc = load_scenario("converge", robot_override=robot).replace(duration=8.0, plant={"sensors": sens},
                                                              controller={"adapt": False, **ctrl})
made = {}
orig = build.build_controller


def spy(*a, **k):
    c = orig(*a, **k)
    made["c"] = c
    return c


import armguard.runtime.simulation.loop as L
L.build_controller = spy
r = simulate(sc, model=m, a0=a_true, record=False)
s = made["c"].pred_stats
print(robot, sens, ctrl, "rel pred err (true a) = %.4f" % np.sqrt(s[0] / s[1]), "final a err",
      np.linalg.norm(r.a_hat - r.a_true) / np.linalg.norm(r.a_true))
