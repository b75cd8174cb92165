"""`make bench` (bench/replay.json): the streaming Monitor over a 20 s, 7-joint, 1 kHz log (Panda).

The log is synthetic and deterministic (no PyBullet): a smooth motion within the limits, torques by the
compiled inverse dynamics (friction included) plus 0.05 N m noise, 2^17-count quantised positions, velocities
with 0.02 rad/s noise, stamps 1 ms apart with 20 us jitter and a 2-9 ms gap every 0.25 s. Rows (median of
`repeats` passes, all measured in this run):
  {"mode": "replay_<detector>", "samples", "log_s", "wall_s", "realtime_factor", "us_per_sample"}
  {"mode": "replay_momentum_no_fault_checks", ...}     the same with check_faults off
  {"mode": "replay_momentum[_no_fault_checks]_per_sample", ...}  a plain loop of Monitor.update(t, q, qd, tau),
                                                        nothing precomputed: what a user's own loop costs
  (the fault checks' cost is read as the difference of two measured rows; no row is computed)
The momentum rows take the C fast path (runtime.logs.replay_kernel), bit-identical to the streaming Monitor.
  {"mode": "machine", "np_add_us"}                      a 7-vector np.add, to read the figures on a loaded host
Target: momentum replay of the 20 s log in <= 1 s of wall time (>= 20x real time).
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.logs.io import RobotLog
from armguard.runtime.logs.replay import run_monitor
from armguard.runtime.model import load_model


def synthetic_log(model, seconds=20.0, seed=0) -> RobotLog:
    rng = np.random.default_rng(seed)
    n = model.n
    lim = model.spec.limits()
    mid, half = (lim["q_min"] + lim["q_max"]) / 2, (lim["q_max"] - lim["q_min"]) / 2
    t = np.arange(0.0, seconds, 1e-3)
    keep = np.ones(len(t), bool)
    for k0 in range(100, len(t) - 10, 250):
        keep[k0:k0 + rng.integers(1, 9)] = False
    t = t[keep] + rng.normal(0, 20e-6, keep.sum())
    t = np.maximum.accumulate(t + np.arange(len(t)) * 1e-9)
    w = rng.uniform(0.3, 1.2, n)
    ph = rng.uniform(0, 2 * math.pi, n)
    amp = 0.3 * half
    q = mid + amp * np.sin(np.outer(t, w) + ph)
    qd = amp * w * np.cos(np.outer(t, w) + ph)
    qdd = -amp * w**2 * np.sin(np.outer(t, w) + ph)
    tau = np.array([model.inverse_dynamics(a, b, c) for a, b, c in zip(q, qd, qdd)])
    step = 2 * math.pi / 2**17
    return RobotLog(t=t, q=step * np.round(q / step), qd=qd + rng.normal(0, 0.02, qd.shape),
                    tau=tau + rng.normal(0, 0.05, tau.shape), path="<synthetic panda log>")


def _np_add_us(reps=20000) -> float:
    a, b, c = np.zeros(7), np.ones(7), np.zeros(7)
    t0 = time.perf_counter()
    for _ in range(reps):
        np.add(a, b, out=c)
    return (time.perf_counter() - t0) / reps * 1e6


def run(robot="panda", quick=False, repeats=3) -> list[dict]:
    model = load_model(robot)
    seconds = 5.0 if quick else 20.0
    log = synthetic_log(model, seconds)
    rows = [{"robot": robot, "mode": "machine", "np_add_us": _np_add_us()}]
    for det, checks, mode in (("momentum", True, "batch"), ("momentum", False, "batch"),
                              ("momentum", True, "per_sample"), ("momentum", False, "per_sample"),
                              ("id", True, "batch")):
        opts = MonitorOptions(detector=det, k=5.0, dt0=1e-3, check_faults=checks)
        if mode == "batch":
            def run_once(o=opts):
                return run_monitor(log, model, o)[4]
        else:
            def run_once(o=opts):
                return _user_loop(log, model, o)
        w = statistics.median(run_once() for _ in range(repeats))
        name = f"replay_{det}" + ("" if checks else "_no_fault_checks") + ("" if mode == "batch" else "_per_sample")
        how = ("run_monitor: C fast path (runtime.logs.replay_kernel)" if det == "momentum" and mode == "batch" else
               "run_monitor: checks run ahead, Monitor.update per sample" if mode == "batch" else
               "Monitor.update(t, q, qd, tau) per sample, nothing precomputed (a user's own loop)")
        rows.append({"robot": robot, "mode": name, "samples": len(log.t), "log_s": seconds, "wall_s": w,
                     "realtime_factor": seconds / w, "us_per_sample": w / len(log.t) * 1e6,
                     "target_wall_s": 1.0 if (name == "replay_momentum" and not quick) else None, "how": how})
    return rows


def _user_loop(log, model, opts) -> float:
    """Wall time of a plain per-sample loop over the log, as a user's own 1 kHz loop would call the monitor."""
    mon = Monitor(model, None, opts)
    t, q, qd, tau = log.t, log.q, log.qd, log.tau
    upd = mon.update
    t0 = time.perf_counter()
    for k in range(len(t)):
        upd(t[k], q[k], qd[k], tau[k])
    return time.perf_counter() - t0
