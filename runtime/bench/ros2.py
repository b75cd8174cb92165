"""`armguard bench ros2` (bench/results/ros2.json): the monitor node's cost per JointState at 1 kHz over localhost DDS.

A deterministic 7-joint Panda log (`bench.replay.synthetic_log`: 1 kHz stamps with jitter and 2-9 ms gaps; 20 s,
quick 3 s) is calibrated on its first quarter. Each trial starts `armguard ros2 monitor` in a process of its own
with its defaults (queue 100, its own wait-set loop, SCHED_FIFO 50 when allowed) and plays the log at real time
from this process (`play.play`) in a ROS domain of its own, localhost only. The player stands for the arm's
driver: while it plays, it runs at SCHED_FIFO 10 below the node (normal priority when the node does), so that on a
loaded host it sends a sample every millisecond rather than bursts after being held off a core
(`player_late_ms_p99` and `player_scheduling` say how it went). The node records per message (`node.MonitorNode.stats`):
  receipt_to_publish_ms  the middleware's receive stamp (Fast DDS stamps a sample when its receive thread in the
                         node's process gets it) -> after the sample's last publish call returned: queueing,
                         wake-up, take and the node's work; what a consumer of the outputs sees the node add
  callback_ms            handler entry (the message taken, serialized) -> the same end: the node's own work
  receipt_to_handler_ms  the difference: queued, the wait's wake-up, the take
  cpu_share              the node process's CPU time (all threads, DDS included) / wall time while messages
                         flowed, in cores (1.0 = one core busy)
and in this process, without DDS, `MonitorCore.feed` per sample (the monitor's share). Each trial carries the
host's 1-minute load average before and after it: the figures come from a shared 2-core host, read them with it.
`rows` holds one row, the median over the trials of each figure (median of the trials' medians, of their p99s,
of their CPU shares); `trials` the trials' own rows. Targets: median <= 0.2 ms, p99 <= 1 ms.

    armguard bench ros2 [--quick]                                  3 trials of 20 s (quick: 1 of 3 s)
    python -m armguard.runtime.bench.ros2 --trials 5 [--seconds 20] [--rt-priority N] [--player-rt-priority N]
                                          [--out bench/results/ros2.json]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

TARGETS = {"median_ms": 0.2, "p99_ms": 1.0}
TRIALS = 3
TIMINGS = ("receipt_to_publish_ms", "callback_ms", "receipt_to_handler_ms")


def _core_feed_us(model, cal, opts, log, names) -> dict:
    from armguard.runtime.ros2.core import MonitorCore

    core = MonitorCore(model, cal, opts)
    dt = np.zeros(len(log.t))
    for k in range(len(log.t)):
        t0 = time.perf_counter_ns()
        core.feed(log.t[k], names, log.q[k], log.qd[k], log.tau[k])
        dt[k] = time.perf_counter_ns() - t0
    return {"median": float(np.median(dt)) * 1e-3, "p99": float(np.percentile(dt, 99)) * 1e-3}


def micro_us(names, repeat: int = 2000) -> dict:
    """In this process, without a second one: the median cost (us) of the steps the node's path replaces, each
    against its replacement: `SingleThreadedExecutor.spin_once(0)` with nothing ready / the node's wait on a
    ready subscription (`WaitSet`); publishing a JointState message / its `cdr.EffortWriter` bytes; rclpy's
    deserializer / `cdr.decode_joint_state` on one serialized JointState."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
    from rclpy.serialization import deserialize_message
    from rclpy.signals import SignalHandlerOptions
    from sensor_msgs.msg import JointState

    from armguard.runtime.ros2.cdr import EffortWriter, decode_joint_state, encode_joint_state
    from armguard.runtime.ros2.node import sensor_qos

    def cost(f):
        dt = np.zeros(repeat)
        for k in range(repeat):
            t0 = time.perf_counter_ns()
            f()
            dt[k] = time.perf_counter_ns() - t0
        return float(np.median(dt)) * 1e-3

    n = len(names)
    raw = encode_joint_state(1, 2, names, np.ones(n), np.ones(n), np.ones(n))
    ctx = rclpy.Context()
    rclpy.init(context=ctx, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = rclpy.create_node("armguard_bench_micro", context=ctx)
        pub = node.create_publisher(JointState, "/armguard_bench_micro", sensor_qos(10))
        idle = node.create_subscription(JointState, "/armguard_bench_micro_idle", lambda m: None, sensor_qos(10))
        sub = node.create_subscription(JointState, "/armguard_bench_micro", lambda m: None, sensor_qos(10), raw=True)
        ex = SingleThreadedExecutor(context=ctx)
        ws = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, ctx.handle)
        msg, writer, eff = JointState(name=list(names)), EffortWriter(names), np.ones(n)

        def wait_ready():
            ws.clear_entities()
            ws.add_subscription(sub.handle)
            ws.wait(0)

        def publish_msg():
            msg.effort = eff.tolist()
            pub.publish(msg)
        out = {"publish_message": cost(publish_msg),
               "publish_bytes": cost(lambda: pub.publish(writer.write(1, 2, eff))),
               "deserialize_rclpy": cost(lambda: deserialize_message(raw, JointState)),
               "decode_cdr": cost(lambda: decode_joint_state(raw))}
        time.sleep(0.2)                  # the published messages are queued on `sub`: it is ready from here on
        out["wait_ready_waitset"] = cost(wait_ready)
        ex.add_node(node)
        node.destroy_subscription(sub)   # nothing ready for the executor now (idle has no publisher)
        out["spin_once_idle_executor"] = cost(lambda: ex.spin_once(timeout_sec=0))
        assert idle is not None
        ex.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
    return out


def _trial(log, names, thr, tmp, k, rt_priority, player_rt=0) -> dict:
    """One node process, one play of the log: the node's statistics and the player's."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from armguard.runtime.ros2.play import play
    from armguard.runtime.ros2.spin import realtime

    stats = tmp / f"stats{k}.json"
    env = dict(os.environ, ROS_DOMAIN_ID=str(20 + (os.getpid() + k) % 80), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               ROS_LOCALHOST_ONLY="1", ROS_LOG_DIR=str(tmp / "roslog"), RMW_IMPLEMENTATION="rmw_fastrtps_cpp")
    for key in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_LOG_DIR",
                "RMW_IMPLEMENTATION"):
        os.environ[key] = env[key]
    load0 = os.getloadavg()[0]
    node = subprocess.Popen([sys.executable, "-m", "armguard.cli", "-q", "ros2", "monitor", "--robot", "panda",
                             "--thresholds", str(thr), "--joints", ",".join(names), "--stats-out", str(stats),
                             "--rt-priority", str(rt_priority)],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    policy, param = os.sched_getscheduler(0), os.sched_getparam(0)
    player = realtime(player_rt)             # this thread and the middleware threads of its context
    ctx = rclpy.Context()
    rclpy.init(context=ctx, signal_handler_options=SignalHandlerOptions.NO)
    try:
        pl = play(log, names, rate=1.0, wait_s=60.0, context=ctx, linger_s=1.0)
    finally:
        rclpy.try_shutdown(context=ctx)
        os.sched_setscheduler(0, policy, param)
        node.send_signal(signal.SIGINT)
        try:
            _, err = node.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            node.kill()
            _, err = node.communicate()
    load1 = os.getloadavg()[0]
    if not stats.exists():
        raise RuntimeError(f"the monitor node wrote no statistics: {err[-1000:]}")
    st = json.loads(stats.read_text())
    row = {"published": pl["published"], "taken": st["samples"], "lost": pl["published"] - st["samples"],
           **{key: st.get(key) for key in TIMINGS}, "cpu_share": st.get("cpu_share"),
           "cpu_ms_per_message": st["cpu_share"] * st["wall_s"] / max(st["samples"], 1) * 1e3
           if st.get("cpu_share") is not None else None,
           "player_late_ms_p99": pl["late_ms_p99"], "load_avg_1min": [load0, load1], "scheduling": st.get("scheduling"),
           "player_scheduling": player}
    row["meets"] = _meets(row)
    return row


def _meets(row) -> dict:
    return {key.removesuffix("_ms"): row[key]["median"] <= TARGETS["median_ms"] and row[key]["p99"] <= TARGETS["p99_ms"]
            for key in ("receipt_to_publish_ms", "callback_ms")}


def _median_row(trials) -> dict:
    """The median over the trials of every figure."""
    med = lambda xs: float(np.median([x for x in xs if x is not None])) if any(x is not None for x in xs) else None  # noqa: E731
    out = {key: {q: med([(t[key] or {}).get(q) for t in trials]) for q in ("median", "p99", "max")} for key in TIMINGS}
    for key in ("cpu_share", "cpu_ms_per_message", "player_late_ms_p99"):
        out[key] = med([t[key] for t in trials])
    out["published"] = sum(t["published"] for t in trials)
    out["taken"] = sum(t["taken"] for t in trials)
    out["lost"] = out["published"] - out["taken"]
    loads = [x for t in trials for x in t["load_avg_1min"]]
    out["load_avg_1min"] = [min(loads), max(loads)]
    out["meets"] = _meets(out)
    return out


def run(quick: bool = False, trials: int | None = None, seconds: float | None = None) -> list[dict]:
    """[the median row] (its `trials`: the trials' rows); see the module docstring."""
    return [measure(quick, trials, seconds)]


def measure(quick: bool = False, trials: int | None = None, seconds: float | None = None,
            rt_priority: int | None = None, player_rt: int | None = None) -> dict:
    from armguard.runtime.ros2.extra import require

    require()
    from armguard.runtime.bench.replay import synthetic_log
    from armguard.runtime.control.monitor import MonitorOptions
    from armguard.runtime.logs.replay import replay
    from armguard.runtime.model import load_model
    from armguard.runtime.ros2.spin import RT_PRIORITY
    from armguard.runtime.scenarios.build import paper_k

    seconds = float((3.0 if quick else 20.0) if seconds is None else seconds)
    trials = int((1 if quick else TRIALS) if trials is None else trials)
    rt_priority = RT_PRIORITY if rt_priority is None else int(rt_priority)
    if player_rt is None:               # the arm's driver: real time below the node when the node is
        player_rt = max(rt_priority - 10, 1) if rt_priority else 0
    if not (seconds > 0 and trials > 0):
        raise ValueError(f"seconds {seconds} and trials {trials} must be positive")
    model = load_model("panda")
    log = synthetic_log(model, seconds=seconds)
    names = [f"panda_joint{i + 1}" for i in range(model.n)]
    opts = MonitorOptions(detector="momentum", k=paper_k(model.n), dt0=1e-3)
    cal = replay(log, model, opts, calibrate_until=seconds / 4).calibration
    feed = _core_feed_us(model, cal, opts, log, names)
    with tempfile.TemporaryDirectory(prefix="armguard-bench-ros2-") as tmp:
        tmp = Path(tmp)
        cal.save(tmp / "thr.json")
        rows = [_trial(log, names, tmp / "thr.json", tmp, k, rt_priority, player_rt) for k in range(trials)]
    micro = micro_us(names, 300 if quick else 2000)
    row = {"robot": "panda", "mode": "ros2_monitor_1kHz", "log_s": seconds, "trials_run": trials,
           "scheduling": sorted({str(t["scheduling"]) for t in rows}),
           "player_scheduling": sorted({str(t["player_scheduling"]) for t in rows}),
           **_median_row(rows), "core_feed_us": feed, "micro_us": micro, "targets": TARGETS, "cores": os.cpu_count(),
           "trials": rows}
    from armguard.console import LOG

    LOG.info(f"bench ros2: {summary(row)}")
    return row


def summary(row) -> str:
    """One line: the median over trials of the headline figures, and the load they were measured at."""
    r, c = row["receipt_to_publish_ms"], row["callback_ms"]
    return (f"{row['trials_run']} trials of {row['log_s']:g} s, median over trials: receipt to publish median "
            f"{r['median']:.3f} ms, p99 {r['p99']:.3f} ms; callback median {c['median']:.3f} ms, p99 {c['p99']:.3f} "
            f"ms; CPU share {row['cpu_share']:.3f} cores; lost {row['lost']}/{row['published']}; load average "
            f"(1 min) {row['load_avg_1min'][0]:.2f}-{row['load_avg_1min'][1]:.2f} on {row['cores']} cores; node at "
            f"{', '.join(row['scheduling'])}, player at {', '.join(row['player_scheduling'])} (late p99 "
            f"{row['player_late_ms_p99']:.3f} ms). Steps, us (median): " +
            ", ".join(f"{k} {v:.1f}" for k, v in row.get("micro_us", {}).items()))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m armguard.runtime.bench.ros2", description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=TRIALS, help=f"node runs (default {TRIALS})")
    ap.add_argument("--seconds", type=float, default=20.0, help="log length per trial, s (default 20)")
    ap.add_argument("--out", default="bench/results/ros2.json", help="JSON to write (default bench/results/ros2.json)")
    ap.add_argument("--rt-priority", type=int, help="the node's --rt-priority (default: the node's default; 0: normal)")
    ap.add_argument("--player-rt-priority", type=int, help="SCHED_FIFO priority of the player, as a robot "
                    "driver's (default: 10 below the node's when it runs real time, else 0: normal)")
    a = ap.parse_args(argv)
    if not (a.trials > 0 and a.seconds > 0):
        ap.error(f"--trials ({a.trials}) and --seconds ({a.seconds:g}) must be positive")
    from armguard.runtime.bench.run import _machine, write_json

    row = measure(trials=a.trials, seconds=a.seconds, rt_priority=a.rt_priority, player_rt=a.player_rt_priority)
    write_json(Path(a.out), {"machine": _machine(), "rows": [row]})
    print(f"{a.out}: {summary(row)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
