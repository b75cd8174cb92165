"""`armguard bench loop`: real-time factor of the simulated loop, bare and with controller + detector.

Rows (medians of `repeats` runs, all measured in this run):
  {"robot", "mode": "bare", ...}          PyBullet plant alone (sim.bench.realtime_factor, 'fall')
  {"robot", "mode": "closed_loop", ...}   plant + Slotine-Li controller + residual detector (+ reversal band)
  {"robot", "mode": "python_overhead", "us_per_step"}  controller + detector per step without the plant
  {"robot", "mode": "momentum", ...}      closed loop with the momentum observer as detector
Targets (issue 4/5): >= 30x real time for arm3 and >= 15x for panda at 1 kHz with controller and
detector; Python overhead per control step <= 10 us for panda.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from armguard.runtime.control.calibration import calibrate
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate


def _scenario(robot, seconds):
    return load_scenario("converge", robot_override=robot).replace(
        duration=seconds, controller={"initial": "true", "gamma_mode": "uniform", "gamma": 50.0, "kd_scale": 10.0},
        trajectory={"kind": "fourier", "period": 8.0, "amplitude": 0.4, "candidates": 1},
        detector={"kind": "residual", "reversal_band": True}, reaction={"kind": "none"})


def _fake_calibration(model):
    return calibrate(np.random.default_rng(0).standard_normal((100, model.n)) * 100.0, model.name, "residual",
                     None, model.base_param_names, 0.2)


def python_overhead_us(model, steps=20000) -> float:
    """Controller step + residual + threshold rule per control step, no plant (us, median of 5)."""
    from armguard.runtime.scenarios.build import build_controller, build_detector, trajectory_for

    sc = _scenario(model.name, steps * 1e-3)
    traj = trajectory_for(sc, model.spec, model=model)
    ctrl = build_controller(sc, model, traj)
    rule, _ = build_detector(sc, model, calibration=_fake_calibration(model))
    q, qd = traj.q + 1e-3, traj.qd
    out = []
    for _ in range(5):
        t0 = time.perf_counter()
        for k in range(steps):
            tau_a, tau_d, s = ctrl.step(q[k], qd[k], traj.q[k], traj.qd[k], traj.qdd[k], True)
            rule.update(tau_a - tau_d)
        out.append((time.perf_counter() - t0) / steps * 1e6)
    return statistics.median(out)


def run(robots=("arm3", "panda"), quick=False, repeats=3) -> list[dict]:
    from armguard.sim.bench import realtime_factor

    seconds = 2.0 if quick else 5.0
    rows = []
    for robot in robots:
        model = load_model(robot)
        bare = [realtime_factor(robot, seconds=seconds, mode="fall") for _ in range(repeats)]
        rows.append({"robot": robot, "mode": "bare",
                     "realtime_factor": statistics.median(b["realtime_factor"] for b in bare),
                     "us_per_step": statistics.median(b["us_per_step"] for b in bare)})
        cal = _fake_calibration(model)
        for mode, det in (("closed_loop", "residual"), ("momentum", "momentum")):
            rtf, us = [], []
            for _ in range(repeats):
                r = simulate(_scenario(robot, seconds), model=model, calibration=cal, detector=det, record=False)
                rtf.append(seconds / r.wall_s)
                us.append(r.step_us["total"])
            rows.append({"robot": robot, "mode": mode, "realtime_factor": statistics.median(rtf),
                         "us_per_step": statistics.median(us)})
        rows.append({"robot": robot, "mode": "python_overhead",
                     "us_per_step": python_overhead_us(model, 5000 if quick else 20000)})
    return rows
