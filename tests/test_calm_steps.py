"""The simulator's fast loop (runtime.simulation.calm_steps, C `armguard_tick`) against the general per-step
sequence it stands in for: the same run, bit for bit (every log array, the estimate and its samples, the
detection, the fault, the arming), with most steps taken by the fast loop."""

from __future__ import annotations

import numpy as np
import pytest

from armguard.runtime.control.calibration import calibrate
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate
from armguard.sim.events import pulse, ramp, step
from armguard.sim.plant import Plant
from armguard.sim.plant_native import loud_steps


def _same(a, b) -> list[str]:
    bad = [k for k, v in a.log.items() if v is not None and not np.array_equal(v, b.log[k], equal_nan=True)]
    bad += [f for f in ("a_hat", "a_log", "a_log_t") if not np.array_equal(getattr(a, f), getattr(b, f))]
    bad += [f for f in ("detected", "t_detect", "fault", "armed", "t_contact") if getattr(a, f) != getattr(b, f)]
    return bad


HOLD = {"kind": "repeat", "points": [[0.0, 0.3, -0.3], [0.5, 0.3, 0.2]], "segment_time": 0.6, "dwell": 0.4}


def _scenario(robot, det="residual", react="stop", sensors=None, extra=None, duration=2.0, trajectory=None,
              sigma=1.5):
    m = load_model(robot)
    cal = calibrate(np.random.default_rng(0).standard_normal((100, m.n)) * sigma, m.name, "residual", None,
                    m.base_param_names, 0.2)
    ev = ({"shape": "pulse", "link": 2, "magnitude": 80.0, "direction": [0, 0, 1], "point": [0.1, 0, 0],
           "start": duration - 0.5, "duration": 0.1},
          {"shape": "pulse", "link": 2, "magnitude": 5.0, "direction": [0, 0, 1], "point": [0.1, 0, 0],
           "start": 0.8, "duration": 0.05})
    d = ({"kind": det, "reversal_band": True, "k": [3.0] * m.n, "antimasking": True} if det == "residual"
         else {"kind": det})
    d.update(extra or {})
    sc = load_scenario("converge", robot_override=robot).replace(duration=duration, detector=d,
                                                                 reaction={"kind": react}, events=ev)
    if sensors is not None:
        sc = sc.replace(plant={**sc.plant, "sensors": sensors})
    if trajectory is not None:
        sc = sc.replace(trajectory=trajectory)
    return sc, m, cal


CASES = [
    ("arm3", "residual", "stop", None, None, True),
    ("arm3", "residual", "none", None, {"trajectory": HOLD}, True),      # joint 2 held: the band's mask
    ("arm3", "residual", "none", {"delay_steps": 3, "q_noise_quanta": 2.0}, {"antimasking": False}, True),
    ("arm3", "residual", "float", {"delay_steps": 0, "counts_per_rev": 0, "q_noise": 0.0}, None, True),
    ("arm3", "momentum", "reflex", None, None, True),
    ("arm3", "none", "none", None, None, False),
    ("panda", "residual", "brake", None, {"antimasking": False}, True),
    ("panda", "momentum", "stop", None, None, True),
    ("arm3", "residual", "reflex", None, {"prefilter_ms": 8.0}, True),    # the prefilter, the observer alongside
    ("panda", "residual", "none", None, {"prefilter_ms": 8.0, "antimasking": False}, False),
]


@pytest.mark.parametrize("robot, det, react, sensors, extra, record", CASES)
def test_fast_loop_is_the_general_loop(robot, det, react, sensors, extra, record):
    """Converge runs with a small and a large pulse (an alarm, a detection, the reaction): the fast loop's run
    is the general loop's, bit for bit, and the fast loop took most of the steps."""
    extra = dict(extra or {})
    trajectory = extra.pop("trajectory", None)
    sc, m, cal = _scenario(robot, det, react, sensors, extra, trajectory=trajectory)
    ref = simulate(sc, model=m, calibration=cal, record=record, fast_loop=False)
    res = simulate(sc, model=m, calibration=cal, record=record)
    assert ref.fast_steps == 0
    assert _same(ref, res) == []
    assert res.fast_steps > 0.35 * len(res.t), (res.fast_steps, len(res.t))


def test_fast_loop_with_faults_and_snapshots_stays_general(tmp_path):
    """A sensor fault keeps the whole run general (the sensors' numpy path); identical to fast_loop=False."""
    sc, m, cal = _scenario("arm3")
    sc = sc.replace(faults=({"kind": "stuck", "joint": 2, "start": 1.0, "duration": 0.5},), events=())
    ref = simulate(sc, model=m, calibration=cal, fast_loop=False)
    res = simulate(sc, model=m, calibration=cal)
    assert res.fast_steps == 0 and _same(ref, res) == []
    assert res.fault is not None


def test_loud_steps_are_the_steps_quiet_rejects():
    """sim.plant_native.loud_steps against Plant._quiet at every step of a 3 s run (pulse, ramp with hold, a step
    force to the end and one that starts on a step boundary)."""
    with Plant("arm3") as plant:
        for ev in (pulse(2, 10.0, 0.4003, 0.05), ramp(1, 5.0, 1.0, 0.2, hold=0.3), step(3, 2.0, 2.5),
                   step(2, 1.0, 0.2, 0.1)):
            plant.add(ev)
        plant.reset(np.zeros(plant.n))
        N = 3000
        loud = loud_steps(plant, N)
        brute = [k for k in range(N) if not plant._quiet(k * plant.control_dt)]
        assert loud.tolist() == brute
        assert len(brute) > 500


def _capture(monkeypatch):
    """The Monitor and the Plant of the next simulate() calls (appended to the returned lists)."""
    from armguard.runtime.simulation import loop

    mons, plants = [], []
    mon_for, plant_for = loop.monitor_for, loop.build_plant
    monkeypatch.setattr(loop, "monitor_for", lambda *a, **k: mons.append(mon_for(*a, **k)) or mons[-1])
    monkeypatch.setattr(loop, "build_plant", lambda *a, **k: plants.append(plant_for(*a, **k)) or plants[-1])
    return mons, plants


@pytest.mark.parametrize("robot, noise, k", [("arm3", True, 3.0), ("panda", False, 8.0)])
def test_fast_loop_leaves_the_state_the_general_loop_leaves(monkeypatch, robot, noise, k):
    """After a run that ends in calm steps, the monitor's, the rule's, the plant's, the sensors' and the truth
    log's state are the general loop's: what a step after the fast loop (or a caller) reads."""
    n = load_model(robot).n
    sc, m, cal = _scenario(robot, sensors=None if noise else {"q_noise_quanta": 0.0},
                           extra={"k": [k] * n, "antimasking": False})
    sc = sc.replace(events=sc.events[1:])                 # the small pulse only: no detection, calm at the end
    mons, plants = _capture(monkeypatch)
    ref = simulate(sc, model=m, calibration=cal, fast_loop=False)
    res = simulate(sc, model=m, calibration=cal)
    assert _same(ref, res) == [] and not res.detected and res.fast_steps > 0.5 * len(res.t)
    (ma, mb), (pa, pb) = mons, plants
    for attr in ("_t_prev", "_samples", "_freeze_until", "t_armed", "_ng", "_scale"):
        assert np.array_equal(getattr(ma, attr), getattr(mb, attr)), attr
    for attr in ("_hmax", "suspicious", "detected", "held", "held_s", "_thr", "_dev", "last_threshold"):
        assert np.array_equal(getattr(ma.rule, attr), getattr(mb.rule, attr)), attr
    for attr in ("t", "alarm", "active", "detected_now", "freeze", "suspicious", "residual", "threshold",
                 "noise_gain", "armed", "r_mom"):
        assert np.array_equal(getattr(ma.status, attr), getattr(mb.status, attr)), attr
    assert np.array_equal(ma._q_prev_buf, mb._q_prev_buf)
    for attr in ("steps", "implicit_steps", "_q", "_qd", "_qdl", "_motor"):
        assert np.array_equal(getattr(pa, attr), getattr(pb, attr)), attr
    sa, sb = pa.sensors, pb.sensors
    assert (sa._k, sa._zi) == (sb._k, sb._zi) and np.array_equal(sa._c[4], sb._c[4])
    assert [np.concatenate(x).tolist() for x in sa._buf] == [np.concatenate(x).tolist() for x in sb._buf]
    for attr in ("t", "link_force", "tau_ext"):
        assert np.array_equal(getattr(pa.log, attr), getattr(pb.log, attr)), attr


@pytest.mark.parametrize("change", ["payload", "ramp"])
def test_fast_loop_through_a_payload_attach_and_a_held_ramp(change):
    """A payload attached at 1 s (the arm reloaded mid-run: the fast loop waits for it, then takes the new body)
    and a ramp-and-hold force: the same run as the general loop's, with fast steps on both sides."""
    sc = load_scenario("converge", robot_override="arm3").replace(duration=2.0)
    if change == "payload":
        sc = sc.replace(plant={**sc.plant, "payload": {"mass": 1.0, "attach_time": 1.0}})
    else:
        sc = sc.replace(events=({"shape": "ramp", "link": 3, "magnitude": 8.0, "direction": [0, 1, 0],
                                 "point": [0.1, 0, 0], "start": 0.6, "duration": 0.4, "hold": 0.3},))
    ref = simulate(sc, fast_loop=False)
    res = simulate(sc)
    assert _same(ref, res) == []
    assert 0.3 * len(res.t) < res.fast_steps < len(res.t)


@pytest.mark.parametrize("seed", range(8))
def test_fast_loop_on_drawn_set_ups(seed):
    """Set-ups drawn at random (seeded): the arm, the detector, the reaction, the encoders' delay and noise, the
    anti-masking, k, and one to three force pulses of random link, size and time. Each run is the general
    loop's, bit for bit."""
    rng = np.random.default_rng([seed, 2026])
    robot = ["arm3", "panda"][int(rng.integers(2))]
    det = ["residual", "momentum", "none"][int(rng.integers(3))]
    react = ["stop", "none", "brake", "float"][int(rng.integers(4))]
    n = load_model(robot).n
    sensors = {"delay_steps": int(rng.integers(0, 4)), "q_noise_quanta": float(rng.uniform(0.0, 2.0))}
    extra = {"k": [float(rng.uniform(3.0, 6.0))] * n}
    if det == "residual":
        extra["antimasking"] = bool(rng.integers(2))
    sc, m, cal = _scenario(robot, det, react, sensors, extra, duration=1.5, sigma=3.0)
    events = tuple({"shape": "pulse", "link": int(rng.integers(1, n + 1)), "magnitude": float(rng.uniform(5, 120)),
                    "direction": rng.normal(size=3).tolist(), "point": [0.05, 0.0, 0.0],
                    "start": float(rng.uniform(0.3, 1.3)), "duration": float(rng.uniform(0.02, 0.2))}
                   for _ in range(int(rng.integers(1, 4))))
    sc = sc.replace(events=events)
    ref = simulate(sc, model=m, calibration=cal, fast_loop=False)
    res = simulate(sc, model=m, calibration=cal)
    assert _same(ref, res) == [], (robot, det, react, sensors, extra)
    assert res.fast_steps > 0
