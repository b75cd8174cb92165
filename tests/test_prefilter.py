"""The monitor's prefilter, a causal moving average of the residual before the rule
(prefilter.MovingAverage, MonitorOptions.prefilter_s), against known answers on synthetic signals."""

import numpy as np
import pytest

from armguard.runtime.control.monitor import Monitor, MonitorOptions, prefilter_samples
from armguard.runtime.control.options import DetectorOptions
from armguard.runtime.control.prefilter import MovingAverage, moving_average
from armguard.runtime.model import load_model
from support import smooth_stream


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


@pytest.mark.parametrize("m", [1, 2, 3, 8, 13])
def test_streaming_equals_the_offline_form(m):
    r = np.random.default_rng(m).normal(2.0, 3.0, (5000, 3))
    f = MovingAverage(3, m)
    got = np.array([f.update(x).copy() for x in r])
    assert np.allclose(got, moving_average(r, m), rtol=0, atol=1e-12)
    # the first outputs average the samples so far; later ones the last m exactly (direct sums)
    assert np.allclose(got[0], r[0]) and np.allclose(got[4000], r[4001 - m:4001].mean(axis=0), atol=1e-12)


def test_differenced_noise_falls_as_one_over_m_squared():
    """x_k = e_k - e_(k-1), e white with unit variance (a finite-difference velocity of a noisy encoder):
    var x = 2, and the m-sample average telescopes to (e_k - e_(k-m)) / m, var = 2 / m^2."""
    e = np.random.default_rng(0).standard_normal((400001, 2))
    x = np.diff(e, axis=0)
    assert x.var(axis=0) == pytest.approx([2.0, 2.0], rel=0.02)
    for m in (2, 4, 8):
        y = moving_average(x, m)[m:]
        assert y.var(axis=0) == pytest.approx([2.0 / m**2] * 2, rel=0.03)


def test_a_step_passes_in_full_after_m_samples():
    m, A, k0 = 8, 5.0, 100
    x = np.zeros((200, 1))
    x[k0:] = A
    y = moving_average(x, m)[:, 0]
    assert np.all(y[:k0] == 0.0)
    assert np.allclose(y[k0:k0 + m], A * np.arange(1, m + 1) / m) and np.allclose(y[k0 + m - 1:], A)


_stream = smooth_stream


@pytest.mark.parametrize("kind", ["residual", "momentum"])
def test_the_monitor_filters_what_its_rule_sees(arm3, kind):
    """status.residual with prefilter_s is the moving average of the unfiltered monitor's residual, and r_mom
    alongside is filtered the same way."""
    t = np.arange(0, 1.0, 1e-3)
    q, qd, qdd, tau = _stream(arm3, t)
    tau = tau + np.random.default_rng(1).normal(0, 0.5, tau.shape)
    out = {}
    for pre in (None, 8e-3):
        mon = Monitor(arm3, None, MonitorOptions(detector=kind, k=1e9, prefilter_s=pre, also_momentum=True))
        assert prefilter_samples(mon.opt) == (8 if pre else 1)
        res, mom = [], []
        for a, b, c, d, e in zip(t, q, qd, tau, qdd):
            s = mon.update(a, b, c, d, b, c, e)
            res.append(s.residual.copy())
            mom.append(s.r_mom.copy())
        out[pre] = (np.array(res), np.array(mom))
    assert np.allclose(out[8e-3][0], moving_average(out[None][0], 8), atol=1e-10)
    assert np.allclose(out[8e-3][1], moving_average(out[None][1], 8), atol=1e-10)
    if kind == "residual":     # white torque noise: the std falls as 1 / sqrt(8) = 0.35 (the observer's own
        assert out[8e-3][0].std() < 0.45 * out[None][0].std()      # low-pass leaves little to the average)


def test_detection_of_a_step_waits_half_the_window(arm3):
    """A step of 2 k (N m; mu 0, sigma 1) in the torque on joint 2 at t0: unfiltered, |r| > k from t0; through an
    8-sample average, from the 5th sample on (5/8 of 2 k > k). The same persistence follows, so the
    detection comes exactly 4 samples later."""
    t = np.arange(0, 1.0, 1e-3)
    q, qd, qdd, tau = _stream(arm3, t)
    k = 3.0
    tau = tau.copy()
    tau[t >= 0.6 - 1e-9, 1] += 2 * k
    det = {}
    for pre in (None, 8e-3):
        mon = Monitor(arm3, None, MonitorOptions(detector="residual", k=k, prefilter_s=pre))
        for a, b, c, d, e in zip(t, q, qd, tau, qdd):
            st = mon.update(a, b, c, d, b, c, e)
        det[pre] = st.t_detect
        assert st.alarm and st.joints.tolist() == [False, True, False]
    assert det[8e-3] - det[None] == pytest.approx(4e-3, abs=1e-9)


def test_prefilter_from_the_detector_table():
    o = DetectorOptions(prefilter_ms=8.0).monitor_options(1e-3, 3)
    assert o.prefilter_s == pytest.approx(8e-3) and prefilter_samples(o) == 8
    o = DetectorOptions().monitor_options(1e-3, 3)
    assert o.prefilter_s is None and prefilter_samples(o) == 1
    with pytest.raises(ValueError):
        MovingAverage(3, 0)


def test_a_nan_still_faults_through_the_prefilter(arm3):
    t = np.arange(0, 0.4, 1e-3)
    q, qd, qdd, tau = _stream(arm3, t)
    tau = tau.copy()
    tau[300, 0] = np.nan
    mon = Monitor(arm3, None, MonitorOptions(detector="momentum", prefilter_s=8e-3))
    for k in range(len(t)):
        st = mon.update(t[k], q[k], qd[k], tau[k])
        if k < 300:
            assert st.fault is None
    assert st.fault["kind"] == "nonfinite_tau" and st.fault["t_s"] == pytest.approx(t[300])
    assert np.all(np.isfinite(st.residual))          # the fault check ran before the filter took the sample
