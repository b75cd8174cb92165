"""Scenarios (`scenarios/*.toml`): robot, trajectory, duration, gains, plant options, events, obstacles.

Loaded into frozen dataclasses and validated; errors name the file and the field (exit status 2).
A scenario whose trajectory leaves the robot's position or velocity limits is refused.
Every table and field, with units, is documented in scenarios/README.md.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from armguard import validate as V
from armguard.errors import InputError

SCENARIO_DIR = Path(__file__).resolve().parents[2] / "scenarios"


class ScenarioError(InputError):
    """A scenario is invalid (file, field, problem; exit status 2)."""


NUM = (int, float)
SCHEMA = {
    "": {"name": str, "robot": str, "description": str, "duration": NUM, "control_dt": NUM, "seed": int,
         "trajectory": dict, "controller": dict, "detector": dict, "reaction": dict, "plant": dict,
         "event": list, "obstacle": list, "calibration": dict},
    "trajectory": {"kind": str, "period": NUM, "harmonics": int, "amplitude": NUM, "center": list,
                   "points": list, "segment_time": NUM, "dwell": NUM, "start_delay": NUM, "candidates": int},
    "controller": {"kind": str, "lam": (list, *NUM), "kd": (list, *NUM), "kp": (list, *NUM), "gamma": NUM,
                   "initial_error": NUM, "initial": str, "gamma_mode": str,
                   "kd_scale": NUM, "gamma_reg": NUM, "bounds": bool, "torque_limit": bool},
    "detector": {"kind": str, "k": (list, *NUM), "persistence_ms": NUM, "antimasking": bool,
                 "k_suspect": NUM, "freeze_hold_ms": NUM, "observer_gain": (list, *NUM),
                 "momentum_model": str, "arm_after_s": NUM, "reversal_band": bool, "reversal_velocity": NUM,
                 "reference_lag_s": NUM, "suspect_ms": NUM, "inertia_scaling": bool},
    "reaction": {"kind": str, "delay_ms": NUM},
    "plant": {"friction_scale_v": (list, *NUM), "friction_scale_c": (list, *NUM), "stribeck": NUM,
              "substeps": int, "sensors": dict, "payload": dict, "friction": bool},
    "plant.sensors": {"counts_per_rev": int, "q_noise": NUM, "qd_noise": NUM, "velocity": str,
                      "delay_steps": int},
    "plant.payload": {"mass": NUM, "com": list, "inertia": list, "attach_time": NUM},
    "event": {"shape": str, "link": int, "magnitude": NUM, "direction": list, "point": list, "start": NUM,
              "duration": NUM, "hold": NUM},
    "obstacle": {"kind": str, "position": list, "stand_top": NUM, "crush_force": NUM, "stiffness": NUM,
                 "center": list, "half_extents": list, "region": str, "placement": str},
    "calibration": {"skip": NUM},
}
MAX_STEPS = 20_000_000          # control steps per run
MIN_CONTROL_DT = 1e-5           # s (100 kHz)
MAX_SEGMENTS = 10_000           # quintic segments of a waypoint trajectory
REGIONS = ("skull", "face", "neck", "back", "chest", "belly", "pelvis", "upper_arm", "lower_arm", "hand",
           "thigh", "lower_leg")    # sim.world.ISO_TS_15066_K (not imported: it pulls in PyBullet)
CHOICES = {
    "trajectory.kind": ("fourier", "waypoints", "repeat", "cup_path"),
    "controller.kind": ("adaptive", "pdff"),
    "controller.initial": ("offset", "true", "calibrated"),
    "controller.gamma_mode": ("matrix", "uniform", "column"),
    "detector.kind": ("residual", "momentum", "none"),
    "reaction.kind": ("stop", "float", "none"),
    "detector.momentum_model": ("identified", "live"),
    "plant.sensors.velocity": ("true", "fd"),
    "event.shape": ("pulse", "step", "ramp"),
    "obstacle.kind": ("cup", "wall", "soft"),
    "obstacle.region": REGIONS,
}


@dataclass(frozen=True)
class Scenario:
    """A validated scenario; tables are kept as plain dicts (read-only by convention) with defaults."""

    name: str
    robot: str
    duration: float
    control_dt: float
    seed: int
    trajectory: dict
    controller: dict
    detector: dict
    reaction: dict
    plant: dict
    events: tuple = ()
    obstacles: tuple = ()
    calibration: dict = field(default_factory=dict)
    description: str = ""
    path: str = ""

    @property
    def steps(self) -> int:
        return int(round(self.duration / self.control_dt))

    def replace(self, **changes) -> "Scenario":
        """A copy with top-level fields or table entries changed, e.g. replace(detector={'k': 4.0})."""
        import dataclasses

        out = {}
        for key, val in changes.items():
            cur = getattr(self, key)
            out[key] = {**cur, **val} if isinstance(cur, dict) and isinstance(val, dict) else val
        return dataclasses.replace(self, **out)


def resolve(name) -> Path:
    p = Path(name)
    if p.suffix == ".toml" or p.exists():
        return p
    cand = SCENARIO_DIR / f"{name}.toml"
    if not cand.exists():
        shipped = ", ".join(sorted(f.stem for f in SCENARIO_DIR.glob("*.toml")))
        raise ScenarioError(p, "name", f"no shipped scenario '{name}' (shipped: {shipped}) and no such file")
    return cand


def _check(path, where, table, schema_key):
    schema = SCHEMA[schema_key]
    for key, val in table.items():
        fld = f"{where}{key}"
        if key not in schema:
            raise ScenarioError(path, fld, f"unknown field (allowed: {', '.join(sorted(schema))})")
        typ = schema[key]
        types = typ if isinstance(typ, tuple) else (typ,)
        if isinstance(val, bool) and bool not in types:
            raise ScenarioError(path, fld, f"must not be a boolean, got {val!r}")
        if not isinstance(val, types):
            raise ScenarioError(path, fld, f"wrong type {type(val).__name__} ({val!r})")
        if isinstance(val, float) and not math.isfinite(val):
            raise ScenarioError(path, fld, f"must be finite, got {val!r}")
        if isinstance(val, list) and key != "points" and schema_key not in ("", "plant"):
            for k, x in enumerate(val):
                if isinstance(x, bool) or not isinstance(x, NUM) or not math.isfinite(x):
                    raise ScenarioError(path, f"{fld}[{k}]", f"must be a finite number, got {x!r}")
        choice = CHOICES.get(f"{schema_key}.{key}")
        if choice and val not in choice:
            raise ScenarioError(path, fld, f"must be one of {', '.join(choice)}, got {val!r}")


def load_scenario(name, robot_override: str | None = None) -> Scenario:
    """Load and validate a scenario (shipped name or path). Raises ScenarioError (exit code 2)."""
    path = resolve(name)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ScenarioError(path, "<file>", f"cannot read: {e.strerror}") from None
    except UnicodeDecodeError:
        raise ScenarioError(path, "<file>", "not UTF-8 text") from None
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(path, "<file>", f"not valid TOML: {e}") from None
    _check(path, "", data, "")
    for key in ("name", "robot", "duration"):
        if key not in data:
            raise ScenarioError(path, key, "missing")
    for sub in ("trajectory", "controller", "detector", "reaction", "plant", "calibration"):
        _check(path, f"{sub}.", data.get(sub, {}), sub)
    plant = data.get("plant", {})
    for sub in ("sensors", "payload"):
        if sub in plant:
            _check(path, f"plant.{sub}.", plant[sub], f"plant.{sub}")
    for i, ev in enumerate(data.get("event", []), 1):
        _check(path, f"event[{i}].", ev, "event")
        for key in ("shape", "link", "magnitude", "start"):
            if key not in ev:
                raise ScenarioError(path, f"event[{i}].{key}", "missing")
    for i, ob in enumerate(data.get("obstacle", []), 1):
        _check(path, f"obstacle[{i}].", ob, "obstacle")
        if "kind" not in ob:
            raise ScenarioError(path, f"obstacle[{i}].kind", "missing")
    if data["duration"] <= 0:
        raise ScenarioError(path, "duration", f"must be positive, got {data['duration']}")
    dt = data.get("control_dt", 1e-3)
    if not MIN_CONTROL_DT <= dt <= 0.01:
        raise ScenarioError(path, "control_dt", f"must be in [{MIN_CONTROL_DT:g}, 0.01] s, got {dt}")
    if "trajectory" not in data or "kind" not in data["trajectory"]:
        raise ScenarioError(path, "trajectory.kind", "missing")
    try:
        check_ranges(path, data)
    except ScenarioError:
        raise
    except InputError as e:
        raise ScenarioError(e.path, e.field, e.problem) from None
    sc = Scenario(name=data["name"], robot=robot_override or data["robot"], duration=float(data["duration"]),
                  control_dt=float(dt), seed=int(data.get("seed", 0)), trajectory=data["trajectory"],
                  controller=data.get("controller", {}), detector=data.get("detector", {}),
                  reaction=data.get("reaction", {}), plant=plant, events=tuple(data.get("event", [])),
                  obstacles=tuple(data.get("obstacle", [])), calibration=data.get("calibration", {}),
                  description=data.get("description", ""), path=str(path))
    _check_against_robot(sc)
    return sc


def _num_or_list(path, fld, v, lo=None, hi=None, lo_open=False, unit=""):
    """A gain given as a scalar or per joint (length checked against the robot later)."""
    if isinstance(v, list):
        if not v:
            raise ScenarioError(path, fld, "must not be an empty list")
        for k, x in enumerate(v):
            V.number(path, f"{fld}[{k}]", x, lo, hi, lo_open=lo_open, unit=unit)
    else:
        V.number(path, fld, v, lo, hi, lo_open=lo_open, unit=unit)


# (table, field) -> (lo, hi, lo_open, unit): ranges of the scalar-or-list numbers. A negative gain, k or noise
# turns stability or detection upside down; zero is refused where it divides or disables silently.
RANGES = {
    ("trajectory", "period"): (0.0, 1e4, True, "s"),
    ("trajectory", "amplitude"): (0.0, 1e3, True, "(fraction of the limits; > 1 fails the limits check)"),
    ("trajectory", "segment_time"): (0.0, 1e4, True, "s"),
    ("trajectory", "dwell"): (0.0, 1e4, False, "s"),
    ("trajectory", "start_delay"): (0.0, None, False, "s"),
    ("controller", "lam"): (0.0, 1e4, True, "1/s"),
    ("controller", "kd"): (0.0, 1e6, True, "N m s/rad"),
    ("controller", "kp"): (0.0, 1e8, True, "1/s^2"),
    ("controller", "gamma"): (0.0, 1e6, True, ""),
    ("controller", "initial_error"): (0.0, 10.0, False, "(relative)"),
    ("controller", "kd_scale"): (0.0, 1e4, True, ""),
    ("controller", "gamma_reg"): (0.0, 1e3, False, ""),
    ("detector", "k"): (0.0, 1e6, True, "(sigmas)"),
    ("detector", "persistence_ms"): (0.0, 1e6, False, "ms"),
    ("detector", "k_suspect"): (0.0, 1e6, True, "(sigmas)"),
    ("detector", "freeze_hold_ms"): (0.0, 1e7, False, "ms"),
    ("detector", "observer_gain"): (0.0, None, True, "1/s"),
    ("detector", "arm_after_s"): (0.0, None, False, "s"),
    ("detector", "reversal_velocity"): (0.0, 1e3, True, "rad/s"),
    ("detector", "reference_lag_s"): (0.0, 1e4, True, "s"),
    ("detector", "suspect_ms"): (0.0, 1e6, False, "ms"),
    ("reaction", "delay_ms"): (0.0, 1e5, False, "ms"),
    ("plant", "friction_scale_v"): (0.0, 100.0, False, ""),
    ("plant", "friction_scale_c"): (0.0, 100.0, False, ""),
    ("plant", "stribeck"): (0.0, 10.0, False, "(Fs/Fc)"),
    ("plant.sensors", "q_noise"): (0.0, 1.0, False, "rad"),
    ("plant.sensors", "qd_noise"): (0.0, 100.0, False, "rad/s"),
    ("plant.payload", "mass"): (0.0, 1e3, True, "kg"),
    ("plant.payload", "attach_time"): (0.0, None, False, "s"),
    ("event", "magnitude"): (0.0, 1e5, False, "N (use direction to point the force)"),
    ("event", "start"): (0.0, None, False, "s"),
    ("event", "duration"): (0.0, 1e6, True, "s"),
    ("event", "hold"): (0.0, 1e6, False, "s"),
    ("obstacle", "crush_force"): (0.0, 1e5, True, "N"),
    ("obstacle", "stiffness"): (0.0, 1e9, True, "N/m"),
    ("obstacle", "stand_top"): (-100.0, 100.0, False, "m"),
    ("calibration", "skip"): (0.0, None, False, "s"),
}
INTS = {("trajectory", "harmonics"): (1, 50), ("trajectory", "candidates"): (1, 200),
        ("plant", "substeps"): (1, 100), ("plant.sensors", "counts_per_rev"): (2, 2**40),
        ("plant.sensors", "delay_steps"): (0, 10_000), ("event", "link"): (1, 20), ("", "seed"): (0, 2**63 - 1)}
VEC3 = {("plant.payload", "com"): 10.0, ("event", "direction"): 1e6, ("event", "point"): 10.0,
        ("obstacle", "position"): 100.0, ("obstacle", "center"): 100.0, ("obstacle", "half_extents"): 100.0}


def _table_ranges(path, where, table, key):
    for (tk, fk), (lo, hi, lo_open, unit) in RANGES.items():
        if tk == key and fk in table:
            _num_or_list(path, where + fk, table[fk], lo, hi, lo_open, unit)
    for (tk, fk), (lo, hi) in INTS.items():
        if tk == key and fk in table:
            V.integer(path, where + fk, table[fk], lo, hi)
    for (tk, fk), lim in VEC3.items():
        if tk == key and fk in table:
            V.vector(path, where + fk, table[fk], 3, -lim, lim)


def memory_estimate(steps: int, n: int) -> int:
    """Bytes a recorded run of `steps` control steps on n joints needs: 10 logged (N, n) arrays, the desired
    trajectory (3 x (N+1, n)) and the ground truth's per-step records (~0.5 kB a step)."""
    return int(steps) * (13 * n * 8 + 512)


def memory_budget() -> int:
    """Half the memory available now (Linux /proc/meminfo), at most 8 GiB; 4 GiB if unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return min(8 << 30, int(line.split()[1]) * 1024 // 2)
    except OSError:
        pass
    return 4 << 30


def check_ranges(path, data: dict) -> None:
    """Range checks of a parsed scenario (types were checked by _check); robot-dependent ones come later."""
    name = data["name"]
    if not isinstance(name, str) or not V.IDENTIFIER.fullmatch(name.replace("-", "_").replace(".", "_")):
        raise ScenarioError(path, "name", f"must be an identifier (letters, digits, _ - .), got {name!r}")
    if not data["robot"]:
        raise ScenarioError(path, "robot", "must name a shipped robot or a spec file")
    duration, dt = float(data["duration"]), float(data.get("control_dt", 1e-3))
    steps = duration / dt
    if steps > MAX_STEPS:
        raise ScenarioError(path, "duration", f"{duration:g} s at control_dt {dt:g} s is {steps:.3g} steps "
                                              f"(at most {MAX_STEPS:.0e})")
    if "seed" in data:
        V.integer(path, "seed", data["seed"], *INTS[("", "seed")])
    tables = [("trajectory", "trajectory.", data.get("trajectory", {})),
              ("controller", "controller.", data.get("controller", {})),
              ("detector", "detector.", data.get("detector", {})),
              ("reaction", "reaction.", data.get("reaction", {})),
              ("plant", "plant.", data.get("plant", {})),
              ("calibration", "calibration.", data.get("calibration", {}))]
    plant = data.get("plant", {})
    for sub in ("sensors", "payload"):
        if sub in plant:
            tables.append((f"plant.{sub}", f"plant.{sub}.", plant[sub]))
    tables += [("event", f"event[{i}].", ev) for i, ev in enumerate(data.get("event", []), 1)]
    tables += [("obstacle", f"obstacle[{i}].", ob) for i, ob in enumerate(data.get("obstacle", []), 1)]
    for key, where, table in tables:
        _table_ranges(path, where, table, key)
    for fld, val in (("detector.arm_after_s", data.get("detector", {}).get("arm_after_s", 0.0)),
                     ("calibration.skip", data.get("calibration", {}).get("skip", 0.0)),
                     ("trajectory.start_delay", data.get("trajectory", {}).get("start_delay", 0.0)),
                     ("plant.payload.attach_time", plant.get("payload", {}).get("attach_time", 0.0))):
        if val >= duration:
            raise ScenarioError(path, fld, f"{val:g} s is not before the end of the run ({duration:g} s)")
    og = data.get("detector", {}).get("observer_gain")
    if og is not None and max(og if isinstance(og, list) else [og]) * dt > 1.0:
        raise ScenarioError(path, "detector.observer_gain", f"K_O dt must be <= 1 for a stable discrete "
                                                            f"observer (K_O <= {1 / dt:g} 1/s)")
    _check_trajectory_shape(path, data["trajectory"], duration, dt)
    _check_plant_tables(path, plant)
    for i, ev in enumerate(data.get("event", []), 1):
        if ev["start"] >= duration:
            raise ScenarioError(path, f"event[{i}].start", f"{ev['start']:g} s is after the end of the run "
                                                           f"({duration:g} s): the event would never happen")
        if "direction" in ev and not any(ev["direction"]):
            raise ScenarioError(path, f"event[{i}].direction", "must be non-zero")
    for i, ob in enumerate(data.get("obstacle", []), 1):
        need = {"cup": ("stand_top",) if "position" in ob else (), "wall": ("center", "half_extents"),
                "soft": ("center",) if "region" in ob else ("center", "half_extents")}[ob["kind"]]
        for key in need:
            if key not in ob:
                raise ScenarioError(path, f"obstacle[{i}].{key}", f"missing (needed by a {ob['kind']})")
        if "half_extents" in ob and min(ob["half_extents"]) <= 0:
            raise ScenarioError(path, f"obstacle[{i}].half_extents", "must be positive")


def _check_trajectory_shape(path, tr, duration, dt):
    kind = tr["kind"]
    if kind in ("waypoints", "repeat"):
        pts = tr.get("points")
        if pts is None:
            raise ScenarioError(path, "trajectory.points", f"missing (needed by kind = {kind!r})")
        if len(pts) < 2:
            raise ScenarioError(path, "trajectory.points", f"needs at least 2 points, got {len(pts)}")
        for j, pt in enumerate(pts):
            if not isinstance(pt, list) or not pt:
                raise ScenarioError(path, f"trajectory.points[{j}]", "must be a list of joint angles (rad)")
            for i, x in enumerate(pt):
                V.angle(path, f"trajectory.points[{j}][{i}]", x)
    if "center" in tr:
        for i, x in enumerate(tr["center"]):
            V.angle(path, f"trajectory.center[{i}]", x)
    if kind in ("waypoints", "repeat", "cup_path"):
        seg = tr.get("segment_time", 2.0)
        if seg < 10 * dt:
            raise ScenarioError(path, "trajectory.segment_time", f"must be at least 10 control periods "
                                                                 f"({10 * dt:g} s), got {seg!r}")
        n_seg = (duration - tr.get("start_delay", 0.0)) / (seg + tr.get("dwell", 0.0))
        if n_seg > MAX_SEGMENTS:
            raise ScenarioError(path, "trajectory.segment_time", f"{n_seg:.3g} segments in {duration:g} s "
                                                                 f"(at most {MAX_SEGMENTS})")
    if kind == "fourier" and tr.get("period", 10.0) < 10 * dt:
        raise ScenarioError(path, "trajectory.period", f"must be at least 10 control periods ({10 * dt:g} s)")


def _check_plant_tables(path, plant):
    if "sensors" in plant and not isinstance(plant["sensors"], dict):
        raise ScenarioError(path, "plant.sensors", "must be a table")
    py = plant.get("payload")
    if py is not None:
        if "mass" not in py:
            raise ScenarioError(path, "plant.payload.mass", "missing")
        if "inertia" in py:
            inertia = V.vector(path, "plant.payload.inertia", py["inertia"], 6, -1e3, 1e3, unit="kg m^2")
            _payload_inertia(path, inertia)


def _payload_inertia(path, inertia):
    import numpy as np

    xx, yy, zz, xy, xz, yz = inertia
    eig = np.linalg.eigvalsh(np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]))
    a, b, c = sorted(eig)
    if a <= 0:
        raise ScenarioError(path, "plant.payload.inertia", f"not positive definite (eigenvalues "
                                                           f"{np.round(eig, 9).tolist()} kg m^2)")
    if a + b < c * (1 - 1e-9):
        raise ScenarioError(path, "plant.payload.inertia", "principal moments break the triangle inequality")


def _check_memory(sc: Scenario, n: int):
    need, budget = memory_estimate(sc.steps, n), memory_budget()
    if need > budget:
        raise ScenarioError(sc.path, "duration", f"a recorded run of {sc.steps:.3g} steps on {n} joints needs "
                                                 f"~{need / 2**30:.1f} GiB (budget {budget / 2**30:.1f} GiB: half "
                                                 "the free memory, at most 8)")


def _check_against_robot(sc: Scenario):
    from armguard.derive.spec import load_spec
    from armguard.runtime.scenarios.build import trajectory_for

    spec = load_spec(sc.robot)
    n = spec.n
    _check_memory(sc, n)
    per_joint = [("controller", k) for k in ("lam", "kd", "kp")] + [("detector", "k"), ("detector", "observer_gain")]
    per_joint += [("plant", "friction_scale_v"), ("plant", "friction_scale_c"), ("trajectory", "center")]
    for table, key in per_joint:
        v = getattr(sc, table).get(key)
        if isinstance(v, list) and len(v) != n:
            raise ScenarioError(sc.path, f"{table}.{key}", f"needs {n} entries for {spec.name}, got {len(v)}")
    if sc.trajectory["kind"] == "cup_path" and spec.name != "arm3":
        raise ScenarioError(sc.path, "trajectory.kind", f"'cup_path' has a default placement for arm3 only, "
                                                        f"not {spec.name}; use waypoints")
    for i, ob in enumerate(sc.obstacles, 1):
        if ob["kind"] == "cup" and "position" not in ob and spec.name != "arm3":
            raise ScenarioError(sc.path, f"obstacle[{i}].position", f"missing: the default cup placement is "
                                                                    f"for arm3, not {spec.name}")
    for i, ev in enumerate(sc.events, 1):
        if not 1 <= ev["link"] <= n:
            raise ScenarioError(sc.path, f"event[{i}].link", f"must be in 1..{n}, got {ev['link']}")
    pts = sc.trajectory.get("points")
    if pts is not None:
        for j, pt in enumerate(pts):
            if not isinstance(pt, list) or len(pt) != n:
                raise ScenarioError(sc.path, f"trajectory.points[{j}]", f"needs {n} joint angles (rad)")
    tr = trajectory_for(sc, spec, model=None, t=None, quick_check=True)
    bad = tr.check_limits(spec, margin=1e-9)
    if bad:
        raise ScenarioError(sc.path, "trajectory", f"exceeds the limits of {spec.name}: " + "; ".join(bad))
    _check_torque(sc, spec, tr)


def _check_torque(sc, spec, tr, samples: int = 400):
    """Refuse a trajectory whose rigid-body torque (true parameters, friction and payload excluded) exceeds
    tau_max: the controller would saturate and the adaptive law diverge (measured on the Panda)."""
    import numpy as np

    from armguard.runtime.model import StaleModelError, load_model

    try:
        model = load_model(sc.robot)
    except StaleModelError:
        return                      # no generated code yet: the run itself will say so
    idx = np.linspace(0, len(tr.t) - 1, min(samples, len(tr.t))).astype(int)
    tau = np.array([model.inverse_dynamics(tr.q[k], tr.qd[k], tr.qdd[k], friction=False) for k in idx])
    peak = np.abs(tau).max(axis=0)
    lim = spec.limits()["tau_max"]
    over = [f"joint {i + 1} needs {peak[i]:.1f} N m > tau_max {lim[i]:.1f}" for i in range(spec.n) if peak[i] > lim[i]]
    if over:
        raise ScenarioError(sc.path, "trajectory", f"asks more torque than {spec.name} has: " + "; ".join(over))
