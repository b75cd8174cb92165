"""The case tables of tests/test_bad_inputs.py for the loaders (spec, scenario, thresholds, manifest): per case
the mutation of a valid base input (tests/valid_inputs.py), the field the error must name and a word of its message."""

from __future__ import annotations

import json

from valid_inputs import deep

from support import ROOT

DEL = object()


def setp(d, path, value):
    """d with the entry at `path` (keys / indices) set to value (or deleted with DEL); returns d."""
    cur = d
    for k in path[:-1]:
        cur = cur[k]
    if value is DEL:
        del cur[path[-1]]
    else:
        cur[path[-1]] = value
    return d


def S(*pairs):
    """A mutation: pairs of (path, value)."""
    def mutate(d):
        for path, value in zip(pairs[::2], pairs[1::2]):
            setp(d, path, value)
        return d
    return mutate


L1, L2 = ("link", 0), ("link", 1)

# --- robot specs: (id, mutation, field, word) --------------------------------------------------------
SPEC_CASES = [
    ("name empty", S(("name",), ""), "name", "identifier"),
    ("name path traversal", S(("name",), "../../evil"), "name", "identifier"),
    ("name with slash", S(("name",), "a/b"), "name", "identifier"),
    ("name starts with digit", S(("name",), "3arm"), "name", "identifier"),
    ("name too long", S(("name",), "a" * 65), "name", "identifier"),
    ("name with space", S(("name",), "arm 3"), "name", "identifier"),
    ("name not a string", S(("name",), 3), "name", "must be a str"),
    ("convention unknown", S(("convention",), "craig"), "convention", "unknown convention"),
    ("gravity 2 entries", S(("gravity",), [0.0, -9.81]), "gravity", "3 entries"),
    ("gravity nan", S(("gravity",), [0.0, float("nan"), 0.0]), "gravity[1]", "finite"),
    ("gravity 1000 m/s^2", S(("gravity",), [0.0, -1000.0, 0.0]), "gravity", "physical"),
    ("gravity string entry", S(("gravity",), [0.0, "g", 0.0]), "gravity[1]", "number"),
    ("description not string", S(("description",), 5), "description", "must be a str"),
    ("no links", S(("link",), []), "link", "at least one"),
    ("21 links", lambda d: setp(d, ("link",), [deep(d["link"][1]) for _ in range(21)]), "link", "at most 20"),
    ("link not a table", S(("link",), [1, 2]), "link[1]", "must be a table"),
    ("sources missing dh", S(("sources", "dh"), DEL), "sources.dh", "missing"),
    ("sources empty string", S(("sources", "dh"), " "), "sources.dh", "non-empty"),
    ("sources unknown key", S(("sources", "colour"), "red"), "sources.colour", "unknown"),
    ("unknown top-level key", S(("colour",), "red"), "colour", "unknown"),
    ("alpha 90 (degrees)", S(L1 + ("alpha",), 90.0), "link[1].alpha", "degrees"),
    ("alpha -270", S(L2 + ("alpha",), -270.0), "link[2].alpha", "2 pi"),
    ("alpha nan", S(L1 + ("alpha",), float("nan")), "link[1].alpha", "finite"),
    ("theta 7 rad", S(L1 + ("theta",), 7.0), "link[1].theta", "2 pi"),
    ("theta inf", S(L1 + ("theta",), float("inf")), "link[1].theta", "finite"),
    ("a 1000 m", S(L1 + ("a",), 1000.0), "link[1].a", "<= 100"),
    ("d -500 m", S(L2 + ("d",), -500.0), "link[2].d", ">= -100"),
    ("a is a string", S(L1 + ("a",), "1.0"), "link[1].a", "number"),
    ("mass is a bool", S(L1 + ("mass",), True), "link[1].mass", "number"),
    ("q_min -10 rad", S(L1 + ("q_min",), -10.0), "link[1].q_min", "2 pi"),
    ("q_max 180 (degrees)", S(L1 + ("q_max",), 180.0), "link[1].q_max", "degrees"),
    ("q_min > q_max", S(L1 + ("q_min",), 1.0, L1 + ("q_max",), 0.5), "link[1].q_max", "exceed"),
    ("q_min = q_max", S(L2 + ("q_min",), 0.5, L2 + ("q_max",), 0.5), "link[2].q_max", "exceed"),
    ("qd_max 0", S(L1 + ("qd_max",), 0.0), "link[1].qd_max", "positive"),
    ("qd_max negative", S(L1 + ("qd_max",), -3.0), "link[1].qd_max", "positive"),
    ("qd_max 1e9 rad/s", S(L1 + ("qd_max",), 1e9), "link[1].qd_max", "physical"),
    ("tau_max 0", S(L2 + ("tau_max",), 0.0), "link[2].tau_max", "positive"),
    ("tau_max 1e12", S(L2 + ("tau_max",), 1e12), "link[2].tau_max", "physical"),
    ("mass 0", S(L1 + ("mass",), 0.0), "link[1].mass", "positive"),
    ("mass negative", S(L1 + ("mass",), -2.0), "link[1].mass", "positive"),
    ("mass 1e20 kg", S(L1 + ("mass",), 1e20), "link[1].mass", "physical"),
    ("mass 1e5 kg", S(L2 + ("mass",), 1e5), "link[2].mass", "physical"),
    ("com 2 entries", S(L1 + ("com",), [0.0, 0.0]), "link[1].com", "3 entries"),
    ("com 1 km", S(L1 + ("com",), [1000.0, 0.0, 0.0]), "link[1].com[0]", "<= 100"),
    ("com string entry", S(L1 + ("com",), [0.0, "x", 0.0]), "link[1].com[1]", "number"),
    ("inertia 5 entries", S(L1 + ("inertia",), [0.1] * 5), "link[1].inertia", "6 entries"),
    ("inertia negative moment", S(L1 + ("inertia",), [0.004, 0.1667, -0.1667, 0, 0, 0]), "link[1].inertia",
     "positive definite"),
    ("inertia all zero", S(L1 + ("inertia",), [0.0] * 6), "link[1].inertia", "positive definite"),
    ("inertia big product", S(L1 + ("inertia",), [0.004, 0.1667, 0.1667, 0.0, 0.5, 0.0]), "link[1].inertia",
     "positive definite"),
    ("inertia triangle", S(L2 + ("inertia",), [0.01, 0.01, 0.08, 0, 0, 0]), "link[2].inertia", "triangle"),
    ("inertia 1e20", S(L2 + ("inertia",), [1e20, 1e20, 1e20, 0, 0, 0]), "link[2].inertia", "physical"),
    ("inertia nan", S(L2 + ("inertia",), [0.01, float("nan"), 0.08, 0, 0, 0]), "link[2].inertia[1]", "finite"),
    ("Fv negative", S(L1 + ("Fv",), -0.5), "link[1].Fv", ">= 0"),
    ("Fv 1e9", S(L1 + ("Fv",), 1e9), "link[1].Fv", "<= 100000"),
    ("Fc negative", S(L2 + ("Fc",), -0.1), "link[2].Fc", ">= 0"),
    ("Fc above tau_max", S(L2 + ("Fc",), 150.0), "link[2].Fc", "never move"),
    ("joint prismatic", S(L1 + ("joint",), "prismatic"), "link[1].joint", "unsupported"),
    ("link name empty", S(L1 + ("name",), ""), "link[1].name", "non-empty"),
    ("link unknown key", S(L1 + ("lugre",), 1.0), "link[1].lugre", "unknown"),
    ("link missing mass", S(L2 + ("mass",), DEL), "link[2].mass", "missing"),
    ("link missing inertia", S(L1 + ("inertia",), DEL), "link[1].inertia", "missing"),
]
SPEC_FILE_CASES = [   # (id, file bytes or None for "no file" or "dir" for a folder, field, word)
    ("not TOML", b"name = \n[[link]", "<file>", "TOML"),
    ("not UTF-8", b"name = \"\xff\xfe\"\n", "<file>", "TOML"),
    ("empty file", b"", "name", "missing"),
    ("missing file", None, "<file>", "cannot read"),
    ("a folder", "dir", "<file>", "cannot read"),
    ("over 1 MiB", b"# " + b"x" * (1 << 20) + b"\n", "<file>", "too large"),
]

# --- scenarios -----------------------------------------------------------------------------------
T, C, D, P = ("trajectory",), ("controller",), ("detector",), ("plant",)
EV = {"shape": "pulse", "link": 1, "magnitude": 10.0, "start": 0.1, "duration": 0.05}
PAYLOAD = {"mass": 0.5, "com": [0.0, 0.0, 0.0], "inertia": [1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0]}


def with_event(**kw):
    return S(("event",), [{**EV, **kw}])


def with_payload(**kw):
    return lambda d: setp(d, P, {**d.get("plant", {}), "payload": {k: v for k, v in {**PAYLOAD, **kw}.items()
                                                                    if v is not DEL}})


def with_sensors(**kw):
    return lambda d: setp(d, P, {**d.get("plant", {}), "sensors": kw})


def with_obstacle(**kw):
    return S(("obstacle",), [kw])


SCENARIO_CASES = [
    ("name empty", S(("name",), ""), "name", "identifier"),
    ("name path traversal", S(("name",), "../x"), "name", "identifier"),
    ("robot empty", S(("robot",), ""), "robot", "shipped robot"),
    ("robot path traversal", S(("robot",), "../../evil"), "robot", "not a robot name"),
    ("robot unknown", S(("robot",), "nosuchbot"), "robot", "no shipped robot"),
    ("robot a digit", S(("robot",), "0"), "robot", "not a robot name"),
    ("event not a table", S(("event",), [1.0]), "event[1]", "must be a table"),
    ("obstacle not a table", S(("obstacle",), ["cup"]), "obstacle[1]", "must be a table"),
    ("plant seed negative", S(("plant",), {"seed": -3}), "plant.seed", ">= 0"),
    ("missing robot", S(("robot",), DEL), "robot", "missing"),
    ("missing duration", S(("duration",), DEL), "duration", "missing"),
    ("duration 0", S(("duration",), 0.0), "duration", "positive"),
    ("duration negative", S(("duration",), -1.0), "duration", "positive"),
    ("duration nan", S(("duration",), float("nan")), "duration", "finite"),
    ("duration string", S(("duration",), "1 s"), "duration", "wrong type"),
    ("duration 1e9 s (steps cap)", S(("duration",), 1e9), "duration", "steps"),
    ("memory estimate over budget", S(("duration",), 19_000.0, T + ("segment_time",), 10.0), "duration", "GiB"),
    ("control_dt 1e-9", S(("control_dt",), 1e-9), "control_dt", "must be in"),
    ("control_dt 0", S(("control_dt",), 0.0), "control_dt", "must be in"),
    ("control_dt 0.1", S(("control_dt",), 0.1), "control_dt", "must be in"),
    ("seed negative", S(("seed",), -1), "seed", ">= 0"),
    ("seed float", S(("seed",), 1.5), "seed", "wrong type"),
    ("unknown top-level key", S(("colour",), "red"), "colour", "unknown"),
    ("trajectory missing", S(T, DEL), "trajectory.kind", "missing"),
    ("trajectory kind unknown", S(T + ("kind",), "spline"), "trajectory.kind", "must be one of"),
    ("trajectory unknown key", S(T + ("speed",), 1.0), "trajectory.speed", "unknown"),
    ("segment_time 0 (hang)", S(T + ("segment_time",), 0.0), "trajectory.segment_time", "> 0"),
    ("segment_time negative", S(T + ("segment_time",), -1.0), "trajectory.segment_time", "> 0"),
    ("segment_time 1e-5 s", S(T + ("segment_time",), 1e-5), "trajectory.segment_time", "10 control periods"),
    ("too many segments", S(("duration",), 300.0, T + ("segment_time",), 0.02, T + ("kind",), "repeat"),
     "trajectory.segment_time", "segments"),
    ("dwell negative", S(T + ("dwell",), -0.1), "trajectory.dwell", ">= 0"),
    ("start_delay negative", S(T + ("start_delay",), -0.1), "trajectory.start_delay", ">= 0"),
    ("start_delay after the end", S(T + ("start_delay",), 5.0), "trajectory.start_delay", "end of the run"),
    ("points missing", S(T + ("points",), DEL), "trajectory.points", "missing"),
    ("points one point", S(T + ("points",), [[0.0, 0.0]]), "trajectory.points", "at least 2"),
    ("points nan", S(T + ("points",), [[0.0, 0.0], [float("nan"), 0.1]]), "trajectory.points[1][0]", "finite"),
    ("points inf", S(T + ("points",), [[0.0, 0.0], [0.1, float("-inf")]]), "trajectory.points[1][1]", "finite"),
    ("points in degrees", S(T + ("points",), [[0.0, 0.0], [45.0, 30.0]]), "trajectory.points[1][0]", "degrees"),
    ("points wrong length", S(T + ("points",), [[0.0, 0.0], [0.1, 0.2, 0.3]]), "trajectory.points[1]",
     "joint angles"),
    ("points not lists", S(T + ("points",), [0.0, 0.3]), "trajectory.points[0]", "list"),
    ("points string", S(T + ("points",), [[0.0, 0.0], ["a", 0.1]]), "trajectory.points[1][0]", "number"),
    ("points beyond limits", S(T + ("points",), [[0.0, 0.0], [3.5, 0.0]]), "trajectory", "exceeds the limits"),
    ("fourier period 0", S(T, {"kind": "fourier", "period": 0.0}), "trajectory.period", "> 0"),
    ("fourier period 1 ms", S(T, {"kind": "fourier", "period": 0.001}), "trajectory.period", "10 control"),
    ("fourier amplitude 0", S(T, {"kind": "fourier", "amplitude": 0.0}), "trajectory.amplitude", "> 0"),
    ("fourier amplitude 2", S(T, {"kind": "fourier", "amplitude": 2.0}), "trajectory", "exceeds the limits"),
    ("fourier harmonics 0", S(T, {"kind": "fourier", "harmonics": 0}), "trajectory.harmonics", ">= 1"),
    ("fourier harmonics 1000", S(T, {"kind": "fourier", "harmonics": 1000}), "trajectory.harmonics", "<= 50"),
    ("fourier candidates 0", S(T, {"kind": "fourier", "candidates": 0}), "trajectory.candidates", ">= 1"),
    ("fourier center wrong length", S(T, {"kind": "fourier", "center": [0.0]}), "trajectory.center", "needs 2"),
    ("fourier center 10 rad", S(T, {"kind": "fourier", "center": [10.0, 0.0]}), "trajectory.center[0]", "2 pi"),
    ("cup_path on planar2", S(T, {"kind": "cup_path"}), "trajectory.kind", "arm3's kinematics"),
    ("controller kind unknown", S(C + ("kind",), "pid"), "controller.kind", "must be one of"),
    ("controller initial unknown", S(C + ("initial",), "guess"), "controller.initial", "must be one of"),
    ("lam negative", S(C + ("lam",), -5.0), "controller.lam", "> 0"),
    ("lam zero", S(C + ("lam",), 0.0), "controller.lam", "> 0"),
    ("lam list negative entry", S(C + ("lam",), [5.0, -5.0]), "controller.lam[1]", "> 0"),
    ("lam list wrong length", S(C + ("lam",), [5.0, 5.0, 5.0]), "controller.lam", "needs 2"),
    ("lam empty list", S(C + ("lam",), []), "controller.lam", "empty"),
    ("kd negative", S(C + ("kd",), -10.0), "controller.kd", "> 0"),
    ("kp negative", S(C + ("kp",), [-1.0, 1.0]), "controller.kp[0]", "> 0"),
    ("gamma negative", S(C + ("gamma",), -1.0), "controller.gamma", ">= 0"),
    ("gamma 1e9", S(C + ("gamma",), 1e9), "controller.gamma", "<="),
    ("initial_error negative", S(C + ("initial_error",), -0.5), "controller.initial_error", ">= 0"),
    ("kd_scale 0", S(C + ("kd_scale",), 0.0), "controller.kd_scale", "> 0"),
    ("gamma_reg negative", S(C + ("gamma_reg",), -1e-3), "controller.gamma_reg", ">= 0"),
    ("bounds not bool", S(C + ("bounds",), 1), "controller.bounds", "wrong type"),
    ("detector kind unknown", S(D + ("kind",), "magic"), "detector.kind", "must be one of"),
    ("k negative", S(D + ("k",), -3.0), "detector.k", "> 0"),
    ("k zero", S(D + ("k",), 0.0), "detector.k", "> 0"),
    ("k list wrong length", S(D + ("k",), [4.0, 3.0, 3.0]), "detector.k", "needs 2"),
    ("k list nan", S(D + ("k",), [4.0, float("nan")]), "detector.k[1]", "finite"),
    ("persistence_ms negative", S(D + ("persistence_ms",), -1.0), "detector.persistence_ms", ">= 0"),
    ("k_suspect 0", S(D + ("k_suspect",), 0.0), "detector.k_suspect", "> 0"),
    ("freeze_hold_ms negative", S(D + ("freeze_hold_ms",), -5.0), "detector.freeze_hold_ms", ">= 0"),
    ("observer_gain 0", S(D + ("observer_gain",), 0.0), "detector.observer_gain", "> 0"),
    ("observer_gain unstable", S(D + ("observer_gain",), 5000.0), "detector.observer_gain", "stable"),
    ("arm_after_s negative", S(D + ("arm_after_s",), -0.1), "detector.arm_after_s", ">= 0"),
    ("arm_after_s after the end", S(D + ("arm_after_s",), 1.0), "detector.arm_after_s", "end of the run"),
    ("reversal_velocity 0", S(D + ("reversal_velocity",), 0.0), "detector.reversal_velocity", "> 0"),
    ("reference_lag_s negative", S(D + ("reference_lag_s",), -1.0), "detector.reference_lag_s", "> 0"),
    ("momentum_model unknown", S(D + ("momentum_model",), "x"), "detector.momentum_model", "must be one of"),
    ("reaction kind unknown", S(("reaction",), {"kind": "explode"}), "reaction.kind", "must be one of"),
    ("reaction delay negative", S(("reaction",), {"delay_ms": -1.0}), "reaction.delay_ms", ">= 0"),
    ("reaction gain negative", S(("reaction",), {"kind": "reflex", "gain": -1.0}), "reaction.gain", ">= 0"),
    ("reaction gain wrong length", S(("reaction",), {"kind": "reflex", "gain": [1.0]}), "reaction.gain", "needs 2"),
    ("reaction gain nan", S(("reaction",), {"kind": "reflex", "gain": float("nan")}), "reaction.gain", "finite"),
    ("friction_scale_v negative", S(P, {"friction_scale_v": -0.5}), "plant.friction_scale_v", ">= 0"),
    ("friction_scale_c list negative", S(P, {"friction_scale_c": [1.0, -1.0]}), "plant.friction_scale_c[1]",
     ">= 0"),
    ("friction_scale_v wrong length", S(P, {"friction_scale_v": [1.0]}), "plant.friction_scale_v", "needs 2"),
    ("friction_scale_v nan entry", S(P, {"friction_scale_v": [1.0, float("nan")]}), "plant.friction_scale_v[1]",
     "finite"),
    ("stribeck negative", S(P, {"stribeck": -1.0}), "plant.stribeck", ">= 0"),
    ("substeps 0", S(P, {"substeps": 0}), "plant.substeps", ">= 1"),
    ("substeps 1000", S(P, {"substeps": 1000}), "plant.substeps", "<= 100"),
    ("plant unknown key", S(P, {"gravity": 1.0}), "plant.gravity", "unknown"),
    ("q_noise negative", with_sensors(q_noise=-1e-3), "plant.sensors.q_noise", ">= 0"),
    ("qd_noise negative", with_sensors(qd_noise=-1.0), "plant.sensors.qd_noise", ">= 0"),
    ("q_noise 10 rad", with_sensors(q_noise=10.0), "plant.sensors.q_noise", "<= 1"),
    ("counts_per_rev 0", with_sensors(counts_per_rev=0), "plant.sensors.counts_per_rev", ">= 2"),
    ("delay_steps negative", with_sensors(delay_steps=-1), "plant.sensors.delay_steps", ">= 0"),
    ("velocity unknown", with_sensors(velocity="kalman"), "plant.sensors.velocity", "must be one of"),
    ("sensors unknown key", with_sensors(bias=0.1), "plant.sensors.bias", "unknown"),
    ("payload mass negative", with_payload(mass=-1.0), "plant.payload.mass", "> 0"),
    ("payload mass 0", with_payload(mass=0.0), "plant.payload.mass", "> 0"),
    ("payload mass missing", with_payload(mass=DEL), "plant.payload.mass", "missing"),
    ("payload com 2 entries", with_payload(com=[0.0, 0.0]), "plant.payload.com", "3 entries"),
    ("payload inertia not PD", with_payload(inertia=[1e-3, -1e-3, 1e-3, 0, 0, 0]), "plant.payload.inertia",
     "positive definite"),
    ("payload inertia triangle", with_payload(inertia=[1e-4, 1e-4, 1e-2, 0, 0, 0]), "plant.payload.inertia",
     "triangle"),
    ("payload attach_time negative", with_payload(attach_time=-1.0), "plant.payload.attach_time", ">= 0"),
    ("payload attach after the end", with_payload(attach_time=9.0), "plant.payload.attach_time", "end of the run"),
    ("event after the end", with_event(start=5.0), "event[1].start", "after the end"),
    ("event start negative", with_event(start=-0.1), "event[1].start", ">= 0"),
    ("event link 0", with_event(link=0), "event[1].link", ">= 1"),
    ("event link beyond n", with_event(link=3), "event[1].link", "1..2"),
    ("event magnitude negative", with_event(magnitude=-10.0), "event[1].magnitude", ">= 0"),
    ("event magnitude nan", with_event(magnitude=float("nan")), "event[1].magnitude", "finite"),
    ("event magnitude 1e9 N", with_event(magnitude=1e9), "event[1].magnitude", "<="),
    ("event duration 0", with_event(duration=0.0), "event[1].duration", "> 0"),
    ("event direction zero", with_event(direction=[0.0, 0.0, 0.0]), "event[1].direction", "non-zero"),
    ("event direction 2 entries", with_event(direction=[1.0, 0.0]), "event[1].direction", "3 entries"),
    ("event point 1 km", with_event(point=[1000.0, 0.0, 0.0]), "event[1].point[0]", "<= 10"),
    ("event shape unknown", with_event(shape="square"), "event[1].shape", "must be one of"),
    ("event hold negative", with_event(shape="ramp", hold=-1.0), "event[1].hold", ">= 0"),
    ("event missing start", lambda d: setp(d, ("event",), [{k: v for k, v in EV.items() if k != "start"}]),
     "event[1].start", "missing"),
    ("event unknown key", with_event(colour="red"), "event[1].colour", "unknown"),
    ("obstacle kind missing", with_obstacle(center=[0.0, 0.0, 0.0]), "obstacle[1].kind", "missing"),
    ("obstacle kind unknown", with_obstacle(kind="tree"), "obstacle[1].kind", "must be one of"),
    ("wall without center", with_obstacle(kind="wall", half_extents=[0.1, 0.1, 0.1]), "obstacle[1].center",
     "missing"),
    ("soft half_extents negative", with_obstacle(kind="soft", center=[1.0, 0, 0], half_extents=[0.1, -0.1, 0.1]),
     "obstacle[1].half_extents", "positive"),
    ("soft region unknown", with_obstacle(kind="soft", center=[1.0, 0, 0], region="elbow"), "obstacle[1].region",
     "must be one of"),
    ("cup crush_force 0", with_obstacle(kind="cup", position=[1, 0], stand_top=0.5, crush_force=0.0),
     "obstacle[1].crush_force", "> 0"),
    ("cup default placement on planar2", with_obstacle(kind="cup"), "obstacle[1].position", "arm3"),
    ("cup position 3 entries", with_obstacle(kind="cup", position=[1.0, 0.0, 0.5], stand_top=0.5),
     "obstacle[1].position", "2 entries, [x, y]"),
    ("cup position 1 entry", with_obstacle(kind="cup", position=[1.0], stand_top=0.5), "obstacle[1].position",
     "2 entries"),
    ("cup position not numbers", with_obstacle(kind="cup", position=["a", 0.0], stand_top=0.5),
     "obstacle[1].position[0]", "number"),
    ("cup position without stand_top", with_obstacle(kind="cup", position=[1.0, 0.0]), "obstacle[1].stand_top",
     "missing"),
    ("cup stand_top without position", with_obstacle(kind="cup", stand_top=0.5), "obstacle[1].position", "missing"),
    ("cup stand_top 0", with_obstacle(kind="cup", position=[1.0, 0.0], stand_top=0.0), "obstacle[1].stand_top",
     "> 0"),
    ("wall with a cup's position", with_obstacle(kind="wall", center=[1.0, 0, 0], half_extents=[0.1] * 3,
                                                 position=[1.0, 0.0]), "obstacle[1].position", "cup's field"),
    ("calibration skip negative", S(("calibration",), {"skip": -1.0}), "calibration.skip", ">= 0"),
]
SCENARIO_FILE_CASES = [
    ("not TOML", b"name = [", "<file>", "TOML"),
    ("not UTF-8", b"name = \"\xff\"\n", "<file>", "UTF-8"),
    ("missing file", None, "<file>", "cannot read"),
]

# --- thresholds files: (id, mutation of the JSON dict, field, word), loaded for planar2/residual/adaptive ---
CAL_CASES = [
    ("not a JSON object", lambda d: [1, 2], "<file>", "JSON object"),
    ("unknown field", S(("k",), 3.0), "k", "unknown"),
    ("missing robot", S(("robot",), DEL), "robot", "missing"),
    ("missing mu", S(("mu",), DEL), "mu", "missing"),
    ("missing sigma", S(("sigma",), DEL), "sigma", "missing"),
    ("robot path traversal", S(("robot",), "../x"), "robot", "identifier"),
    ("robot of another arm", S(("robot",), "arm3"), "robot", "not 'planar2'"),
    ("mu nan", S(("mu",), [float("nan"), 0.0]), "mu", "finite"),
    ("mu string", S(("mu",), ["0", 0.0]), "mu", "number"),
    ("mu empty", S(("mu",), []), "mu", "1 to 20"),
    ("mu not a list", S(("mu",), 0.1), "mu", "1 to 20"),
    ("mu 3 joints for planar2", S(("mu",), [0.0] * 3, ("sigma",), [1.0] * 3, ("noise_gain",), None), "robot",
     "n=3"),
    ("sigma 0", S(("sigma",), [0.0, 0.4]), "sigma", "> 0"),
    ("sigma negative", S(("sigma",), [0.5, -0.4]), "sigma", "> 0"),
    ("sigma inf", S(("sigma",), [0.5, float("inf")]), "sigma", "finite"),
    ("sigma wrong length", S(("sigma",), [0.5]), "sigma", "2 numbers"),
    ("noise_gain nan (silently blind)", S(("noise_gain",), [float("nan"), 2.0]), "noise_gain", "finite"),
    ("noise_gain 0", S(("noise_gain",), [0.0, 2.0]), "noise_gain", "> 0"),
    ("noise_gain wrong length", S(("noise_gain",), [3.0]), "noise_gain", "2 numbers"),
    ("a_hat nan", lambda d: setp(d, ("a_hat", 0), float("nan")), "a_hat", "finite"),
    ("a_hat wrong length", lambda d: setp(d, ("a_hat",), d["a_hat"][:-1]), "a_hat", "numbers"),
    ("base_param_names of another robot", lambda d: setp(d, ("base_param_names",), [*d["base_param_names"][:-1],
                                                                                  "ZZ9"]),
     "base_param_names", "do not match"),
    ("detector unknown", S(("detector",), "magic"), "detector", "must be one of"),
    ("detector momentum used with residual", S(("detector",), "momentum"), "detector", "not residual"),
    ("controller pdff used with adaptive", S(("controller",), "pdff"), "controller", "not adaptive"),
    ("controller unknown", S(("controller",), "pid"), "controller", "must be one of"),
    ("samples 0", S(("samples",), 0), "samples", ">= 2"),
    ("samples float", S(("samples",), 10.5), "samples", "integer"),
    ("skip_s negative", S(("skip_s",), -1.0), "skip_s", ">= 0"),
    ("format 3", S(("format",), 3), "format", "unsupported"),
    ("scenario not a string", S(("scenario",), 5), "scenario", "string"),
]
CAL_FILE_CASES = [
    ("not JSON", b"{mu: [1, 2]}", "<file>", "JSON"),
    ("truncated JSON", None, "<file>", "JSON"),         # filled in: the valid file cut in half
    ("not UTF-8", b"{\"robot\": \"\xff\"}", "<file>", "UTF-8"),
    ("missing file", "missing", "<file>", "cannot read"),
]

# --- generated manifests (loader: load_model with a copied generated/planar2) ---------------------
MANIFEST_CASES = [   # (id, mutation of the text (str -> str), field, word)
    ("truncated", lambda t: t[: len(t) // 2], "<file>", "truncated"),
    ("empty", lambda t: "", "<file>", "not valid JSON"),
    ("garbage", lambda t: "\x00\x01garbage", "<file>", "not valid JSON"),
    ("a JSON list", lambda t: "[]", "<file>", "JSON object"),
    ("missing functions", lambda t: _mf(t, lambda m: m.pop("functions")), "functions", "missing"),
    ("missing hashes.input", lambda t: _mf(t, lambda m: m["hashes"].pop("input")), "hashes.input", "missing"),
    ("param_names wrong length", lambda t: _mf(t, lambda m: m["param_names"].pop()), "param_names", "24 names"),
    ("base_index out of range", lambda t: _mf(t, lambda m: m["base_index"].__setitem__(0, 999)), "base_index",
     "indices"),
    ("K_d wrong shape", lambda t: _mf(t, lambda m: m.__setitem__("K_d", [[1.0]])), "K_d", "matrix"),
    ("function shape negative", lambda t: _mf(t, lambda m: m["functions"][0]["inputs"][0].__setitem__(
        "shape", [-1, 1])), "functions[0].inputs", "shape"),
    ("another robot's manifest", lambda t: (ROOT / "generated" / "arm3" / "manifest.json").read_text(), "robot",
     "names 'planar2'"),
    ("n wrong", lambda t: _mf(t, lambda m: m.__setitem__("n", 3)), "param_names", "36 names"),
]


def _mf(text, change):
    m = json.loads(text)
    change(m)
    return json.dumps(m)
