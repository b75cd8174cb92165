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
            assert np.array_equal(fc._cand_at, ref._cand_at)
            if want is not None:
                break
        kinds.add(None if want is None else want[0])
    expect = {"none": {None}, "nan_q": {"nonfinite_q"}, "inf_qd": {"nonfinite_qd"}, "nan_tau": {"nonfinite_tau"},
              "nan_a": {"nonfinite_estimate"}, "nan_qdes": {"nonfinite_desired"}, "q_box": {"position_limit"},
              "qd_box": {"velocity_limit"}, "stamp": {"timestamp"}, "jump": {"consistency"},
              "drift": {"consistency"}, "huge": {None}, "stuck": {"stuck"}, "tracking": {"tracking"}}[fault]
    assert expect <= kinds | {None}, kinds
    assert kinds - {None, "consistency", "velocity_limit", "position_limit"} <= expect, kinds


def _still_stream(model, case, N=450, j=1):
    """Joint j (arm3's shoulder: gravity-loaded) moves, then its reading freezes at sample 100 (t = 0.1 s).

    hold: the desired position, 0.06 rad behind the reading at the freeze (the puma560 wrist's case: stiction
      stops the joint ahead of a decelerating desired), jumps to the frozen reading 5 ms later and stays (a stop
      reaction holds the arm where it is measured);
    still_true_velocity: the desired moves on 0.3 rad, an independent velocity sensor reads a still joint;
    stiction: the desired moves on, the velocity is derived from q, the torque stays within gravity + 1.5 Fc^
      (static friction can hold that), and the joint breaks free 0.1 s later;
    stuck: the same, the torque grows past gravity + 2 Fc^ (the controller pushing a joint that does move);
    stuck_weak: the torque stays within gravity + 1.5 Fc^ and the reading never moves again (a light wrist
      runs away under a small torque: the measured puma560 joint 5 case)."""
    n, rng = model.n, np.random.default_rng(3)
    a = np.array(model.nominal_base_params, float)
    lim = model.spec.limits()
    mid = (lim["q_min"] + lim["q_max"]) / 2
    t = np.arange(1, N + 1) * 1e-3
    q = np.tile(mid, (N, 1)).astype(float)
    q[:100, j] += np.linspace(-0.05, 0.0, 100)
    if case == "stiction":
        q[200:, j] += np.linspace(0.0, 0.2, N - 200)            # breaks free after 0.1 s
    q_des = q.copy()
    if case == "hold":
        q_des[95:105, j] += 0.06
        q_des[105:, j] = q[105, j]
    else:
        q_des[100:, j] = q[100, j] + np.linspace(0.0, 0.3, N - 100)
    qd = np.vstack([np.zeros(n), np.diff(q, axis=0) / 1e-3])
    if case == "still_true_velocity":
        qd[100:, j] = rng.normal(0, 0.01, N - 100)
    G = np.array([model.G(x, a) for x in q])
    fc = a[model.base_param_names.index(f"Fc{j + 1}")]
    tau = G.copy()
    tau[100:, j] += (np.linspace(0.0, 30.0 * fc, N - 100) if case == "stuck" else 1.5 * fc)
    return t, q, qd, tau, q_des, a


@pytest.mark.parametrize("use_c", [True, False])
@pytest.mark.parametrize("case", ["hold", "still_true_velocity", "stiction", "stuck", "stuck_weak"])
def test_stuck_or_still(case, use_c):
    """A still joint is not a stuck encoder: its desired position held at the reading, an independent velocity
    sensor saying it is still, or a torque beyond gravity that static friction can hold (the old rule faulted on
    all three: the desired moved more than stuck_travel since the freeze). A frozen reading with the velocity
    derived from it while the desired moves away is stuck when the torque goes beyond what friction holds (at
    once), or when the torque stays small but the freeze lasts stuck_hold_s more (the light-wrist case)."""
    model = load_model("arm3")
    t, q, qd, tau, q_des, a = _still_stream(model, case)
    opts = MonitorOptions()
    fc = FaultCheck(model, opts, use_c=use_c)
    assert (fc._c is not None) == use_c
    got = None
    for k in range(len(t)):
        got = fc.check(t[k], 1e-3, q[k], qd[k], tau[k], a, q_des[k], np.zeros(model.n), q[k - 1] if k else None)
        if got is not None:
            break
    # the reading froze at 0.1 s; the desired is 0.05 rad away from it after ~0.05 s; 30 ms frozen by then
    t_cand = 0.1 + 0.05 / 0.3 * 0.35
    if case == "stuck":
        assert got == ("stuck", 1) and t_cand - 0.01 <= t[k] <= t_cand + 0.02, (got, t[k])
    elif case == "stuck_weak":
        assert got == ("stuck", 1), got
        assert t[k] == pytest.approx(t_cand + opts.stuck_hold_s, abs=0.01), t[k]
    else:
        assert got is None, (got, t[k])
