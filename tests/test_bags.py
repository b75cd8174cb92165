"""rosbag2 (sqlite3, MCAP) and lone .mcap files as logs: the same replay summary and identification as the CSV of
the same simulated Panda run; joint names mapped by name; bad bags named with exit status 2."""

import dataclasses
import json

import numpy as np
import pytest

pytest.importorskip("rosbags")
pytest.importorskip("mcap_ros2")

from armguard.cli import main  # noqa: E402
from armguard.runtime.logs.bags import bag_columns, joint_map, stamps_ns, write_bag  # noqa: E402
from armguard.runtime.logs.io import read_log, run_log, write_log  # noqa: E402
from armguard.runtime.model import load_model  # noqa: E402
from armguard.runtime.scenarios.scenario import load_scenario  # noqa: E402
from armguard.runtime.simulation.loop import simulate  # noqa: E402

NAMES = [f"panda_joint{i + 1}" for i in range(7)]
INJECT = "link=5,force=30,start=3.0,duration=0.3,direction=x"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A 4 s simulated Panda run (Fourier trajectory, adaptive controller, realistic sensors) as CSV and as
    rosbag2 in both storages, JointState names panda_joint1..7 (Franka's)."""
    d = tmp_path_factory.mktemp("bags")
    m = load_model("panda")
    sc = load_scenario("converge").replace(robot="panda", duration=4.0, seed=3)
    log = run_log(simulate(sc, model=m, detector="none"))
    # a JointState bag carries no desired trajectory: the CSV it is compared with leaves it out too (replay's
    # defaults depend on it, e.g. the reversal band)
    log = dataclasses.replace(log, q_des=None, qd_des=None, qdd_des=None)
    write_log(d / "run.csv", log)
    for st in ("sqlite3", "mcap"):
        write_bag(d / f"bag_{st}", log, st, names=NAMES)
    return d, log, m


def _summary(path, out, extra=()):
    assert main(["replay", str(path), "--robot", "panda", "--out", str(out), "--calibrate-until", "2.5",
                 "--arm-after", "1.0", "--inject", INJECT, "--no-plots", *extra]) == 0
    s = json.loads((out / "summary.json").read_text())
    for k in ("log", "wall_s", "us_per_sample"):
        s.pop(k)
    return s


def _same(a, b, path=""):
    """Equal structure; ints and strings equal, floats within 1e-9 (the bag's stamps are rounded to the ns)."""
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            _same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{path}[{i}]")
    elif isinstance(a, float):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-9), path
    else:
        assert a == b, path


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_bag_replay_summary_equals_the_csv(run, storage, tmp_path):
    d, log, m = run
    ref = _summary(d / "run.csv", tmp_path / "csv")
    assert ref["injections"][0]["detected"] and ref["samples"] == len(log.t)     # a summary with content
    _same(ref, _summary(d / f"bag_{storage}", tmp_path / storage))


@pytest.mark.slow     # two identifications of a 7-joint log per storage
@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_bag_identification_equals_the_csv(run, storage, tmp_path):
    d, log, m = run
    out = {}
    for name, path in (("csv", d / "run.csv"), ("bag", d / f"bag_{storage}")):
        assert main(["identify", str(path), "--robot", "panda", "--out", str(tmp_path / f"{name}.json")]) == 0
        out[name] = json.loads((tmp_path / f"{name}.json").read_text())
    a, b = np.array(out["csv"]["base_params"]), np.array(out["bag"]["base_params"])
    np.testing.assert_allclose(b, a, rtol=1e-6, atol=1e-9 * np.abs(a).max())
    np.testing.assert_allclose(out["bag"]["validation_rms_Nm"], out["csv"]["validation_rms_Nm"], rtol=1e-6)


def test_mcap_bag_decodes_with_the_reference_reader_and_as_a_lone_file(run):
    """The MCAP bag rosbags writes, read by the mcap library itself (the format's reference implementation,
    an independent decoder): the log's samples exactly, stamps to the ns; and the .mcap alone is a log too."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    d, log, m = run
    (f,) = (d / "bag_mcap").glob("*.mcap")
    with open(f, "rb") as fh:
        msgs = [dm for _s, _c, _m, dm in make_reader(fh, decoder_factories=[DecoderFactory()]).iter_decoded_messages()]
    assert len(msgs) == len(log.t)
    ns = stamps_ns(log.t)
    assert all(mm.header.stamp.sec * 10**9 + mm.header.stamp.nanosec == k for mm, k in zip(msgs, ns))
    assert np.array_equal(np.array([mm.position for mm in msgs]), log.q)
    assert np.array_equal(np.array([mm.effort for mm in msgs]), log.tau)
    assert list(msgs[0].name) == NAMES
    lone = read_log(f, n=7)
    assert np.array_equal(lone.q, log.q) and np.array_equal(lone.qd, log.qd) and np.array_equal(lone.tau, log.tau)
    assert np.abs(lone.t - log.t).max() < 1e-9


def _custom_bag(path, log, rows, storage="sqlite3", topic="/joint_states"):
    """A bag of hand-made JointState messages: rows = [(k, names, order, with_velocity)] (order: a permutation
    of the log's joints giving each name's column), and gripper messages for k = None."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    JS, H, T = (store.types[x] for x in ("sensor_msgs/msg/JointState", "std_msgs/msg/Header",
                                          "builtin_interfaces/msg/Time"))
    plug = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}[storage]
    with Writer(path, version=9, storage_plugin=plug) as w:
        c = w.add_connection(topic, "sensor_msgs/msg/JointState", typestore=store)
        ns_all = stamps_ns(log.t)
        for i, (k, names, order, vel) in enumerate(rows):
            ns = int(ns_all[k]) if k is not None else int(ns_all[rows[i - 1][0]]) + 1
            stamp = T(sec=ns // 10**9, nanosec=ns % 10**9)
            if k is None:
                msg = JS(header=H(stamp=stamp, frame_id=""), name=["panda_finger_joint1", "panda_finger_joint2"],
                         position=np.array([0.04, 0.04]), velocity=np.zeros(2), effort=np.zeros(2))
            else:
                msg = JS(header=H(stamp=stamp, frame_id=""), name=names, position=log.q[k][order],
                         velocity=log.qd[k][order] if vel else np.zeros(0), effort=log.tau[k][order])
            w.write(c, ns, store.serialize_cdr(msg, "sensor_msgs/msg/JointState"))
    return path


def test_joint_names_mapped_by_name(run, tmp_path):
    """Names in a shuffled order, a gripper's JointState on the same topic, no velocities: the same q and tau
    columns in the spec's order; UR-style names need --joints, and are then mapped by it."""
    d, log, m = run
    perm = np.random.default_rng(1).permutation(7)
    names = [NAMES[j] for j in perm]               # message entry i is spec joint perm[i]
    rows = []
    for k in range(300):
        rows.append((k, names, perm, False))
        if k % 50 == 7:
            rows.append((None, None, None, False))
    bag = _custom_bag(tmp_path / "shuffled", log, rows, "mcap")
    cols = bag_columns(bag, 7)
    assert np.array_equal(cols["q"], log.q[:300]) and np.array_equal(cols["tau"], log.tau[:300])
    assert "qd" not in cols
    lg = read_log(bag, n=7)
    assert lg.qd_estimated and lg.q.shape == (300, 7)
    ur = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_a", "wrist_b", "wrist_c", "flange_x"]
    bag2 = _custom_bag(tmp_path / "ur", log, [(k, ur, np.arange(7), True) for k in range(100)])
    assert main(["replay", str(bag2), "--robot", "panda", "--out", str(tmp_path / "o"), "--no-plots"]) == 2
    cols = bag_columns(bag2, 7, joints=ur[::-1])
    assert np.array_equal(cols["q"], log.q[:100, ::-1])
    assert joint_map(["a1", "b2", "joint_1", "joint_2"], 2) == ["joint_1", "joint_2"]
    assert joint_map(["link2", "link1", "x"], 2, ["link1", "link2"]) == ["link1", "link2"]
    assert joint_map(["a1", "a2", "b1", "b2"], 2) is None               # two families: ambiguous


def test_bad_bags_exit_2_naming_the_field(run, tmp_path, capsys):
    d, log, m = run
    cases = [
        ([str(d / "bag_sqlite3"), "--topic", "/nothing"], "--topic"),
        ([str(tmp_path)], "metadata.yaml"),                                # a folder that is not a bag
        ([str(d / "bag_mcap"), "--joints", "a,b"], "--joints"),
        ([str(d / "bag_sqlite3"), "--joints", ",".join(f"j{i}" for i in range(7))], "--joints"),
    ]
    (tmp_path / "junk.mcap").write_bytes(b"\x89MCAP0\r\nnot really")
    cases.append(([str(tmp_path / "junk.mcap")], "<file>"))
    for argv, field in cases:
        assert main(["replay", *argv, "--robot", "panda", "--out", str(tmp_path / "o"), "--no-plots"]) == 2, argv
        err = capsys.readouterr().err
        assert field in err, (argv, err)
        assert not (tmp_path / "o").exists()
