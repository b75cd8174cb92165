"""Scenarios (`scenarios/*.toml`): robot, trajectory, duration, gains, plant options, events, obstacles.

Loaded into frozen dataclasses and validated; errors name the file and the field (exit status 2).
A scenario whose trajectory leaves the robot's position or velocity limits is refused.
Every table and field, with units, is documented in scenarios/README.md; the [controller], [detector] and
[reaction] tables with every default in docs/scenarios.md (made from runtime.control.options).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from armguard.errors import InputError
from armguard.runtime.control.options import TABLES, ControllerOptions, DetectorOptions, ReactionOptions
from armguard.runtime.control.tables import build as build_options
from armguard.runtime.control.tables import choices as table_choices
from armguard.runtime.control.tables import frozen_value
from armguard.runtime.control.tables import schema as table_schema

SCENARIO_DIR = Path(__file__).resolve().parents[2] / "scenarios"


class ScenarioError(InputError):
    """A scenario is invalid (file, field, problem; exit status 2)."""


MIN_CONTROL_DT = 1e-5           # s (100 kHz)
NUM = (int, float)
SCHEMA = {
    "": {"name": str, "robot": str, "description": str, "duration": NUM, "control_dt": NUM, "seed": int,
         "trajectory": dict, "controller": dict, "detector": dict, "reaction": dict, "plant": dict,
         "event": list, "obstacle": list, "calibration": dict, "fault": list},
    "trajectory": {"kind": str, "period": NUM, "harmonics": int, "amplitude": NUM, "center": list,
                   "points": list, "segment_time": NUM, "dwell": NUM, "start_delay": NUM, "candidates": int,
                   "torque_margin": NUM},
    "plant": {"friction_scale_v": (list, *NUM), "friction_scale_c": (list, *NUM), "stribeck": NUM,
              "substeps": int, "sensors": dict, "payload": dict, "friction": bool, "spec": str, "perturb": bool,
              "seed": int},
    "plant.sensors": {"counts_per_rev": int, "q_noise": NUM, "q_noise_quanta": NUM, "qd_noise": NUM,
                      "velocity": str, "delay_steps": int},
    "plant.payload": {"mass": NUM, "com": list, "inertia": list, "attach_time": NUM},
    "event": {"shape": str, "link": int, "magnitude": NUM, "direction": list, "point": list, "start": NUM,
              "duration": NUM, "hold": NUM},
    "obstacle": {"kind": str, "position": list, "stand_top": NUM, "crush_force": NUM, "stiffness": NUM,
                 "center": list, "half_extents": list, "region": str, "placement": str, "mass": NUM,
                 "collapse": bool},
    "calibration": {"skip": NUM},
    **{name: table_schema(cls) for name, cls in TABLES.items()},     # [controller], [detector], [reaction]
    "fault": {"kind": str, "joint": int, "start": NUM, "duration": NUM, "magnitude": NUM},
}
CHOICES = {
    "trajectory.kind": ("fourier", "waypoints", "repeat", "cup_path"),
    "plant.sensors.velocity": ("true", "fd"),
    "event.shape": ("pulse", "step", "ramp"),
    "obstacle.kind": ("cup", "wall", "soft", "free"),
    "fault.kind": ("nan", "stuck", "dropout", "spike", "delay"),
    "obstacle.region": ("skull", "face", "neck", "back", "chest", "belly", "pelvis", "upper_arm", "lower_arm",
                        "hand", "thigh", "lower_leg"),   # sim.world.ISO_TS_15066_K (importing it pulls in PyBullet)
    **{k: v for name, cls in TABLES.items() for k, v in table_choices(cls, name).items()},
}


# a_hat(0): from the nominal model ('nominal', 'nominal_offset'; 'offset' and 'true' are the old names of
# those two: with the nominal model kept apart from the plant neither is the truth), the calibration file,
# or a JSON file path (runtime.scenarios.build.initial_estimate)
INITIAL_CHOICES = ("nominal", "nominal_offset", "calibrated", "offset", "true")


def _relative_to(scenario_path: Path, file: str) -> Path:
    """A file named in a scenario: as given if it exists, else relative to the scenario's folder."""
    f = Path(file)
    if f.is_absolute() or f.exists():
        return f
    cand = Path(scenario_path).parent / f
    return cand if cand.exists() else f


@dataclass(frozen=True)
class Scenario:
    """A validated scenario. [controller], [detector] and [reaction] are typed options (runtime.control.options;
    a dict given here is checked and converted, missing fields take the dataclass defaults); the other tables
    are plain dicts (read-only by convention)."""

    name: str
    robot: str
    duration: float
    control_dt: float
    seed: int
    trajectory: dict
    controller: ControllerOptions
    detector: DetectorOptions
    reaction: ReactionOptions
    plant: dict
    events: tuple = ()
    obstacles: tuple = ()
    calibration: dict = field(default_factory=dict)
    description: str = ""
    path: str = ""
    faults: tuple = ()                 # [[fault]] sensor faults (sim.sensors.SensorFault fields)

    def __post_init__(self):
        for name, cls in TABLES.items():
            val = getattr(self, name)
            if isinstance(val, dict):
                object.__setattr__(self, name, parse_table(self.path or self.name, name, val))
            elif not isinstance(val, cls):
                raise TypeError(f"Scenario.{name} must be a {cls.__name__} or a dict, got {type(val).__name__}")

    @property
    def steps(self) -> int:
        return int(round(self.duration / self.control_dt))

    def replace(self, **changes) -> "Scenario":
        """A copy with top-level fields or table entries changed, e.g. replace(detector={'k': 4.0}): a dict
        updates a table's entries (checked as a scenario file's), options or any other value replace the field."""
        import dataclasses

        out = {}
        for key, val in changes.items():
            cur = getattr(self, key)
            if key in TABLES and isinstance(val, dict):
                _check_table(self.path or self.name, key, val)
                val = dataclasses.replace(cur, **{k: frozen_value(v) for k, v in val.items()})
            elif isinstance(cur, dict) and isinstance(val, dict):
                val = {**cur, **val}
            out[key] = val
        return dataclasses.replace(self, **out)


def parse_table(path, name: str, table: dict):
    """The [name] table (controller, detector, reaction) as its options dataclass; unknown fields, wrong types,
    choices and ranges refused (ScenarioError naming the file and the field)."""
    _check_table(path, name, table)
    return build_options(TABLES[name], table)


def _check_table(path, name: str, table: dict) -> None:
    """Fields, types, choices (the schema) and the value ranges (ranges.RANGES) of one option table."""
    from armguard.runtime.scenarios.ranges import _table_ranges

    _check(path, f"{name}.", table, name)
    try:
        _table_ranges(path, f"{name}.", table, name)
    except ScenarioError:
        raise
    except InputError as e:
        raise ScenarioError(e.path, e.field, e.problem) from None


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
    for table in ("event", "obstacle"):
        for i, entry in enumerate(data.get(table, []), 1):
            if not isinstance(entry, dict):
                raise ScenarioError(path, f"{table}[{i}]", f"must be a table ([[{table}]]), got {entry!r}")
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
    init = data.get("controller", {}).get("initial")
    if init is not None and init not in INITIAL_CHOICES and not init.endswith(".json"):
        raise ScenarioError(path, "controller.initial",
                            f"must be one of {', '.join(INITIAL_CHOICES)} or a .json file, got {init!r}")
    if init is not None and init.endswith(".json"):
        data["controller"]["initial"] = str(_relative_to(path, init))
    if "spec" in plant:
        plant["spec"] = str(_relative_to(path, plant["spec"]))
    if "trajectory" not in data or "kind" not in data["trajectory"]:
        raise ScenarioError(path, "trajectory.kind", "missing")
    try:
        from armguard.runtime.scenarios.ranges import check_ranges

        check_ranges(path, data)
    except ScenarioError:
        raise
    except InputError as e:
        raise ScenarioError(e.path, e.field, e.problem) from None
    tables = {name: build_options(cls, data.get(name, {})) for name, cls in TABLES.items()}   # checked above
    sc = Scenario(name=data["name"], robot=robot_override or data["robot"], duration=float(data["duration"]),
                  control_dt=float(dt), seed=int(data.get("seed", 0)), trajectory=data["trajectory"],
                  **tables, plant=plant, events=tuple(data.get("event", [])),
                  obstacles=tuple(data.get("obstacle", [])), calibration=data.get("calibration", {}),
                  description=data.get("description", ""), path=str(path),
                  faults=_faults(path, data.get("fault", []), float(data["duration"])))
    _check_against_robot(sc, robot_from_file=robot_override is None)
    return sc


def _faults(path, entries, duration) -> tuple:
    """[[fault]] tables: kind (nan|stuck|dropout|spike|delay), joint (1-based), start s, duration s >= 0,
    magnitude (spike: rad, |m| <= 2 pi; delay: s in [0, 1]); start within the run."""
    out = []
    for i, f in enumerate(entries, 1):
        if not isinstance(f, dict):
            raise ScenarioError(path, f"fault[{i}]", "must be a table")
        _check(path, f"fault[{i}].", f, "fault")
        for key in ("kind", "joint", "start"):
            if key not in f:
                raise ScenarioError(path, f"fault[{i}].{key}", "missing")
        if f["joint"] < 1:
            raise ScenarioError(path, f"fault[{i}].joint", f"is 1-based, got {f['joint']}")
        if not 0 <= f["start"] < duration:
            raise ScenarioError(path, f"fault[{i}].start", f"must be in [0, duration = {duration}) s, got {f['start']}")
        if f.get("duration", 0.0) < 0:
            raise ScenarioError(path, f"fault[{i}].duration", f"must be >= 0 s, got {f['duration']}")
        m = f.get("magnitude", 0.0)
        if f["kind"] == "spike" and abs(m) > 2 * math.pi:
            raise ScenarioError(path, f"fault[{i}].magnitude", f"a spike is in rad, |m| <= 2 pi, got {m}")
        if f["kind"] == "delay" and not 0 <= m <= 1.0:
            raise ScenarioError(path, f"fault[{i}].magnitude", f"a delay is in s, in [0, 1], got {m}")
        out.append(dict(f))
    return tuple(out)


def _check_memory(sc: Scenario, n: int):
    from armguard.runtime.scenarios.ranges import memory_budget, memory_estimate

    need, budget = memory_estimate(sc.steps, n), memory_budget()
    if need > budget:
        raise ScenarioError(sc.path, "duration", f"a recorded run of {sc.steps:.3g} steps on {n} joints needs "
                                                 f"~{need / 2**30:.1f} GiB (budget {budget / 2**30:.1f} GiB: half "
                                                 "the free memory, at most 8)")


def _check_against_robot(sc: Scenario, robot_from_file: bool = True):
    from armguard.derive.spec import load_spec
    from armguard.runtime.scenarios.build import trajectory_for

    try:
        spec = load_spec(sc.robot)
    except InputError as e:
        if robot_from_file and not Path(sc.robot).exists():    # the scenario names no robot we know
            raise ScenarioError(sc.path, "robot", e.problem) from None
        raise
    n = spec.n
    _check_memory(sc, n)
    per_joint = [("controller", k) for k in ("lam", "kd", "kp")] + [("detector", "k"), ("detector", "observer_gain"),
                                                                   ("reaction", "gain"), ("reaction", "damping")]
    per_joint += [("plant", "friction_scale_v"), ("plant", "friction_scale_c"), ("trajectory", "center")]
    for table, key in per_joint:
        t = getattr(sc, table)
        v = t.get(key) if isinstance(t, dict) else getattr(t, key)
        if isinstance(v, (list, tuple)) and len(v) != n:
            raise ScenarioError(sc.path, f"{table}.{key}", f"needs {n} entries for {spec.name}, got {len(v)}")
    for i, f in enumerate(sc.faults, 1):
        if f["joint"] > n:
            raise ScenarioError(sc.path, f"fault[{i}].joint", f"must be in 1..{n}, got {f['joint']}")
    from armguard.sim.cup_placement import default_cup_mismatch

    why = None
    if sc.trajectory["kind"] == "cup_path" or any(ob["kind"] == "cup" and "position" not in ob
                                                   for ob in sc.obstacles):
        why = default_cup_mismatch(spec)
    if sc.trajectory["kind"] == "cup_path" and why:
        raise ScenarioError(sc.path, "trajectory.kind", f"'cup_path' is the sweep of arm3's default cup placement, "
                                                        f"computed from arm3's kinematics; {spec.name}: {why}; "
                                                        "use waypoints")
    for i, ob in enumerate(sc.obstacles, 1):
        if ob["kind"] == "cup" and "position" not in ob and why:
            raise ScenarioError(sc.path, f"obstacle[{i}].position", f"missing: the default cup placement is "
                                                                    f"computed from arm3's kinematics; "
                                                                    f"{spec.name}: {why}")
    for i, ev in enumerate(sc.events, 1):
        if not 1 <= ev["link"] <= n:
            raise ScenarioError(sc.path, f"event[{i}].link", f"must be in 1..{n}, got {ev['link']}")
    pts = sc.trajectory.get("points")
    if pts is not None:
        for j, pt in enumerate(pts):
            if not isinstance(pt, list) or len(pt) != n:
                raise ScenarioError(sc.path, f"trajectory.points[{j}]", f"needs {n} joint angles (rad)")
    model = None
    if sc.trajectory.get("torque_margin"):        # the design shrinks it to the torques: check that one
        from armguard.runtime.model import StaleModelError, load_model

        try:
            model = load_model(sc.robot)
        except StaleModelError:
            model = None
    tr = trajectory_for(sc, spec, model=model, t=None, quick_check=True)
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
    tau = model.inverse_dynamics(tr.q[idx], tr.qd[idx], tr.qdd[idx], friction=False)     # one C loop
    peak = np.abs(tau).max(axis=0)
    lim = spec.limits()["tau_max"]
    over = [f"joint {i + 1} needs {peak[i]:.1f} N m > tau_max {lim[i]:.1f}" for i in range(spec.n) if peak[i] > lim[i]]
    if over:
        raise ScenarioError(sc.path, "trajectory", f"asks more torque than {spec.name} has: " + "; ".join(over))
