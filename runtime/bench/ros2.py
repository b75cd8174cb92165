"""`armguard bench ros2` (bench/ros2.json): the monitor node's own cost per JointState at 1 kHz over localhost DDS.

A deterministic 7-joint Panda log (`bench.replay.synthetic_log`: 1 kHz stamps with jitter and 2-9 ms gaps; 20 s,
quick 3 s) is calibrated on its first quarter; `armguard ros2 monitor` runs in a process of its own with its
defaults (queue 100) and this process plays the log at real time (`play.play`) in a ROS domain of its own,
localhost only. The node records per message (`node.MonitorNode.stats`):
  callback_ms            callback entry -> after the last publish (monitor update + 4 publishes): its own work
  receipt_to_publish_ms  the middleware's receive stamp -> after the last publish: + queueing and executor
                         wake-up, what a consumer of the flags sees added by the node
  cpu_share              the node process's CPU time (all threads, DDS included) / wall time while messages
                         flowed, in cores (1.0 = one core busy)
and in this process, without DDS, `MonitorCore.feed` per sample (the monitor's share). Rows also carry the
host's load average before and after: the figures are from a shared 2-core host, read them with it.
Targets: callback and receipt-to-publish median <= 0.2 ms, p99 <= 1 ms.
"""

from __future__ import annotations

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


def _core_feed_us(model, cal, opts, log, names) -> dict:
    from armguard.runtime.ros2.core import MonitorCore

    core = MonitorCore(model, cal, opts)
    dt = np.zeros(len(log.t))
    for k in range(len(log.t)):
        t0 = time.perf_counter_ns()
        core.feed(log.t[k], names, log.q[k], log.qd[k], log.tau[k])
        dt[k] = time.perf_counter_ns() - t0
    return {"median": float(np.median(dt)) * 1e-3, "p99": float(np.percentile(dt, 99)) * 1e-3}


def run(quick: bool = False) -> list[dict]:
    from armguard.runtime.ros2.extra import require

    require()
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from armguard.runtime.bench.replay import synthetic_log
    from armguard.runtime.control.monitor import MonitorOptions
    from armguard.runtime.logs.replay import replay
    from armguard.runtime.model import load_model
    from armguard.runtime.ros2.play import play
    from armguard.runtime.scenarios.build import paper_k

    seconds = 3.0 if quick else 20.0
    model = load_model("panda")
    log = synthetic_log(model, seconds=seconds)
    names = [f"panda_joint{i + 1}" for i in range(model.n)]
    opts = MonitorOptions(detector="momentum", k=paper_k(model.n), dt0=1e-3)
    cal = replay(log, model, opts, calibrate_until=seconds / 4).calibration
    feed = _core_feed_us(model, cal, opts, log, names)
    with tempfile.TemporaryDirectory(prefix="armguard-bench-ros2-") as tmp:
        tmp = Path(tmp)
        cal.save(tmp / "thr.json")
        env = dict(os.environ, ROS_DOMAIN_ID=str(20 + os.getpid() % 80), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                   ROS_LOCALHOST_ONLY="1", ROS_LOG_DIR=str(tmp / "roslog"), RMW_IMPLEMENTATION="rmw_fastrtps_cpp")
        for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_LOG_DIR",
                  "RMW_IMPLEMENTATION"):
            os.environ[k] = env[k]
        load0 = os.getloadavg()
        node = subprocess.Popen([sys.executable, "-m", "armguard.cli", "-q", "ros2", "monitor", "--robot", "panda",
                                 "--thresholds", str(tmp / "thr.json"), "--joints", ",".join(names),
                                 "--stats-out", str(tmp / "stats.json")], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        ctx = rclpy.Context()
        rclpy.init(context=ctx, signal_handler_options=SignalHandlerOptions.NO)
        try:
            pl = play(log, names, rate=1.0, wait_s=60.0, context=ctx, linger_s=1.0)
        finally:
            rclpy.try_shutdown(context=ctx)
            node.send_signal(signal.SIGINT)
            try:
                _, err = node.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                node.kill()
                _, err = node.communicate()
        load1 = os.getloadavg()
        if not (tmp / "stats.json").exists():
            raise RuntimeError(f"the monitor node wrote no statistics: {err[-1000:]}")
        st = json.loads((tmp / "stats.json").read_text())
    cb, rx = st["callback_ms"], st["receipt_to_publish_ms"]
    row = {"robot": "panda", "mode": "ros2_monitor_1kHz", "log_s": seconds, "published": pl["published"],
           "taken": st["samples"], "lost": pl["published"] - st["samples"], "callback_ms": cb,
           "receipt_to_publish_ms": rx, "cpu_share": st.get("cpu_share"),
           "cpu_ms_per_message": st["cpu_share"] * st["wall_s"] / max(st["samples"], 1) * 1e3
           if st.get("cpu_share") is not None else None,
           "core_feed_us": feed, "player_late_ms_p99": pl["late_ms_p99"], "targets": TARGETS,
           "meets": {"callback": cb["median"] <= TARGETS["median_ms"] and cb["p99"] <= TARGETS["p99_ms"],
                     "receipt_to_publish": rx["median"] <= TARGETS["median_ms"] and rx["p99"] <= TARGETS["p99_ms"]},
           "load_avg_1min": [load0[0], load1[0]], "cores": os.cpu_count()}
    return [row]
