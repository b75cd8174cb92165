"""The fast paths' gates: each a named predicate that says why a fast path does not run, and agrees with
whether the owner took it."""

from __future__ import annotations

import numpy as np

from armguard.runtime.control import controllers as C
from armguard.runtime.control.calibration import calibrate
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.control.native_monitor import FusedMomentum, FusedResidual, FusedResidualX
from armguard.runtime.logs import replay_kernel
from armguard.runtime.model.compiled import load_model


def _monitor(m, detector="residual", use_c=True, **kw):
    rng = np.random.default_rng(0)
    cal = calibrate(rng.standard_normal((400, m.n)) * 0.5, m.name, "residual", None, m.base_param_names, 0.0)
    opt = MonitorOptions(detector=detector, k=3.0, persistence_s=5e-3, **kw)
    return Monitor(m, cal, opt, a_hat=m.nominal_base_params.copy(), use_c=use_c)


def test_monitor_set_up_predicates_name_the_reason_and_match_the_fused_step():
    m = load_model("arm3")
    res, mom, ident = _monitor(m), _monitor(m, "momentum"), _monitor(m, "id")
    assert FusedResidual.supports(res) == (True, "") and type(res.native().fused) is FusedResidual
    assert FusedMomentum.supports(mom) == (True, "") and type(mom.native().fused) is FusedMomentum
    for kind in (FusedResidual, FusedMomentum, FusedResidualX):
        ok, why = kind.supports(ident)
        assert not ok and "detector 'id'" in why
    assert ident.native().fused is None
    ok, why = FusedResidualX.supports(res)
    assert not ok and "neither a prefilter nor the observer alongside" in why
    py = _monitor(m, use_c=False)                     # the Python rule and checks: no fused step
    ok, why = FusedResidual.supports(py)
    assert not ok and "Python" in why and py.native().fused is None


def test_per_sample_predicate_says_why_a_sample_runs_in_python():
    m = load_model("arm3")
    mon = _monitor(m, reversal_band=False)
    z = np.zeros(m.n)
    assert mon.why_not_fused(z, None, z, z, z) == "the rule is not armed yet"
    assert mon.why_not_fused(None, None, z, z, z) == "no reference torque"
    assert _monitor(m, "none", reversal_band=False).why_not_fused(z, None, z, z, z) == "the first sample"
    mon.update(0.0, z, z, z, z, z, tau_ref=z)
    assert mon.why_not_fused(z, None, z, z, z) == "the rule is not armed yet"
    assert mon.why_not_fused(z, None, None, z, z) == "the rule is not armed yet"
    t = 0.0
    while not mon.status.armed:
        t += 1e-3
        mon.update(t, z, z, z, z, z, tau_ref=z)
    assert mon.why_not_fused(z, None, z, z, z) == ""
    assert mon.why_not_fused(z, None, None, z, z) == "no measured velocity or desired state"
    assert mon.why_not_fused(z, None, z, z, z, prechecked=True) == "a batch caller's precomputed terms or checks"
    calls = []
    real = mon.native().fused.update
    mon.native().fused.update = lambda *a: calls.append(1) or real(*a)
    mon.update(t + 1e-3, z, z, z, z, z, tau_ref=z)     # "" above: the sample takes the fused step
    assert calls == [1]


def test_replay_and_controller_predicates():
    m = load_model("arm3")
    ok, why = replay_kernel.supports(_monitor(m))
    assert not ok and "detector 'residual'" in why
    assert replay_kernel.supports(_monitor(m, "momentum", observer_model="identified")) == (True, "")
    n, p = m.n, m.p_b
    ctrl = C.AdaptiveController(m, m.nominal_base_params.copy(), np.full(n, 10.0), np.full(n, 5.0), np.full(p, 0.01),
                                1e-3)
    assert C._CtrlStep.supports(ctrl) == (True, "")
    g = C.AdaptiveController(m, m.nominal_base_params.copy(), np.full(n, 10.0), np.full(n, 5.0), np.eye(p) * 0.01,
                             1e-3)
    ok, why = C._CtrlStep.supports(g)
    assert (ok, why) == (False, "a Gamma matrix") and getattr(g, "c_step", None) is None


def test_the_inline_gate_is_the_predicate():
    """Monitor.update tests why_not_fused's conditions inline: on every combination of the per-sample inputs
    (and the noise-gain update every gain_every samples), the fused step runs exactly when the predicate is ""."""
    import itertools

    m = load_model("arm3")
    mon = _monitor(m, reversal_band=True, kd=np.full(m.n, 10.0), lam=np.full(m.n, 5.0), track_noise_gain=True,
                   gain_every=3)
    z, held = np.zeros(m.n), np.zeros(m.n, bool)
    t = 0.0
    while not mon.status.armed:
        t += 1e-3
        mon.update(t, z, z, z, z, z, tau_ref=z, held=held)
    calls = []
    real = mon.native().fused.update
    mon.native().fused.update = lambda *a: calls.append(1) or real(*a)
    seen = set()
    for tau_ref, h, qd, q_des, pre in itertools.product((z, None), (held, None), (z, None), (z, None), (False, True)):
        for _ in range(3):                             # through a noise-gain update
            t += 1e-3
            why = mon.why_not_fused(tau_ref, h, qd, q_des, z, pre)
            n0 = len(calls)
            d = z if q_des is not None else None
            mon.update(t, z, qd, z, q_des, d, d, tau_ref=tau_ref, held=h,
                       prechecked=pre and q_des is not None)
            if not (pre and q_des is None):
                assert (len(calls) - n0 == 1) == (why == ""), (tau_ref is None, h is None, qd is None, why)
                seen.add(why)
            assert mon.status.fault is None
    assert "" in seen and "a periodic update (noise gain, uncertainty terms) is due" in seen and len(seen) >= 5
