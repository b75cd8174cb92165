"""`armguard ros2 play LOG`: publish a log (CSV, NPZ or bag) as sensor_msgs/JointState, paced by its stamps.

Each sample k goes out at wall time start + (t_k - t_0) / rate with header stamp t_k (or, with restamp, the
wall clock's now-equivalent: t_k - t_0 + the start's system time); a sample due in the past goes out at once
(order kept), so a loaded host delays messages but never reorders or drops them. Before the first sample it
waits until `subscribers` subscriptions match (at most wait_s). Best-effort QoS, as a robot driver publishes.
"""

from __future__ import annotations

import time
from array import array

import numpy as np

from armguard.runtime.logs.bags import stamps_ns


def play(log, names, topic="/joint_states", rate=1.0, restamp=False, subscribers=1, wait_s=15.0,
         linger_s=0.5, node_name="armguard_play", context=None) -> dict:
    """Publish `log` (RobotLog) on `topic` with joint names `names` (n,); returns {"published", "late_ms_p99",
    "wall_s", "matched"}. Needs rclpy initialised (rclpy.init) in `context`."""
    import rclpy
    from sensor_msgs.msg import JointState

    from armguard.runtime.ros2.node import sensor_qos

    node = rclpy.create_node(node_name, context=context)
    try:
        pub = node.create_publisher(JointState, topic, sensor_qos(10))
        t_end = time.monotonic() + wait_s
        while pub.get_subscription_count() < subscribers and time.monotonic() < t_end:
            time.sleep(0.02)
        matched = pub.get_subscription_count()
        if matched < subscribers:
            raise TimeoutError(f"{topic}: {matched} of {subscribers} subscribers matched after {wait_s:g} s")
        time.sleep(0.2)                                   # let the subscribers' discovery settle too
        ns = stamps_ns(log.t)
        if restamp:
            ns = ns - ns[0] + time.time_ns()
        sec, nsec = ns // 1_000_000_000, ns % 1_000_000_000
        q, tau = np.ascontiguousarray(log.q, float), np.ascontiguousarray(log.tau, float)
        qd = None if log.qd is None or log.qd_estimated else np.ascontiguousarray(log.qd, float)
        msg = JointState()
        msg.name = list(names)
        late = np.zeros(len(ns))
        t0, w0 = float(log.t[0]), time.perf_counter()
        for k in range(len(ns)):
            due = w0 + (float(log.t[k]) - t0) / rate
            wait = due - time.perf_counter()
            if wait > 0:
                time.sleep(wait)
            late[k] = time.perf_counter() - due
            msg.header.stamp.sec, msg.header.stamp.nanosec = int(sec[k]), int(nsec[k])
            msg.position = array("d", q[k].tobytes())
            msg.velocity = array("d") if qd is None else array("d", qd[k].tobytes())
            msg.effort = array("d", tau[k].tobytes())
            pub.publish(msg)
        wall = time.perf_counter() - w0
        time.sleep(linger_s)                               # the last messages leave before the node goes
        return {"published": int(len(ns)), "late_ms_p99": float(np.percentile(late, 99) * 1e3),
                "late_ms_max": float(late.max() * 1e3), "wall_s": wall, "matched": int(matched)}
    finally:
        node.destroy_node()
