"""End to end over real DDS on this host only: `armguard ros2 play` (one process) publishes a simulated Panda run
with an injected contact as JointState at 1 kHz, `armguard ros2 monitor` (another) reports the collision with
the same joint and within 1 ms of the sample `armguard replay` reports on the same CSV; after ~/reset, the clean
run gives nothing. The services (reset, reload while idle only) are called over DDS too.

Traffic stays on localhost (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, ROS_LOCALHOST_ONLY=1) in a domain of its
own. The comparison is by sample stamp, not by wall time: the only waits are bounded timeouts."""

import copy
import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from armguard.runtime.ros2.extra import missing

if missing():
    pytest.skip(f"the ros2 extra is not installed ({missing()})", allow_module_level=True)

from armguard.cli import main  # noqa: E402
from armguard.runtime.control.calibration import load_calibration  # noqa: E402
from armguard.runtime.control.monitor import MonitorOptions  # noqa: E402
from armguard.runtime.logs.identify import identify_log  # noqa: E402
from armguard.runtime.logs.inject import Injection, inject  # noqa: E402
from armguard.runtime.logs.io import read_log, run_log, write_log  # noqa: E402
from armguard.runtime.logs.replay import replay, run_monitor  # noqa: E402
from armguard.runtime.model import load_model  # noqa: E402
from armguard.runtime.scenarios.build import paper_k  # noqa: E402
from armguard.runtime.scenarios.scenario import load_scenario  # noqa: E402
from armguard.runtime.simulation.loop import simulate  # noqa: E402

pytestmark = pytest.mark.slow     # 35-60 s measured on this 2-core host at load 10-13 (simulation included)

NAMES = [f"panda_joint{i + 1}" for i in range(7)]
ARM = "1.0"          # s: the rule arms after the start-up transient of the run (both replay and the node)


def ros_env(tmp_path) -> dict:
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(120 + os.getpid() % 100), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               ROS_LOCALHOST_ONLY="1", ROS_LOG_DIR=str(tmp_path / "roslog"), RMW_IMPLEMENTATION="rmw_fastrtps_cpp",
               PYTHONUNBUFFERED="1")
    env.pop("ROS_STATIC_PEERS", None)
    return env


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    """A 4 s simulated Panda run: parameters identified from it, thresholds from its first 2.5 s (armed after
    1 s), and the same run with a 30 N contact on link 5 from t = 3 s (runtime/logs/inject.py)."""
    d = tmp_path_factory.mktemp("e2e")
    m = load_model("panda")
    sc = load_scenario("converge").replace(robot="panda", duration=4.0, seed=3)
    log = run_log(simulate(sc, model=m, detector="none"))
    a = np.array(identify_log(log, m)["base_params"])
    (d / "params.json").write_text(json.dumps({"robot": "panda", "base_params": a.tolist()}))
    opts = MonitorOptions(detector="momentum", k=paper_k(7), persistence_s=5e-3, observer_gain=50.0,
                          dt0=float(np.median(np.diff(log.t))), arm_after_s=float(ARM))
    replay(log, m, opts, a_hat=a, calibrate_until=2.5).calibration.save(d / "thr.json")
    hit = copy.copy(log)
    hit.tau = inject(log, m.spec, [Injection(link=5, force=30.0, start=3.0, duration=0.3, direction="x")])[0]
    write_log(d / "clean.csv", log)
    write_log(d / "contact.csv", hit)
    return d, m, opts, a


def _replay_reference(d, m, opts, a, name, tmp_path):
    """What `armguard replay` says on the CSV: its summary (CLI) and the latched detection (the same engine)."""
    out = tmp_path / f"replay_{name}"
    assert main(["replay", str(d / f"{name}.csv"), "--robot", "panda", "--out", str(out), "--thresholds",
                 str(d / "thr.json"), "--params", str(d / "params.json"), "--arm-after", ARM, "--no-plots"]) == 0
    s = json.loads((out / "summary.json").read_text())
    log = read_log(d / f"{name}.csv", n=7)
    mon = run_monitor(log, m, opts, load_calibration(d / "thr.json", m), a_hat=a)[3]
    return s, mon.status.t_detect, [NAMES[i] for i in np.flatnonzero(mon.status.joints)], len(log.t)


class Listener:
    """The test's own rclpy node: what the monitor publishes, and its services."""

    def __init__(self):
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from rclpy.signals import SignalHandlerOptions
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Bool
        from std_srvs.srv import Trigger

        self.rclpy = rclpy
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node("armguard_test_listener", context=self.ctx)
        self.lock = threading.Lock()
        self.collision_joints, self.collision, self.samples = [], [], 0
        self.node.create_subscription(JointState, "/armguard_monitor/collision_joints", self._cj,
                                      QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.node.create_subscription(Bool, "/armguard_monitor/collision", self._col, QoSProfile(depth=1000))
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._diag, QoSProfile(depth=100))
        self.reset = self.node.create_client(Trigger, "/armguard_monitor/reset")
        self.reload = self.node.create_client(Trigger, "/armguard_monitor/reload_thresholds")
        self.Trigger = Trigger
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        try:
            while self.ctx.ok():
                self.ex.spin_once(timeout_sec=0.05)
        except Exception:        # the context went away at close()
            pass

    def _cj(self, m):
        with self.lock:
            self.collision_joints.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, list(m.name)))

    def _col(self, m):
        with self.lock:
            self.collision.append(bool(m.data))

    def _diag(self, m):
        for s in m.status:
            if s.name.startswith("armguard:"):
                v = {kv.key: kv.value for kv in s.values}
                with self.lock:
                    self.samples = max(self.samples, int(v.get("samples", 0)))

    def call(self, client, timeout=30.0):
        assert client.wait_for_service(timeout_sec=timeout), "the monitor's services did not appear"
        fut = client.call_async(self.Trigger.Request())
        t_end = time.monotonic() + timeout
        while not fut.done() and time.monotonic() < t_end:
            time.sleep(0.02)
        assert fut.done(), "no answer from the service"
        return fut.result()

    def wait_samples(self, n, timeout=45.0):
        """Until the monitor has taken n samples (its diagnostics say so) or nothing new came for 1.5 s (the
        player has finished: a sample that did not arrive by then was lost on the way)."""
        t_end, last, t_last = time.monotonic() + timeout, -1, time.monotonic()
        while time.monotonic() < t_end:
            with self.lock:
                s = self.samples
            if s >= n:
                return s
            if s != last:
                last, t_last = s, time.monotonic()
            elif time.monotonic() - t_last > 1.5:
                break
            time.sleep(0.1)
        return last

    def close(self):
        self.ex.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.ctx)


def _play(csv, env, tmp_path):
    r = subprocess.run([sys.executable, "-m", "armguard.cli", "ros2", "play", str(csv), "--robot", "panda",
                        "--names", ",".join(NAMES)], env=env, capture_output=True, text=True, timeout=90)
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stderr + r.stdout


def test_node_reports_the_collision_replay_reports_and_nothing_on_a_clean_run(data, tmp_path, monkeypatch):
    d, m, opts, a = data
    s_hit, t_ref, joints_ref, N = _replay_reference(d, m, opts, a, "contact", tmp_path)
    s_clean, t_clean, _, _ = _replay_reference(d, m, opts, a, "clean", tmp_path)
    assert t_ref is not None and s_hit["false_alarms"] >= 1 and s_hit["false_alarm_times_s"][0] == t_ref
    assert t_clean is None and s_clean["false_alarms"] == 0
    env = ros_env(tmp_path)
    for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOCALHOST_ONLY", "ROS_LOG_DIR",
              "RMW_IMPLEMENTATION"):
        monkeypatch.setenv(k, env[k])
    stats = tmp_path / "stats.json"
    node = subprocess.Popen([sys.executable, "-m", "armguard.cli", "ros2", "monitor", "--robot", "panda",
                             "--thresholds", str(d / "thr.json"), "--params", str(d / "params.json"),
                             "--arm-after", ARM, "--queue", "5000", "--stats-out", str(stats)],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lis = Listener()
    try:
        assert lis.reset.wait_for_service(timeout_sec=60.0), "the monitor node did not come up"
        _play(d / "contact.csv", env, tmp_path)
        got = lis.wait_samples(N)
        with lis.lock:
            hits = [h for h in lis.collision_joints if h[1]]
        assert hits, f"no collision reported ({got} of {N} samples taken)"
        t_node, joints_node = hits[0]
        assert joints_node == joints_ref
        assert abs(t_node - t_ref) <= 1e-3 + 1e-9, (t_node, t_ref)
        assert not lis.call(lis.reload).success                # not idle: a collision is latched
        assert lis.call(lis.reset).success
        with lis.lock:
            n_before = len(lis.collision)
        assert lis.call(lis.reload).success                    # idle now
        _play(d / "clean.csv", env, tmp_path)
        lis.wait_samples(2 * N)
        time.sleep(0.5)
        with lis.lock:
            after, cj = lis.collision[n_before:], [h for h in lis.collision_joints if h[1]]
        assert after and not any(after), "the clean run raised the collision flag"
        assert len(cj) == 1                                    # only the contact run's
    finally:
        lis.close()
        node.send_signal(signal.SIGINT)
        try:
            out, _ = node.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            node.kill()
            out, _ = node.communicate()
    st = json.loads(stats.read_text())
    assert st["resets"] == 1 and st["reloads"] == 1 and st["t_collision"] is None, out[-2000:]
    assert st["samples"] <= 2 * N and st["dropped_out_of_order"] == 0
    print(f"e2e: node {t_node:.6f} s {joints_node} vs replay {t_ref:.6f} s {joints_ref}; samples taken "
          f"{st['samples']} of {2 * N}; callback median {st['callback_ms']['median']:.3f} ms")
