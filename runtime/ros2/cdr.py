"""sensor_msgs/JointState straight from its serialized form (XCDR1 little endian, what ROS 2 middlewares send):
`decode_joint_state(buf) -> (sec, nanosec, names, position, velocity, effort)`, arrays as float64 views of buf.

rclpy's conversion of a taken message into Python objects costs ~90 us per JointState on this host, against
~4 us for taking it serialized (measured); this decoder takes a few us. Layout after the 4-byte encapsulation
header (alignment relative to its end): int32 sec, uint32 nanosec, string frame_id (uint32 length with the NUL,
bytes), sequence<string> name (uint32 count, each string 4-aligned), then position, velocity, effort:
sequence<double> (uint32 count, the doubles 8-aligned). Anything else (big endian, a short buffer) returns None:
the caller falls back to rclpy's deserializer. numpy only.
"""

from __future__ import annotations

import struct

import numpy as np

_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")
_names_cache: dict[bytes, tuple] = {}


def decode_joint_state(buf):
    """(sec, nanosec, names tuple, position (m,), velocity (m,) or (0,), effort (m,) or (0,)) or None."""
    try:
        if len(buf) < 16 or buf[0] != 0 or buf[1] != 1:      # CDR_LE encapsulation only
            return None
        u32 = _U32.unpack_from
        sec, nsec = _STAMP.unpack_from(buf, 4)
        o = 12
        o += 4 + u32(buf, o)[0]                               # frame_id
        o = 4 + ((o - 4 + 3) & ~3)
        count = u32(buf, o)[0]
        o += 4
        n0 = o
        for _ in range(count):
            o = 4 + ((o - 4 + 3) & ~3)
            o += 4 + u32(buf, o)[0]
        key = bytes(buf[n0:o])
        names = _names_cache.get(key)
        if names is None:
            names, p = [], n0
            for _ in range(count):
                p = 4 + ((p - 4 + 3) & ~3)
                ln = u32(buf, p)[0]
                names.append(bytes(buf[p + 4:p + 3 + ln]).decode("utf-8"))
                p += 4 + ln
            names = tuple(names)
            if len(_names_cache) < 64:
                _names_cache[key] = names
        arrays = []
        for _ in range(3):
            o = 4 + ((o - 4 + 3) & ~3)
            c = u32(buf, o)[0]
            o += 4
            if c:
                o = 4 + ((o - 4 + 7) & ~7)
                arrays.append(np.frombuffer(buf, "<f8", c, o))
                o += 8 * c
            else:
                arrays.append(np.zeros(0))
        if o > len(buf):
            return None
        return sec, nsec, names, arrays[0], arrays[1], arrays[2]
    except (struct.error, ValueError, UnicodeDecodeError):
        return None
