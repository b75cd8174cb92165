"""`armguard bench loop`: the simulated 1 kHz loop against the bare PyBullet step, same URDF, same run.

Rows (medians of `repeats` runs, each figure measured in this run; none computed from another row):
  {"robot", "mode": "bare_pybullet", "us_per_step"}   set torques, stepSimulation, getJointStates on the
                                                      plant's own body (no wrapper): the floor
  {"robot", "mode": "plant", ...}          Plant.step + Plant.measure alone (sim.bench.realtime_factor, 'fall')
  {"robot", "mode": "closed_loop", ...}    plant + Slotine-Li controller + residual detector (+ reversal band),
                                           as simulate runs it (its calm steps through simulation.calm_steps)
  {"robot", "mode": "closed_loop_general"}  the same run with fast_loop=False (every step the general sequence)
  {"robot", "mode": "momentum", ...}       closed loop with the momentum observer as detector
  {"robot", "mode": "python_overhead", "us_per_step"}  controller + detector per step without the plant
  {"robot", "mode": "monitor_step[_no_fault_checks]", "us_per_step"}  Monitor.update as the loop calls it, with
                                            and without the fault checks (their hot-path cost: the difference)
  {"robot": "arm3", "mode": "whole_run", "wall_s", "realtime_factor"}  `armguard run arm3` of a 20 s converge
                                            scenario as a fresh process, end to end (imports, model load, plant,
                                            trajectory, the loop, the run folder), median of `repeats`
The ratios (closed_loop / bare_pybullet etc.) go to the JSON's "ratios" with the rows they divide.
Targets: closed loop <= 3x the bare PyBullet step on arm3, <= 2.5x on panda; the whole run >= 15x
real time.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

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
    from armguard.runtime.scenarios.build import build_detector, controller_for, trajectory_for

    sc = _scenario(model.name, steps * 1e-3)
    traj = trajectory_for(sc, model.spec, model=model)
    ctrl = controller_for(sc, model, traj)
    rule, _ = build_detector(sc.detector, model, sc.control_dt, calibration=_fake_calibration(model))
    q, qd = traj.q + 1e-3, traj.qd
    out = []
    for _ in range(5):
        t0 = time.perf_counter()
        for k in range(steps):
            tau_a, tau_d, s = ctrl.step(q[k], qd[k], traj.q[k], traj.qd[k], traj.qdd[k], True)
            rule.update(tau_a - tau_d)
        out.append((time.perf_counter() - t0) / steps * 1e6)
    return statistics.median(out)


def monitor_step_us(model, steps=20000, repeats=5) -> dict:
    """Monitor.update per control step as the closed loop calls it (residual detector with the reversal band,
    the controller's tau_d as reference, desired trajectory given), with and without the fault checks,
    alternated in one run: {True: us, False: us}, medians of `repeats`. The inputs are the controller's
    outputs along the trajectory, computed beforehand."""
    from armguard.runtime.scenarios.build import controller_for, trajectory_for
    from armguard.runtime.simulation.loop import held_mask, monitor_for

    sc = _scenario(model.name, steps * 1e-3)
    traj = trajectory_for(sc, model.spec, model=model)
    ctrl = controller_for(sc, model, traj)
    q, qd = traj.q + 1e-3, traj.qd
    tau_a, tau_d = np.zeros((steps, model.n)), np.zeros((steps, model.n))
    held = held_mask(traj.t, traj.qd, 1e-3, 0.25)          # the joints held still, as simulate() passes them
    for k in range(steps):
        a, d, _ = ctrl.step(q[k], qd[k], traj.q[k], traj.qd[k], traj.qdd[k], True)
        tau_a[k], tau_d[k] = a, d
    out = {True: [], False: []}
    for _ in range(repeats):
        for checks in (True, False):
            mon = monitor_for(sc, model, ctrl, "residual", _fake_calibration(model), record=False)
            mon.opt.check_faults = checks
            upd, tq, tqd, tqdd = mon.update, traj.q, traj.qd, traj.qdd
            t0 = time.perf_counter()
            for k in range(steps):
                st = upd(k * 1e-3, q[k], qd[k], tau_a[k], tq[k], tqd[k], tqdd[k], tau_ref=tau_d[k], held=held[k])
            out[checks].append((time.perf_counter() - t0) / steps * 1e6)
            if st.fault is not None:
                raise RuntimeError(f"monitor_step_us: the benchmark's own run faulted: {st.fault}")
    return {c: statistics.median(v) for c, v in out.items()}


def bare_pybullet_us(robot, seconds: float = 2.0) -> float:
    """us per step of the bare PyBullet torque loop on the plant's own body (same URDF and set-up)."""
    import pybullet as p

    from armguard.sim.plant import Plant

    with Plant(robot) as plant:
        plant.reset(np.full(plant.n, 0.1))
        z = [0.0] * plant.n
        body, joints, cid = plant.body, plant.joints, plant.client
        steps = round(seconds / plant.control_dt)
        t0 = time.perf_counter()
        for _ in range(steps):
            p.setJointMotorControlArray(body, joints, p.TORQUE_CONTROL, forces=z, physicsClientId=cid)
            p.stepSimulation(physicsClientId=cid)
            p.getJointStates(body, joints, physicsClientId=cid)
        return (time.perf_counter() - t0) / steps * 1e6


def whole_run_s(seconds: float = 20.0, robot: str = "arm3") -> float:
    """Wall seconds of `armguard run ROBOT --scenario <converge, `seconds` long> -q` as a fresh process."""
    from armguard.runtime.scenarios.scenario import SCENARIO_DIR

    src = (SCENARIO_DIR / "converge.toml").read_text()
    lines = [f"duration = {seconds}" if ln.startswith("duration =") else ln for ln in src.splitlines()]
    with tempfile.TemporaryDirectory() as d:
        sc = Path(d) / "converge_short.toml"
        sc.write_text("\n".join(lines) + "\n")
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "armguard.cli", "run", robot, "--scenario", str(sc), "--out",
                        str(Path(d) / "run"), "-q"], check=True, capture_output=True)
        return time.perf_counter() - t


def run(robots=("arm3", "panda"), quick=False, repeats=3) -> list[dict]:
    from armguard.sim.bench import realtime_factor

    seconds = 2.0 if quick else 5.0
    rows = []
    for robot in robots:
        model = load_model(robot)
        bare, plant = [], []
        for _ in range(repeats):          # interleaved, so both see the same machine load
            bare.append(bare_pybullet_us(robot, seconds))
            plant.append(realtime_factor(robot, seconds=seconds, mode="fall", kernels=model.lib))
        rows.append({"robot": robot, "mode": "bare_pybullet", "us_per_step": statistics.median(bare),
                     "realtime_factor": 1e3 / statistics.median(bare),
                     "how": f"setJointMotorControlArray + stepSimulation + getJointStates, {seconds} s, "
                            f"median of {repeats}"})
        rows.append({"robot": robot, "mode": "plant",
                     "realtime_factor": statistics.median(b["realtime_factor"] for b in plant),
                     "us_per_step": statistics.median(b["us_per_step"] for b in plant),
                     "how": f"Plant.step + Plant.measure, zero torque, perfect sensors, the model library's C kernels "
                            f"(Plant.use_kernels, as the loop runs it), {seconds} s, median of {repeats}"})
        cal = _fake_calibration(model)
        for mode, det, fast in (("closed_loop", "residual", True), ("closed_loop_general", "residual", False),
                                ("momentum", "momentum", True)):
            rtf, us, frac = [], [], []
            for _ in range(repeats):
                r = simulate(_scenario(robot, seconds), model=model, calibration=cal, detector=det, record=False,
                             fast_loop=fast)
                rtf.append(seconds / r.wall_s)
                us.append(r.step_us["total"])
                frac.append(r.fast_steps / len(r.t))
            how = ("the calm steps in one C call each (simulation.calm_steps)" if fast else
                   "fast_loop=False: every step through simulate's general sequence (the same run, bit for bit)")
            rows.append({"robot": robot, "mode": mode, "realtime_factor": statistics.median(rtf),
                         "us_per_step": statistics.median(us), "fast_step_fraction": statistics.median(frac),
                         "how": f"simulate(record=False), {det} detector, {how}, {seconds} s, median of {repeats}"})
        mon_us = monitor_step_us(model, 5000 if quick else 20000)
        for checks in (True, False):
            rows.append({"robot": robot, "mode": "monitor_step" + ("" if checks else "_no_fault_checks"),
                         "us_per_step": mon_us[checks],
                         "how": "Monitor.update per control step as the loop calls it (residual + reversal band, "
                                "desired state and held given), fault checks " + ("on" if checks else "off") +
                                ", alternated with the other row in this run, median of 5"})
        rows.append({"robot": robot, "mode": "python_overhead",
                     "us_per_step": python_overhead_us(model, 5000 if quick else 20000),
                     "how": "controller step + residual rule per step without the plant, median of 5"})
    if "arm3" in robots:
        sec = 5.0 if quick else 20.0
        walls = [whole_run_s(sec) for _ in range(repeats)]
        rows.append({"robot": "arm3", "mode": "whole_run", "wall_s": statistics.median(walls),
                     "realtime_factor": sec / statistics.median(walls), "simulated_s": sec,
                     "how": f"`python -m armguard.cli run arm3 --scenario <converge, duration {sec:g} s> -q` as a "
                            f"fresh process, wall time end to end, median of {repeats}"})
    return rows


def ratios(rows) -> list[dict]:
    """Same-run ratios of measured rows (us per step of a mode / us per step of bare_pybullet)."""
    out = []
    for robot in sorted({r["robot"] for r in rows}):
        us = {r["mode"]: r["us_per_step"] for r in rows if r["robot"] == robot and "us_per_step" in r}
        for mode in ("plant", "closed_loop", "closed_loop_general", "momentum"):
            if mode in us and "bare_pybullet" in us:
                out.append({"robot": robot, "ratio": f"{mode} / bare_pybullet", "value": us[mode] / us["bare_pybullet"],
                            "target": {"arm3": 3.0, "panda": 2.5}.get(robot) if mode == "closed_loop" else None})
    for r in rows:
        if r["mode"] == "whole_run":     # not a ratio of two rows: the row's own measured real-time factor
            out.append({"robot": r["robot"], "ratio": "whole_run realtime_factor", "value": r["realtime_factor"],
                        "target": 15.0})
    return out
