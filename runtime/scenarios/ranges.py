"""Range checks of a parsed scenario: what types alone let through.

Called by `scenario.load_scenario` after the type checks; robot-dependent checks (per-joint lengths, limits,
torque, memory for n joints) stay there. Raises InputError naming the field (re-raised as ScenarioError).
A negative gain, k or noise turns stability or detection upside down; zero is refused where it divides or
silently disables something; windows and events must start before the run ends; step count and memory are
capped (segment_time = 0 used to loop forever, control_dt = 1e-9 to exhaust 22 GB).
"""

from __future__ import annotations

from armguard import validate as V
from armguard.errors import InputError as ScenarioError

MAX_STEPS = 20_000_000          # control steps per run
MAX_SEGMENTS = 10_000           # quintic segments of a waypoint trajectory


def _num_or_list(path, fld, v, lo=None, hi=None, lo_open=False, unit=""):
    """A gain given as a scalar or per joint (length checked against the robot later)."""
    if isinstance(v, list):
        if not v:
            raise ScenarioError(path, fld, "must not be an empty list")
        for k, x in enumerate(v):
            V.number(path, f"{fld}[{k}]", x, lo, hi, lo_open=lo_open, unit=unit)
    else:
        V.number(path, fld, v, lo, hi, lo_open=lo_open, unit=unit)


# (table, field) -> (lo, hi, lo_open, unit): ranges of the scalar-or-list numbers
RANGES = {
    ("trajectory", "period"): (0.0, 1e4, True, "s"),
    ("trajectory", "amplitude"): (0.0, 1e3, True, "(fraction of the limits; > 1 fails the limits check)"),
    ("trajectory", "segment_time"): (0.0, 1e4, True, "s"),
    ("trajectory", "dwell"): (0.0, 1e4, False, "s"),
    ("trajectory", "start_delay"): (0.0, None, False, "s"),
    ("controller", "lam"): (0.0, 1e4, True, "1/s"),
    ("controller", "kd"): (0.0, 1e6, True, "N m s/rad"),
    ("controller", "kp"): (0.0, 1e8, True, "1/s^2"),
    ("controller", "gamma"): (0.0, 1e6, False, "(0: no adaptation)"),
    ("controller", "initial_error"): (0.0, 10.0, False, "(relative)"),
    ("controller", "kd_scale"): (0.0, 1e4, True, ""),
    ("controller", "gamma_reg"): (0.0, 1e3, False, ""),
    ("controller", "inertia_floor"): (0.0, 0.99, False, "x H_nom (0: off)"),
    ("detector", "k"): (0.0, 1e6, True, "(sigmas)"),
    ("detector", "persistence_ms"): (0.0, 1e6, False, "ms"),
    ("detector", "prefilter_ms"): (0.0, 1e3, False, "ms"),
    ("detector", "k_suspect"): (0.0, 1e6, True, "(sigmas)"),
    ("detector", "freeze_hold_ms"): (0.0, 1e7, False, "ms"),
    ("detector", "observer_gain"): (0.0, None, True, "1/s"),
    ("detector", "arm_after_s"): (0.0, None, False, "s"),
    ("detector", "arm_settle_rate"): (0.0, None, True, "1/s"),
    ("detector", "arm_settle_max_s"): (0.0, None, False, "s"),
    ("detector", "reversal_velocity"): (0.0, 1e3, True, "rad/s"),
    ("detector", "stick_band"): (0.0, 10.0, False, "x Fc"),
    ("detector", "stick_velocity"): (0.0, 1e3, True, "rad/s"),
    ("detector", "stick_width"): (0.0, 1e3, True, "rad/s"),
    ("detector", "friction_margin"): (0.0, 10.0, False, "x Fc"),
    ("detector", "reference_lag_s"): (0.0, 1e4, True, "s"),
    ("detector", "noise_adapt_s"): (0.0, 1e5, True, "s"),
    ("detector", "noise_max_scale"): (1.0, 100.0, False, "x (thresholds are never lowered)"),
    ("detector", "suspect_ms"): (0.0, 1e6, False, "ms"),
    ("reaction", "delay_ms"): (0.0, 1e5, False, "ms"),
    ("reaction", "gain"): (0.0, 1e3, False, "(K_R of the reflex, dimensionless)"),
    ("reaction", "damping"): (0.0, 1e5, False, "N m s/rad"),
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
    ("obstacle", "mass"): (0.0, 1e3, True, "kg"),
    ("obstacle", "stand_top"): (0.0, 100.0, True, "m (the stand's top above the floor z = 0)"),
    ("calibration", "skip"): (0.0, None, False, "s"),
}
INTS = {("trajectory", "harmonics"): (1, 50), ("trajectory", "candidates"): (1, 200),
        ("plant", "substeps"): (1, 100), ("plant.sensors", "counts_per_rev"): (2, 2**40),
        ("plant.sensors", "delay_steps"): (0, 10_000), ("event", "link"): (1, 20), ("", "seed"): (0, 2**63 - 1),
        ("plant", "seed"): (0, 2**63 - 1)}
VEC3 = {("plant.payload", "com"): 10.0, ("event", "direction"): 1e6, ("event", "point"): 10.0,
        ("obstacle", "center"): 100.0, ("obstacle", "half_extents"): 100.0}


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
                "soft": ("center",) if "region" in ob else ("center", "half_extents"),
                "free": ("center",)}[ob["kind"]]
        for key in need:
            if key not in ob:
                raise ScenarioError(path, f"obstacle[{i}].{key}", f"missing (needed by a {ob['kind']})")
        _check_cup_position(path, i, ob)
        if "half_extents" in ob and min(ob["half_extents"]) <= 0:
            raise ScenarioError(path, f"obstacle[{i}].half_extents", "must be positive")


def _check_cup_position(path, i, ob):
    """A cup's `position` is [x, y] m, its axis on the floor plane; the cup stands on a stand whose top is at
    z = stand_top m. Either both are given or neither (then the default placement, from arm3's kinematics)."""
    fld = f"obstacle[{i}]"
    if "position" in ob and ob["kind"] != "cup":
        raise ScenarioError(path, f"{fld}.position", f"is a cup's field; a {ob['kind']} is placed by center")
    if "stand_top" in ob and ob["kind"] != "cup":
        raise ScenarioError(path, f"{fld}.stand_top", f"is a cup's field, not a {ob['kind']}'s")
    if ob["kind"] != "cup":
        return
    if "stand_top" in ob and "position" not in ob:
        raise ScenarioError(path, f"{fld}.position", "missing (needed with stand_top; or leave both out for the "
                                                     "default placement)")
    if "position" in ob:
        pos = ob["position"]
        if isinstance(pos, list) and len(pos) != 2:
            raise ScenarioError(path, f"{fld}.position", f"must have 2 entries, [x, y] m of the cup's axis (its height "
                                                         f"is stand_top), got {len(pos)}")
        V.vector(path, f"{fld}.position", pos, 2, -100.0, 100.0, unit="m")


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
