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


def _fields(m):
    return (m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id, list(m.name), list(m.position),
            list(m.velocity), list(m.effort))


@pytest.mark.parametrize("frame,names,m_pos,m_vel,m_eff", [("", ["panda_joint1", "panda_joint2"], 2, 2, 2),
                                                           ("base_link", ["a", "bb", "ccc", "dddd", "e"], 5, 0, 5),
                                                           ("xy", [f"joint_{i}" for i in range(7)], 0, 0, 7),
                                                           ("abc", ["j"], 1, 1, 0), ("", [], 0, 0, 0)])
def test_encoder_read_back_by_rclpy(frame, names, m_pos, m_vel, m_eff):
    """rclpy's deserializer reads encode_joint_state's bytes (and EffortWriter's, rewritten) as the message they
    encode. (rclpy's own serialization leaves its padding bytes unset, so bytes are not compared.)"""
    from armguard.runtime.ros2.cdr import EffortWriter, encode_joint_state

    rng = np.random.default_rng(len(names) + m_vel)
    m = JointState()
    m.header.stamp.sec, m.header.stamp.nanosec = -5 + len(frame), 999_999_999
    m.header.frame_id = frame
    m.name = names
    m.position, m.velocity, m.effort = (rng.standard_normal(k).tolist() for k in (m_pos, m_vel, m_eff))
    raw = encode_joint_state(-5 + len(frame), 999_999_999, names, m.position, m.velocity, m.effort, frame_id=frame)
    assert _fields(deserialize_message(raw, JointState)) == _fields(m)
    assert len(raw) <= len(serialize_message(m))
    d = decode_joint_state(raw)
    assert (d[0], d[1], list(d[2])) == (m.header.stamp.sec, m.header.stamp.nanosec, names)
    for a, b in zip(d[3:], (m.position, m.velocity, m.effort)):
        assert np.array_equal(a, np.asarray(b, float))
    if m_pos + m_vel + m_eff:
        assert decode_joint_state(raw[:-1]) is None                  # the last double cut short
    w = EffortWriter(names)
    for sec, nsec in ((1_766_370_000, 1), (7, 500_000_000)):
        e = rng.standard_normal(len(names))
        ref = JointState(name=names, effort=e.tolist())
        ref.header.stamp.sec, ref.header.stamp.nanosec = sec, nsec
        assert _fields(deserialize_message(w.write(sec, nsec, e), JointState)) == _fields(ref)


def test_decoder_names_of_the_last_message_reused_only_when_they_match():
    """The decoder reuses the last message's names when the bytes match, padding aside (serializers leave it
    unset): a message with other names, or the same count and lengths with another name, decodes anew."""
    from armguard.runtime.ros2.cdr import encode_joint_state

    def raw(names, pad_byte):
        b = bytearray(encode_joint_state(3, 4, names, [1.0] * len(names), [2.0] * len(names), [3.0] * len(names)))
        o = 24                                   # the first name's length (after frame_id "" and the count)
        for s in names:
            o += 4 + len(s) + 1
            while (o - 4) % 4:
                b[o] = pad_byte                  # padding: any value
                o += 1
        return bytes(b)

    for names in (["j1", "j22", "j333"], ["j1", "j22", "j333"], ["j1", "j23", "j333"], ["j1", "j22"],
                  ["j1", "j22", "j333"]):
        for pad in (0, 0xA5, 0xFF):
            d = decode_joint_state(raw(names, pad))
            assert list(d[2]) == names and d[3].tolist() == [1.0] * len(names) and d[5].tolist() == [3.0] * len(names)
