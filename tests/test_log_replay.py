"""`armguard replay` on real-looking logs: gaps are segment boundaries, the calibration time actually used,
100 Hz like 1 kHz, labels and their scoring rule, per-sample output."""

import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.logs.commands import persistence_s
from armguard.runtime.logs.degrade import degrade_real, simulated_log
from armguard.runtime.logs.inject import Injection
from armguard.runtime.logs.io import write_log
from armguard.runtime.logs.replay import replay, run_monitor
from armguard.runtime.logs.scoring import alarm_episodes, score_labels
from armguard.runtime.model import load_model

OPTS = MonitorOptions(detector="momentum", k=[4.0, 3.0, 3.0], persistence_s=5e-3, dt0=1e-3)


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


@pytest.fixture(scope="module")
def run(arm3):
    return simulated_log("arm3", 8.0, seed=5, model=arm3)[0]


def _cut(log, t0, t1):
    return log.select((log.t < t0) | (log.t >= t1))


def test_gap_is_a_segment_boundary_not_a_fault(arm3, run):
    """A 0.5 s hole: no fault (the consistency check used to stop the replay there), the monitor restarts:
    the residuals after the gap are those of a replay of the second segment alone, bit for bit, and the rule
    re-arms arm_after_s after the segment's first sample (a 40 N contact right after the gap is not flagged
    before then, and is after)."""
    log = _cut(run, 3.0, 3.5)
    R, T, A, mon, _ = run_monitor(log, arm3, OPTS)
    assert mon.status.fault is None and len(R) == len(log.t)
    after = log.t >= 3.5
    R2 = run_monitor(log.select(after), arm3, OPTS)[0]
    assert np.array_equal(R[after], R2)
    # the old behaviour (one segment through the hole) faults on this log
    assert run_monitor(log, arm3, OPTS, segment_factor=1e9)[3].status.fault["kind"] == "consistency"
    inj = Injection(link=3, force=40.0, start=3.5, duration=0.6, direction="z")
    res = replay(log, arm3, OPTS, calibrate_until=2.5, injections=[inj])
    s = res.summary
    assert s["fault"] is None and s["segments"] == 2 and s["gaps"] == 1
    on = res.t[res.active]
    assert on[on >= 3.5].min() >= 3.5 + OPTS.arm_after_s - 1e-9
    assert s["injections"][0]["detected"] is False or s["injections"][0]["delay_ms"] >= 200.0 - 1e-6


def test_calibrated_on_says_the_time_used(arm3, run):
    """Calibration until 4 s with a hole [1.5, 2.0): used = (1.5 - 0.2) + (4.0 - 2.0 - 0.2) s."""
    log = _cut(run, 1.5, 2.0)
    s = replay(log, arm3, OPTS, calibrate_until=4.0).summary
    assert s["calibrated_until_s"] == pytest.approx(4.0)
    assert s["calibration_used_s"] == pytest.approx(1.3 + 1.8, abs=3e-3)
    assert s["calibration_samples"] == pytest.approx(3100, abs=3)


def test_100hz_log_works_like_1khz(arm3, run):
    """The same run every 10th sample: the momentum observer runs in time (its residual at the shared stamps
    stays within a fraction of the residual's own spread), the fast C path honours the stamps (equal to the
    streaming Monitor), and the rule's persistence is at least two samples."""
    slow = run.select(np.arange(0, len(run.t), 10))
    o100 = MonitorOptions(detector="momentum", k=[4.0, 3.0, 3.0], persistence_s=persistence_s(5e-3, 0.01), dt0=0.01)
    assert o100.persistence_s == pytest.approx(0.015) and persistence_s(5e-3, 1e-3) == pytest.approx(5e-3)
    R1 = run_monitor(run, arm3, OPTS)[0]
    R100, _, _, mon, _ = run_monitor(slow, arm3, o100)
    Rs = []
    ref = Monitor(arm3, None, o100)
    for k in range(len(slow.t)):
        Rs.append(ref.update(slow.t[k], slow.q[k], slow.qd[k], slow.tau[k]).residual.copy())
    assert np.array_equal(R100, np.array(Rs))
    shared = R1[::10][slow.t > 0.5]
    spread = shared.std(axis=0)
    assert np.all(np.abs(R100[slow.t > 0.5] - shared).mean(axis=0) < 0.35 * spread)
    # the inverse-dynamics residual's filter is in time too: bounded at 100 Hz
    oid = MonitorOptions(detector="id", dt0=0.01, persistence_s=0.015)
    Rid = run_monitor(slow, arm3, oid)[0]
    Rid1 = run_monitor(run, arm3, MonitorOptions(detector="id", dt0=1e-3))[0]
    assert np.all(np.abs(Rid[slow.t > 0.5]).max(axis=0) < 3 * np.abs(Rid1[run.t > 0.5]).max(axis=0))


def test_label_scoring_rule():
    """By hand: 10 ms steps; collisions [2.0, 2.3] and [5.0, 5.2] and [8.0, 8.1]."""
    t = np.arange(1000) * 0.01
    lab = ((t >= 2.0) & (t <= 2.3)) | ((t >= 5.0) & (t <= 5.2)) | ((t >= 8.0) & (t <= 8.1))
    act = np.zeros(1000, bool)
    act[(t >= 2.05) & (t < 2.1)] = True        # detects collision 1, delay 50 ms
    act[(t >= 2.6) & (t < 2.65)] = True        # within 1 s of the last active sample: the same episode
    act[(t >= 5.28) & (t < 5.3)] = True        # after the offset, within 0.1 s: detects collision 2 (280 ms)
    act[(t >= 7.95) & (t < 8.2)] = True        # starts 50 ms before collision 3: not false, does not detect it
    act[(t >= 9.5) & (t < 9.6)] = True         # a false alarm
    assert np.allclose(alarm_episodes(t, act), [2.05, 5.28, 7.95, 9.5])
    s = score_labels(t, act, lab.astype(float))
    assert (s["collisions"], s["detected"], s["false_alarms"]) == (3, 2, 1)
    assert s["delay_ms"]["median"] == pytest.approx(165.0) and s["false_alarm_times_s"] == pytest.approx([9.5])
    # per minute of label-0 time: each sample's step to the next
    assert s["false_alarms_per_min"] == pytest.approx(1 / (0.01 * (1000 - lab.sum() - 1) / 60.0))
    assert score_labels(t, act, lab.astype(float), t_from=6.0)["collisions"] == 1


def test_replay_labels_and_per_sample_output(arm3, run, tmp_path, capsys):
    """Contacts in the log (degrade_real) with their 0/1 column: `--labels collision` scores them; samples.npz
    holds every sample's residual, threshold, alarm; bad label columns are refused (exit 2)."""
    log = degrade_real(run, arm3.spec, 1000.0, seed=1, gaps=2, gap_min_s=0.05, gap_max_s=0.3,
                       contacts=[(5.0, 0.2, 3, 60.0, "z"), (6.5, 0.2, 3, 60.0, "-y")], keep_from_s=1.0)
    path = write_log(tmp_path / "log.npz", log)
    out = tmp_path / "rep"
    assert main(["replay", str(path), "--robot", "arm3", "--out", str(out), "--calibrate-until", "4",
                 "--labels", "collision", "--no-plots"]) == 0
    s = json.loads((out / "summary.json").read_text())
    lab = s["labelled"]
    assert set(lab) >= {"collisions", "detected", "false_alarms", "false_alarms_per_min", "delay_ms"}
    assert lab["collisions"] == 2 and lab["detected"] >= 1 and s["fault"] is None
    assert set(lab["delay_ms"]) == {"median", "p90"}
    z = np.load(out / "samples.npz")
    assert z["residual"].shape == (len(log.t), 3) and z["threshold"].shape == (len(log.t), 3)
    assert len(z["active"]) == len(z["t"]) == len(z["label"]) == len(z["segment"]) == len(log.t)
    assert np.allclose(z["t"][z["alarm_start"]], s["alarm_episodes_s"])
    assert s["segments"] == z["segment"].max() + 1
    # the log has q_des only: the paper's residual runs on qd_des, qdd_des differentiated per segment
    assert main(["replay", str(path), "--robot", "arm3", "--out", str(tmp_path / "res"), "--calibrate-until", "4",
                 "--detector", "residual", "--no-plots"]) == 0
    sr = json.loads((tmp_path / "res" / "summary.json").read_text())
    assert sr["derived_desired"] == ["qd_des", "qdd_des"] and sr["fault"] is None and sr["detector"] == "residual"
    assert main(["replay", str(path), "--robot", "arm3", "--out", str(tmp_path / "x"), "--labels", "nope"]) == 2
    assert "nope" in capsys.readouterr().err and not (tmp_path / "x").exists()
    bad = log.select(np.ones(len(log.t), bool))
    bad.extra = {"collision": 2.0 * log.extra["collision"]}
    p2 = write_log(tmp_path / "bad.npz", bad)
    assert main(["replay", str(p2), "--robot", "arm3", "--out", str(tmp_path / "y"), "--labels", "collision"]) == 2
    assert "only 0 and 1" in capsys.readouterr().err


def test_monitor_restart_keeps_the_latched_detection(arm3):
    mon = Monitor(arm3, None, MonitorOptions(detector="momentum", k=1.0, persistence_s=2e-3, arm_after_s=0.0))
    q, qd = np.zeros(3), np.zeros(3)
    for k in range(50):
        st = mon.update(k * 1e-3, q, qd, np.array([0.0, 200.0 if k > 10 else 0.0, 0.0]))
    assert st.alarm and st.t_detect is not None
    t_det = st.t_detect
    mon.restart()
    assert mon.status.alarm and mon.status.t_detect == t_det and mon.observer.p0 is None
    assert mon._t0 is None and not mon.status.active
    for k in range(60, 120):
        mon.update(k * 1e-3, q, qd, np.array([0.0, 200.0, 0.0]))
    assert mon.status.t_detect == t_det
