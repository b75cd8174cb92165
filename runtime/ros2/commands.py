"""`armguard ros2 monitor` (the node) and `armguard ros2 play` (a log as JointState). Without the ros2 extra
both say what to install and exit 2; nothing here imports rclpy until a command runs."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from armguard.errors import InputError


def monitor_options(args, model):
    """The Monitor's options from the flags, with `armguard replay`'s defaults (its detector, k = 4, 3, 3...,
    5 ms persistence, K_O = 50 1/s, armed after 0.2 s); dt0 = 1 / --rate-hz."""
    from armguard.runtime.control.monitor import MonitorOptions
    from armguard.runtime.control.options import paper_k

    if not (np.isfinite(args.rate_hz) and args.rate_hz > 0):
        raise InputError("--rate-hz", str(args.rate_hz), "must be a positive number of Hz")
    pre = args.prefilter_ms or 0.0
    if not (np.isfinite(pre) and 0.0 <= pre <= 1000.0):
        raise InputError("--prefilter-ms", str(pre), "must be a number of ms in [0, 1000]")
    if args.detector == "residual" and not args.desired:
        raise InputError("--detector", "residual", "the paper's residual needs the desired trajectory: --desired TOPIC")
    k = paper_k(model.n) if args.k is None else float(args.k)
    return MonitorOptions(detector=args.detector, k=k, persistence_s=args.persistence_ms * 1e-3,
                          observer_gain=args.observer_gain, dt0=1.0 / args.rate_hz, arm_after_s=args.arm_after,
                          prefilter_s=pre * 1e-3 or None)


def _thresholds_loader(model, detector):
    from armguard.runtime.control.calibration import DETECTORS, load_calibration

    def load(path):
        if not path:
            raise InputError("thresholds", "<parameter>", "empty: set the node's parameter 'thresholds' to a file")
        return load_calibration(path, model, detector=detector if detector in DETECTORS else None)
    return load


def _cmd_monitor(args) -> int:
    from armguard.runtime.ros2.extra import require

    require()
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    from armguard.console import LOG
    from armguard.runtime.logs.bags import parse_joints
    from armguard.runtime.logs.identify import load_params
    from armguard.runtime.model import load_model
    from armguard.runtime.ros2.core import MonitorCore
    from armguard.runtime.ros2.node import MonitorNode
    from armguard.runtime.ros2.spin import realtime, spin

    model = load_model(args.robot)
    opts = monitor_options(args, model)
    load = _thresholds_loader(model, opts.detector)
    cal = load(args.thresholds)
    a_hat = load_params(args.params, model) if args.params else None
    if args.gap_ms is not None and not (np.isfinite(args.gap_ms) and args.gap_ms > 0):
        raise InputError("--gap-ms", str(args.gap_ms), "must be a positive number of ms")
    core = MonitorCore(model, cal, opts, a_hat=a_hat, joints=parse_joints(args.joints, model.n),
                       gap_s=None if args.gap_ms is None else args.gap_ms * 1e-3)
    if args.stats_out:
        Path(args.stats_out).parent.mkdir(parents=True, exist_ok=True)
    sched = realtime(args.rt_priority)
    if args.rt_priority and not sched.startswith("SCHED_FIFO"):
        LOG.warning(f"armguard ros2 monitor: running at {sched}; the latency then depends on the host's load "
                    f"(--rt-priority 0: do not ask)")
    rclpy.init()
    node = None
    try:
        node = MonitorNode(core, load, thresholds_path=args.thresholds, joint_states=args.joint_states,
                           desired=args.desired, namespace=args.namespace or "", name=args.name, queue=args.queue,
                           hardware_id=model.name)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        LOG.info(f"armguard ros2 monitor: {node.get_fully_qualified_name()} on "
                 f"{node.resolve_topic_name(args.joint_states)} ({model.name}, {opts.detector}, thresholds "
                 f"{args.thresholds}, {sched})")
        t_end = None if args.max_seconds is None else time.monotonic() + args.max_seconds
        try:
            spin(node, ex, until=t_end)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
    finally:
        if node is not None:
            s = {**node.stats(), "scheduling": sched}
            if args.stats_out:
                from armguard.fileio import atomic_write_text

                atomic_write_text(Path(args.stats_out), json.dumps(s, indent=1) + "\n")
            hit = ("none" if s["t_collision"] is None else
                   f"at {s['t_collision']:.6f} s on {', '.join(s['collision_joints'])}")
            LOG.info(f"armguard ros2 monitor: {s['messages']} joint states, collision {hit}, "
                     f"{s['dropped_out_of_order']} out of order, {s['restarts_after_gap']} restarts after gaps")
            node.destroy_node()
        rclpy.try_shutdown()
    return 4 if core.fault is not None else 0


def _cmd_play(args) -> int:
    from armguard.runtime.ros2.extra import require

    require()
    import rclpy

    from armguard.console import LOG
    from armguard.runtime.logs.bags import bag_options, link_names, parse_joints
    from armguard.runtime.logs.io import read_log
    from armguard.runtime.model import load_model
    from armguard.runtime.ros2.play import play

    model = load_model(args.robot)
    log = read_log(args.log, n=model.n, **bag_options(args, model))
    names = parse_joints(args.names, model.n, "--names") or link_names(model)
    if not (np.isfinite(args.rate) and args.rate > 0):
        raise InputError("--rate", str(args.rate), "must be a positive factor of real time")
    rclpy.init()
    try:
        r = play(log, names, topic=args.to, rate=args.rate, restamp=args.restamp, subscribers=args.wait_subscribers,
                 wait_s=args.wait_s)
    except TimeoutError as e:
        LOG.error(f"armguard ros2 play: {e}")
        return 1
    finally:
        rclpy.try_shutdown()
    LOG.info(f"armguard ros2 play: {r['published']} joint states on {args.to} in {r['wall_s']:.2f} s "
             f"(p99 {r['late_ms_p99']:.3f} ms behind schedule)")
    return 0


def _cmd_ros2(args) -> int:
    from armguard.runtime.ros2.extra import require

    require()
    args.parser.print_help()
    return 2


def add_ros2_commands(sub) -> None:
    from armguard.runtime.logs.bags import DEFAULT_TOPIC, add_bag_arguments
    from armguard.runtime.logs.commands import DEFAULT_DETECTOR, DEFAULTS
    from armguard.runtime.ros2.spin import RT_PRIORITY

    top = sub.add_parser("ros2", help="the monitor as a ROS 2 node, and logs played as JointState (the ros2 extra)")
    top.set_defaults(func=_cmd_ros2, parser=top)
    s = top.add_subparsers(dest="ros2_cmd")
    p = s.add_parser("monitor", help="run the collision monitor on a JointState topic")
    p.add_argument("--robot", required=True, help="shipped robot or spec path")
    p.add_argument("--thresholds", required=True, help="thresholds JSON (armguard calibrate); the node's "
                   "parameter 'thresholds', re-read by ~/reload_thresholds")
    p.add_argument("--params", help="base parameters JSON from `armguard identify` (default: the thresholds "
                   "file's estimate, else the nominal spec)")
    p.add_argument("--joint-states", default=DEFAULT_TOPIC, help=f"JointState topic (default {DEFAULT_TOPIC})")
    p.add_argument("--namespace", default="", help="node namespace (its ~/ topics and services move with it)")
    p.add_argument("--name", default="armguard_monitor", help="node name (default armguard_monitor)")
    p.add_argument("--joints", metavar="NAME,...", help="the message's joint names in the spec's joint order "
                   "(default: the spec's link names, else <prefix>1..n such as panda_joint1..7)")
    p.add_argument("--desired", metavar="TOPIC", help="trajectory_msgs/JointTrajectoryPoint topic of the desired "
                   "trajectory (spec joint order); needed by --detector residual")
    p.add_argument("--detector", choices=["momentum", "residual", "id"], default=DEFAULT_DETECTOR,
                   help=f"residual to monitor (default {DEFAULT_DETECTOR}, as armguard replay)")
    p.add_argument("--k", type=float, help="threshold in sigmas, all joints (default 4, 3, 3, ...)")
    p.add_argument("--persistence-ms", type=float, default=DEFAULTS.persistence_ms)
    p.add_argument("--prefilter-ms", type=float, default=DEFAULTS.prefilter_ms,
                   help="causal moving average of the residual, ms (default off)")
    p.add_argument("--observer-gain", type=float, default=DEFAULTS.observer_gain, help="momentum observer K_O, 1/s")
    p.add_argument("--arm-after", type=float, default=DEFAULTS.arm_after_s, help="s before the rule is armed")
    p.add_argument("--rate-hz", type=float, default=1000.0, help="nominal joint-state rate (the first step)")
    p.add_argument("--gap-ms", type=float, help="a step longer than this restarts the monitor (default "
                   "max(3 steps, 10 ms))")
    p.add_argument("--queue", type=int, default=100, help="subscription depth (sensor-data QoS), messages")
    p.add_argument("--stats-out", help="write the callback timing and counts as JSON when the node stops")
    p.add_argument("--max-seconds", type=float, help="stop after this many seconds (default: until Ctrl-C)")
    p.add_argument("--rt-priority", type=int, default=RT_PRIORITY, metavar="N", help="run at SCHED_FIFO priority N "
                   f"(1..99), as a controller's real-time thread (default {RT_PRIORITY}; needs CAP_SYS_NICE or an "
                   "rtprio limit, else the node runs at normal priority and says so; 0: normal priority)")
    p.set_defaults(func=_cmd_monitor)
    p = s.add_parser("play", help="publish a log (CSV/NPZ/bag) as JointState, paced by its stamps")
    p.add_argument("log")
    p.add_argument("--robot", required=True)
    p.add_argument("--to", default=DEFAULT_TOPIC, help=f"topic to publish on (default {DEFAULT_TOPIC})")
    p.add_argument("--names", metavar="NAME,...", help="joint names to publish (default the spec's link names)")
    p.add_argument("--rate", type=float, default=1.0, help="factor of real time (default 1)")
    p.add_argument("--restamp", action="store_true", help="stamp with the wall clock instead of the log's stamps")
    p.add_argument("--wait-subscribers", type=int, default=1, help="subscribers to wait for before playing")
    p.add_argument("--wait-s", type=float, default=15.0, help="how long to wait for them, s")
    add_bag_arguments(p)
    p.set_defaults(func=_cmd_play)
