"""The four reactions in the closed loop (runtime.simulation.reaction): each does what it says.

arm3, nominal plant with perfect sensors (so a fixed threshold of 3 x 0.3 N m is collision-free), a joint-space
move, and a 40 N force on link 3 from t = 1.0 s (a ForceEvent: it keeps pushing whatever the arm does).
"""

from __future__ import annotations

import numpy as np
import pytest

from armguard.errors import InputError
from armguard.runtime.bench.cases import link_point
from armguard.runtime.control.calibration import Calibration
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import Scenario
from armguard.runtime.simulation.loop import simulate
from armguard.runtime.simulation.reaction import Reaction

Q0 = [0.0, -0.4, -0.65]


@pytest.fixture(scope="module")
def setup():
    model = load_model("arm3")
    local, _ = link_point(model.spec, 3, 0.8, (0, 0, -1), np.array(Q0))
    cal = Calibration(robot="arm3", detector="residual", mu=(0.0,) * 3, sigma=(0.3,) * 3, a_hat=None,
                      base_param_names=(), samples=1000, skip_s=0.2)
    return model, local, cal


def _scenario(local, kind, duration=0.15, t_end=1.5, **reaction):
    ev = {"shape": "pulse" if duration < 1 else "step", "link": 3, "magnitude": 40.0, "direction": [0.0, 0.0, 1.0],
          "point": local, "start": 1.0, "duration": duration}
    return Scenario(name="reaction_test", robot="arm3", duration=t_end, control_dt=1e-3, seed=0,
                    trajectory={"kind": "waypoints", "points": [Q0, [0.4, -0.2, -1.0]], "segment_time": 2.0,
                                "start_delay": 0.2},
                    controller={"kind": "adaptive"},
                    detector={"kind": "residual", "k": [3.0] * 3, "persistence_ms": 3.0},
                    reaction={"kind": kind, **reaction},
                    plant={"perturb": False, "sensors": {"counts_per_rev": 0, "velocity": "true", "delay_steps": 0}},
                    events=(ev,))


def _run(setup, kind, **kw):
    model, local, cal = setup
    r = simulate(_scenario(local, kind, **kw), model=model, calibration=cal)
    assert r.detected and r.t_contact is not None and r.t_detect > r.t_contact, "detected after the onset"
    return r, int(round(r.t_detect / r.dt))      # detection step k: the reaction acts from step k + 1


def test_stop_holds_the_measured_position(setup):
    r, k = _run(setup, "stop", t_end=2.0)
    hold = r.log["q_meas"][k - 1]                 # the hold is the position measured at the detection step
    assert np.allclose(r.log["q_des"][k:], hold)
    assert np.abs(r.log["q"][-1] - hold).max() < 0.01          # back on the hold after the pulse
    free, _ = _run(setup, "none", t_end=2.0)
    assert np.abs(free.log["q"][-1] - hold).max() > 0.1        # the trajectory would have moved on


def test_brake_brings_the_joints_to_rest(setup):
    r, k = _run(setup, "brake", duration=10.0)                # the force keeps pushing
    assert np.abs(r.log["qd"][k - 2]).max() > 0.2               # moving just before
    assert np.abs(r.log["qd"][k + 50:]).max() < 0.01           # at rest 50 ms later, against the push
    assert r.fault is None


def test_float_commands_gravity_of_the_estimate(setup):
    model, _, _ = setup
    r, k = _run(setup, "float")
    tau_max = model.spec.limits()["tau_max"]
    g = np.array([np.clip(model.G(q, r.a_hat), -tau_max, tau_max) for q in r.log["q_meas"][k:]])
    assert r.log["tau_a"][k:] == pytest.approx(g, abs=1e-9)   # a_hat is frozen from the detection on
    assert np.abs(g).max() > 5.0                                # not a zero torque


def test_reflex_moves_along_the_external_torque(setup):
    r, k = _run(setup, "reflex", duration=0.1)
    model = setup[0]
    tau_ext, qd = r.log["tau_ext"], r.log["qd"]
    # the law: tau = G^(q) + K_R r (K_R = 1), r the momentum residual the monitor ran alongside
    g = np.array([model.G(q, r.a_hat) for q in r.log["q_meas"][k:k + 50]])
    assert r.log["tau_a"][k:k + 50] == pytest.approx(g + r.log["r_mom"][k:k + 50], abs=1e-9)
    # 30 ms after the reaction the arm moves along the external torque (away from the contact)
    j = k + 30
    assert tau_ext[j] @ tau_ext[j] > 1.0
    # qd . tau_ext = v . F: the contact point moves along the force, away from what pushes (per joint the sign
    # need not follow: H^-1 couples the joints)
    assert qd[j] @ tau_ext[j] > 0
    fl, kf = _run(setup, "float", duration=0.1)
    assert qd[j] @ tau_ext[j] > fl.log["qd"][kf + 30] @ fl.log["tau_ext"][kf + 30]   # faster than yielding


def test_unknown_kind_and_bad_gain_are_input_errors(setup):
    _, local, _ = setup
    with pytest.raises(InputError, match="reaction.kind"):
        simulate(_scenario(local, "explode"))
    with pytest.raises(InputError, match="reaction.gain"):
        Reaction("reflex", 0.0, 1e-3, 3, [10.0] * 3, gain=[1.0, -1.0, 1.0])
    with pytest.raises(InputError, match="reaction.gain"):
        Reaction("reflex", 0.0, 1e-3, 3, [10.0] * 3, gain=[1.0, 1.0])
    with pytest.raises(InputError, match="reaction.delay_ms"):
        Reaction("stop", -1e-3, 1e-3, 3, [10.0] * 3)


def test_damping_of_float_and_reflex_and_its_validation():
    class Model:
        def G(self, q, a):
            return np.array([1.0, 2.0, 3.0])

    class Status:
        r_mom, residual = np.array([0.5, 0.0, -0.5]), None

    qd = np.array([1.0, -2.0, 0.5])
    for kind, push in (("float", 0.0), ("reflex", 2.0)):
        re = Reaction(kind, 0.0, 1e-3, 3, [100.0] * 3, gain=2.0, damping=[0.1, 0.2, 0.4])
        re.detected(0)
        re.after_monitor(0, np.zeros(3), Status(), qd)
        tau = re.command(0, np.zeros(3), Model(), None)
        assert tau == pytest.approx(np.array([1.0, 2.0, 3.0]) + push * Status.r_mom - np.array([0.1, 0.2, 0.4]) * qd)
    with pytest.raises(InputError, match="reaction.damping"):
        Reaction("float", 0.0, 1e-3, 3, [10.0] * 3, damping=-1.0)
