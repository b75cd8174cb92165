"""The ROS 2 node's logic without DDS (runtime/ros2/core.py): sample by sample it is replay's Monitor, with the
stamp rule (out of order dropped, a long gap restarts), latches and reset. No rclpy needed."""

import copy
from dataclasses import replace

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.bench.replay import synthetic_log
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.logs.inject import Injection, inject
from armguard.runtime.logs.replay import replay, run_monitor
from armguard.runtime.model import load_model
from armguard.runtime.ros2.core import ERROR, OK, WARN, MonitorCore, gap_limit_s, stamp_action

NAMES = [f"panda_joint{i + 1}" for i in range(7)]


@pytest.fixture(scope="module")
def setup():
    """A 4 s synthetic Panda log (inverse dynamics + noise, 2-9 ms gaps), thresholds from its first 2 s (k = 6:
    the short log's sigma of the wrist joints is mostly quantisation), and the same log with a 60 N contact on
    link 5 from t = 3 s."""
    m = load_model("panda")
    log = synthetic_log(m, seconds=4.0, seed=2)
    opts = MonitorOptions(detector="momentum", k=6.0, persistence_s=5e-3, observer_gain=50.0, dt0=1e-3,
                          arm_after_s=0.2)
    cal = replay(log, m, opts, calibrate_until=2.0).calibration
    hit = copy.copy(log)
    hit.tau = inject(log, m.spec, [Injection(link=5, force=60.0, start=3.0, duration=0.3, direction="x")])[0]
    return m, opts, cal, log, hit


def _feed(core, log, order=None, names=NAMES):
    order = np.arange(log.n) if order is None else order
    contact = []
    for k in range(len(log.t)):
        core.feed(log.t[k], [names[j] for j in order], log.q[k][order], log.qd[k][order], log.tau[k][order])
        contact.append(core.contact)
    return np.array(contact)


def _contact_reference(m, cal, opts, log):
    """Per sample, a plain Monitor fed in spec order: its contact level if its Status has one, else armed and
    some |r - mu| > threshold."""
    mon = Monitor(m, cal, opts)
    mu, out = np.asarray(cal.mu), []
    for k in range(len(log.t)):
        st = mon.update(log.t[k], log.q[k], log.qd[k], log.tau[k])
        c = getattr(st, "contact", None)
        out.append(bool(c) if c is not None else st.armed and bool(np.any(np.abs(st.residual - mu) > st.threshold)))
    return np.array(out)


def test_stamp_rule():
    g = gap_limit_s(1e-3)
    assert g == pytest.approx(0.010) and gap_limit_s(5e-3) == pytest.approx(0.015)
    assert stamp_action(1.0, None, g) == "ok" and stamp_action(1.001, 1.0, g) == "ok"
    assert stamp_action(1.0, 1.0, g) == "drop" and stamp_action(0.999, 1.0, g) == "drop"
    assert stamp_action(1.0101, 1.0, g) == "restart" and stamp_action(1.0099, 1.0, g) == "ok"


def test_core_is_replays_monitor_sample_by_sample(setup):
    """Shuffled message order: the collision stamp and joints are replay's; contact at every sample is
    armed and |r - mu| > threshold of replay's own residual and threshold arrays; the clean log gives none."""
    m, opts, cal, log, hit = setup
    R, T, A, mon, _ = run_monitor(hit, m, opts, cal)
    assert mon.status.t_detect is not None and mon.status.fault is None
    perm = np.random.default_rng(0).permutation(7)
    core = MonitorCore(m, cal, opts)
    contact = _feed(core, hit, perm)
    assert core.collision and core.t_collision == mon.status.t_detect
    assert np.array_equal(core.collision_joints, mon.status.joints)
    assert np.array_equal(contact, _contact_reference(m, cal, opts, hit)) and contact.any()
    assert core.level == ERROR and "collision" in core.message and NAMES[np.flatnonzero(mon.status.joints)[0]] in \
        core.message
    clean = MonitorCore(m, cal, opts)
    _feed(clean, log)
    assert not clean.collision and clean.level == OK and clean.counts["samples"] == len(log.t)
    assert run_monitor(log, m, opts, cal)[3].status.t_detect is None


def test_out_of_order_dropped_gap_restarts_latch_kept_reset_clears(setup):
    m, opts, cal, log, hit = setup
    core = MonitorCore(m, cal, opts)
    _feed(core, hit.select(hit.t < 3.2))
    assert core.collision
    t_hit = core.t_collision
    t_last = core.t
    core.feed(t_last - 0.5, NAMES, hit.q[0], hit.qd[0], hit.tau[0])          # out of order: dropped, counted
    core.feed(t_last, NAMES, hit.q[0], hit.qd[0], hit.tau[0])                # repeated: dropped
    assert core.counts["dropped_out_of_order"] == 2 and core.t == t_last
    later = hit.select(hit.t > 3.5)                                           # a 0.3 s gap: the monitor restarts
    core.feed(later.t[0], NAMES, later.q[0], later.qd[0], later.tau[0])
    assert core.counts["restarts_after_gap"] == 1 and not core.mon.status.armed
    assert core.collision and core.t_collision == t_hit                        # the latch survives the gap
    core.feed(later.t[1], ["panda_finger_joint1"], [0.0], [0.0], [0.0])       # a gripper's message: skipped
    assert core.counts["skipped_other_joints"] == 1
    assert "collision" in core.reset() and not core.collision and core.idle and core.t_prev is None
    _feed(core, log)                                                           # from the start again: clean
    assert not core.collision and core.level == OK


def test_contact_level_is_warn_and_not_latched(setup):
    """A contact shorter than the persistence (here 0.4 s): over threshold (WARN, contact joints named) but no
    collision, and contact drops when the residual is back."""
    m, opts, cal, log, hit = setup
    core = MonitorCore(m, cal, replace(opts, persistence_s=0.4))
    short = hit
    levels, contact, msgs = [], [], set()
    for k in range(len(short.t)):
        core.feed(short.t[k], NAMES, short.q[k], short.qd[k], short.tau[k])
        levels.append(core.level)
        contact.append(core.contact)
        if core.level == WARN:
            msgs.add(core.message)
    assert all(s.startswith("contact: panda_joint") for s in msgs) and msgs
    assert WARN in levels and any(contact) and not contact[-1]
    assert not core.collision and core.level == OK


def test_without_the_extra_ros2_says_what_to_install(monkeypatch, capsys):
    """`armguard ros2 ...` with rclpy missing (None in sys.modules: its import raises): exit 2, the pip line."""
    import sys

    monkeypatch.setitem(sys.modules, "rclpy", None)
    for argv in (["ros2"], ["ros2", "monitor", "--robot", "panda", "--thresholds", "x.json"]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert "pip install 'armguard[ros2]'" in err and "ros-rclpy" in err


def test_realtime_priority_is_set_refused_with_a_reason_or_rejected(monkeypatch):
    """`--rt-priority`: 0 is normal priority; outside 1..99 an InputError; refused by the OS, normal priority
    and the reason; granted (in a child process, where root or an rtprio limit allow it), SCHED_FIFO for real."""
    import os
    import subprocess
    import sys

    from armguard.errors import InputError
    from armguard.runtime.ros2 import spin

    assert spin.realtime(0) == "SCHED_OTHER"
    with pytest.raises(InputError, match="1..99"):
        spin.realtime(100)

    def refuse(*a):
        raise PermissionError(1, "Operation not permitted")
    monkeypatch.setattr(spin.os, "sched_setscheduler", refuse)
    assert spin.realtime(50) == "SCHED_OTHER (SCHED_FIFO 50 refused: Operation not permitted)"
    monkeypatch.undo()
    r = subprocess.run([sys.executable, "-c", "import os; from armguard.runtime.ros2.spin import realtime; "
                        "s = realtime(7); print(s, os.sched_getscheduler(0) == os.SCHED_FIFO, "
                        "os.sched_getparam(0).sched_priority)"], capture_output=True, text=True, timeout=60)
    out = r.stdout.split()
    assert r.returncode == 0, r.stderr
    if out[0] == "SCHED_FIFO":
        assert out[1:] == ["7", "True", "7"]
    else:
        assert out[1] == "(SCHED_FIFO" and os.geteuid() != 0
