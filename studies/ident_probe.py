"""Probe: identification error over time for one configuration (development measurements)."""
import json
import sys
import time

import numpy as np

from armguard.runtime import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate


def probe(robot, duration, ctrl=None, plant=None, traj=None, seed=0):
    m = load_model(robot)
    sc = load_scenario("converge", robot_override=robot).replace(duration=duration, seed=seed)
    if ctrl:
        sc = sc.replace(controller=ctrl)
    if plant:
        sc = sc.replace(plant=plant)
    if traj:
        sc = sc.replace(trajectory=traj)
    t0 = time.time()
    r = simulate(sc, model=m, record=False)
    err = np.linalg.norm(r.a_log - r.a_true, axis=1) / np.linalg.norm(r.a_true)
    below = np.flatnonzero(err > 0.02)
    t2 = None if err[-1] > 0.02 else (r.a_log_t[below[-1] + 1] if len(below) else 0.0)
    out = {"robot": robot, "err0": float(err[0]), "err_10": float(err[min(len(err) - 1, 200)]),
           "err_30": float(err[min(len(err) - 1, 600)]), "err_end": float(err[-1]), "t_2pct": t2,
           "max_err": float(err.max()), "wall": time.time() - t0}
    c = r  # noqa
    return out


if __name__ == "__main__":
    robot, dur = sys.argv[1], float(sys.argv[2])
    ctrl = json.loads(sys.argv[3]) if len(sys.argv) > 3 else None
    plant = json.loads(sys.argv[4]) if len(sys.argv) > 4 else None
    traj = json.loads(sys.argv[5]) if len(sys.argv) > 5 else None
    print(json.dumps(probe(robot, dur, ctrl, plant, traj)))
