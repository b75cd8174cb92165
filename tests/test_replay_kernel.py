"""The replay's C kernel (logs.replay_kernel, observer.c + rule.c) on calibrated thresholds: non-zero mu and a
sigma per joint, the case a thresholds file gives (test_replay.py's equivalence runs on mu = 0)."""

import numpy as np
import pytest

from armguard.runtime.control.calibration import calibrate
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.logs import replay_kernel
from armguard.runtime.logs.io import RobotLog
from armguard.runtime.logs.replay import run_monitor
from armguard.runtime.model import load_model


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


def _log(model, N=1500):
    rng = np.random.default_rng(7)
    t = np.arange(N) * 1e-3 + rng.normal(0, 2e-5, N)
    w = np.array([0.7, 1.1, 1.6])
    q = 0.3 * np.sin(np.outer(t, w))
    qd = 0.3 * w * np.cos(np.outer(t, w)) + rng.normal(0, 0.01, (N, model.n))
    tau = rng.normal(0, 0.5, (N, model.n)) + 2.0
    tau[900:950, 1] += 30.0                         # a contact, so alarms happen
    return RobotLog(t=t, q=q, qd=qd, tau=tau, path="<test>")


@pytest.mark.parametrize("checks", [True, False])
def test_kernel_on_calibrated_mu_and_sigma_equals_streaming(arm3, checks):
    """run_monitor's C kernel gives the streaming Python Monitor's residuals, thresholds and alarms bit for bit
    when mu is far from zero (|r - mu| then differs from |r| by about k sigma). The reference runs the Python
    rule (use_c=False: ThresholdRule, not rule.c), so a fault in the shared C step cannot hide in both."""
    log = _log(arm3)
    opts = MonitorOptions(detector="momentum", dt0=1e-3, k=3.0, check_faults=checks)
    R0 = run_monitor(log, arm3, MonitorOptions(detector="momentum", dt0=1e-3, k=1e9))[0]
    r = R0[300:800] + np.array([1.5, -2.0, 0.8])    # the deviation |r - mu| then differs from |r| by ~ k sigma
    cal = calibrate(r, arm3.name, "momentum", None, arm3.base_param_names, 0.2)
    assert np.all(np.abs(cal.mu) > 0.5)
    ref = Monitor(arm3, cal, opts, use_c=False)
    R, T, A, mon, _ = run_monitor(log, arm3, opts, cal)
    assert replay_kernel.eligible(Monitor(arm3, cal, opts)), replay_kernel.supports(Monitor(arm3, cal, opts))[1]
    rows = []
    for k in range(len(log.t)):
        st = ref.update(log.t[k], log.q[k], log.qd[k], log.tau[k])
        rows.append((st.residual.copy(), st.threshold.copy(), st.active))
    assert np.array_equal(R, np.array([x[0] for x in rows]))
    assert np.array_equal(T, np.array([x[1] for x in rows]))
    assert np.array_equal(A, np.array([x[2] for x in rows]))
    assert A.any() and not A.all()
    assert np.array_equal(mon.rule.held, ref.rule.held) and mon.rule.detected == ref.rule.detected
    assert mon.status.t_detect == ref.status.t_detect
