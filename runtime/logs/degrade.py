"""Logs as a real controller writes them, made from a simulated run (the tests' and the log study's input).

`simulated_log(robot, seconds, seed, still_joint)`: a run against the default perturbed plant (sim.perturb:
masses, moments +-25 %, COM +-2 cm) carrying a tool the spec lacks, on a random-walk waypoint trajectory
(quintic segments of SEGMENT_S, peak speeds within 35 % of qd_max); `still_joint` (1-based) is held at its
start for the first `still_until` fraction of the run. Returns the monitor's inputs at 1 kHz (`io.run_log`).

`degrade_real(log, rate_hz, ...)`: what a logger delivers from it:
  rate        every k-th sample (100 Hz: k = 10 of a 1 kHz run)
  gaps        `gaps` holes of log-uniform length in [gap_min_s, gap_max_s] (20 ms .. 0.8 s), at random times
  dropped     each remaining row dropped with probability drop_p (single rows: no gap by the segment rule)
  torque      a motor-current estimate: tau + white N(0, (noise_rel tau_max)^2) + a first-order colored part
              (time constant 30 ms, the same deviation) + ripple 0.5 noise_rel tau_max sin(6 q), quantised to
              1e-3 tau_max
  contacts    `contacts` = [(t_start, duration, link, force_N, direction)]: J_L^T F added to the torques
              (`inject.inject`), and a 0/1 column `collision` set over their windows
  desired     q_des only (the controller's desired velocity and acceleration are not logged)
Units: s, rad, N m. The returned log's qd is the run's measured velocity.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.logs.inject import Injection, inject
from armguard.runtime.logs.io import RobotLog, run_log

SEGMENT_S = 1.0
TOOL = {"mass": 0.6, "com": [-0.04, 0.0, 0.02], "attach_time": 0.0}


def waypoints_for(spec, seconds, seed, still_joint=None, still_until=0.5, segment_s=SEGMENT_S) -> list:
    """Random-walk waypoints within half the joint ranges about their middle, one per segment_s; joint
    still_joint (1-based) keeps its first value for the first still_until fraction of them."""
    lim = spec.limits()
    mid, half = (lim["q_min"] + lim["q_max"]) / 2, (lim["q_max"] - lim["q_min"]) / 2
    step = np.minimum(0.35 * lim["qd_max"] * segment_s / 1.875, 0.5 * half)    # quintic peak speed 1.875 d / T
    rng = np.random.default_rng(seed)
    p, pts = mid.copy(), [mid.tolist()]
    m = int(np.ceil(seconds / segment_s)) + 1
    for k in range(m):
        p = np.clip(p + rng.uniform(-1.0, 1.0, spec.n) * step, mid - 0.5 * half, mid + 0.5 * half)
        if still_joint is not None and k < still_until * m:
            p[still_joint - 1] = mid[still_joint - 1]
        pts.append(p.tolist())
    return pts


def simulated_log(robot, seconds=40.0, seed=0, still_joint=None, still_until=0.5, model=None):
    """(RobotLog at 1 kHz, RunResult) of a simulated run; see the module docstring."""
    from armguard.runtime.model import load_model
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    model = model or load_model(robot)
    pts = waypoints_for(model.spec, seconds, seed, still_joint, still_until)
    sc = load_scenario("converge").replace(
        robot=model.name, duration=float(seconds), seed=int(seed), plant={"payload": TOOL},
        trajectory={"kind": "waypoints", "points": pts, "segment_time": SEGMENT_S},
        controller={"initial": "true", "gamma": 0.0})
    res = simulate(sc, model=model, detector="none")
    if res.fault is not None:
        raise RuntimeError(f"simulated run of {robot} faulted: {res.fault}")
    return run_log(res), res


def degrade_real(log: RobotLog, spec, rate_hz=100.0, seed=0, gaps=6, gap_min_s=0.02, gap_max_s=0.8,
                 drop_p=0.01, noise_rel=0.004, contacts=(), keep_from_s=0.0) -> RobotLog:
    """The degraded log (see the module docstring). Gaps start after keep_from_s (s from the log's start)."""
    rng = np.random.default_rng(seed)
    dt0 = float(np.median(np.diff(log.t)))
    every = max(int(round(1.0 / (rate_hz * dt0))), 1)
    idx = np.arange(0, len(log.t), every)
    tau_max = np.asarray(spec.limits()["tau_max"], float)
    src = RobotLog(t=log.t[idx], q=log.q[idx], qd=log.qd[idx], tau=log.tau[idx], q_des=log.q_des[idx]
                   if log.q_des is not None else None, path=log.path)
    injections = [Injection(link=int(c[2]), force=float(c[3]), start=float(c[0]), duration=float(c[1]),
                            direction=str(c[4])) for c in contacts]
    tau = inject(src, spec, injections)[0] if injections else src.tau.copy()
    N, n = tau.shape
    dt = every * dt0
    s = noise_rel * tau_max
    white = rng.normal(0.0, 1.0, (N, n)) * s
    a = np.exp(-dt / 0.03)
    e = rng.normal(0.0, 1.0, (N, n)) * np.sqrt(1 - a * a)
    col = np.zeros((N, n))
    for k in range(1, N):
        col[k] = a * col[k - 1] + e[k]
    tau = tau + white + col * s + 0.5 * s * np.sin(6.0 * src.q)
    q_step = 1e-3 * tau_max
    tau = np.round(tau / q_step) * q_step
    label = np.zeros(N)
    for inj in injections:
        label[inj.window(src.t)] = 1.0
    keep = rng.random(N) >= drop_p
    keep[0] = True
    t = src.t
    t0 = t[0] + keep_from_s
    for _ in range(int(gaps)):
        length = float(np.exp(rng.uniform(np.log(gap_min_s), np.log(gap_max_s))))
        for _try in range(50):
            start = rng.uniform(t0, t[-1] - length - 0.5)
            hole = (t > start) & (t < start + length)
            # keep labelled contacts whole (a contact cut by a gap is scored on what is left of it)
            if not np.any(hole & (label > 0)):
                keep &= ~hole
                break
    out = RobotLog(t=t[keep], q=src.q[keep], qd=src.qd[keep], tau=tau[keep],
                   q_des=None if src.q_des is None else src.q_des[keep], path=f"{log.path} degraded",
                   extra={"collision": label[keep]} if injections else {})
    return out


def contact_plan(t_from, t_to, count, n, force, seed=0, duration=0.2):
    """[(start, duration, link, force, direction)] `count` contacts spread over [t_from, t_to] s at the last
    link, in random world directions, at least 2 s apart."""
    rng = np.random.default_rng(seed)
    starts = np.linspace(t_from, t_to, count + 2)[1:-1]
    dirs = ["x", "y", "z", "-x", "-y", "-z"]
    return [(float(s + rng.uniform(-0.3, 0.3)), duration, n, float(force), dirs[int(rng.integers(6))])
            for s in starts]
