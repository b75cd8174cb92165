"""Speed of the bare simulated loop (no controller): plant.step + plant.measure at the control rate."""

from __future__ import annotations

import time

import numpy as np

from armguard.sim.plant import Plant


def realtime_factor(robot, seconds: float = 2.0, control_dt: float = 1e-3, physics_substeps: int = 1,
                    sensors=None, mode: str = "hold", kernels=None) -> dict:
    """Run `seconds` of simulated time with a constant torque, reading the sensors every step.

    mode "hold": the gravity torque of the start pose (the arm rests: every joint near qd = 0, the
    worst case for the implicit friction); "fall": zero torque (the arm swings under gravity).

    kernels: a model library for the plant's C numerics (`Plant.use_kernels`), as the closed loop runs it.

    Returns {'robot', 'steps', 'wall_s', 'steps_per_s', 'realtime_factor', 'us_per_step'}:
    realtime_factor = simulated time / wall time.
    """
    import pybullet as p

    with Plant(robot, control_dt=control_dt, physics_substeps=physics_substeps, sensors=sensors) as plant:
        plant.use_kernels(kernels)
        q0 = 0.1  # rad, every joint
        plant.reset(np.full(plant.n, q0))
        z = [0.0] * plant.n
        tau = np.array(p.calculateInverseDynamics(plant.body, [q0] * plant.n, z, z,
                                                  physicsClientId=plant.client))
        if mode == "fall":
            tau = np.zeros(plant.n)
        elif mode != "hold":
            raise ValueError(f"mode must be 'hold' or 'fall', got {mode!r}")
        steps = round(seconds / control_dt)
        t0 = time.perf_counter()
        for _ in range(steps):
            plant.step(tau)
            plant.measure()
        wall = time.perf_counter() - t0
    return {"robot": str(robot), "mode": mode, "steps": steps, "wall_s": wall, "steps_per_s": steps / wall,
            "realtime_factor": steps * control_dt / wall, "us_per_step": 1e6 * wall / steps}


if __name__ == "__main__":
    import sys

    for r in sys.argv[1:] or ["arm3"]:
        for mode in ("hold", "fall"):
            res = realtime_factor(r, mode=mode)
            print(f"{r} {mode}: {res['steps_per_s']:.0f} steps/s, {res['realtime_factor']:.1f}x real time, "
                  f"{res['us_per_step']:.1f} us/step")
