"""The control loop's hand-written C kernels against the Python implementations they replace.

The Python code stays the reference (use_c=False). Every comparison runs both on the same stream:
  - composite filter (armguard_cp_prepare/filter): every state array after every sample, to round-off
    (tanh is libm's in C and numpy's in Python);
  - composite RLS (armguard_rls): the correction and P after every step, with row subsets, no valid row,
    and forgetting with the prior bound;
  - the monitor's threshold step (armguard_band_rule): every Status field at every sample, with the
    reversal band (static-friction term, margin, held joints), the suspicion band, anti-masking and
    noise-model scaling, through an injected collision.
"""

from __future__ import annotations

import numpy as np
import pytest

from armguard.runtime.control.calibration import calibrate
from armguard.runtime.control.composite import CompositeLS, FilteredPrediction
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.model import load_model

ROBOTS = ["arm3", "panda"]


def _walk(n, steps, seed):
    rng = np.random.default_rng(seed)
    v = np.cumsum(rng.normal(0, 0.05, (steps, n)), axis=0)          # rad/s, a random smooth velocity
    v[steps // 3: steps // 3 + 300, 0] = 0.0                          # joint 1 at standstill for 0.3 s
    q = np.cumsum(v * 1e-3, axis=0)
    return q, v, rng.normal(0, 2.0, (steps, n))


@pytest.mark.parametrize("robot", ROBOTS)
def test_composite_filter_c_equals_python(robot):
    m = load_model(robot)
    c, py = FilteredPrediction(m, 1e-3, use_c=True), FilteredPrediction(m, 1e-3, use_c=False)
    assert c._cprep is not None and py._cprep is None
    q, _, tau = _walk(m.n, 2500, 1)
    for k in range(len(q)):
        assert c.update(q[k], tau[k]) == py.update(q[k], tau[k])
        assert c.ready == py.ready
        for name in ("W", "tau_f", "p1", "w2", "n1", "n2", "t1", "s1", "s2"):
            a, b = getattr(c, name), getattr(py, name)
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * (np.abs(b).max() + 1e-300), err_msg=name)
        assert np.array_equal(c.valid, py.valid)
    assert c._k == py._k > 400
    assert not c.valid.all() and c.valid.any()       # the standstill made joint 1's rows invalid for a while


class _Traj:
    def __init__(self, q, v):
        self.q, self.qd, self.qdd = q[::10], v[::10], np.gradient(v[::10], axis=0) * 100.0


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("forgetting", [0.0, 0.5])
def test_composite_rls_c_equals_python(robot, forgetting):
    m = load_model(robot)
    q, v, _ = _walk(m.n, 2000, 2)
    traj, a0 = _Traj(q, v), m.nominal_base_params
    c = CompositeLS(m, traj, a0, 5e-3, forgetting=forgetting, use_c=True)
    py = CompositeLS(m, traj, a0, 5e-3, forgetting=forgetting, use_c=False)
    assert c._c is not None and py._c is None
    rng = np.random.default_rng(3)
    bounded = 0
    for k in range(300):
        W = rng.normal(0, 1.0, (m.n, m.p_b)) * (1.0 + 10.0 * (k % 7 == 0))
        e = rng.normal(0, 1.0, m.n)
        valid = None if k % 5 == 0 else rng.random(m.n) > 0.3
        if k % 37 == 0:
            valid = np.zeros(m.n, bool)                               # no valid row: no step
        gc, gp = c.update(W, e, valid).copy(), py.update(W, e, valid)
        np.testing.assert_allclose(gc, gp, rtol=1e-9, atol=1e-12 * (np.abs(gp).max() + 1e-300))
        np.testing.assert_allclose(c.P, py.P, rtol=1e-9, atol=1e-12 * np.abs(py.P).max())
        if valid is not None and not valid.any():
            assert not gc.any()
        bounded += bool(np.any(np.isclose(np.diag(c.P), c._p0_diag)))
    if forgetting:
        assert bounded > 0                                            # the prior bound was exercised


def _monitor(m, use_c, scaling, detector="residual", band=True, prefilter_s=None, also_momentum=False):
    rng = np.random.default_rng(0)
    cal = calibrate(rng.standard_normal((400, m.n)) * 0.5, m.name, "residual", None, m.base_param_names, 0.0,
                    noise_gain=np.full(m.n, 20.0) if scaling else None)
    opt = MonitorOptions(detector=detector, k=3.0, persistence_s=5e-3, reversal_band=band, k_suspect=2.0,
                         antimasking=True, inertia_scaling=scaling, kd=np.full(m.n, 10.0), lam=np.full(m.n, 5.0),
                         stuck_travel=np.inf, prefilter_s=prefilter_s, also_momentum=also_momentum)
    a = m.nominal_base_params.copy()
    return Monitor(m, cal, opt, a_hat=a, use_c=use_c), a


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("scaling", [False, True])
@pytest.mark.parametrize("held_kind", ["given", "causal", "all"])
def test_band_rule_c_equals_python(robot, scaling, held_kind):
    m = load_model(robot)
    (mc, ac), (mp, ap) = _monitor(m, True, scaling), _monitor(m, False, scaling)
    assert mc._crule is not None and mp._crule is None
    n, steps = m.n, 1500
    t = np.arange(steps) * 1e-3
    qd_des = 0.3 * np.sin(2 * np.pi * 0.7 * t[:, None] + np.arange(n))        # reversals on every joint
    qd_des[:, -1] = 0.0                                                        # the last joint held
    q_des = np.cumsum(qd_des * 1e-3, axis=0)
    rng = np.random.default_rng(4)
    qd = qd_des + rng.normal(0, 0.02, (steps, n))
    q = q_des + np.cumsum((qd - qd_des) * 1e-3, axis=0)
    tau = rng.normal(0, 0.5, (steps, n)) + np.where(t[:, None] > 1.0, 60.0, 0.0) * (np.arange(n) == 1)
    held = np.abs(qd_des) < 1e-3
    seen = {"suspicious": 0}
    for k in range(steps):
        h = {"given": held[k], "causal": None, "all": True}[held_kind]
        tau_d = np.zeros(n)
        sc = mc.update(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], np.zeros(n), tau_ref=tau_d, held=h)
        sp = mp.update(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], np.zeros(n), tau_ref=tau_d, held=h)
        assert sc.fault is None and sp.fault is None
        for f in ("alarm", "active", "detected_now", "freeze", "suspicious", "armed", "t_detect"):
            assert getattr(sc, f) == getattr(sp, f), (f, k)
        np.testing.assert_allclose(sc.threshold, sp.threshold, rtol=1e-12)
        assert np.array_equal(sc.joints, sp.joints)
        assert mc.rule.score == pytest.approx(mp.rule.score, rel=1e-12)
        seen["suspicious"] += sc.suspicious
        ac += 1e-4 * np.sin(k)                                                 # a live estimate moves
        ap += 1e-4 * np.sin(k)
    assert mc.status.alarm and seen["suspicious"] > 0                          # the collision was detected


@pytest.mark.parametrize("robot", ROBOTS)
def test_controller_state_in_one_copy_equals_five(robot, monkeypatch):
    """The controllers copy (q, qd, q_des, qd_des, qdd_des) into their fused step's input block at once
    (CFunction.leading_inputs); with the view refused (five copies, the reference) every output is the same,
    bit for bit, along a random walk; and the view aliases the five input buffers."""
    from armguard.runtime.control import controllers as C
    from armguard.runtime.model.cfunction import CFunction

    m = load_model(robot)
    n, p = m.n, m.p_b
    f = m.functions["adaptive_step"]
    head = f.leading_inputs(5)
    head[:] = np.arange(5 * n)
    assert all(np.array_equal(f.inputs[i], np.arange(i * n, (i + 1) * n)) for i in range(5))
    q, v, _ = _walk(n, 600, 4)
    a0 = m.nominal_base_params * 1.1
    outs = []
    for refuse in (False, True):
        if refuse:
            monkeypatch.setattr(CFunction, "leading_inputs", lambda self, k: None)
        ctrl = C.AdaptiveController(m, a0, np.full(n, 10.0), np.full(n, 5.0), np.full(p, 0.01), 1e-3)
        pd = C.PDFFController(m, a0, np.full(n, 100.0), np.full(n, 5.0), 1e-3)
        rows = []
        for k in range(len(q)):
            qd_des, qdd_des = v[k] * 0.9, np.gradient(v[:, 0])[k] * np.ones(n)
            for c in (ctrl, pd):
                tau_a, tau_d, s = c.step(q[k] + 1e-3, v[k], q[k], qd_des, qdd_des)
                rows.append(np.concatenate((tau_a, tau_d, s, c.a_hat)))
        outs.append(np.array(rows))
    assert np.array_equal(outs[0], outs[1])


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("scaling, detector, band, extra", [
    (False, "residual", True, ""), (True, "residual", True, ""), (False, "residual", False, ""),
    (False, "none", True, ""), (False, "momentum", True, ""), (True, "momentum", True, ""),
    (False, "residual", True, "pre"), (True, "residual", True, "mom"), (True, "residual", True, "pre+mom"),
    (False, "none", True, "pre+mom")])
@pytest.mark.parametrize("case", ["collision", "nan_q", "nan_ref", "stuck", "velocity"])
def test_fused_monitor_step_equals_the_unfused_sequence(robot, scaling, detector, band, extra, case):
    """control.native_monitor (fault checks + residual + threshold step in one C call) against Monitor.update's own
    sequence of C calls (the fused step refused), on the same stream: every Status field bit for bit at every
    sample, through a collision, a NaN position, a NaN reference torque (a residual fault), a frozen encoder and
    a velocity beyond the limit, for the residual detector (with and without the band, with the inertia
    scaling), "none" (eps only) and the momentum observer (FusedMomentum; its NaN case is a NaN torque); with
    the 8 ms prefilter and/or the observer alongside (FusedResidualX: status.r_mom too); and the fused step
    took most samples."""
    from armguard.runtime.control import native_monitor as F

    m = load_model(robot)
    kw = {"prefilter_s": 8e-3 if "pre" in extra else None, "also_momentum": "mom" in extra}
    (mf, af), (mu, au) = (_monitor(m, True, scaling, detector, band, **kw),
                          _monitor(m, True, scaling, detector, band, **kw))
    kind = F.FusedMomentum if detector == "momentum" else F.FusedResidualX if extra else F.FusedResidual
    for mon in (mf, mu):
        mon.opt.stuck_travel = 0.01
        mon.faults = type(mon.faults)(m, mon.opt)        # the options are read at construction
        if mon is mf:
            mon._fused = kind(mon)
    mu._fused = None
    assert mf._fused is not None
    calls = [0]
    real = mf._fused.update

    def counted(*a, **k):
        calls[0] += 1
        return real(*a, **k)

    mf._fused.update = counted
    n, steps = m.n, 1500
    t = np.arange(steps) * 1e-3
    qd_des = 0.3 * np.sin(2 * np.pi * 0.7 * t[:, None] + np.arange(n))
    qd_des[:, -1] = 0.0
    q_des = np.cumsum(qd_des * 1e-3, axis=0)
    rng = np.random.default_rng(5)
    qd = qd_des + rng.normal(0, 0.02, (steps, n))
    q = q_des + np.cumsum((qd - qd_des) * 1e-3, axis=0)
    tau = rng.normal(0, 0.5, (steps, n)) + np.where(t[:, None] > 1.0, 60.0, 0.0) * (np.arange(n) == 1)
    tau_ref = np.zeros((steps, n))
    held = np.abs(qd_des) < 1e-3
    k_bad = 1200
    if case == "nan_q":
        q[k_bad, 1] = np.nan
    elif case == "nan_ref" and detector != "momentum":
        tau_ref[k_bad, 2] = np.nan
    elif case == "nan_ref":                            # the observer's own input: a NaN torque
        tau[k_bad, 2] = np.nan
    elif case == "stuck":
        q[k_bad:, 0] = q[k_bad, 0]
        qd[k_bad + 1:, 0] = 0.0                        # the velocity derived from the frozen reading
    elif case == "velocity":
        qd[k_bad, 1] = 1e3
    for k in range(steps):
        h = held[k] if band else None
        sa = mf.update(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], np.zeros(n), tau_ref=tau_ref[k], held=h)
        sb = mu.update(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], np.zeros(n), tau_ref=tau_ref[k], held=h)
        for f in ("alarm", "active", "detected_now", "freeze", "suspicious", "armed", "t_detect", "fault", "t"):
            assert getattr(sa, f) == getattr(sb, f), (f, k)
        for f in ("threshold", "residual"):
            assert np.array_equal(getattr(sa, f), getattr(sb, f), equal_nan=True), (f, k)
        if "mom" in extra:
            assert np.array_equal(sa.r_mom, sb.r_mom, equal_nan=True), ("r_mom", k)
        assert np.array_equal(sa.joints, sb.joints), k
        assert np.array_equal(mf._q_prev, mu._q_prev) and mf._samples == mu._samples
        af += 1e-4 * np.sin(k)
        au += 1e-4 * np.sin(k)
    assert calls[0] > 900
    if case == "collision":
        assert mf.status.alarm == (detector != "none") and mf.status.fault is None
    else:
        assert mf.status.fault is not None
        assert mf.status.fault["kind"] == {"nan_q": "nonfinite_q", "stuck": "stuck", "velocity": "velocity_limit",
                                           "nan_ref": "nonfinite_tau" if detector == "momentum" else "residual"}[case]


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("law", ["composite_ls", "composite_gradient", "gradient"])
def test_controller_c_step_equals_the_python_step(robot, law, monkeypatch):
    """AdaptiveController.step between filtered samples in one C call (controllers._CtrlStep) against the Python
    step (the C step refused): tau_a, tau_d, s, tau_cmd, the estimate and the prediction statistics equal bit
    for bit at every step of 1.2 s (composite least squares: 238 filtered samples, 38 after the warm-up with RLS
    updates and the friction bounds' projection; the composite gradient law; the plain gradient law without a
    filter), with adaptation frozen for 0.2 s."""
    from armguard.runtime.bench import loop as BL
    from armguard.runtime.control import controllers as C
    from armguard.runtime.scenarios.build import controller_for, trajectory_for

    m = load_model(robot)
    sc = BL._scenario(robot, 1.2)
    if law != "composite_ls":
        sc = sc.replace(controller={"initial": "nominal", "gamma_mode": "uniform", "gamma": 50.0, "kd_scale": 10.0,
                                    "composite": "none" if law == "gradient" else "gradient"})
    traj = trajectory_for(sc, m.spec, model=m)
    rng = np.random.default_rng(7)
    noise = rng.normal(0.0, 2e-4, traj.q.shape)
    runs = []
    for refuse in (False, True):
        if refuse:
            monkeypatch.setattr(C._CtrlStep, "bind", classmethod(lambda cls, ctrl: None))
        ctrl = controller_for(sc, m, traj)
        assert (ctrl._cstep is None) == refuse
        rows = []
        for k in range(len(traj.q)):
            q = traj.q[k] + noise[k]
            tau_a, tau_d, s = ctrl.step(q, traj.qd[k] + noise[k] * 50.0, traj.q[k], traj.qd[k], traj.qdd[k],
                                        adapt=not (500 <= k < 700))
            rows.append(np.concatenate((tau_a, tau_d, s, ctrl.tau_cmd, ctrl.a_hat, ctrl.pred_stats)))
        runs.append((np.array(rows), ctrl))
    assert np.array_equal(runs[0][0], runs[1][0])
    if law != "gradient":
        assert runs[0][1].prediction._k > 200 and runs[0][1].pred_stats[2] > 30
    assert not np.array_equal(runs[0][0][0, -m.p_b - 3:-3], runs[0][0][-1, -m.p_b - 3:-3])   # it adapted
