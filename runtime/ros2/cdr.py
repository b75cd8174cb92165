"""sensor_msgs/JointState straight from and to its serialized form (XCDR1 little endian, what ROS 2 middlewares
send): `decode_joint_state(buf) -> (sec, nanosec, names, position, velocity, effort)`, arrays as float64 views of
buf; `encode_joint_state(...) -> bytes` and `EffortWriter` (a fixed-names JointState with effort only, for
`Publisher.publish(bytes)`: rclpy's conversion of a Python message costs ~7 us of its ~11 us publish).

rclpy's conversion of a taken message into Python objects costs ~90 us per JointState on this host, against
~4 us for taking it serialized (measured); this decoder takes a few us (the names of the last message are
matched by one regex, the three arrays are views of one). Layout after the 4-byte encapsulation
header (alignment relative to its end): int32 sec, uint32 nanosec, string frame_id (uint32 length with the NUL,
bytes), sequence<string> name (uint32 count, each string 4-aligned), then position, velocity, effort:
sequence<double> (uint32 count, the doubles 8-aligned). Anything else (big endian, a short buffer) returns None:
the caller falls back to rclpy's deserializer. numpy only.
"""

from __future__ import annotations

import re
import struct

import numpy as np

_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")
_EMPTY = np.zeros(0)
_EMPTY.flags.writeable = False
_last = [(None, None)]          # the last name block: (names, a regex matching the block, padding bytes any)


def _names(buf, o):
    """(names, end) of the sequence<string> at offset o of buf. The padding between strings is not compared
    (serializers leave it unset): the last block matches when its count and each string's bytes do."""
    names, block = _last[0]
    if block is not None:
        hit = block.match(buf, o)
        if hit is not None:
            return names, hit.end()
    count = _U32.unpack_from(buf, o)[0]
    names, parts, p = [], [re.escape(bytes(buf[o:o + 4]))], o + 4
    for _ in range(count):
        pad = (-(p - 4)) % 4
        p += pad
        ln = _U32.unpack_from(buf, p)[0]
        names.append(bytes(buf[p + 4:p + 3 + ln]).decode("utf-8"))
        parts.append(b"." * pad + re.escape(bytes(buf[p:p + 4 + ln])))
        p += 4 + ln
    if p > len(buf):
        raise ValueError("short buffer")
    names = tuple(names)
    _last[0] = names, re.compile(b"".join(parts), re.DOTALL)
    return names, p


def _arrays(buf, o, sec, nsec, names):
    """The general case of the three float64 sequences from offset o (4-aligned): any of them empty."""
    out = []
    for _ in range(3):
        o = (o + 3) & ~3
        c = _U32.unpack_from(buf, o)[0]
        o += 4
        if c:
            o |= 4
            out.append(np.frombuffer(buf, "<f8", c, o))
            o += 8 * c
        else:
            out.append(_EMPTY)
    return sec, nsec, names, out[0], out[1], out[2]


def decode_joint_state(buf):
    """(sec, nanosec, names tuple, position (m,), velocity (m,) or (0,), effort (m,) or (0,)) or None."""
    try:
        if len(buf) < 16 or buf[0] != 0 or buf[1] != 1:      # CDR_LE encapsulation only
            return None
        u32 = _U32.unpack_from
        sec, nsec = _STAMP.unpack_from(buf, 4)
        names, o = _names(buf, (16 + u32(buf, 12)[0] + 3) & ~3)      # after frame_id, 4-aligned
        o0 = o = (o + 3) & ~3
        cp = u32(buf, o)[0]
        if cp:
            # the usual layout, all three sequences non-empty: their doubles in one run of 8-byte slots (at
            # offsets 4 mod 8: 8-aligned after the header), each count in the slot before its doubles
            p0 = (o + 4) | 4
            o = p0 + 8 * cp
            cv = u32(buf, o)[0]
            if cv:
                o += 8 + 8 * cv
                ce = u32(buf, o)[0]
                if ce:
                    a = np.frombuffer(buf, "<f8", cp + cv + ce + 2, p0)
                    return sec, nsec, names, a[:cp], a[cp + 1:cp + 1 + cv], a[cp + 2 + cv:]
        return _arrays(buf, o0, sec, nsec, names)
    except (struct.error, ValueError, UnicodeDecodeError):
        return None


def _pad(out: bytearray, align: int) -> None:
    """Zero bytes up to the next multiple of align (relative to the end of the 4-byte encapsulation header)."""
    out.extend(b"\0" * (-(len(out) - 4) % align))


def encode_joint_state(sec, nanosec, names, position=(), velocity=(), effort=(), frame_id="") -> bytes:
    """The CDR_LE serialization of a JointState (the layout `decode_joint_state` reads): stamp (int32 s,
    uint32 ns), frame_id, names, then position, velocity, effort (float64 sequences)."""
    out = bytearray(b"\0\x01\0\0")
    out += _STAMP.pack(int(sec), int(nanosec))
    for s in [frame_id]:
        b = s.encode("utf-8")
        out += _U32.pack(len(b) + 1) + b + b"\0"
    _pad(out, 4)
    out += _U32.pack(len(names))
    for s in names:
        _pad(out, 4)
        b = s.encode("utf-8")
        out += _U32.pack(len(b) + 1) + b + b"\0"
    for x in (position, velocity, effort):
        a = np.ascontiguousarray(x, "<f8").ravel()
        _pad(out, 4)
        out += _U32.pack(len(a))
        if len(a):
            _pad(out, 8)
            out += a.tobytes()
    return bytes(out)


class EffortWriter:
    """A JointState with fixed names, empty position and velocity and n efforts, serialized into one buffer:
    `write(sec, nanosec, effort (n,)) -> bytes`, only the stamp and the n doubles rewritten (~1 us)."""

    def __init__(self, names):
        self.n = n = len(names)
        self._buf = bytearray(encode_joint_state(0, 0, list(names), effort=np.zeros(n)))
        self._eff = np.frombuffer(self._buf, "<f8", n, len(self._buf) - 8 * n)

    def write(self, sec, nanosec, effort) -> bytes:
        _STAMP.pack_into(self._buf, 4, sec, nanosec)
        self._eff[:] = effort
        return bytes(self._buf)
