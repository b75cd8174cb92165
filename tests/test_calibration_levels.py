"""Two levels: the contact level is reported while it holds and never latches; the collision level latches.
Both go into Status, the thresholds file and the replay / run summaries."""

import dataclasses

import numpy as np
import pytest

from armguard.runtime.control.calibration import Calibration
from armguard.runtime.control.contact_level import contact_holds
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.control.thresholds import STRUCTURE, TERMS_OFF
from armguard.runtime.model import load_model


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


def _cal(model, k=10.0, kc=4.0):
    n = model.n
    rule = {**STRUCTURE, **TERMS_OFF, "prefilter_s": None, "reversal_band": False, "k": [k] * n, "k_contact": [kc] * n,
            "false_alarm_rate_per_h": 0.1, "expected_false_alarms_per_h": 0.01, "contact_rate_per_h": 10.0,
            "tail": {}, "origin": "test"}
    return Calibration(robot=model.name, detector="residual", mu=(0.0,) * n, sigma=(1.0,) * n,
                       a_hat=tuple(model.nominal_base_params), base_param_names=tuple(model.base_param_names),
                       samples=1000, skip_s=0.2, format=2, rule=rule, spec_sha256=model.spec.sha256)


def _feed(mon, model, bumps, T=1.5, dt=1e-3):
    """Residual eps = tau - tau_ref with tau_ref = 0: joint 2 gets the bumps [(t0, t1, N m)]."""
    q = np.zeros(model.n)
    out = []
    for k in range(int(T / dt)):
        t = k * dt
        tau = np.zeros(model.n)
        for t0, t1, a in bumps:
            if t0 <= t < t1:
                tau[1] = a
        z = np.zeros(model.n)
        st = mon.update(t, q, z, tau, q, z, z, tau_ref=z)
        out.append((t, st.contact, st.alarm, st.contact_joints.copy(), st.active))
    return out


def test_contact_reported_while_it_holds_not_latched(arm3):
    mon = Monitor(arm3, _cal(arm3), MonitorOptions(detector="residual", check_faults=False))
    rec = _feed(mon, arm3, [(0.5, 0.56, 6.0)])                 # 6 sigma: above contact (4), below collision (10)
    contact = np.array([c for _, c, _, _, _ in rec])
    t = np.array([x[0] for x in rec])
    assert contact[(t > 0.51) & (t < 0.559)].all()             # after the 5 ms persistence, while it lasts
    assert not contact[t > 0.57].any() and not contact[t < 0.5].any()
    assert not any(a for _, _, a, _, _ in rec)                 # never a collision
    j = [cj for (_, c, _, cj, _) in rec if c][0]
    assert j.tolist() == [False, True, False]


def test_collision_latched_and_contact_follows(arm3):
    mon = Monitor(arm3, _cal(arm3), MonitorOptions(detector="residual", check_faults=False))
    rec = _feed(mon, arm3, [(0.5, 0.52, 12.0)])
    t = np.array([x[0] for x in rec])
    alarm = np.array([a for _, _, a, _, _ in rec])
    contact = np.array([c for _, c, _, _, _ in rec])
    assert not alarm[t < 0.504].any() and alarm[t > 0.505].all()   # latched to the end
    assert not contact[t > 0.53].any() and contact[(t > 0.505) & (t < 0.519)].all()
    assert mon.status.as_dict()["contact"] is False and mon.status.as_dict()["alarm"] is True


def test_contact_level_off_without_k_contact(arm3):
    cal = _cal(arm3)
    mon = Monitor(arm3, dataclasses.replace(cal, rule=None, format=1),
                  MonitorOptions(detector="residual", k=10.0, check_faults=False))
    rec = _feed(mon, arm3, [(0.5, 0.56, 6.0)])
    assert not any(c for _, c, _, _, _ in rec)


def test_offline_contact_holds_equal_the_monitor(arm3):
    """contact_level.contact_holds on the record (the run and replay summaries) gives the monitor's st.contact."""
    mon = Monitor(arm3, _cal(arm3), MonitorOptions(detector="residual", check_faults=False))
    q = np.zeros(arm3.n)
    rng = np.random.default_rng(2)
    R, T, C, ts = [], [], [], []
    for k in range(1500):
        t = k * 1e-3
        tau = rng.standard_normal(arm3.n) * 2.0 + (5.0 if 0.7 <= t < 0.75 else 0.0)
        st = mon.update(t, q, np.zeros(arm3.n), tau, q, np.zeros(arm3.n), np.zeros(arm3.n), tau_ref=np.zeros(arm3.n))
        R.append(st.residual.copy())
        T.append(st.threshold.copy())
        C.append(st.contact_joints.copy())
        ts.append(t)
    holds = contact_holds(np.array(ts), np.array(R), np.array(T), np.zeros(3), np.ones(3), [10.0] * 3, [4.0] * 3,
                          5e-3, armed_from=mon.t_armed)
    assert np.array(C).any() and np.array_equal(holds, np.array(C))
