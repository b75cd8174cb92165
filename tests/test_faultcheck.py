"""The monitor's fault checks in C (`armguard_faultcheck`) against the Python reference implementation.

Random streams of samples with every kind of fault injected at random places (NaN and inf in each input,
the (q, qd) box, non-increasing stamps, position jumps and drifts, huge finite values): both give the
same (kind, joint) at the same sample and the same consistency state.
"""

from __future__ import annotations

import numpy as np
import pytest

from armguard.runtime.control.faultcheck import FaultCheck
from armguard.runtime.control.monitor import MonitorOptions
from armguard.runtime.model import load_model

FAULTS = ["none", "nan_q", "inf_qd", "nan_tau", "nan_a", "nan_qdes", "q_box", "qd_box", "stamp", "jump",
          "drift", "huge", "stuck", "tracking"]
ROBOTS = ["arm3", "panda"]


def _stream(model, rng, fault, N=700):
    n = model.n
    lim = model.spec.limits()
    mid = (lim["q_min"] + lim["q_max"]) / 2
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, N))
    if rng.random() < 0.3:
        t[rng.integers(1, N):] += rng.uniform(0.005, 0.3)           # a gap
    qd = rng.normal(0, 0.5, (N, n))
    q = mid + np.cumsum(qd * np.diff(t, prepend=t[0] - 1e-3)[:, None], axis=0) + rng.normal(0, 1e-4, (N, n))
    tau = rng.normal(0, 5, (N, n))
    q_des, qd_des = q + rng.normal(0, 1e-3, (N, n)), qd.copy()
    a = np.tile(model.nominal_base_params, (N, 1))
    k, j = int(rng.integers(5, N)), int(rng.integers(n))
    if fault == "nan_q":
        q[k, j] = np.nan
    elif fault == "inf_qd":
        qd[k, j] = -np.inf
    elif fault == "nan_tau":
        tau[k, j] = np.nan
    elif fault == "nan_a":
        a[k, int(rng.integers(a.shape[1]))] = np.nan
    elif fault == "nan_qdes":
        q_des[k, j] = np.nan
    elif fault == "q_box":
        q[k:, j] = lim["q_max"][j] + rng.uniform(0.05, 0.3)
    elif fault == "qd_box":
        qd[k, j] = rng.choice([-1, 1]) * lim["qd_max"][j] * rng.uniform(1.4, 3.0)
    elif fault == "stamp":
        t[k] = t[k - 1] - rng.uniform(0, 1e-3) * rng.integers(0, 2)
    elif fault == "jump":
        q[k:, j] += rng.choice([-1, 1]) * rng.uniform(0.01, 0.1)
    elif fault == "drift":
        q[k:, j] += np.linspace(0, rng.uniform(0.01, 0.2), N - k)
    elif fault == "stuck":                         # frozen reading while the desired position moves on
        q[k:, j] = q[k, j]
        qd[k + 1:, j] = 0.0                        # the velocity derived from the frozen reading
        q_des[k:, j] += np.linspace(0, rng.uniform(0.1, 0.5), N - k)
    elif fault == "tracking":
        q_des[k:, j] += rng.choice([-1, 1]) * rng.uniform(0.06, 0.2)
    elif fault == "huge":
        tau[k, :] = 1.5e308                            # finite (no fault), but a sum over the sample overflows
    return t, q, qd, tau, a, q_des, qd_des


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")   # "huge": the reference's sum
@pytest.mark.parametrize("fault", FAULTS)
@pytest.mark.parametrize("robot", ROBOTS)
def test_c_fault_check_equals_the_python_reference(robot, fault):
    model = load_model(robot)
    rng = np.random.default_rng([ROBOTS.index(robot), FAULTS.index(fault)])
    kinds = set()
    for trial in range(12):
        opts = MonitorOptions(consistency_max=float(rng.choice([0.005, 0.03])),
                              consistency_window_s=float(rng.choice([0.05, 0.2])),
                              tracking_max=0.05 if fault == "tracking" else rng.choice([None, 0.5]),
                              stuck_s=float(rng.choice([0.01, 0.03])))
        fc, ref = FaultCheck(model, opts), FaultCheck(model, opts, use_c=False)
        assert fc._c is not None and ref._c is None
        t, q, qd, tau, a, q_des, qd_des = _stream(model, rng, fault)
        des = trial % 2 == 0 or fault in ("stuck", "tracking", "nan_qdes")
        got = want = None
        for k in range(len(t)):
            dt = 1e-3 if k == 0 else t[k] - t[k - 1]
            args = (t[k], dt, q[k], qd[k], tau[k], a[k], q_des[k] if des else None, qd_des[k] if des else None,
                    q[k - 1] if k else None)
            got, want = fc.check(*args), ref.check(*args)
            assert got == want, (k, got, want)
            assert np.array_equal(fc._integral_qd, ref._integral_qd) and fc._anchor_t == ref._anchor_t
            assert np.array_equal(fc._changed_at, ref._changed_at)
            assert np.array_equal(fc._qdes_at_change, ref._qdes_at_change)
            if want is not None:
                break
        kinds.add(None if want is None else want[0])
    expect = {"none": {None}, "nan_q": {"nonfinite_q"}, "inf_qd": {"nonfinite_qd"}, "nan_tau": {"nonfinite_tau"},
              "nan_a": {"nonfinite_estimate"}, "nan_qdes": {"nonfinite_desired"}, "q_box": {"position_limit"},
              "qd_box": {"velocity_limit"}, "stamp": {"timestamp"}, "jump": {"consistency"},
              "drift": {"consistency"}, "huge": {None}, "stuck": {"stuck"}, "tracking": {"tracking"}}[fault]
    assert expect <= kinds | {None}, kinds
    assert kinds - {None, "consistency", "velocity_limit", "position_limit"} <= expect, kinds


def _still_stream(model, hold: bool, velocity: str, N=400):
    """Joint 0 moves, then its reading freezes at sample 100 (a physically still joint) for the rest of the
    stream. hold=True: the desired position, 0.06 rad behind the reading at the freeze (the puma560 wrist's case:
    stiction stops the joint ahead of a decelerating desired), jumps to the frozen reading 5 ms later and stays
    (a stop reaction holds the arm where it is measured); False: the desired moves on 0.3 rad
    (stiction holds the joint while the desired leaves). velocity "fd": derived from q (0 while frozen);
    "true": an independent velocity sensor reading a still joint (noise 0.01 rad/s)."""
    n, rng = model.n, np.random.default_rng(3)
    lim = model.spec.limits()
    mid = (lim["q_min"] + lim["q_max"]) / 2
    t = np.arange(1, N + 1) * 1e-3
    q = np.tile(mid, (N, 1)).astype(float)
    q[:100, 0] += np.linspace(-0.05, 0.0, 100)
    q_des = q.copy()
    if hold:
        q_des[95:105, 0] += 0.06
    else:
        q_des[100:, 0] += np.linspace(0.0, 0.3, N - 100)
    qd = np.gradient(q, t, axis=0) if velocity == "true" else np.vstack([np.zeros(n), np.diff(q, axis=0) / 1e-3])
    if velocity == "true":
        qd[100:, 0] = rng.normal(0, 0.01, N - 100)
    return t, q, qd, np.zeros((N, n)), q_des


@pytest.mark.parametrize("use_c", [True, False])
@pytest.mark.parametrize("case", ["hold", "stiction_true_velocity", "stuck_fd"])
def test_stuck_or_still(case, use_c):
    """A still joint whose desired position is held at the reading, or whose independent velocity sensor says
    it is still, is not a stuck encoder; a frozen reading with the velocity derived from it while the desired
    moves away is (the old rule faulted on all three: the desired moved > stuck_travel since the freeze)."""
    model = load_model("arm3")
    hold, velocity = {"hold": (True, "fd"), "stiction_true_velocity": (False, "true"),
                      "stuck_fd": (False, "fd")}[case]
    t, q, qd, tau, q_des = _still_stream(model, hold, velocity)
    if hold:
        q_des[105:, 0] = q[105, 0]                 # the stop: hold at the measured position
    fc = FaultCheck(model, MonitorOptions(), use_c=use_c)
    assert (fc._c is not None) == use_c
    got = None
    for k in range(len(t)):
        got = fc.check(t[k], 1e-3, q[k], qd[k], tau[k], model.nominal_base_params, q_des[k], np.zeros(model.n),
                       q[k - 1] if k else None)
        if got is not None:
            break
    if case == "stuck_fd":
        assert got == ("stuck", 0) and 0.13 <= t[k] <= 0.2, (got, t[k])
    else:
        assert got is None or got[0] != "stuck", (got, t[k])
        assert got is None, got
