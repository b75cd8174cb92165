"""The monitor node's own loop: one rcl wait set holding only the JointState subscription (and the desired
trajectory's, and the SIGINT guard condition), every queued message taken per wake-up; everything else the node
has (services, parameters, the heartbeat timer) goes through the executor every POLL_S.

Why: rclpy's Python `SingleThreadedExecutor.spin_once` rebuilds its wait set and task list on every call, ~0.2 ms
on this host even with nothing ready, which a 1 kHz subscriber pays on every wake-up; this loop's wait with a
message ready costs ~4 us (measured with `rclpy_implementation.WaitSet`, the one the executor uses). Services
and parameter changes are answered within POLL_S (0.1 s); the heartbeat (1 s) runs within POLL_S of its due time.

    spin(node, executor, until=None)     until: time.monotonic() deadline or None (until shutdown / SIGINT)
    realtime(priority)                   SCHED_FIFO for the process's threads to come (`--rt-priority`)
"""

from __future__ import annotations

import gc
import os
import time

from armguard.errors import InputError

RT_PRIORITY = 50       # SCHED_FIFO priority of the node by default (ros2_control's default for its update thread)
POLL_S = 0.1           # s between executor passes (services, parameters, timers)
DRAIN = 1000           # messages taken per wake-up at most (then the executor's turn comes if due)


def spin(node, executor, until: float | None = None, poll_s: float = POLL_S) -> None:
    """Run `node` (MonitorNode, added to `executor`) until the context shuts down, SIGINT, or `until`."""
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
    from rclpy.signals import SignalHandlerGuardCondition
    from sensor_msgs.msg import JointState

    ctx = node.context
    sigint = SignalHandlerGuardCondition(context=ctx)
    js = node.joint_state_sub.handle
    ds = node.desired_sub
    ws = _rclpy.WaitSet(2 if ds else 1, 1, 0, 0, 0, 0, ctx.handle)
    handle, on_desired = node.handle_serialized, node.on_desired
    gc.collect()
    gc.freeze()         # start-up objects out of the collector's way: shorter full collections while running
    next_poll = 0.0
    try:
        while ctx.ok():
            now = time.monotonic()
            if until is not None and now >= until:
                return
            if now >= next_poll:
                executor.spin_once(timeout_sec=0)
                next_poll = time.monotonic() + poll_s
            ws.clear_entities()
            ws.add_subscription(js)
            if ds:
                ws.add_subscription(ds.handle)
            ws.add_guard_condition(sigint.handle)
            ws.wait(max(int((next_poll - time.monotonic()) * 1e9), 0))
            if ws.is_ready("guard_condition", 0):
                return
            if ds and ws.is_ready("subscription", 1):
                with ds.handle:
                    r = ds.handle.take_message(ds.msg_type, False)
                    while r is not None:
                        on_desired(r[0])
                        r = ds.handle.take_message(ds.msg_type, False)
            if ws.is_ready("subscription", 0):
                with js:
                    for _ in range(DRAIN):
                        r = js.take_message(JointState, True)
                        if r is None:
                            break
                        handle(r[0], r[1])
    finally:
        gc.unfreeze()
        sigint.destroy()


def realtime(priority: int) -> str:
    """SCHED_FIFO at `priority` (1..99) for the calling thread, before rclpy starts its middleware threads (they
    inherit it); returns what the process runs at. Without the privilege (CAP_SYS_NICE, rtprio limit) it stays at
    normal priority and says why."""
    if not priority:
        return "SCHED_OTHER"
    if not 1 <= priority <= 99:
        raise InputError("--rt-priority", str(priority), "must be a SCHED_FIFO priority in 1..99 (0: off)")
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except OSError as e:
        return f"SCHED_OTHER (SCHED_FIFO {priority} refused: {e.strerror})"
    return f"SCHED_FIFO {priority}"
