"""Measure identification on shipped robots: relative_error_vs_plant at 60 s, time to 2 %, observable criteria.

Usage: python studies/measure_identification.py OUT.json ROBOT[:PLANT.toml] ...  (60 s each, default sensors)
"""
import json
import sys
import time

from armguard.runtime import load_model
from armguard.runtime.experiments.identify import identify_robot

out, items = sys.argv[1], sys.argv[2:]
rows = []
for it in items:
    robot, _, plant = it.partition(":")
    m = load_model(robot)
    t0 = time.time()
    res, ident, setup = identify_robot(m, duration=60.0, plant_spec=plant or None)
    ident.pop("a_hat")
    err = ident["relative_error_vs_plant"]
    row = {"robot": robot, "plant": plant or "perturbed (default)", "error_at_60s": err,
           "time_to_2pct_s": ident["time_to_2pct_s"], "converged": ident["converged"],
           "heldout_residual": ident["heldout_prediction_residual"], "drift_per_s": ident["drift_rate_per_s"],
           "saturation": ident["saturation_fraction"], "wall_s": time.time() - t0}
    print(json.dumps(row), flush=True)
    rows.append(row)
    with open(out, "w") as fh:
        json.dump(rows, fh, indent=1)
