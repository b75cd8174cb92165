"""The payload watch (runtime/control/payload_watch.py): its fit against the closed form of a point mass (the
position Jacobian of its point from the DH forward kinematics, by central differences; independent of the
generated dynamics), what it refuses (a horizontal contact at the flange, a load beyond its bound), its following
fit against a friction drift's closed form (within the share it allows, and beyond it), and in the closed loop: a
1 kg load picked up mid-run on a calibrated arm raises no alarm with the watch and does without it, while a
contact during the change is still detected."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from point_jacobian import jacobian as _jacobian

from armguard.runtime.control.payload_watch import PayloadWatch
from armguard.runtime.model import load_model

ROBOTS = ("arm3", "ur5", "panda")


def _state(m, rng):
    lim = m.spec.limits()
    return rng.uniform(lim["q_min"], lim["q_max"]) * 0.8


def _load_torque(m, q, mass, c):
    """The static torque of a point mass at c (last DH frame): -J^T m g."""
    return -_jacobian(m.spec, q, c).T @ (mass * np.asarray(m.spec.gravity, float))


@pytest.mark.parametrize("robot", ROBOTS)
def test_a_load_within_the_bounds_is_explained_and_its_mass_found(robot):
    m = load_model(robot)
    rng = np.random.default_rng(5)
    w = PayloadWatch(m, 3.0, 0.1)
    z = np.zeros(m.n)
    for sign in (1.0, -1.0):                     # picked up, and put down after the estimate had absorbed it
        for _ in range(4):
            q = _state(m, rng)
            c = rng.uniform(-0.05, 0.05, 3)
            tau = sign * _load_torque(m, q, 1.2, c)
            thr = np.full(m.n, 0.02 * max(np.abs(tau).max(), 1.0))
            assert w.explains(tau, z, thr, q, z, z)
            assert w.mass_kg == pytest.approx(sign * 1.2, rel=0.05)


@pytest.mark.parametrize("robot", ROBOTS)
def test_a_horizontal_contact_and_a_heavy_load_are_not(robot):
    m = load_model(robot)
    rng = np.random.default_rng(6)
    w = PayloadWatch(m, 3.0, 0.1)
    z = np.zeros(m.n)
    g = np.asarray(m.spec.gravity, float)
    horizontal = np.cross(g, [1.0, 0.0, 0.0] if abs(g[0]) < abs(g).max() else [0.0, 1.0, 0.0])
    horizontal /= np.linalg.norm(horizontal)
    refused = {"contact": 0, "heavy": 0}
    for _ in range(6):
        q = _state(m, rng)
        # 60 N along a horizontal direction at the flange
        J = _jacobian(m.spec, q, np.zeros(3))
        cases = {"contact": J.T @ (60.0 * horizontal),
                 "heavy": _load_torque(m, q, 6.0, np.zeros(3))}
        for name, tau in cases.items():
            thr = np.full(m.n, 0.02 * max(np.abs(tau).max(), 1.0))
            refused[name] += not w.explains(tau, z, thr, q, z, z)
    # a configuration can make a case look like a load (e.g. the flange's axis along gravity); most cannot
    assert refused["contact"] >= 5 and refused["heavy"] == 6, refused


def test_the_fit_is_the_generated_dynamics_of_the_load():
    """G theta from the generated inverse dynamics equals the point-mass closed form, with inertial terms."""
    m = load_model("panda")
    rng = np.random.default_rng(7)
    w = PayloadWatch(m, 3.0, 0.1)
    q, qdd = _state(m, rng), rng.normal(0.0, 2.0, m.n)
    c, mass = np.array([0.01, -0.02, 0.05]), 1.5
    J = _jacobian(m.spec, q, c)
    ref = J.T @ (mass * (J @ qdd - np.asarray(m.spec.gravity, float)))
    G = w.regressor(q, np.zeros(m.n), qdd)
    got = G @ np.r_[mass, mass * c]
    # the point mass's own inertia about the frame origin (m |c|^2) is left out of G: first order in c
    np.testing.assert_allclose(got, ref, atol=mass * (c @ c) * np.abs(qdd).max() * 3 + 1e-6)


def _friction_torque(m, a, qd, dv, dc):
    """The closed form of a friction drift: joint i's torque changes by dv_i Fv^_i qd_i + dc_i Fc^_i sgn(qd_i),
    sgn(x) = tanh(x / 0.01 rad/s) (derive/regressor.py's smooth sign), Fv^, Fc^ read from the estimate a."""
    names = m.base_param_names
    fv = np.array([a[names.index(f"Fv{i + 1}")] for i in range(m.n)])
    fc = np.array([a[names.index(f"Fc{i + 1}")] for i in range(m.n)])
    return dv * fv * qd + dc * fc * np.tanh(qd / 0.01)


def _follow(w, m, a, dv, dc, thr, seconds=1.0, dt=1e-3):
    """Feed the following fit `seconds` of a friction drift (dv, dc) along a motion whose velocities change sign;
    returns the largest corrected residual over the last 0.2 s in threshold units, and explained()."""
    t = np.arange(0.0, seconds, dt)
    ph = np.arange(m.n) * 0.7
    q0 = _state(m, np.random.default_rng(9))
    z = np.zeros(m.n)
    w.regressor(q0, z, z)
    w.mass_kg = 0.0
    w.start(0.0, a, thr, np.zeros(m.n, bool))
    worst = 0.0
    for tk in t:
        q = q0 + 0.3 * np.sin(2 * np.pi * 1.3 * tk + ph)
        qd = 0.3 * 2 * np.pi * 1.3 * np.cos(2 * np.pi * 1.3 * tk + ph)
        rc = w.correct(_friction_torque(m, a, qd, dv, dc), z, thr, q, qd, z, dt, False, tk)
        if tk > seconds - 0.2:
            worst = max(worst, float(np.max(np.abs(rc) / thr)))
    return worst, w.explained()


@pytest.mark.parametrize("robot", ("arm3", "puma560"))
def test_a_friction_drift_within_its_share_is_followed_and_beyond_it_not(robot):
    """The following fit, over a motion whose velocities reverse, takes a friction drift of up to its share (half
    of each coefficient) out of the residual; without the friction columns, or for a drift of 120 % on one joint,
    it cannot."""
    m = load_model(robot)
    a = m.nominal_base_params
    rng = np.random.default_rng(8)
    dv, dc = rng.uniform(-0.45, 0.45, m.n), rng.uniform(-0.45, 0.45, m.n)
    thr = 0.05 * np.abs(_friction_torque(m, a, np.ones(m.n), np.full(m.n, 0.5), np.full(m.n, 0.5)))
    worst, share = _follow(PayloadWatch(m, 3.0, 0.1, a, 0.5), m, a, dv, dc, thr)
    assert worst < 1.0 and share > 0.95, (worst, share)
    worst, share = _follow(PayloadWatch(m, 3.0, 0.1), m, a, dv, dc, thr)
    assert worst > 1.0, (worst, share)
    dc2 = dc.copy()
    dc2[0] = 1.2
    worst, share = _follow(PayloadWatch(m, 3.0, 0.1, a, 0.5), m, a, dv, dc2, thr)
    assert worst > 1.0, (worst, share)


@pytest.mark.slow
def test_a_load_picked_up_mid_run_is_followed_and_a_contact_during_it_detected(tmp_path):
    """planar2, calibrated by `armguard calibrate`; 40 s of the identify motion with friction +30 % and Stribeck
    and a 1 kg load at 20 s: 0 alarm episodes with the watch, some without; a 60 N pulse 0.5 s and one 5 s after
    the load's attachment, on the middle link, are detected."""
    from armguard.cli import main as cli
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    m = load_model("planar2")
    out = tmp_path / "thr.json"
    assert cli(["-q", "calibrate", "planar2", "--out", str(out)]) in (0, None)
    cal = load_calibration(out, m, detector="residual")
    assert cal.rule["payload_watch_kg"] > 0

    def run(cal, events=()):
        sc = load_scenario("identify", robot_override="planar2").replace(
            duration=40.0, seed=7, controller={"initial": "calibrated"}, detector={"kind": "residual"},
            reaction={"kind": "none"}, events=tuple(events),
            plant={"friction_scale_v": 1.3, "friction_scale_c": 1.3, "stribeck": 1.5,
                   "payload": {"mass": 1.0, "com": [0.0, 0.0, 0.05], "attach_time": 20.0}})
        res = simulate(sc, model=m, calibration=cal, record=True)
        a = res.log["alarm"]
        return res.t[np.flatnonzero(a & ~np.r_[False, a[:-1]])]

    assert len(run(cal)) == 0
    off = dataclasses.replace(cal, rule={**cal.rule, "payload_watch_kg": 0.0})
    assert len(run(off)) > 0
    pulses = [{"shape": "pulse", "link": 1, "magnitude": 60.0, "direction": [1.0, 0.0, 0.0], "start": s,
               "duration": 0.06} for s in (20.5, 25.0)]
    ep = run(cal, pulses)
    for p in pulses:
        assert any(p["start"] <= e < p["start"] + 0.26 for e in ep), (p["start"], ep)


def test_a_held_load_is_handed_over_through_its_onset_then_the_adaptation_resumes():
    """A change confirmed as a load of at least HOLD_MIN_KG: its estimate a0 + da(s theta) at every sample of the
    onset with the adaptation frozen, s ramping from 0 to 1 over RAMP_S from the first handover (bumpless), once
    more at the first sample past it, then nothing (the adaptation runs); dropping it afterwards takes back only
    what was handed over, not what the adaptation learnt since."""
    from armguard.runtime.control.payload_watch import DECIDE_S, ONSET_S, RAMP_S
    from armguard.runtime.control.uncertainty import payload_params

    m = load_model("arm3")
    a0 = m.nominal_base_params.copy()
    w = PayloadWatch(m, 3.0, 0.1, a0, 0.5)
    z = np.zeros(m.n)
    w.regressor(_state(m, np.random.default_rng(3)), z, z)
    w.mass_kg = 1.0
    w.start(0.0, a0, np.ones(m.n), np.zeros(m.n, bool))
    w.theta[:] = 0.0
    w.theta[0] = 1.0
    assert w.handover(0.1) is None                      # not decided yet
    w.confirm()
    assert w.hold and w.frozen
    expected = a0 + payload_params(m, 1.0)              # 1 kg at the last frame's origin
    np.testing.assert_allclose(w.estimate(), expected, atol=1e-12)
    assert not np.allclose(expected, a0)
    assert 0 < RAMP_S < ONSET_S - DECIDE_S
    ramp = ((DECIDE_S, 0.0), (DECIDE_S + 0.25 * RAMP_S, 0.25), (DECIDE_S + RAMP_S, 1.0), (ONSET_S - 1e-3, 1.0))
    for t, share in ramp:
        np.testing.assert_allclose(w.handover(t), a0 + share * (expected - a0), atol=1e-12)
        assert w.frozen
    w.take_back(a0)
    np.testing.assert_allclose(w.take_back(a0 + 1.0), a0)    # frozen: back to a0 itself
    np.testing.assert_allclose(w.handover(ONSET_S + 1e-3), expected, atol=1e-12)
    assert not w.frozen
    assert w.handover(ONSET_S + 2e-3) is None
    learnt = expected + 0.01
    np.testing.assert_allclose(w.take_back(learnt), a0 + 0.01)


def _following(m, e0=None):
    """A watch following a 1 kg change started at t = 0 with unit thresholds (e0: the start's residual); returns
    (watch, zeros (n,), thresholds (n,))."""
    w = PayloadWatch(m, 3.0, 0.1)
    z = np.zeros(m.n)
    w.regressor(_state(m, np.random.default_rng(4)), z, z)
    w.mass_kg = 1.0
    thr = np.ones(m.n)
    w.start(0.0, m.nominal_base_params, thr, np.zeros(m.n, bool), e0)
    return w, z, thr


def test_a_threshold_that_widens_is_not_a_pulse_that_ended():
    """fell(): the residual's fall is measured against the start's threshold. A residual that stays while the
    threshold widens (the friction band at a reversal) has not fallen; one that drops to noise has."""
    m = load_model("arm3")
    w, z, thr = _following(m)
    r = np.zeros(m.n)
    r[0] = 1.2
    rc = np.zeros(m.n)
    rc[0] = -1.5                                # the fit overshot: the corrected residual is the larger
    assert not w.fell(r, rc, z, thr)            # the peak
    assert not w.fell(r, rc, z, 6.0 * thr)      # the same residual, the threshold six times wider
    small = 0.1 * r
    assert w.fell(small, rc, z, thr)            # the residual itself fell


def test_a_swing_that_falls_back_to_the_start_is_not_a_pulse_that_ended():
    """fell(): a load's residual with a swing on top (a reversal's friction) that the fit took for more load falls
    back to the level of the start: nearer the start's residual than zero, so not a pulse that ended, although
    the overshot fit's corrected residual is the larger; a residual that falls to noise is."""
    m = load_model("arm3")
    e0 = np.zeros(m.n)
    e0[0] = 1.1
    w, z, thr = _following(m, e0)
    assert not w.fell(4.0 * e0, z, z, 4.0 * thr)          # the swing, the threshold widened with it
    rc = -0.6 * e0                                         # the fit took the swing for more load
    assert not w.fell(e0, rc, z, 1.2 * thr)                # back at the start's level
    assert w.fell(0.05 * e0, rc, z, thr)                   # the residual fell to noise


def test_while_following_the_level_is_raised_by_the_load_margin():
    """correct() keeps the fitted load's torque G theta (checked against the regressor times the unit mass's base
    parameters); judged() puts joint i beyond its threshold exactly where |e_i| > thr_i + LOAD_MARGIN |G theta|_i."""
    from armguard.runtime.control.payload_watch import LOAD_MARGIN
    from armguard.runtime.control.uncertainty import payload_params

    m = load_model("arm3")
    w, z, thr = _following(m)
    rng = np.random.default_rng(5)
    q, qd, qdd = _state(m, rng), rng.normal(size=m.n), rng.normal(size=m.n)
    w.theta[:] = 0.0
    w.theta[0] = 1.0
    w.correct(np.zeros(m.n), z, thr, q, qd, qdd, 1e-3, True, 5.0)    # past the onset, over: theta kept
    tau = m.regressor(q, qd, qdd) @ payload_params(m, 1.0)
    np.testing.assert_allclose(w.load_torque, tau, rtol=1e-9, atol=1e-12)
    big = np.abs(tau) > 1e-3
    assert big.any()
    for share, beyond in ((0.9, False), (1.1, True)):
        e = thr + share * LOAD_MARGIN * np.abs(tau)
        assert np.all((np.abs(w.judged(e, thr)) > thr)[big] == beyond)
        assert np.all((np.abs(w.judged(-e, thr)) > thr)[big] == beyond)
