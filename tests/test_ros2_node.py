"""The node's message path in process (no DDS timing involved): a serialized JointState and a desired
trajectory point through MonitorNode's handlers give the residual a plain Monitor computes on the same samples,
and its publishers exist with the documented names and types."""

import numpy as np
import pytest

from armguard.runtime.ros2.extra import missing

if missing():
    pytest.skip(f"the ros2 extra is not installed ({missing()})", allow_module_level=True)

from armguard.runtime.bench.replay import synthetic_log  # noqa: E402
from armguard.runtime.control.monitor import Monitor, MonitorOptions  # noqa: E402
from armguard.runtime.logs.bags import stamps_ns  # noqa: E402
from armguard.runtime.model import load_model  # noqa: E402
from armguard.runtime.ros2.core import MonitorCore  # noqa: E402


def test_joint_state_and_desired_through_the_node_handlers(monkeypatch, tmp_path):
    import rclpy
    from rclpy.serialization import serialize_message
    from rclpy.signals import SignalHandlerOptions
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectoryPoint

    from armguard.runtime.ros2.node import MonitorNode

    monkeypatch.setenv("ROS_DOMAIN_ID", str(60 + __import__("os").getpid() % 50))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("ROS_LOG_DIR", str(tmp_path))
    m = load_model("panda")
    log = synthetic_log(m, seconds=0.5)
    opts = MonitorOptions(detector="residual", k=3.0, dt0=1e-3)
    names = [f"panda_joint{i + 1}" for i in range(7)][::-1]          # reversed in the message
    ctx = rclpy.Context()
    rclpy.init(context=ctx, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = MonitorNode(MonitorCore(m, None, opts), lambda p: None, desired="/desired", context=ctx)
        topics = dict(node.get_publisher_names_and_types_by_node(node.get_name(), node.get_namespace()))
        ref = Monitor(m, None, opts)
        ns = stamps_ns(log.t - log.t[0] + 1.0)
        qdd = np.zeros(7)
        for k in range(len(log.t)):
            node.on_desired(JointTrajectoryPoint(positions=log.q[k].tolist(), velocities=log.qd[k].tolist(),
                                                  accelerations=qdd.tolist()))
            js = JointState(name=names, position=log.q[k][::-1].tolist(), velocity=log.qd[k][::-1].tolist(),
                            effort=log.tau[k][::-1].tolist())
            js.header.stamp.sec, js.header.stamp.nanosec = int(ns[k] // 10**9), int(ns[k] % 10**9)
            node.handle_serialized(serialize_message(js), {"received_timestamp": 0})
            st = ref.update(js.header.stamp.sec + js.header.stamp.nanosec * 1e-9, log.q[k], log.qd[k], log.tau[k],
                            log.q[k], log.qd[k], qdd)
            np.testing.assert_allclose(node.core.dev, st.residual, rtol=1e-12, atol=1e-12)
        assert np.abs(node.core.dev).max() > 0 and node.stats()["messages"] == len(log.t) and st.fault is None
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
    ns = "/armguard_monitor/"
    assert topics[ns + "contact"] == ["std_msgs/msg/Bool"] and topics[ns + "collision"] == ["std_msgs/msg/Bool"]
    for t in ("residual", "threshold", "contact_joints", "collision_joints"):
        assert topics[ns + t] == ["sensor_msgs/msg/JointState"], t
    assert topics["/diagnostics"] == ["diagnostic_msgs/msg/DiagnosticArray"]


def test_diagnostics_at_once_on_a_level_change_else_at_most_every_diag_min_s(monkeypatch, tmp_path):
    """The publish rule of /diagnostics (node._publish): a change of level goes out with its sample; changes
    within one level wait until DIAG_MIN_S after the last status, then the pending one goes out. The residual
    goes out at every sample. A scripted core (changed, level per sample) and a scripted wall clock."""
    import types

    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from armguard.runtime.ros2 import node as node_mod
    from armguard.runtime.ros2.node import DIAG_MIN_S, MonitorNode

    monkeypatch.setenv("ROS_DOMAIN_ID", str(60 + __import__("os").getpid() % 50))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("ROS_LOG_DIR", str(tmp_path))
    n = 3
    core = types.SimpleNamespace(n=n, names=("a", "b", "c"), contact=False, collision=False, dev=np.zeros(n),
                                 thr=np.ones(n), over=np.zeros(n, bool), collision_joints=np.zeros(n, bool),
                                 changed=False, level=0, message="OK", values=lambda: {"k": "v"})
    # (wall s, changed, level): a WARN at 0.010 (level change), joint-set changes at 0.020, 0.030, 0.050, none
    # after; back to OK at 0.200 (level change); a change at 0.250 waits for 0.300
    script = [(0.000, True, 0), (0.010, True, 1), (0.020, True, 1), (0.030, True, 1), (0.050, True, 1),
              (0.090, False, 1), (0.111, False, 1), (0.150, False, 1), (0.200, True, 0), (0.250, True, 0),
              (0.260, False, 0), (0.301, False, 0)]
    expect = [0.000, 0.010, 0.111, 0.200, 0.301]
    assert DIAG_MIN_S == 0.1
    ctx = rclpy.Context()
    rclpy.init(context=ctx, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = MonitorNode(core, lambda p: None, context=ctx)
        sent, residuals = [], []
        wall = [0.0]
        monkeypatch.setattr(node_mod.time, "perf_counter", lambda: wall[0])
        node.publish_diagnostics = (lambda f: lambda *a: (sent.append(wall[0]), f(*a)))(node.publish_diagnostics)
        node.p_residual.publish = lambda raw: residuals.append(raw)
        for t, changed, level in script:
            wall[0], core.changed, core.level = t, changed, level
            node._publish(1, 0)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
    assert sent == expect and len(residuals) == len(script)
