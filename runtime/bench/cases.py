"""Cases of the detection benchmark: seeded scenario instances, each a pure function of (family, seed).

A `Case` is plain data (picklable, sent to process-pool or dask workers); `scenario(case)` turns it into
a `Scenario`. Every random choice comes from numpy generators seeded by the case seed, so a case is
reproducible whatever the executor. Calibration cases use their own seed range (never evaluated).

Task motion: a Fourier trajectory (period 6 s, 4 harmonics, `amplitude` of the joint range and speed
limit; the seed picks the coefficients, hence the start state and the velocity reversals).
Plant conditions (drawn per seed):
  nominal   model = plant (spec friction), perfect sensors
  noise     the package's default encoders (2^18 counts/rev), 0.5-1.0 quanta of Gaussian position noise,
            velocity by backward finite difference, one-step measurement delay
  friction  viscous and Coulomb friction 1.2-1.6 x the model's per joint, Stribeck Fs/Fc 1.3-2.0
  payload   unknown payload 0-3 kg on arm3, 0-1 kg on panda (COM within 3 cm of the flange), from the start
  full      noise + friction + payload (the headline condition)
  cup       scenarios/cup.toml's plant (2^17 counts, finite difference, delay), 0-0.5 quanta noise
Families: nominal/noise/friction/payload (impacts under that condition), payload_step (collision-free,
a 0.3-1 x max payload attaches mid-run), cold (impact 1-2.5 s after start from a 50 %-off estimate),
impact (the force sweep: PULSES pulses per run, 5-150 N, 20-200 ms, on every link; each pulse is
scored on its own), push (slow ramp, the masking test), rest (contact on a still arm),
orthogonal (pulse orthogonal to the contact point's velocity), body (an ISO/TS 15066 body region, a
compliant box, in the path; closed loop with the stop reaction), cup (arm3, closed loop), free (long
collision-free runs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

FAMILIES = ("nominal", "noise", "friction", "payload", "payload_step", "cold", "impact", "push", "rest",
            "orthogonal", "body", "cup", "free")
CONDITION = {"nominal": "nominal", "noise": "noise", "friction": "friction", "payload": "payload",
             "payload_step": "payload", "cup": "cup"}            # every other family: "full"
CLOSED_LOOP = ("body", "cup")
CONTROLLER = {"kind": "adaptive"}      # the package defaults (gains, Gamma, bounds)
ROBOTS = {
    "arm3": {"amplitude": 0.5, "impact_N": (10.0, 400.0), "push_N": (40.0, 120.0), "rest_N": (20.0, 100.0),
             "orth_N": (20.0, 120.0), "push_links": (2, 3), "body_links": (2, 3), "cold_error": 0.5,
             "payload_kg": 3.0},
    # panda: payload up to 1 kg (measured: 1.68 kg made the adaptive estimate diverge, error 44 after 30 s)
    "panda": {"amplitude": 0.4, "impact_N": (5.0, 200.0), "push_N": (20.0, 60.0), "rest_N": (10.0, 60.0),
              "orth_N": (10.0, 80.0), "push_links": (4, 5, 6, 7), "body_links": (4, 6, 7), "cold_error": 0.2,
              "payload_kg": 1.0},
}
DEFAULT = {"arm3": {"nominal": 12, "noise": 12, "friction": 12, "payload": 12, "payload_step": 8, "cold": 12,
                    "impact": 40, "push": 20, "rest": 12, "orthogonal": 16, "body": 16, "cup": 6, "free": 61},
           "panda": {"impact": 40, "push": 8, "rest": 6, "orthogonal": 6, "body": 8, "cold": 6, "free": 61}}
# free: 61 runs of 60 s, so that the exposure after the 0.2 s arming delay of each run, 61 x 59.8 s = 1.013 h,
# reaches the target's hour (60 runs gave 0.997 h, which the report rounded to "1.00 h")
QUICK = {"arm3": {"impact": 3, "push": 2, "rest": 1, "orthogonal": 1, "cold": 1, "body": 1, "free": 2}}
PULSES = {False: 6, True: 4}          # pulses per impact run (default, quick)
PULSE_N = (5.0, 150.0)                 # N, peak force range of the impact sweep (log-uniform)
PULSE_S = (0.02, 0.2)                  # s, pulse width range (log-uniform)
PULSE_GAP_S = (1.6, 2.0)               # s of free motion between pulses (> grace + refractory)
FREE_S = {False: 60.0, True: 15.0}     # s per free run (default, quick)
WARMUP_S = {False: 5.0, True: 3.0}     # s of adaptation on the same task before a run
REGIONS = ("hand", "lower_arm", "upper_arm", "chest", "belly", "thigh")
RADIUS = 0.04                          # m, link capsule radius (sim.urdf.DEFAULT_RADIUS)
Q18 = 2 * math.pi / 2**18


@dataclass(frozen=True)
class Case:
    """One seeded run of the benchmark (units s, N, m; see the module docstring)."""

    id: str
    robot: str
    family: str
    seed: int
    role: str = "eval"                  # "eval" or "calib"
    duration: float = 4.0
    warmup: float = 5.0
    plant: dict = field(default_factory=dict)
    trajectory: dict = field(default_factory=dict)
    controller: dict = field(default_factory=dict)
    events: tuple = ()
    obstacles: tuple = ()
    truth: dict = field(default_factory=dict)

    @property
    def condition(self) -> str:
        return CONDITION.get(self.family, "full")

    @property
    def closed_loop(self) -> bool:
        return self.family in CLOSED_LOOP


def scenario(case: Case):
    """The Scenario of a case (open loop: reaction none; closed loop: stop on detection)."""
    from armguard.runtime.scenarios.scenario import Scenario, load_scenario

    if case.family == "cup":
        base = load_scenario("cup", robot_override=case.robot)
        return base.replace(seed=case.seed, plant=case.plant, controller=dict(CONTROLLER),
                            obstacles=case.obstacles, duration=case.duration)
    return Scenario(name=case.family, robot=case.robot, duration=case.duration, control_dt=1e-3, seed=case.seed,
                    trajectory=case.trajectory, controller={**CONTROLLER, **case.controller},
                    detector={"kind": "residual", "persistence_ms": 5.0},
                    reaction={"kind": "stop" if case.closed_loop else "none"}, plant=case.plant,
                    events=case.events, obstacles=case.obstacles, description=case.id)


def task(robot: str) -> dict:
    return {"kind": "fourier", "period": 6.0, "harmonics": 4, "amplitude": ROBOTS[robot]["amplitude"],
            "candidates": 1}


def plant_condition(cond: str, rng, n: int, payload_kg: float = 3.0) -> dict:
    """The plant table of a condition, drawn from rng (payload mass uniform in 0..payload_kg)."""
    pl: dict = {}
    if cond in ("noise", "full"):
        pl["sensors"] = {"counts_per_rev": 2**18, "q_noise": float(rng.uniform(0.5, 1.0) * Q18), "velocity": "fd",
                         "delay_steps": 1}
    if cond in ("friction", "full"):
        pl["friction_scale_v"] = rng.uniform(1.2, 1.6, n).round(4).tolist()
        pl["friction_scale_c"] = rng.uniform(1.2, 1.6, n).round(4).tolist()
        pl["stribeck"] = float(rng.uniform(1.3, 2.0))
    if cond in ("payload", "full"):
        m = float(rng.uniform(0.0, payload_kg))
        if m >= 0.1:
            pl["payload"] = {"mass": round(m, 4), "com": rng.uniform(-0.03, 0.03, 3).round(4).tolist(),
                             "attach_time": 0.0}
    if cond == "cup":
        q17 = 2 * math.pi / 2**17
        pl["sensors"] = {"counts_per_rev": 2**17, "q_noise": float(rng.uniform(0.0, 0.5) * q17), "velocity": "fd",
                         "delay_steps": 1}
    return pl


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / max(np.linalg.norm(v), 1e-12)


def link_point(spec, link: int, s: float, u, q0) -> tuple[list, np.ndarray]:
    """A point on link `link`'s capsule surface: s (0..1) along its axis, radial direction from u (3,).

    Returns (point in DH frame `link` (3,) as used by ForceEvent, the world point at q0 (3,))."""
    from armguard.sim.kinematics import forward_kinematics, joint_axes

    fr = forward_kinematics(spec, q0)
    origins, _ = joint_axes(spec, fr)
    a = origins[link - 1]
    b = origins[link] if link < spec.n else fr[spec.n][:3, 3]
    axis = b - a
    u = np.asarray(u, float)
    if np.linalg.norm(axis) > 1e-6:
        u = u - axis * (u @ axis) / (axis @ axis)
    p = a + s * axis + RADIUS * _unit(u)
    T = fr[link]
    return (T[:3, :3].T @ (p - T[:3, 3])).round(6).tolist(), p


def point_path(spec, link: int, local, q) -> np.ndarray:
    """(K, 3) world positions of a point fixed in DH frame `link` along joint positions q (K, n)."""
    from armguard.sim.kinematics import forward_kinematics

    loc = np.asarray(local, float)
    out = np.empty((len(q), 3))
    for i, qi in enumerate(q):
        T = forward_kinematics(spec, qi)[link]
        out[i] = T[:3, :3] @ loc + T[:3, 3]
    return out


def _traj(robot, spec, seed, duration, trajectory):
    from armguard.runtime.scenarios.build import trajectory_for
    from armguard.runtime.scenarios.scenario import Scenario

    sc = Scenario(name="t", robot=robot, duration=duration, control_dt=1e-3, seed=seed, trajectory=trajectory,
                  controller={}, detector={}, reaction={}, plant={})
    return trajectory_for(sc, spec)


def _force_event(spec, rng, traj, link, shape, peak, onset, duration, hold=0.0, orthogonal=False):
    k = int(round(onset / 1e-3))
    u = rng.normal(size=3)
    local, p = link_point(spec, link, float(rng.uniform(0.3, 1.0)), u, traj.q[min(k, len(traj.q) - 1)])
    direction = _unit(rng.normal(size=3))
    speed = None
    if orthogonal:
        km = min(int(round((onset + duration / 2) / 1e-3)), len(traj.q) - 2)
        pp = point_path(spec, link, local, traj.q[[km - 5, km + 5]])
        v = (pp[1] - pp[0]) / 0.01
        speed = float(np.linalg.norm(v))
        if speed > 1e-3:
            vh = v / speed
            direction = _unit(direction - vh * (direction @ vh))
    ev = {"shape": shape, "link": int(link), "magnitude": round(float(peak), 4),
          "direction": direction.round(6).tolist(), "point": local, "start": round(float(onset), 4),
          "duration": round(float(duration), 4)}
    if shape == "ramp":
        ev["hold"] = round(float(hold), 4)
    truth = {"kind": shape, "link": int(link), "peak_N": ev["magnitude"], "onset_s": ev["start"],
             "end_s": round(float(onset + duration + hold), 4), "direction": ev["direction"]}
    if speed is not None:
        truth["point_speed_mps"] = speed
    return ev, truth


def _aabb_distance(pts, c, h) -> np.ndarray:
    return np.linalg.norm(np.maximum(np.abs(pts - c) - h, 0.0), axis=-1)


def _body_obstacle(robot, spec, rng, seed, traj, links):
    """Place a body-region box so that a point of one link meets it at a chosen time (None if no fit)."""
    from armguard.sim.kinematics import forward_kinematics, joint_axes

    h = 0.04
    for _ in range(60):
        link = int(rng.choice(links))
        tc = float(rng.uniform(1.2, 3.2))
        kc = int(round(tc / 1e-3))
        local, _ = link_point(spec, link, float(rng.uniform(0.5, 1.0)), rng.normal(size=3), traj.q[kc])
        pp = point_path(spec, link, local, traj.q[[kc - 5, kc, kc + 5]])
        v = (pp[2] - pp[0]) / 0.01
        speed = float(np.linalg.norm(v))
        if speed < 0.1:
            continue
        c = pp[1] + _unit(v) * (h + 0.002)
        ok = True
        for k in range(0, kc - 250, 20):      # no link comes near the box before tc - 0.25 s
            fr = forward_kinematics(spec, traj.q[k])
            o, _ = joint_axes(spec, fr)
            ends = np.vstack([o, fr[spec.n][:3, 3]])
            seg = ends[:-1, None, :] + np.linspace(0, 1, 6)[None, :, None] * (ends[1:] - ends[:-1])[:, None, :]
            if _aabb_distance(seg.reshape(-1, 3), c, h).min() < RADIUS + 0.01:
                ok = False
                break
        if ok:
            region = str(rng.choice(REGIONS))
            ob = {"kind": "soft", "region": region, "center": c.round(5).tolist(), "half_extents": [h, h, h]}
            return ob, {"kind": "body", "region": region, "link": link, "planned_contact_s": tc,
                        "approach_speed_mps": speed}
    return None, None


def make_case(robot: str, family: str, index: int, quick: bool = False, role: str = "eval",
              duration: float | None = None) -> Case:
    """The index-th case of a family on a robot (eval seeds 1000 f + i; calibration seeds 900000 + ...)."""
    from armguard.derive.spec import load_spec

    spec = load_spec(robot)
    n = spec.n
    fam_no = FAMILIES.index(family)
    seed = (900000 + 1000 * fam_no + index) if role == "calib" else (1000 * (fam_no + 1) + index)
    seed += 50000 * (robot != "arm3")
    rng = np.random.default_rng([seed, 11])
    cfg = ROBOTS[robot]
    cond = CONDITION.get(family, "full")
    plant = plant_condition(cond, rng, n, cfg["payload_kg"])
    tr = task(robot)
    warm = WARMUP_S[quick]
    ctrl: dict = {}
    events, obstacles, truth = [], [], {}
    cid = f"{robot}/{family}/{role}{index:03d}"
    if role == "calib" or family in ("free", "payload_step"):
        dur = duration or (FREE_S[quick] if family == "free" else 16.0)
        if family == "payload_step" and role == "eval":
            t_att = float(rng.uniform(6.0, 10.0))
            plant["payload"] = {"mass": round(float(rng.uniform(0.3, 1.0) * cfg["payload_kg"]), 4),
                                "com": rng.uniform(-0.03, 0.03, 3).round(4).tolist(), "attach_time": round(t_att, 4)}
            truth = {"kind": "payload_step", "attach_s": plant["payload"]["attach_time"],
                     "mass_kg": plant["payload"]["mass"]}
        if family == "cup":
            dur, warm = 3.5, 3.5
        return Case(cid, robot, family, seed, role, dur, warm, plant, tr, ctrl, (), (), truth)
    if family == "cup":
        return Case(cid, robot, family, seed, role, 3.5, 3.5, plant, tr, ctrl, (), ({"kind": "cup"},),
                    {"kind": "cup"})
    if family == "rest":
        q0 = _traj(robot, spec, seed, 2.0, tr).q[int(rng.integers(0, 2000))]
        tr = {"kind": "waypoints", "points": [q0.round(6).tolist()] * 2, "segment_time": 1.0}
    if family == "cold":
        warm = 0.0
        ctrl = {"initial": "offset", "initial_error": cfg["cold_error"]}
    if family == "body":
        dur = 4.5
        for j in range(6):                      # another task motion of the same case if nothing fits
            traj = _traj(robot, spec, seed + 7919 * j, dur, tr)
            ob, truth = _body_obstacle(robot, spec, rng, seed, traj, cfg["body_links"])
            if ob:
                seed += 7919 * j
                break
        obstacles = [ob] if ob else []
        return Case(cid, robot, family, seed, role, dur, warm, plant, tr, ctrl, (), tuple(obstacles),
                    truth or {"kind": "body", "placement_failed": True})
    if family == "push":
        onset, ramp, hold = rng.uniform(1.0, 2.0), rng.uniform(2.0, 4.0), rng.uniform(1.5, 3.0)
        dur = float(onset + ramp + hold + 0.6)
        traj = _traj(robot, spec, seed, dur, tr)
        ev, truth = _force_event(spec, rng, traj, int(rng.choice(cfg["push_links"])), "ramp",
                                 rng.uniform(*cfg["push_N"]), onset, ramp, hold)
    elif family == "rest":
        onset = rng.uniform(1.5, 3.0)
        shape = str(rng.choice(["step", "ramp"]))
        dur_ev, hold = (1.0, 0.0) if shape == "step" else (1.0, 1.0)
        dur = float(onset + dur_ev + hold + 0.8)
        traj = _traj(robot, spec, seed, dur, tr)
        ev, truth = _force_event(spec, rng, traj, int(rng.integers(2, n + 1)), shape,
                                 rng.uniform(*cfg["rest_N"]), onset, dur_ev, hold)
    elif family == "orthogonal":
        onset, width = rng.uniform(1.5, 3.0), rng.uniform(0.1, 0.3)
        dur = float(onset + width + 0.8)
        traj = _traj(robot, spec, seed, dur, tr)
        ev, truth = _force_event(spec, rng, traj, int(rng.integers(2, n + 1)), "pulse",
                                 rng.uniform(*cfg["orth_N"]), onset, width, orthogonal=True)
    elif family == "impact":                            # the force sweep: several pulses per run (PULSES)
        return _impact_case(cid, robot, spec, rng, seed, role, warm, plant, tr, ctrl, quick)
    else:                                               # impacts: nominal, noise, friction, payload, cold
        lo, hi = cfg["impact_N"]
        onset = rng.uniform(1.0, 2.5) if family == "cold" else rng.uniform(1.0, 3.0)
        width = rng.uniform(0.02, 0.08)
        dur = float(onset + width + 0.8)
        traj = _traj(robot, spec, seed, dur, tr)
        ev, truth = _force_event(spec, rng, traj, int(rng.integers(1, n + 1)), "pulse",
                                 math.exp(rng.uniform(math.log(lo), math.log(hi))), onset, width)
    events = [ev]
    truth["payload_kg"] = plant.get("payload", {}).get("mass", 0.0)
    return Case(cid, robot, family, seed, role, round(dur, 4), warm, plant, tr, ctrl, tuple(events), (), truth)


def _impact_case(cid, robot, spec, rng, seed, role, warm, plant, tr, ctrl, quick) -> Case:
    """PULSES half-sine pulses, one after the other (each on a random link, point and direction; peak
    log-uniform in PULSE_N, width log-uniform in PULSE_S), separated by PULSE_GAP_S of free motion so that
    each is scored in its own window (detection window, refractory time) without its neighbours."""
    k = PULSES[quick]
    onsets, widths, t = [], [], float(rng.uniform(1.0, 1.5))
    for _ in range(k):
        w = math.exp(rng.uniform(math.log(PULSE_S[0]), math.log(PULSE_S[1])))
        onsets.append(t)
        widths.append(w)
        t += w + float(rng.uniform(*PULSE_GAP_S))
    dur = float(onsets[-1] + widths[-1] + 0.8)
    traj = _traj(robot, spec, seed, dur, tr)
    events, pulses = [], []
    for on, w in zip(onsets, widths):
        peak = math.exp(rng.uniform(math.log(PULSE_N[0]), math.log(PULSE_N[1])))
        ev, tru = _force_event(spec, rng, traj, int(rng.integers(1, spec.n + 1)), "pulse", peak, on, w)
        tru.update({"width_s": round(w, 4), "point": ev["point"]})
        events.append(ev)
        pulses.append(tru)
    truth = {**pulses[0], "pulses": pulses, "payload_kg": plant.get("payload", {}).get("mass", 0.0)}
    return Case(cid, robot, "impact", seed, role, round(dur, 4), warm, plant, tr, ctrl, tuple(events), (), truth)


def make_cases(quick: bool = False, robots=None, counts=None) -> list[Case]:
    """The evaluation cases of the suite (default or quick), in a fixed order."""
    table = counts or (QUICK if quick else DEFAULT)
    out = []
    for robot, fams in table.items():
        if robots and robot not in robots:
            continue
        for fam in FAMILIES:
            for i in range(fams.get(fam, 0)):
                out.append(make_case(robot, fam, i, quick=quick))
    return out


def calibration_cases(robot: str, condition: str, quick: bool = False) -> list[Case]:
    """Collision-free calibration runs of a (robot, condition), seeds disjoint from evaluation."""
    fam = {"full": "impact"}.get(condition, condition)
    if condition == "cup":
        count, dur = (2, 3.5) if quick else (6, 3.5)
    else:
        count = 2 if quick else (12 if condition == "full" else 6)
        dur = 8.0 if quick else (20.0 if robot == "arm3" else 15.0)
    return [make_case(robot, fam, i, quick=quick, role="calib", duration=dur) for i in range(count)]
