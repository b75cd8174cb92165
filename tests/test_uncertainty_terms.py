"""The threshold terms that follow the model's uncertainty (runtime/control/uncertainty.py): the payload's base
parameters against the closed form of a point mass (the position Jacobian of its point from the DH forward
kinematics, by central differences), the payload bound against every centre of mass within its radius, the
monitor's thresholds against the terms computed here, the C paths against the Python reference, and the rule
fields in a thresholds file."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from point_jacobian import jacobian as _jacobian

from armguard.runtime.control.calibration import CalibrationError, calibrate, load_calibration
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.control.thresholds import STRUCTURE, TERM_KEYS, check_rule
from armguard.runtime.control.uncertainty import payload_bound, payload_params
from armguard.runtime.model import load_model

ROBOTS = ("arm3", "ur5", "panda")


@pytest.mark.parametrize("robot", ROBOTS)
def test_payload_torque_is_the_point_mass_closed_form(robot):
    """Y(q, 0, qdd) payload_params(m, c) = J^T m (J qdd - g): gravity and the inertial part of a point mass at c
    (at rest, where the velocity terms vanish), J its position Jacobian; to finite-difference accuracy."""
    m = load_model(robot)
    rng = np.random.default_rng(3)
    g = np.asarray(m.spec.gravity, float)
    lim = m.spec.limits()
    for _ in range(5):
        q = rng.uniform(lim["q_min"], lim["q_max"]) * 0.8
        qdd = rng.normal(0.0, 2.0, m.n)
        c = rng.uniform(-0.1, 0.1, 3)
        mass = rng.uniform(0.5, 3.0)
        da = payload_params(m, mass, c)
        J = _jacobian(m.spec, q, c)
        ref = J.T @ (mass * (J @ qdd - g))
        tau = m.inverse_dynamics(q, np.zeros(m.n), qdd, da)
        np.testing.assert_allclose(tau, ref, atol=1e-6 * max(1.0, np.abs(ref).max()))
        np.testing.assert_allclose(m.inverse_dynamics(q, np.zeros(m.n), np.zeros(m.n), da), -J.T @ (mass * g),
                                   atol=1e-6 * max(1.0, np.abs(ref).max()))


@pytest.mark.parametrize("robot", ROBOTS)
def test_payload_bound_covers_every_centre_of_mass_within_the_radius(robot):
    """At rest the payload's torque is linear in its centre of mass, so the bound |tau_0| + sqrt(sum_j tau_j^2)
    holds for every c with |c| <= R (Cauchy-Schwarz), and it is tight: some c within R come close to it."""
    m = load_model(robot)
    rng = np.random.default_rng(4)
    lim = m.spec.limits()
    z = np.zeros(m.n)
    R, mass = 0.1, 1.5
    for _ in range(3):
        q = rng.uniform(lim["q_min"], lim["q_max"]) * 0.8
        bound = payload_bound(m, q, z, z, mass, R)
        best = np.zeros(m.n)
        for _ in range(300):
            c = rng.normal(size=3)
            c *= R * rng.uniform() ** (1 / 3) / np.linalg.norm(c)
            tau = np.abs(m.inverse_dynamics(q, z, z, payload_params(m, mass, c)))
            assert np.all(tau <= bound + 1e-9), (tau, bound)
            best = np.maximum(best, tau)
        big = bound > 0.05 * bound.max()
        assert np.all(best[big] >= 0.8 * bound[big])


def _opts(**kw):
    return MonitorOptions(detector="residual", k=3.0, persistence_s=5e-3, arm_after_s=0.05, stuck_travel=np.inf, **kw)


def _stream(m, steps=600, seed=7):
    n, lim = m.n, m.spec.limits()
    t = np.arange(steps) * 1e-3
    qd_des = 0.4 * np.sin(2 * np.pi * 0.5 * t[:, None] + np.arange(n))
    qdd_des = 0.4 * 2 * np.pi * 0.5 * np.cos(2 * np.pi * 0.5 * t[:, None] + np.arange(n))
    q_des = 0.5 * (lim["q_min"] + lim["q_max"]) + np.cumsum(qd_des * 1e-3, axis=0)
    qd = qd_des + np.random.default_rng(seed).normal(0, 0.01, (steps, n))
    return t, q_des, qd_des, qdd_des, q_des.copy(), qd


@pytest.mark.parametrize("robot", ("arm3", "panda"))
def test_monitor_threshold_is_k_sigma_plus_the_terms(robot):
    """status.threshold = k sigma + viscous |Fv^ qd| + coulomb |Fc^| + the payload bound at the desired state,
    computed here from the model, at every sample the terms were evaluated on (every gain_every samples); a
    residual between k sigma and that threshold is quiet with the terms and a collision without them."""
    m = load_model(robot)
    n = m.n
    cal = calibrate(np.random.default_rng(0).standard_normal((400, n)) * 0.2, m.name, "residual", None,
                    m.base_param_names, 0.0)
    sigma = np.asarray(cal.sigma)
    a = m.nominal_base_params.copy()
    terms = dict(viscous_margin=0.5, coulomb_margin=0.2, payload_kg=1.0, payload_radius=0.1)
    on, off = Monitor(m, cal, _opts(**terms), a_hat=a), Monitor(m, cal, _opts(), a_hat=a)
    names = m.base_param_names
    fv = a[[names.index(f"Fv{i + 1}") for i in range(n)]]
    fc = a[[names.index(f"Fc{i + 1}") for i in range(n)]]
    t, q_des, qd_des, qdd_des, q, qd = _stream(m)
    checked, e_prev = 0, None
    for k in range(len(t)):
        e = 0.5 * np.abs(fv * qd[k]) + 0.2 * np.abs(fc) + payload_bound(m, q_des[k], qd_des[k], qdd_des[k], 1.0, 0.1)
        r = np.asarray(cal.mu) + 3.0 * sigma + 0.5 * e          # above k sigma, below k sigma + e
        tau_ref = np.zeros(n)
        st = on.update(t[k], q[k], qd[k], r, q_des[k], qd_des[k], qdd_des[k], tau_ref=tau_ref)
        assert st.fault is None
        if k % on.opt.gain_every == 0 and st.armed and k > 2 * on.opt.gain_every:
            # the held value is max(e_k, 2 e_k - e_(k-1)): e_k itself where the terms do not grow
            held = np.maximum(e, 2 * e - e_prev)
            np.testing.assert_allclose(st.threshold, 3.0 * sigma + held, rtol=1e-9)
            checked += 1
        if k % on.opt.gain_every == 0:
            e_prev = e
        off.update(t[k], q[k], qd[k], r, q_des[k], qd_des[k], qdd_des[k], tau_ref=tau_ref)
    assert checked > 20
    assert not on.status.alarm and off.status.alarm


@pytest.mark.parametrize("robot", ("arm3", "panda"))
def test_terms_c_paths_equal_the_python_reference(robot):
    """With the terms on: the fused C step and the C threshold step (use_c) against the Python reference
    (use_c=False), through a collision, on a moving estimate: the same decisions, thresholds to round-off."""
    m = load_model(robot)
    n = m.n
    cal = calibrate(np.random.default_rng(1).standard_normal((400, n)) * 0.3, m.name, "residual", None,
                    m.base_param_names, 0.0)
    terms = dict(viscous_margin=0.5, coulomb_margin=0.2, payload_kg=1.0, adapt_margin=0.5, reversal_band=True)
    ac, ap = m.nominal_base_params.copy(), m.nominal_base_params.copy()
    mc, mp = Monitor(m, cal, _opts(**terms), a_hat=ac), Monitor(m, cal, _opts(**terms), a_hat=ap, use_c=False)
    assert mc._fused is not None and mp._fused is None and mp._crule is None
    t, q_des, qd_des, qdd_des, q, qd = _stream(m, 1500)
    rng = np.random.default_rng(2)
    tau = rng.normal(0, 0.3, (len(t), n)) + np.where(t[:, None] > 1.2, 80.0, 0.0) * (np.arange(n) == 1)
    held = np.zeros(n, bool)
    for k in range(len(t)):
        sc = mc.update(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], qdd_des[k], tau_ref=np.zeros(n), held=held)
        sp = mp.update(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], qdd_des[k], tau_ref=np.zeros(n), held=held)
        for f in ("alarm", "active", "detected_now", "armed", "t_detect"):
            assert getattr(sc, f) == getattr(sp, f), (f, k)
        np.testing.assert_allclose(sc.threshold, sp.threshold, rtol=1e-12, atol=1e-12)
        ac += 1e-4 * np.sin(k)
        ap += 1e-4 * np.sin(k)
    assert mc.status.alarm and 1.2 < mc.status.t_detect < 1.3


def test_fast_loop_with_the_terms_is_the_general_loop():
    """A simulated run whose calibration carries the terms (format 2): the fast loop (C tick, the terms in its
    every-gain_every-samples Python step) and the general loop give the same log, bit for bit."""
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    m = load_model("arm3")
    rule = {**STRUCTURE, "k": [3.0] * m.n, "k_contact": [2.0] * m.n, "payload_kg": 1.0, "coulomb_margin": 0.2,
            "adapt_margin": 0.5}
    cal = calibrate(np.random.default_rng(0).standard_normal((100, m.n)) * 0.3, m.name, "residual", None,
                    m.base_param_names, 0.2, rule=rule)
    sc = load_scenario("converge", robot_override="arm3").replace(
        duration=2.0, detector={"kind": "residual"}, reaction={"kind": "none"},
        plant={"payload": {"mass": 1.0, "attach_time": 1.0}})
    ref = simulate(sc, model=m, calibration=cal, fast_loop=False)
    res = simulate(sc, model=m, calibration=cal)
    assert res.fast_steps > 0.3 * len(res.t)
    for key in ("r", "threshold", "alarm", "q", "tau_a"):
        assert np.array_equal(ref.log[key], res.log[key], equal_nan=True), key
    k_sig = 3.0 * np.asarray(cal.sigma)
    assert np.all(res.log["threshold"][500:] > k_sig + 0.1)       # the payload term is on the thresholds


def test_rule_fields_in_a_thresholds_file(tmp_path):
    """The calibration's rule carries the terms; a file without them (written before them) still loads (the terms
    off); a negative payload or a zero window is refused naming the field."""
    n = 3
    assert all(k in STRUCTURE for k in TERM_KEYS) and STRUCTURE["viscous_margin"] > 0
    rule = {**STRUCTURE, "k": [3.0] * n, "k_contact": [2.0] * n, "payload_kg": 1.0}
    check_rule("thr.json", "rule", rule, n)
    old = {k: v for k, v in rule.items() if k not in TERM_KEYS}
    check_rule("thr.json", "rule", old, n)
    for key, bad in (("payload_kg", -1.0), ("viscous_margin", -0.1), ("adapt_window_s", 0.0)):
        with pytest.raises(CalibrationError) as e:
            check_rule("thr.json", "rule", {**rule, key: bad}, n)
        assert e.value.field == f"rule.{key}"
    m = load_model("arm3")
    cal = calibrate(np.random.default_rng(0).standard_normal((100, n)), "arm3", "residual", None,
                    m.base_param_names, 0.2, rule=old)
    path = tmp_path / "thr.json"
    cal.save(path)
    mon = Monitor(m, load_calibration(path, m, detector="residual"))
    assert mon._terms is None
    data = json.loads(path.read_text())
    data["rule"] = rule
    path.write_text(json.dumps(data))
    mon = Monitor(m, load_calibration(path, m, detector="residual"))
    assert mon._terms is not None and mon.opt.payload_kg == rule["payload_kg"]
    assert dataclasses.asdict(mon.opt)["coulomb_margin"] == rule["coulomb_margin"]


def test_calibrate_payload_option(tmp_path, capsys):
    """`armguard calibrate --payload KG` refuses a negative or non-finite mass before any simulation (exit 2,
    naming the option); with_payload sets the allowance in the rule and every section, nothing else."""
    from armguard.cli import main
    from armguard.runtime.control.thresholds import with_payload

    for bad in ("-1", "nan"):
        assert main(["calibrate", "arm3", "--payload", bad, "--out", str(tmp_path / "thr.json")]) == 2
        assert "--payload" in capsys.readouterr().err
    assert not (tmp_path / "thr.json").exists()
    m = load_model("arm3")
    rule = {**STRUCTURE, "k": [3.0] * m.n, "k_contact": [2.0] * m.n}
    cal = calibrate(np.ones((10, m.n)) + np.arange(10)[:, None], "arm3", "residual", None, m.base_param_names, 0.2,
                    rule=rule, sections={"momentum": {"mu": [0.0] * m.n, "sigma": [1.0] * m.n, "rule": rule}})
    two = with_payload(cal, 2.5)
    assert two.rule["payload_kg"] == 2.5 and two.sections["momentum"]["rule"]["payload_kg"] == 2.5
    assert {k: v for k, v in two.rule.items() if k != "payload_kg"} == {k: v for k, v in cal.rule.items()
                                                                        if k != "payload_kg"}
    assert with_payload(cal, None) is cal
    off = with_payload(cal, None, 0.0)                  # --payload-watch 0: the watch off, nothing else changed
    assert off.rule["payload_watch_kg"] == 0.0 and off.sections["momentum"]["rule"]["payload_watch_kg"] == 0.0
    assert off.rule["payload_kg"] == cal.rule["payload_kg"]
    for bad in ("-2", "inf"):
        assert main(["calibrate", "arm3", "--payload-watch", bad, "--out", str(tmp_path / "thr.json")]) == 2
        assert "--payload-watch" in capsys.readouterr().err
    assert not (tmp_path / "thr.json").exists()


def test_calibration_writes_the_terms_and_fits_k_without_them():
    """choose_rule (what `armguard calibrate` writes) carries the terms of STRUCTURE, and its k does not depend on
    them (they widen the rule for a plant that changes after calibration; the fit sees the calibrated plant)."""
    from armguard.runtime.control.thresholds import choose_rule

    rng = np.random.default_rng(5)
    segs = [(rng.standard_normal((20000, 2)) * [0.1, 0.3], None) for _ in range(2)]
    a = choose_rule(segs, 1e-3, structure={**STRUCTURE, "reversal_band": False}, boot=20)
    b = choose_rule(segs, 1e-3, structure={**STRUCTURE, "reversal_band": False, "payload_kg": 3.0,
                                           "viscous_margin": 2.0}, boot=20)
    assert all(a["rule"][k] == STRUCTURE[k] for k in TERM_KEYS)
    assert b["rule"]["payload_kg"] == 3.0 and a["rule"]["k"] == b["rule"]["k"]
