"""The serialized-JointState decoder against rclpy's own serializer and deserializer (the reference)."""

import numpy as np
import pytest

pytest.importorskip("rclpy")
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from armguard.runtime.ros2.cdr import decode_joint_state  # noqa: E402


@pytest.mark.parametrize("frame,names,m_vel", [("", ["panda_joint1", "panda_joint2"], 2),
                                               ("base_link", ["a", "bb", "ccc", "dddd", "e"], 0),
                                               ("x" * 7, [f"joint_{i}" for i in range(7)], 7),
                                               ("", [], 0)])
def test_decoder_equals_rclpy(frame, names, m_vel):
    rng = np.random.default_rng(len(names))
    m = JointState()
    m.header.stamp.sec, m.header.stamp.nanosec = 1_766_370_000 + len(frame), 123_456_789
    m.header.frame_id = frame
    m.name = names
    m.position = rng.standard_normal(len(names)).tolist()
    m.velocity = rng.standard_normal(m_vel).tolist() if m_vel else []
    m.effort = rng.standard_normal(len(names)).tolist()
    raw = serialize_message(m)
    ref = deserialize_message(raw, JointState)
    d = decode_joint_state(raw)
    assert d is not None
    sec, nsec, nm, p, v, e = d
    assert (sec, nsec) == (ref.header.stamp.sec, ref.header.stamp.nanosec) and list(nm) == list(ref.name)
    for a, b in ((p, ref.position), (v, ref.velocity), (e, ref.effort)):
        assert np.array_equal(a, np.asarray(b, float))
    assert decode_joint_state(raw[:10]) is None and decode_joint_state(b"\x00\x00" + raw[2:]) is None
