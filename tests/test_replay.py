"""A replayed log runs the same monitor as the loop; injected contacts; irregular stamps."""

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.control.calibration import calibrate
from armguard.runtime.control.monitor import MonitorOptions
from armguard.runtime.logs.inject import Injection, contact_torque, inject, parse_injection
from armguard.runtime.logs.io import RobotLog, degrade, read_log, run_log, write_log
from armguard.runtime.logs.replay import replay, run_monitor
from armguard.runtime.logs.signals import gap_limit
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


def _scenario(detector, **over):
    sc = load_scenario("cup").replace(
        duration=2.0, obstacles=(), seed=4,
        trajectory={"kind": "fourier", "period": 4.0, "amplitude": 0.4, "candidates": 1},
        controller={"initial": "true"},
        detector={"kind": detector, "reversal_band": False, "inertia_scaling": False, **over},
        events=({"shape": "step", "link": 3, "magnitude": 15.0, "direction": [0, 0, -1], "point": [-0.1, 0, 0],
                 "start": 1.2, "duration": 0.5},))
    return sc


def _cal(model, detector):
    r = np.random.default_rng(0).standard_normal((500, model.n)) * 0.3
    return calibrate(r, model.name, detector, None, model.base_param_names, 0.2)


@pytest.mark.parametrize("detector", ["momentum", "residual"])
def test_replay_of_simulated_log_equals_in_loop_detector(arm3, detector, tmp_path):
    sc = _scenario(detector)
    cal = _cal(arm3, detector)
    res = simulate(sc, model=arm3, calibration=cal)
    assert res.detected and res.fault is None
    path = write_log(tmp_path / "run.npz", run_log(res))          # through the file format
    log = read_log(path, n=arm3.n)
    R, T, A, mon, _ = run_monitor(log, arm3, res.monitor_options, cal, a_hat=res.a_monitor)
    k = len(R)
    assert k == len(res.t)
    assert np.array_equal(R, res.log["r"][:k])                    # bit for bit
    assert np.array_equal(A, res.log["alarm"][:k])
    assert mon.status.t_detect + res.dt == pytest.approx(res.t_detect, abs=1e-12)


def test_injected_contact_detected_with_the_expected_delay(arm3):
    """Momentum observer (first order, K_O = 50 1/s) on a contact-free simulated log; a 30 N step at link 3.
    Expected delay: the first joint whose r_i = tau_ext,i (1 - exp(-K t)) leaves mu_i +- k_i sigma_i, plus
    the persistence (3 ms)."""
    sc = _scenario("none").replace(events=(), duration=3.0, plant={"perturb": False})  # plant = nominal
    res = simulate(sc, model=arm3)
    log = run_log(res)
    inj = Injection(link=3, force=30.0, start=2.0, duration=0.3, direction="z")
    opts = MonitorOptions(detector="momentum", k=[4.0, 3.0, 3.0], persistence_s=3e-3, observer_gain=50.0)
    out = replay(log, arm3, opts, a_hat=res.a_monitor, calibrate_until=1.5, injections=[inj])
    s = out.summary
    assert s["false_alarms"] == 0
    (hit,) = s["injections"]
    assert hit["detected"]
    k0 = np.searchsorted(log.t, 2.0)
    step = contact_torque(arm3.spec, log.q[k0], 3, [0, 0, 30.0])
    mu, thr = np.array(out.calibration.mu), np.array(out.calibration.sigma) * np.array([4.0, 3.0, 3.0])
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(np.abs(step) > thr, (thr + np.sign(step) * mu) / np.abs(step), np.nan)
        expect = np.nanmin(-np.log(1 - frac) / 50.0) * 1e3 + 3.0
    assert hit["delay_ms"] == pytest.approx(expect, abs=3.0)


def test_irregular_stamps_and_gaps(arm3):
    """Gaps up to 9 ms and 20 us jitter: dt is taken from the stamps, so the momentum observer's integral
    stays right (a fixed dt would accumulate the missing time as a torque error) and nothing fires; the
    gaps shift the residual by about one sigma at most."""
    sc = _scenario("none").replace(events=(), duration=3.0, plant={"perturb": False})  # plant = nominal
    res = simulate(sc, model=arm3)
    log = degrade(run_log(res), seed=1, gaps_per_s=20.0)
    dts = np.diff(log.t)
    assert np.median(dts) == pytest.approx(1e-3, abs=1e-5) and dts.max() > 5e-3
    opts = MonitorOptions(detector="momentum", k=[4.0, 3.0, 3.0], persistence_s=3e-3, dt0=1e-3)
    out = replay(log, arm3, opts, a_hat=res.a_monitor, calibrate_until=1.0)
    assert out.fault is None and out.summary["false_alarms"] == 0
    # against the residual of the complete log at the same samples: the gaps shift it by a fraction of sigma
    full = run_log(res)
    R_full = run_monitor(full, arm3, opts, None, a_hat=res.a_monitor)[0]
    R_gap, _, _, mon, _ = run_monitor(log, arm3, opts, None, a_hat=res.a_monitor)
    assert mon.status.fault is None and len(R_gap) == len(log.t)
    idx = np.rint((log.t - full.t[0]) / 1e-3).astype(int)
    after = log.t > 0.5
    diff = np.abs(R_gap - R_full[idx])[after].max(axis=0)
    sigma = R_full[full.t > 0.5].std(axis=0)
    assert np.all(diff < 1.5 * sigma), (diff, sigma)    # measured: 0.73-1.15 sigma


def test_inject_is_jacobian_transpose(arm3):
    """J^T F by finite differences of the link frame's position: tau = (d p_L / d q)^T F."""
    from armguard.sim.kinematics import forward_kinematics

    q = np.array([0.3, -0.5, 0.8])
    F = np.array([1.0, -2.0, 3.0])
    J = np.zeros((3, arm3.n))
    for j in range(arm3.n):
        dq = np.zeros(arm3.n)
        dq[j] = 1e-6
        hi, lo = forward_kinematics(arm3.spec, q + dq)[3], forward_kinematics(arm3.spec, q - dq)[3]
        J[:, j] = (hi[:3, 3] - lo[:3, 3]) / 2e-6
    np.testing.assert_allclose(contact_torque(arm3.spec, q, 3, F), J.T @ F, atol=1e-6)
    log = RobotLog(t=np.arange(5) * 1e-3, q=np.tile(q, (5, 1)), qd=np.zeros((5, 3)), tau=np.zeros((5, 3)))
    tau, ext = inject(log, arm3.spec, [Injection(3, 10.0, 1e-3, 2e-3, "y")])
    assert np.all(ext[[0, 3, 4]] == 0) and np.allclose(ext[1], contact_torque(arm3.spec, q, 3, [0, 10.0, 0]))
    assert parse_injection("link=2,force=5,start=1,duration=0.1,direction=z", 3) == Injection(2, 5.0, 1.0, 0.1, "z")
    for bad in ("link=9,force=5,start=1", "link=1,force=5", "link=1,force=5,start=1,direction=w", "lnk=1"):
        with pytest.raises(Exception) as e:
            parse_injection(bad, 3)
        assert type(e.value).__name__ == "InputError"


def test_replay_cli_and_bad_logs(arm3, tmp_path, capsys):
    sc = _scenario("none").replace(events=(), duration=2.0)
    res = simulate(sc, model=arm3)
    log = degrade(run_log(res), seed=2)
    write_log(tmp_path / "log.csv", log)
    back = read_log(tmp_path / "log.csv", n=3)
    np.testing.assert_array_equal(back.q, log.q)
    out = tmp_path / "rep"
    assert main(["replay", str(tmp_path / "log.csv"), "--robot", "arm3", "--out", str(out), "--calibrate-until",
                 "1.0", "--inject", "link=3,force=40,start=1.5,duration=0.2,direction=z", "--no-plots"]) == 0
    import json

    s = json.loads((out / "summary.json").read_text())
    assert s["injections"][0]["detected"] and s["false_alarms"] == 0 and len(s["residual_sigma_Nm"]) == 3
    # through the 8 ms prefilter the quiet log's residual sigma falls on every joint (the fast C path, which has
    # no prefilter, must not be taken: it was, before this test). With the fixed paper k the lower sigma exposes
    # the slow model error of this log (measured: 14 false alarms), which is why the benchmark calibrates k too
    assert main(["replay", str(tmp_path / "log.csv"), "--robot", "arm3", "--out", str(tmp_path / "rep8"),
                 "--calibrate-until", "1.0", "--no-plots", "--prefilter-ms", "8"]) == 0
    s8 = json.loads((tmp_path / "rep8" / "summary.json").read_text())
    assert all(a < 0.5 * b for a, b in zip(s8["residual_sigma_Nm"], s["residual_sigma_Nm"]))
    assert main(["replay", str(tmp_path / "log.csv"), "--robot", "arm3", "--out", str(tmp_path / "rep9"),
                 "--calibrate-until", "1.0", "--prefilter-ms", "-1"]) == 2
    assert "--prefilter-ms" in capsys.readouterr().err and not (tmp_path / "rep9").exists()
    (tmp_path / "bad.csv").write_text("t,q1,q2,q3,tau1,tau2,tau3\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n")
    assert main(["replay", str(tmp_path / "bad.csv"), "--robot", "arm3", "--out", str(tmp_path / "x")]) == 2
    assert "strictly increasing" in capsys.readouterr().err
    (tmp_path / "bad2.csv").write_text("t,q1,q2,tau1,tau2,tau3\n0,0,0,0,0,0\n")
    assert main(["replay", str(tmp_path / "bad2.csv"), "--robot", "arm3", "--out", str(tmp_path / "x")]) == 2


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")   # the overflow cases, on purpose
@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
@pytest.mark.parametrize("fault", ["none", "nan", "limit", "jump", "stamp", "overflow", "overflow_unchecked"])
def test_batched_replay_equals_sample_by_sample_monitor(arm3, fault):
    """run_monitor's batch path (vectorised stateless checks, the observer's terms in one C loop) gives the
    streaming Monitor's residuals, thresholds, alarms and fault bit for bit, also when a fault stops it."""
    from armguard.runtime.control.monitor import Monitor

    rng = np.random.default_rng(4)
    N, n = 1500, arm3.n
    t = np.arange(N) * 1e-3 + rng.normal(0, 2e-5, N)
    q = 0.3 * np.sin(np.outer(t, [0.7, 1.1, 1.6]))
    qd = 0.3 * np.array([0.7, 1.1, 1.6]) * np.cos(np.outer(t, [0.7, 1.1, 1.6])) + rng.normal(0, 0.01, (N, n))
    tau = rng.normal(0, 0.5, (N, n)) + 2.0
    tau[900:950, 1] += 30.0                         # a contact, so alarms happen
    if fault == "nan":
        q[1000, 2] = np.nan
    elif fault == "limit":
        qd[1000, 0] = 1e3
    elif fault == "jump":
        q[1000:, 1] += 0.05
    elif fault == "stamp":
        t[1000] = t[999]
    elif fault.startswith("overflow"):             # finite inputs, an observer residual that overflows to inf
        tau[1000, 1] = 1e12
    log = RobotLog(t=t, q=q, qd=qd, tau=tau, path="<test>")
    opts = MonitorOptions(detector="momentum", dt0=1e-3, k=3.0,
                          observer_gain=1e298 if fault.startswith("overflow") else 50.0,
                          check_faults=fault != "overflow_unchecked")
    R, T, A, mon, _ = run_monitor(log, arm3, opts)
    ref = Monitor(arm3, None, opts)
    rows = []
    for k in range(N):
        st = ref.update(t[k], q[k], qd[k], tau[k])
        if st.fault is not None:
            break
        rows.append((st.residual.copy(), st.threshold.copy(), st.active))
    assert len(R) == len(rows)
    assert np.array_equal(R, np.array([r[0] for r in rows]), equal_nan=True)
    assert np.array_equal(T, np.array([r[1] for r in rows]))
    assert np.array_equal(A, np.array([r[2] for r in rows]))
    assert mon.status.fault == ref.status.fault
    assert (fault in ("none", "overflow_unchecked")) == (mon.status.fault is None)
    assert fault != "overflow" or mon.status.fault["kind"] == "residual"
    assert A.any() or fault.startswith("overflow")
    _same_state(mon, ref)


def _same_state(mon, ref):
    """The monitor after the batch path is in the streaming monitor's state (so a caller can go on)."""
    a, b = mon.status.as_dict(), ref.status.as_dict()
    assert np.array_equal(a.pop("residual"), b.pop("residual"), equal_nan=True) and a == b
    assert mon.status.armed == ref.status.armed and mon.status.detected_now == ref.status.detected_now
    for a, b in ((mon.observer.integral, ref.observer.integral), (mon.observer.p0, ref.observer.p0),
                 (mon.rule.held, ref.rule.held), (mon.rule.over, ref.rule.over), (mon._q_prev, ref._q_prev),
                 (mon.faults._integral_qd, ref.faults._integral_qd)):
        assert np.array_equal(a, b, equal_nan=True), (a, b)
    assert (mon._t_prev, mon._t0, mon.rule._hmax, mon.rule.detected, mon._samples) == \
        (ref._t_prev, ref._t0, ref.rule._hmax, ref.rule.detected, ref._samples)


@pytest.mark.parametrize("case", ["none", "drift", "jump_before_anchor", "jump_at_anchor", "jump_after_anchor",
                                  "stuck", "gap"])
def test_batched_consistency_and_stuck_checks_equal_streaming(arm3, case):
    """The consistency integral run ahead over the log (`FaultCheck.batch_ok`) and the stuck check kept per
    sample give the streaming Monitor's fault (kind, joint, stamp) and residuals bit for bit, with a desired
    trajectory given, gaps in the stamps and faults at and between the integral's re-anchors."""
    from armguard.runtime.control.monitor import Monitor

    rng = np.random.default_rng(11)
    N, n = 2500, arm3.n
    t = np.arange(N) * 1e-3 + rng.normal(0, 2e-5, N)
    w = np.array([0.7, 1.1, 1.6])
    q = 0.3 * np.sin(np.outer(t, w))
    qd = 0.3 * w * np.cos(np.outer(t, w)) + rng.normal(0, 0.01, (N, n))
    q_des, qd_des, qdd_des = q.copy(), 0.3 * w * np.cos(np.outer(t, w)), -0.3 * w**2 * np.sin(np.outer(t, w))
    tau = rng.normal(0, 0.5, (N, n)) + 2.0
    if case == "drift":                          # a slow disagreement: fails inside a window, not at a jump
        q[1300:, 2] += np.linspace(0.0, 0.2, N - 1300)
    elif case.startswith("jump"):
        t = np.arange(N) * 1e-3                  # the 0.2 s windows re-anchor at sample 1402 (1.402 s)
        q[{"jump_before_anchor": 1401, "jump_at_anchor": 1402, "jump_after_anchor": 1403}[case]:, 0] += 0.05
    elif case == "stuck":
        q[1200:, 1] = q[1200, 1]
        qd[1200:, 1] = 0.0
    elif case == "gap":
        keep = np.ones(N, bool)
        keep[700:760] = False                    # 60 ms without samples
        t, q, qd, tau = t[keep], q[keep], qd[keep], tau[keep]
        q_des, qd_des, qdd_des = q_des[keep], qd_des[keep], qdd_des[keep]
    log = RobotLog(t=t, q=q, qd=qd, tau=tau, q_des=q_des, qd_des=qd_des, qdd_des=qdd_des, path="<test>")
    opts = MonitorOptions(detector="momentum", dt0=1e-3, k=3.0)
    R, T, A, mon, _ = run_monitor(log, arm3, opts)
    ref = Monitor(arm3, None, opts)
    rows = []
    lim = gap_limit(t)
    for k in range(len(t)):
        if k and t[k] - t[k - 1] > lim:            # a gap: replay restarts the monitor there (a new segment)
            ref.restart()
        st = ref.update(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], qdd_des[k])
        if st.fault is not None:
            break
        rows.append(st.residual.copy())
    assert mon.status.fault == ref.status.fault
    expect = {"none": None, "gap": None, "drift": "consistency", "jump_before_anchor": "consistency",
              "jump_at_anchor": "consistency", "jump_after_anchor": "consistency", "stuck": "stuck"}[case]
    assert (None if mon.status.fault is None else mon.status.fault["kind"]) == expect
    assert len(R) == len(rows) and np.array_equal(R, np.array(rows))
    _same_state(mon, ref)


@pytest.mark.parametrize("split", [1, 150, 1401, 1402, 1403, 1700, 1720])
def test_consistency_state_after_a_batch_continues_streaming(arm3, split):
    """batch_ok over the first `split` samples leaves the integral's state as streaming would: checking the
    rest sample by sample then finds the same fault at the same sample as checking all of them streaming."""
    from armguard.runtime.control.faultcheck import FaultCheck

    rng = np.random.default_rng(5)
    N, n = 2000, arm3.n
    t = np.arange(N) * 1e-3
    qd = rng.normal(0, 0.3, (N, n))
    q = np.cumsum(qd * 1e-3, axis=0)
    q[1650:, 2] += np.linspace(0.0, 0.1, N - 1650)   # a ramp: crosses consistency_max mid-window (~1.75 s)
    tau, a_hat = np.zeros((N, n)), arm3.nominal_base_params

    def stream(fc, ks):
        for k in ks:
            dt = 1e-3 if k == 0 else t[k] - t[k - 1]
            f = fc.check(t[k], dt, q[k], qd[k], tau[k], a_hat, None, None, q[k - 1] if k else None)
            if f is not None:
                return k, f
        return None

    opts = MonitorOptions()
    whole = stream(FaultCheck(arm3, opts), range(N))
    fc = FaultCheck(arm3, opts)
    assert fc.batch_ok(t[:split], q[:split], qd[:split], tau[:split], a_hat) == split
    assert stream(fc, range(split, N)) == whole
    assert whole is not None and whole[1][0] == "consistency" and whole[0] > 1720
