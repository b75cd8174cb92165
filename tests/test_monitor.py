"""The streaming Monitor on synthetic streams (exact model, no simulator): residuals against an
independent reference, dt from the stamps, persistence in time, fault handling."""

import math

import numpy as np
import pytest

from armguard.runtime.control.calibration import calibrate
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.model import load_model
from support import smooth_stream


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


_stream = smooth_stream


def _irregular(T, seed=0):
    rng = np.random.default_rng(seed)
    steps = rng.choice([0.5e-3, 1e-3, 1e-3, 1e-3, 2e-3, 9e-3], size=int(T / 1e-3) + 10)
    return np.cumsum(steps)[np.cumsum(steps) < T]


def test_momentum_observer_follows_external_torque_on_irregular_stamps(arm3):
    """De Luca: r_dot = K (tau_ext - r). 5 N m more motor torque on joint 2 from t = 1 s with the same motion,
    i.e. an external torque of -5 N m; stamps 0.5 .. 9 ms apart.
    Reference: the exact first-order response -5 (1 - exp(-K (t - 1)))."""
    t = _irregular(2.0)
    q, qd, qdd, tau = _stream(arm3, t)
    ext = np.zeros_like(tau)
    ext[t >= 1.0, 1] = 5.0
    K = 40.0
    mon = Monitor(arm3, None, MonitorOptions(detector="momentum", observer_gain=K, k=1e9))
    r = np.array([mon.update(tk, a, b, c + e).residual.copy() for tk, a, b, c, e in zip(t, q, qd, tau, ext)])
    ref = np.where(t >= 1.0, -5.0 * (1 - np.exp(-K * np.clip(t - 1.0, 0, None))), 0.0)
    # explicit Euler over steps up to 9 ms at K = 40 1/s: first-order error K dt / 2 of the step at most
    assert np.abs(r[:, 1] - ref).max() < 0.25 * 5.0
    late = t > 1.3
    assert np.abs(r[late, 1] + 5.0).max() < 0.05 and np.abs(r[late][:, [0, 2]]).max() < 0.05


def test_residual_and_id_residual_are_zero_on_the_exact_model(arm3):
    t = np.arange(0, 1.0, 1e-3)
    q, qd, qdd, tau = _stream(arm3, t)
    mon = Monitor(arm3, None, MonitorOptions(detector="residual", k=1e9))
    eps = np.array([mon.update(a, b, c, d, b, c, e).residual.copy() for a, b, c, d, e in zip(t, q, qd, tau, qdd)])
    assert np.abs(eps).max() < 1e-9                       # tau_d from the estimate, on the desired = measured
    mon = Monitor(arm3, None, MonitorOptions(detector="id", k=1e9, id_bandwidth=200.0))
    r = np.array([mon.update(a, b, c, d).residual.copy() for a, b, c, d in zip(t, q, qd, tau)])
    # filtered qd, qdd and tau share the filter lag: the residual is small against the torque itself
    assert np.abs(r[t > 0.2]).max() < 0.05 * np.abs(tau).max()


def test_persistence_is_time_not_samples(arm3):
    """The same 10 ms persistence fires after 10 ms whether the stamps are 0.5 ms or 2 ms apart."""
    cal = calibrate(np.random.default_rng(0).standard_normal((100, 3)), "arm3", "residual", None, [], 0.2)
    for step in (0.5e-3, 2e-3):
        t = np.arange(0, 1.0, step)
        q, qd, qdd, tau = _stream(arm3, t)
        mon = Monitor(arm3, cal, MonitorOptions(detector="residual", k=3.0, persistence_s=10e-3, arm_after_s=0.1,
                                                dt0=step))
        bump = np.where(t >= 0.5, 100.0, 0.0)
        td = None
        for k in range(len(t)):
            st = mon.update(t[k], q[k], qd[k], tau[k] + [0, bump[k], 0], q[k], qd[k], qdd[k])
            if st.detected_now:
                td = st.t_detect
        first = t[t >= 0.5][0]
        assert td == pytest.approx(first + 10e-3 - step, abs=1e-9)
        assert list(np.flatnonzero(mon.status.joints) + 1) == [2]


@pytest.mark.parametrize("what,kind", [("q", "nonfinite_q"), ("qd", "nonfinite_qd"), ("tau", "nonfinite_tau"),
                                       ("inf", "nonfinite_tau"), ("limit", "position_limit"),
                                       ("speed", "velocity_limit"), ("stamp", "timestamp"),
                                       ("estimate", "nonfinite_estimate"), ("jump", "consistency")])
def test_faults_latch_and_nan_never_passes(arm3, what, kind):
    t = np.arange(0, 0.5, 1e-3)
    q, qd, qdd, tau = _stream(arm3, t)
    a = arm3.nominal_base_params.copy()
    mon = Monitor(arm3, None, MonitorOptions(detector="momentum"), a_hat=a)
    for k in range(len(t)):
        qq, vv, tt, stamp = q[k].copy(), qd[k].copy(), tau[k].copy(), t[k]
        if k == 300:
            if what == "q":
                qq[1] = np.nan
            elif what == "qd":
                vv[2] = np.nan
            elif what == "tau":
                tt[0] = np.nan
            elif what == "inf":
                tt[0] = np.inf
            elif what == "limit":
                qq[1] = arm3.spec.limits()["q_max"][1] + 0.2
            elif what == "speed":
                vv[1] = 2 * arm3.spec.limits()["qd_max"][1]
            elif what == "stamp":
                stamp = t[k - 1]
            elif what == "estimate":
                a[4] = np.nan
            elif what == "jump":
                qq[1] += 0.05
        st = mon.update(stamp, qq, vv, tt)
        if k < 300:
            assert st.fault is None
    assert st.fault["kind"] == kind and st.fault["t_s"] == pytest.approx(t[299] if what == "stamp" else t[300])
    if what in ("q", "limit", "speed", "jump"):
        assert st.fault["joint"] == 2
    assert st.freeze and math.isfinite(st.residual.sum())   # the residual buffer never took the NaN


def test_stuck_reading_while_commanded_to_move(arm3):
    t = np.arange(0, 1.0, 1e-3)
    q, qd, qdd, tau = _stream(arm3, t)
    mon = Monitor(arm3, None, MonitorOptions(detector="residual", k=1e9))
    frozen = q[500].copy()
    for k in range(len(t)):
        qq = q[k].copy()
        if k >= 500:
            qq[0] = frozen[0]
        st = mon.update(t[k], qq, qd[k], tau[k], q[k], qd[k], qdd[k])
        if st.fault:
            break
    assert st.fault["kind"] in ("stuck", "consistency") and st.fault["joint"] == 1
    assert st.fault["t_s"] < 0.5 + 0.1


def _noise_monitor(model, **kw):
    from armguard.runtime.control.calibration import Calibration
    from armguard.runtime.control.monitor import Monitor, MonitorOptions

    n = model.n
    cal = Calibration(robot="arm3", detector="momentum", mu=(0.0,) * n, sigma=(1.0,) * n, a_hat=None,
                      base_param_names=(), samples=1000, skip_s=0.0)
    return Monitor(model, cal, MonitorOptions(detector="momentum", k=1e6, arm_after_s=0.0, check_faults=False,
                                              **kw))


def test_online_noise_estimate_tracks_a_noisier_residual_and_never_lowers_a_threshold():
    """The online noise estimate (noise_adapt_s) against known answers on synthetic residuals fed to the rule:
    white noise at 1.6x the calibrated sigma raises the threshold scale to about 1.6 within a few time
    constants; at 0.5x it stays at 1 (thresholds are never lowered); at 5x it stops at noise_max_scale."""
    from armguard.runtime.model import load_model

    m = load_model("arm3")
    rng = np.random.default_rng(0)
    for gain, want in ((1.6, 1.6), (0.5, 1.0), (5.0, 2.0)):
        mon = _noise_monitor(m, noise_adapt_s=0.5, noise_gate=4.0)
        for _ in range(5000):                                   # 5 s = 10 time constants at 1 kHz
            s = mon._noise_scale(gain * rng.standard_normal(m.n), 1e-3)
        assert s == pytest.approx(np.full(m.n, want), rel=0.12), (gain, s)


def test_online_noise_estimate_freezes_on_a_contact_and_while_suspicious():
    """A step of 20 sigma (a contact) is gated out: the scale does not move; nor does it while the rule is
    suspicious or after a detection, whatever the samples."""
    from armguard.runtime.model import load_model

    m = load_model("arm3")
    rng = np.random.default_rng(1)
    mon = _noise_monitor(m, noise_adapt_s=0.5)
    for _ in range(2000):
        s0 = mon._noise_scale(rng.standard_normal(m.n), 1e-3).copy()
    for _ in range(500):
        s1 = mon._noise_scale(20.0 + rng.standard_normal(m.n), 1e-3)
    assert np.array_equal(s1, s0)
    mon.rule.suspicious = True
    for _ in range(500):
        s2 = mon._noise_scale(2.0 * rng.standard_normal(m.n), 1e-3)
    assert np.array_equal(s2, s0)
    mon.rule.suspicious, mon.rule.detected = False, True
    assert np.array_equal(mon._noise_scale(np.full(m.n, 1.5), 1e-3), s0)


def test_online_noise_estimate_reaches_the_rule_through_update():
    """Through Monitor.update (residual detector, reference torque given): after 4 s of noise at 1.6x sigma
    the reported thresholds are about 1.6 k sigma, and a rule that fired without the estimate stays silent."""
    from armguard.runtime.control.calibration import Calibration
    from armguard.runtime.control.monitor import Monitor, MonitorOptions
    from armguard.runtime.model import load_model

    m = load_model("arm3")
    n = m.n
    cal = Calibration(robot="arm3", detector="residual", mu=(0.0,) * n, sigma=(1.0,) * n, a_hat=None,
                      base_param_names=(), samples=1000, skip_s=0.0)
    fired = {}
    for adapt in (None, 0.3):
        mon = Monitor(m, cal, MonitorOptions(detector="residual", k=3.0, persistence_s=3e-3, arm_after_s=2.0,
                                             check_faults=False, noise_adapt_s=adapt))
        rng = np.random.default_rng(2)
        z = np.zeros(n)
        for k in range(6000):
            st = mon.update(k * 1e-3, z, z, 1.6 * rng.standard_normal(n), z, z, z, tau_ref=z)
        fired[adapt] = st.alarm
        if adapt is not None:
            assert st.threshold == pytest.approx(np.full(n, 3.0 * 1.6), rel=0.15)
    assert fired[None] and not fired[0.3]


def _settle_monitor(m, a_hat, **kw):
    from armguard.runtime.control.calibration import Calibration

    n = m.n
    cal = Calibration(robot="arm3", detector="residual", mu=(0.0,) * n, sigma=(1.0,) * n, a_hat=None,
                      base_param_names=(), samples=1000, skip_s=0.0)
    return Monitor(m, cal, MonitorOptions(detector="residual", k=3.0, persistence_s=3e-3, check_faults=False,
                                          **kw), a_hat=a_hat)


@pytest.mark.parametrize("speed, stop, want_t, want_by", [
    # 2 %/s until 5 s, then still: the 1 s window's change falls to 0.5 %/s of |a| = 1.1 |a0| at 5.725 s
    (0.02, 5.0, 5.75, "settled"),
    (0.003, None, 2.0, "settled"),      # 0.3 %/s <= 0.5 %/s throughout: armed at arm_after_s
    (0.02, None, 15.0, "timeout"),      # never settles: armed at arm_settle_max_s
])
def test_arming_waits_for_the_estimate_to_settle(arm3, speed, stop, want_t, want_by):
    """arm_settle_rate: the rule arms once ||a(t) - a(t - 1 s)|| / ||a(t)|| per s <= the rate (here 0.5 %/s),
    not before arm_after_s, at the latest at arm_settle_max_s; a residual far above threshold the whole time
    shows when it armed. Then it latches: the estimate moving again does not disarm it."""
    m = arm3
    a = m.nominal_base_params.copy()
    a0 = a.copy()
    mon = _settle_monitor(m, a, arm_after_s=2.0, arm_settle_rate=0.005)
    z = np.zeros(m.n)
    big = np.full(m.n, 100.0)
    t_alarm = None
    for k in range(20000):
        t = k * 1e-3
        a[:] = a0 * (1.0 + speed * (t if stop is None else min(t, stop)))
        if k > 18000:
            a[:] = a0 * 3.0                              # moving again after arming: stays armed
        st = mon.update(t, z, z, big, z, z, z, tau_ref=z)
        if st.alarm and t_alarm is None:
            t_alarm = t
    assert mon.armed_by == want_by and st.armed
    assert mon.t_armed == pytest.approx(want_t, abs=0.11)
    assert t_alarm == pytest.approx(want_t + 3e-3, abs=0.11)


def test_arming_without_a_settle_rate_is_the_delay(arm3):
    a = arm3.nominal_base_params.copy()
    mon = _settle_monitor(arm3, a, arm_after_s=0.5)
    z = np.zeros(arm3.n)
    for k in range(1000):
        a *= 1.001                                   # moving fast: irrelevant without arm_settle_rate
        mon.update(k * 1e-3, z, z, z, z, z, z, tau_ref=z)
    assert mon.armed_by == "delay" and mon.t_armed == pytest.approx(0.5, abs=2e-3)
