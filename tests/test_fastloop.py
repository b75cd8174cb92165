"""The simulator's fast loop (runtime.simulation.fastloop, C `armguard_tick`) against the general per-step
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
from armguard.sim.fastpath import loud_steps
from armguard.sim.plant import Plant


def _same(a, b) -> list[str]:
    bad = [k for k, v in a.log.items() if v is not None and not np.array_equal(v, b.log[k], equal_nan=True)]
    bad += [f for f in ("a_hat", "a_log", "a_log_t") if not np.array_equal(getattr(a, f), getattr(b, f))]
    bad += [f for f in ("detected", "t_detect", "fault", "armed", "t_contact") if getattr(a, f) != getattr(b, f)]
    return bad


def _scenario(robot, det="residual", react="stop", sensors=None, extra=None, duration=2.0):
    m = load_model(robot)
    cal = calibrate(np.random.default_rng(0).standard_normal((100, m.n)) * 1.5, m.name, "residual", None,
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
    return sc, m, cal


CASES = [
    ("arm3", "residual", "stop", None, None, True),
    ("arm3", "residual", "none", {"delay_steps": 3, "q_noise_quanta": 2.0}, {"antimasking": False}, True),
    ("arm3", "residual", "float", {"delay_steps": 0, "counts_per_rev": 0, "q_noise": 0.0}, None, True),
    ("arm3", "momentum", "reflex", None, None, True),
    ("arm3", "none", "none", None, None, False),
    ("panda", "residual", "brake", None, {"antimasking": False}, True),
    ("panda", "momentum", "stop", None, None, True),
]


@pytest.mark.parametrize("robot, det, react, sensors, extra, record", CASES)
def test_fast_loop_is_the_general_loop(robot, det, react, sensors, extra, record):
    """Converge runs with a small and a large pulse (an alarm, a detection, the reaction): the fast loop's run
    is the general loop's, bit for bit, and the fast loop took most of the steps."""
    sc, m, cal = _scenario(robot, det, react, sensors, extra)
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
    """sim.fastpath.loud_steps against Plant._quiet at every step of a 3 s run (pulse, ramp with hold, a step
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
