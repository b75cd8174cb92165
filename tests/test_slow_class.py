"""Sigma's slow class (detectors.SlowClass, thresholds.slow_ratio / choose_rule): where a joint is still, the
residual's noise is its own (static friction), and the rule's sigma follows it there only."""

import math

import numpy as np
import pytest

from armguard.runtime.control import tailfit as TF
from armguard.runtime.control.calibration import Calibration, CalibrationError
from armguard.runtime.control.detectors import SlowClass
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.control.thresholds import STRUCTURE, check_rule, choose_rule, slow_ratio, slow_transform
from armguard.runtime.model import load_model

DT = 1e-3


def _segments(rng, seconds=60.0, still_sigma=4.0, with_w=True):
    """Two joints, 1 kHz, in 2 s segments: joint 1 is still (w = 1) for 0.3 s of each 2 s, its residual then
    N(0, still_sigma^2) against N(0, 1) while moving; joint 2 always moves, N(0, 1)."""
    segs = []
    for _ in range(int(seconds / 2)):
        N = int(2.0 / DT)
        w = np.zeros((N, 2))
        w[:300, 0] = 1.0
        r = rng.normal(size=(N, 2))
        r[:300, 0] *= still_sigma
        segs.append((r, None, w) if with_w else (r, None))
    return segs


def test_weights_are_the_monitor_recursion():
    """SlowClass.weights (calibration, closed form) equals update() sample by sample (the monitor), stamps jittered."""
    rng = np.random.default_rng(2)
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, 3000))
    qd = np.sin(np.linspace(0, 12, 3000))[:, None] * np.array([0.3, 1.0]) + rng.normal(0, 0.01, (3000, 2))
    W = SlowClass.weights(t, qd, 0.05, 0.05)
    sc = SlowClass(np.array([2.0, 0.5]), 0.05, 0.05)
    for k in range(len(t)):
        s = sc.update(qd[k], 1e-3 if k == 0 else t[k] - t[k - 1])
        assert np.allclose(s, 1.0 + np.array([2.0, 0.5]) * W[k], rtol=1e-9, atol=1e-12)
    assert W.max() > 0.99 and W.min() < 1e-6           # still at the sine's turns, moving between them


def test_slow_ratio_reads_each_class():
    rng = np.random.default_rng(4)
    segs = _segments(rng)
    rho = slow_ratio(segs, np.zeros(2), DT)
    assert rho[0] == pytest.approx(4.0, rel=0.05)
    assert rho[1] == 1.0                               # joint 2 is never still: no class of its own


def test_the_slow_class_lowers_the_moving_threshold():
    """With the velocity in the data, calibration keeps the slow class: the moving threshold k sigma drops to
    about the one of N(0, 1) and the still one covers N(0, 16); without it, one sigma and one k for both."""
    rng = np.random.default_rng(6)
    segs = _segments(rng)
    st = {**STRUCTURE, "reversal_band": False, "prefilter_s": None}
    with_ = choose_rule(segs, DT, structure=st, boot=50)
    plain = choose_rule([(r, b) for r, b, _ in segs], DT, structure=st, boot=50)
    assert plain["rule"]["slow_scale"] is None
    rho = with_["rule"]["slow_scale"]
    assert rho is not None and rho[0] == pytest.approx(4.0, rel=0.05) and rho[1] == 1.0
    moving = with_["rule"]["k"][0] * with_["sigma"][0]
    assert moving < 0.6 * plain["rule"]["k"][0] * plain["sigma"][0]
    assert "slow class" in with_["rule"]["origin"]
    # the rule's persistent z on the still samples, as the monitor computes it (sigma x 4 there), stays below k
    P = int(round(st["persistence_s"] / DT))
    for r, _, _ in segs:
        z = np.abs(r[:300, :1] - with_["mu"][0]) / (with_["sigma"][0] * rho[0])
        assert TF.persistent_excursion(z, P).max() < with_["rule"]["k"][0]


def test_transform_gives_the_scaled_z():
    rng = np.random.default_rng(8)
    r, b, w = rng.normal(size=(50, 3)), np.abs(rng.normal(size=(50, 3))), rng.uniform(size=(50, 3))
    mu, rho, sig = np.array([0.1, -0.2, 0.0]), np.array([3.0, 1.0, 1.5]), np.array([0.5, 1.0, 2.0])
    r2, b2 = slow_transform(r, b, w, mu, rho)
    assert np.allclose((np.abs(r2 - mu) - b2) / sig, (np.abs(r - mu) - b) / (sig * (1 + (rho - 1) * w)))


def test_monitor_threshold_follows_the_still_joint():
    """The monitor's threshold is k sigma slow_scale on a still joint and k sigma on a moving one, in the C rule and
    the Python one alike."""
    planar2 = load_model("planar2")
    n = planar2.n
    cal = Calibration(robot=planar2.name, detector="momentum", mu=(0.0,) * n, sigma=(1.0,) * n, a_hat=None,
                      base_param_names=tuple(planar2.base_param_names), samples=1000, skip_s=0.0)
    got = {}
    for use_c in (True, False):
        o = MonitorOptions(detector="momentum", k=3.0, arm_after_s=0.0, slow_scale=[4.0, 1.0], prefilter_s=None,
                           check_faults=False)
        mon = Monitor(planar2, cal, o, use_c=use_c)
        q, tau = np.zeros(n), np.zeros(n)
        for k in range(200):                           # still: the weight is 1 on both joints
            st = mon.update(k * DT, q, np.zeros(n), tau)
        still = st.threshold.copy()
        for k in range(200, 400):                      # joint 1 moves at 1 rad/s: its weight decays (hold 0.05 s)
            st = mon.update(k * DT, q, np.array([1.0, 1.0]), tau)
        got[use_c] = (still, st.threshold.copy())
    for still, moving in got.values():
        assert still == pytest.approx([12.0, 3.0])
        assert moving[0] == pytest.approx(3.0 * (1 + 3.0 * math.exp(-0.2 / 0.05)), rel=0.05)
        assert moving[1] == pytest.approx(3.0)
    assert np.allclose(got[True][0], got[False][0]) and np.allclose(got[True][1], got[False][1])


def test_a_monitor_with_the_slow_class_is_not_fused():
    mon = Monitor(load_model("planar2"), None, MonitorOptions(detector="momentum", slow_scale=[2.0, 1.0]))
    assert mon.native().fused is None


@pytest.mark.parametrize("bad, field", [([2.0], "slow_scale"), ([0.5, 1.0], "slow_scale"), ("x", "slow_scale")])
def test_a_bad_slow_class_is_refused(bad, field):
    rule = {**STRUCTURE, "k": [3.0, 3.0], "k_contact": [2.0, 2.0], "slow_scale": bad}
    with pytest.raises(CalibrationError, match=field):
        check_rule("thr.json", "rule", rule, 2)
    with pytest.raises(CalibrationError, match="slow_hold_s"):
        check_rule("thr.json", "rule", {**rule, "slow_scale": None, "slow_hold_s": 0.0}, 2)


def test_the_record_gives_the_monitors_contact_level():
    """contact_level.contact_holds with the slow class's scale (the replay's summary) gives the monitor's
    st.contact_joints sample for sample, on a joint that stops and starts."""
    from armguard.runtime.control.contact_level import contact_holds

    m = load_model("planar2")
    n = m.n
    cal = Calibration(robot=m.name, detector="residual", mu=(0.0,) * n, sigma=(1.0,) * n, a_hat=None,
                      base_param_names=tuple(m.base_param_names), samples=1000, skip_s=0.0)
    o = MonitorOptions(detector="residual", k=10.0, k_contact=4.0, slow_scale=[3.0, 1.0], arm_after_s=0.0,
                       prefilter_s=None, check_faults=False)
    mon = Monitor(m, cal, o)
    rng = np.random.default_rng(3)
    N = 1500
    t = np.arange(N) * DT
    qd = np.where((t % 0.5) < 0.2, 0.0, 0.4)[:, None] * np.ones(n)
    R, T, C = [], [], []
    q = np.zeros(n)
    for k in range(N):
        tau = rng.standard_normal(n) * 5.0 + (np.array([20.0, 0.0]) if 0.05 <= t[k] < 0.08 else 0.0)  # still: 12
        st = mon.update(t[k], q, qd[k], tau, q, qd[k], np.zeros(n), tau_ref=np.zeros(n))
        R.append(st.residual.copy())
        T.append(st.threshold.copy())
        C.append(st.contact_joints.copy())
    scale = 1.0 + np.array([2.0, 0.0]) * SlowClass.weights(t, qd, o.slow_velocity, o.slow_hold_s)
    holds = contact_holds(t, np.array(R), np.array(T), np.zeros(n), np.ones(n), [10.0] * n, [4.0] * n,
                          o.persistence_s, armed_from=mon.t_armed, scale=scale)
    C = np.array(C)
    assert C[:, 0].any() and C[:, 1].any()
    assert np.array_equal(holds, C)
    assert not np.array_equal(contact_holds(t, np.array(R), np.array(T), np.zeros(n), np.ones(n), [10.0] * n,
                                            [4.0] * n, o.persistence_s, armed_from=mon.t_armed), C)


def test_a_file_without_the_slow_class_loads_without_it():
    """A rule written before the slow class (no slow_* fields) passes check_rule and gives a monitor without it."""
    from armguard.runtime.control.thresholds import SLOW_KEYS, apply_rule

    rule = {**STRUCTURE, "k": [3.0, 3.0], "k_contact": [2.0, 2.0]}
    old = {k: v for k, v in rule.items() if k not in SLOW_KEYS}
    check_rule("thr.json", "rule", old, 2)
    assert apply_rule(MonitorOptions(), old).slow_scale is None
    assert apply_rule(MonitorOptions(), {**rule, "slow_scale": [2.0, 1.0]}).slow_scale == [2.0, 1.0]
