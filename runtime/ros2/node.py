"""The rclpy node of `armguard ros2 monitor`: JointState in, contact / collision flags, residuals and
diagnostics out, with standard message types only (docs/ros2.md has the table).

  subscribes  <joint_states>        sensor_msgs/JointState        sensor-data QoS (best effort, volatile,
                                                                  keep last `queue`)
              <desired> (optional)  trajectory_msgs/JointTrajectoryPoint  positions, velocities,
                                                                  accelerations in the spec's joint order
  publishes   ~/contact             std_msgs/Bool       on change and once a second (transient local):
                                                        some joint over its threshold now
              ~/collision           std_msgs/Bool       on change and once a second (transient local):
                                                        the latched collision
              ~/residual            sensor_msgs/JointState  every sample: effort = residual - mu, N m
              ~/threshold           sensor_msgs/JointState  effort = threshold about mu, N m: when it
                                                        changes, and once a second (transient local)
              ~/contact_joints      sensor_msgs/JointState  when the set over threshold changes: those
                                                        joints, effort = their residual - mu
              ~/collision_joints    sensor_msgs/JointState  at a detection (and empty at a reset); transient
                                                        local: a late subscriber gets the last one
              /diagnostics          diagnostic_msgs/DiagnosticArray  at once on a change of level, other
                                                        changes at most every DIAG_MIN_S (0.1 s), and once a
                                                        second: OK / WARN contact / ERROR collision or fault / STALE
  services    ~/reset               std_srvs/Trigger    clear a latched collision or fault, forget history
              ~/reload_thresholds   std_srvs/Trigger    re-read the file of parameter `thresholds` (idle only)

Header stamps of the outputs are the joint state's (the sample they describe). The residual and the threshold go
out serialized by `cdr.EffortWriter` (`Publisher.publish(bytes)`). The node runs in any rclpy executor
(`_on_joint_state`); `spin.spin` is the cheaper loop the CLI runs. The timing of every sample is kept for `stats()`
(the benchmark's figures): from the middleware's receive stamp and from the handler's entry (the message taken),
each to after the last publish.
"""

from __future__ import annotations

import time
from array import array

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectoryPoint

from armguard.runtime.ros2.cdr import EffortWriter, decode_joint_state
from armguard.runtime.ros2.core import STALE

STATS_CAP = 1 << 21     # samples of timing kept (35 min at 1 kHz)
DRAIN = 100             # queued messages taken per executor wake-up
DIAG_MIN_S = 0.1        # s: diagnostics of one level at most this often (a level change goes out at once)


def sensor_qos(depth: int) -> QoSProfile:
    return QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST, depth=depth,
                      durability=DurabilityPolicy.VOLATILE)


def _darray(x) -> array:
    a = array("d")
    a.frombytes(np.ascontiguousarray(x, float).tobytes())
    return a


class MonitorNode(Node):
    """See the module docstring. core: MonitorCore; load_thresholds: path -> Calibration (raises InputError)."""

    def __init__(self, core, load_thresholds, thresholds_path="", joint_states="/joint_states", desired=None,
                 namespace="", name="armguard_monitor", queue=20, hardware_id="", context=None):
        super().__init__(name, namespace=namespace, context=context)
        self.core, self._load = core, load_thresholds
        self.declare_parameter("thresholds", str(thresholds_path))
        self.joint_states = joint_states
        reliable = QoSProfile(depth=10)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.p_contact = self.create_publisher(Bool, "~/contact", latched)
        self.p_collision = self.create_publisher(Bool, "~/collision", latched)
        self.p_residual = self.create_publisher(JointState, "~/residual", sensor_qos(10))
        self.p_threshold = self.create_publisher(JointState, "~/threshold", latched)
        self.p_contact_joints = self.create_publisher(JointState, "~/contact_joints", reliable)
        self.p_collision_joints = self.create_publisher(JointState, "~/collision_joints", latched)
        self.p_diag = self.create_publisher(DiagnosticArray, "/diagnostics", reliable)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.create_service(Trigger, "~/reload_thresholds", self._on_reload)
        self.joint_state_sub = self.create_subscription(JointState, joint_states, self._on_joint_state,
                                                        sensor_qos(queue), raw=True)
        self._stamp = (0, 0)
        self._desired = None
        self.desired_sub = None if not desired else self.create_subscription(
            JointTrajectoryPoint, desired, self.on_desired, QoSProfile(depth=10))
        self.create_timer(1.0, self._heartbeat)
        self._b_contact, self._b_collision = Bool(), Bool()
        self._writer = None                          # EffortWriter of the joint names, once known
        self._thr_sent = b""
        self._was_collision = False
        self._last_wall = None
        self._diag_pending, self._diag_level, self._diag_wall = False, None, -1.0
        self.diag_name = f"armguard: {self.get_fully_qualified_name()}"
        self.hardware_id = hardware_id
        self._cb = np.zeros(STATS_CAP, np.int64)        # ns, callback entry -> after the last publish
        self._rx = np.zeros(STATS_CAP, np.int64)        # ns, middleware receive stamp -> after the last publish
        self._k = 0
        self._cpu0 = self._wall0 = self._cpu1 = self._wall1 = None

    # ------------------------------------------------------------------ inputs
    def on_desired(self, msg) -> None:
        p, v, a = (np.asarray(x, float) for x in (msg.positions, msg.velocities, msg.accelerations))
        n = self.core.n
        self._desired = (p, v, a) if len(p) == len(v) == len(a) == n else None

    def _on_joint_state(self, msg, info) -> None:
        """The executor's callback: this message, then the ones already queued behind it (at most DRAIN), taken
        directly from the subscription: rclpy's Python executor costs more per wake-up than the monitor."""
        self.handle_serialized(msg, info)
        sub = self.joint_state_sub
        try:
            with sub.handle:
                for _ in range(DRAIN):
                    r = sub.handle.take_message(JointState, True)
                    if r is None:
                        break
                    self.handle_serialized(r[0], r[1])
        except AttributeError:     # an rclpy without Subscription.handle.take_message: one message per wake-up
            pass

    def handle_serialized(self, raw, info) -> None:
        """One serialized JointState (`cdr.decode_joint_state`; rclpy's deserializer for anything else);
        info: the middleware's message info (its `received_timestamp`: ns of the system clock when the middleware's
        receive thread in this process got the message)."""
        t_in = time.perf_counter_ns()
        if self._cpu0 is None:
            self._cpu0, self._wall0 = time.process_time(), time.perf_counter()
            self._cpu1, self._wall1 = self._cpu0, self._wall0
        d = decode_joint_state(raw)
        if d is None:
            m = deserialize_message(raw, JointState)
            d = (m.header.stamp.sec, m.header.stamp.nanosec, m.name, m.position, m.velocity, m.effort)
        sec, nsec, names, pos, vel, eff = d
        if not self.core.feed(sec + nsec * 1e-9, names, pos, vel, eff, self._desired):
            return
        self._stamp = (sec, nsec)
        self._publish(sec, nsec)
        k = self._k
        if k < STATS_CAP:
            t_out = time.time_ns()
            self._cb[k] = time.perf_counter_ns() - t_in
            self._rx[k] = t_out - info["received_timestamp"]
            self._k = k + 1
        self._last_wall = time.perf_counter()

    # ------------------------------------------------------------------ outputs
    def _publish(self, sec, nsec) -> None:
        core = self.core
        if self._writer is None:
            if core.names is None:
                return
            self._writer = EffortWriter(core.names)
        if core.contact != self._b_contact.data or core.collision != self._b_collision.data:
            self._publish_flags()
        self.p_residual.publish(self._writer.write(sec, nsec, core.dev))
        if core.thr.tobytes() != self._thr_sent:     # constant unless the threshold scales or bands
            self._publish_threshold(sec, nsec)
        if core.changed:
            self.p_contact_joints.publish(self._joints_msg(sec, nsec, core.over))
            if core.collision and not self._was_collision:
                self.p_collision_joints.publish(self._joints_msg(sec, nsec, core.collision_joints))
            self._was_collision = core.collision
            self._diag_pending = True
        if self._diag_pending and (core.level != self._diag_level
                                   or time.perf_counter() - self._diag_wall >= DIAG_MIN_S):
            self.publish_diagnostics()

    def _publish_flags(self) -> None:
        self._b_contact.data = self.core.contact
        self.p_contact.publish(self._b_contact)
        self._b_collision.data = self.core.collision
        self.p_collision.publish(self._b_collision)

    def _publish_threshold(self, sec, nsec) -> None:
        self._thr_sent = self.core.thr.tobytes()
        self.p_threshold.publish(self._writer.write(sec, nsec, self.core.thr))

    def _joints_msg(self, sec, nsec, mask) -> JointState:
        m = JointState()
        m.header.stamp.sec, m.header.stamp.nanosec = sec, nsec
        idx = np.flatnonzero(mask)
        m.name = [self.core.names[i] for i in idx]
        m.effort = _darray(self.core.dev[idx])
        return m

    def publish_diagnostics(self, level=None, message=None) -> None:
        core = self.core
        level = core.level if level is None else level
        s = DiagnosticStatus(name=self.diag_name, hardware_id=self.hardware_id, level=bytes([level]),
                             message=core.message if message is None else message,
                             values=[KeyValue(key=k, value=v) for k, v in core.values().items()])
        a = DiagnosticArray(status=[s])
        a.header.stamp = self.get_clock().now().to_msg()
        self.p_diag.publish(a)
        self._diag_pending, self._diag_level, self._diag_wall = False, level, time.perf_counter()

    def _heartbeat(self) -> None:
        if self._last_wall is not None and self._last_wall > self._wall1:
            # the process's CPU time, read here rather than per message (a call costs up to ~1 ms in a process
            # with many threads, measured): the CPU share covers the first message to the last heartbeat after
            # a message
            self._cpu1, self._wall1 = time.process_time(), time.perf_counter()
        if self._last_wall is not None and time.perf_counter() - self._last_wall > 1.0:
            self.publish_diagnostics(STALE, f"no joint states on {self.joint_states} for "
                                            f"{time.perf_counter() - self._last_wall:.1f} s; last: {self.core.message}")
        elif self._last_wall is None:
            self.publish_diagnostics(STALE, f"no joint states on {self.joint_states} yet")
        else:
            self.publish_diagnostics()
            if self._writer is not None:
                self._publish_threshold(*self._stamp)
        self._publish_flags()

    # ------------------------------------------------------------------ services
    def _on_reset(self, request, response):
        what = self.core.reset()
        self._was_collision = False
        m = JointState()
        m.header.stamp = self.get_clock().now().to_msg()
        self.p_collision_joints.publish(m)               # the latched message says: nothing now
        response.success = True
        response.message = (f"reset: cleared {what}; the monitor restarts at the next joint state and arms "
                            f"{self.core.options.arm_after_s:g} s later")
        self.get_logger().info(response.message)
        self.publish_diagnostics()
        self._publish_flags()
        return response

    def _on_reload(self, request, response):
        core = self.core
        path = self.get_parameter("thresholds").value
        if not core.idle:
            why = "a fault is latched" if core.fault else "a collision is latched" if core.collision else \
                "a joint is over its threshold"
            response.success, response.message = False, f"not idle ({why}): thresholds kept; reset first"
            return response
        try:
            cal = self._load(path)
        except Exception as e:      # InputError and friends: keep the thresholds in force
            response.success, response.message = False, f"thresholds kept: {e}"
            return response
        core.set_calibration(cal)
        core.counts["reloads"] += 1
        response.success = True
        response.message = f"thresholds reloaded from {path}; the monitor restarts at the next joint state"
        self.get_logger().info(response.message)
        self.publish_diagnostics()
        return response

    # ------------------------------------------------------------------ figures
    def stats(self) -> dict:
        """Counts, and the timing of the samples that published, ms (median, p99, max):
          receipt_to_publish_ms  the middleware's receive stamp (its receive thread in this process has the
                                 message) -> after the sample's last publish call returned
          callback_ms            handler entry (the message taken, still serialized) -> the same end: the node's work
          receipt_to_handler_ms  the difference: queued, the wait's wake-up and the take
        cpu_share: the process's CPU time (all its threads, DDS included) over the wall time from the first joint
        state to the heartbeat after the last (at most 1 s later) or to this call, in cores."""
        k = self._k
        out = {"messages": int(k), **{key: int(v) for key, v in self.core.counts.items()},
               "t_collision": self.core.t_collision,
               "collision_joints": self.core.joint_names(self.core.collision_joints) if self.core.names else [],
               "fault": self.core.fault}
        for key, a in (("callback_ms", self._cb[:k]), ("receipt_to_publish_ms", self._rx[:k]),
                       ("receipt_to_handler_ms", self._rx[:k] - self._cb[:k])):
            if k:
                out[key] = {"median": float(np.median(a)) * 1e-6, "p99": float(np.percentile(a, 99)) * 1e-6,
                            "max": float(a.max()) * 1e-6}
        if self._last_wall is not None and self._last_wall > self._wall1:
            self._cpu1, self._wall1 = time.process_time(), time.perf_counter()
        if self._cpu0 is not None and self._wall1 > self._wall0:
            out["wall_s"] = self._wall1 - self._wall0
            out["cpu_share"] = (self._cpu1 - self._cpu0) / (self._wall1 - self._wall0)
        return out
