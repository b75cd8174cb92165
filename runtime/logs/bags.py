"""ROS 2 recordings as logs: `sensor_msgs/JointState` from a rosbag2 folder (sqlite3 or MCAP storage) or a lone
`.mcap` file, returned as the columns `read_log` turns into a `RobotLog` (the same object a CSV or NPZ gives).

  t      s, the messages' header stamps (sec + nanosec 1e-9); when every header stamp is zero (a driver that
         does not stamp), the recording's receive stamps, with a warning
  q      rad,   JointState.position
  qd     rad/s, JointState.velocity (absent when every message's is empty: then estimated, as for a CSV)
  tau    N m,   JointState.effort (required)

Joint order: the message's `name` field is mapped to the spec's joints (`joint_map`): an explicit `joints`
list (message names in the spec's joint order) if given; else the spec's link names if the message has all of
them; else the one family `<prefix>1 .. <prefix>n` (e.g. panda_joint1..7, joint_1..joint_6). Messages that
do not carry the mapped joints (a gripper's own JointState on the same topic) are skipped and counted.

Use from code (what `armguard replay`, `identify` and `calibrate --log` do):

    from armguard.runtime.logs.io import read_log
    log = read_log("run_bag/", n=model.n, topic="/joint_states", joints=None, names=link_names(model))

or `read_bag_log(path, model, topic, joints)`. On the command line, `add_bag_arguments(parser)` adds
--topic and --joints, and `bag_options(args, model)` gives read_log's keyword arguments.

Libraries (the `ros2` extra), imported only when a bag is read: `rosbags` for rosbag2 folders (both storages,
the standard message definitions built in, also the writer `write_bag` uses); `mcap` + `mcap-ros2-support`
(the format's reference reader, decoding with the schema stored in the file) for a lone `.mcap` file, which
rosbags' reader does not open without a metadata.yaml. This module is numpy-only at import.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from armguard.errors import InputError

DEFAULT_TOPIC = "/joint_states"
JOINT_STATE = "sensor_msgs/msg/JointState"
EXTRA = "pip install 'armguard[ros2]'"


def is_bag(path) -> bool:
    """A rosbag2 folder (any folder: that it is a bag is checked when read), a `.mcap` file, or a bag's `.db3`."""
    p = Path(path)
    return p.is_dir() or p.suffix in (".mcap", ".db3")


def link_names(model) -> list[str]:
    """The spec's joint (link) names, in joint order."""
    return [lk.name for lk in model.spec.links]


def parse_joints(text: str | None, n: int, where="--joints") -> list[str] | None:
    """'a,b,c' -> ['a', 'b', 'c'] (n distinct names) or None."""
    if text is None:
        return None
    names = [s.strip() for s in text.split(",") if s.strip()]
    if len(names) != n:
        raise InputError(where, text, f"needs {n} comma-separated joint names (one per spec joint), got {len(names)}")
    if len(set(names)) != n:
        raise InputError(where, text, "names a joint twice")
    return names


def joint_map(names, n: int, spec_names=None, explicit=None) -> list[str] | None:
    """The message names (n,) that are the spec's joints 1..n, or None when `names` does not carry them.

    explicit: the user's list (used as is); else spec_names when all are in `names`; else the single family
    of names `<prefix><i>` (i = 1..n, an optional separator before i) that covers 1..n."""
    names = list(names)
    have = set(names)
    if explicit is not None:
        return list(explicit) if have.issuperset(explicit) else None
    if spec_names is not None and len(spec_names) == n and have.issuperset(spec_names):
        return list(spec_names)
    fam: dict[str, dict[int, str]] = {}
    for nm in names:
        m = re.fullmatch(r"(.*?)[_\-]?(\d+)", nm)
        if m:
            fam.setdefault(m.group(1), {})[int(m.group(2))] = nm
    full = [f for f, idx in fam.items() if all(i in idx for i in range(1, n + 1))]
    if len(full) != 1:
        return None
    return [fam[full[0]][i] for i in range(1, n + 1)]


def bag_options(args, model) -> dict:
    """read_log's keyword arguments from --topic/--joints (`add_bag_arguments`)."""
    return {"topic": getattr(args, "topic", None) or DEFAULT_TOPIC,
            "joints": parse_joints(getattr(args, "joints", None), model.n),
            "names": link_names(model)}


def add_bag_arguments(p) -> None:
    """--topic and --joints on a command that reads a log."""
    p.add_argument("--topic", default=DEFAULT_TOPIC, help="JointState topic when the log is a rosbag2 folder or an "
                   f".mcap file (default {DEFAULT_TOPIC})")
    p.add_argument("--joints", metavar="NAME,...", help="the message's joint names in the spec's joint order "
                   "(default: the spec's link names, else <prefix>1..n such as panda_joint1..7)")


def _require(*mods):
    import importlib

    for m in mods:
        try:
            importlib.import_module(m)
        except ImportError as e:
            raise InputError("<bag>", "ros2 extra", f"reading a bag needs {m} ({e}): {EXTRA}") from None


# ------------------------------------------------------------------ reading
def _rosbag2_messages(path: Path, topic: str):
    """(header_ns, record_ns, names, position, velocity, effort) per JointState message of a rosbag2 folder."""
    _require("rosbags")
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    if not (path / "metadata.yaml").exists():
        raise InputError(path, "metadata.yaml", "missing: not a rosbag2 folder (give a CSV, NPZ, rosbag2 folder "
                         "or .mcap file)")
    store = get_typestore(Stores.ROS2_HUMBLE)     # JointState is the same message in every ROS 2 distribution
    try:
        reader = Reader(path)
        reader.open()
    except Exception as e:   # rosbags' ReaderError and YAML errors: the bag is not readable
        raise InputError(path, "metadata.yaml", f"not a readable rosbag2 bag: {e}") from None
    try:
        _connections(path, topic, [(c.topic, c.msgtype) for c in reader.connections])
        use = [c for c in reader.connections if c.topic == topic]
        des = store.deserialize_cdr
        for conn, ts, raw in reader.messages(connections=use):
            m = des(raw, conn.msgtype)
            yield (m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec, ts, m.name, m.position,
                   m.velocity, m.effort)
    finally:
        reader.close()


def _mcap_messages(path: Path, topic: str):
    """The same from a lone .mcap file (schemas stored in the file)."""
    _require("mcap", "mcap_ros2")
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    try:
        fh = open(path, "rb")
    except OSError as e:
        raise InputError(path, "<file>", f"cannot read: {e.strerror or e}") from None
    with fh:
        try:
            reader = make_reader(fh, decoder_factories=[DecoderFactory()])
            summary = reader.get_summary()
            chans = [] if summary is None else [(c.topic, summary.schemas[c.schema_id].name)
                                                for c in summary.channels.values()]
            if summary is not None:
                _connections(path, topic, chans)
            for _s, _c, msg, m in reader.iter_decoded_messages(topics=[topic], log_time_order=False):
                yield (m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec, msg.log_time, m.name,
                       m.position, m.velocity, m.effort)
        except InputError:
            raise
        except Exception as e:   # the mcap library's own errors: a damaged or foreign file
            raise InputError(path, "<file>", f"not a readable MCAP file: {type(e).__name__}: {e}") from None


def _connections(path, topic, chans):
    types = {t for tp, t in chans if tp == topic}
    if not types:
        have = sorted({tp for tp, _ in chans})
        raise InputError(path, "--topic", f"no topic {topic!r} in the bag (topics: {', '.join(have) or 'none'})")
    bad = types - {JOINT_STATE, "sensor_msgs/JointState"}
    if bad:
        raise InputError(path, "--topic", f"{topic} carries {', '.join(sorted(bad))}, not {JOINT_STATE}")
    return chans


def bag_columns(path, n: int | None = None, topic: str = DEFAULT_TOPIC, joints=None, names=None) -> dict:
    """{"t": (N,), "q": (N, n), "qd": (N, n) (when recorded), "tau": (N, n)} from the JointState messages on
    `topic` of a rosbag2 folder or a .mcap file; see the module docstring. n: the spec's joint count (needed
    unless `joints` or `names` gives it). InputError (path, field, problem) on a bag that cannot serve."""
    from armguard.console import LOG

    path = Path(path)
    n = n if n is not None else len(joints if joints is not None else (names or []))
    if not n:
        raise InputError(path, "--joints", "the joint count is unknown: pass the robot")
    topic = topic or DEFAULT_TOPIC
    if path.suffix == ".db3":            # a rosbag2 folder's database: the folder
        path = path.parent
    gen = _mcap_messages(path, topic) if path.suffix == ".mcap" and path.is_file() else _rosbag2_messages(path, topic)
    chosen, cache = None, {}
    t_h, t_r, Q, QD, TAU = [], [], [], [], []
    skipped, first_names, k = 0, None, -1
    for k, (th, tr, nm, pos, vel, eff) in enumerate(gen):
        key = tuple(nm)
        if first_names is None:
            first_names = key
        idx = cache.get(key)
        if idx is None:
            if chosen is None:
                chosen = joint_map(key, n, names, joints)
            where = {s: i for i, s in enumerate(key)}
            idx = cache[key] = (np.array([where[s] for s in chosen], int)
                                if chosen is not None and all(s in where for s in chosen) else False)
        if idx is False:
            skipped += 1
            continue
        m = len(key)
        pos, vel, eff = np.asarray(pos, float), np.asarray(vel, float), np.asarray(eff, float)
        if len(pos) != m:
            raise InputError(path, f"{topic}: position", f"message {k} has {len(pos)} positions for {m} names")
        if len(eff) != m:
            raise InputError(path, f"{topic}: effort", f"message {k} has {len(eff)} efforts for {m} names (the "
                             "monitor needs the joint torques)")
        if len(vel) not in (0, m):
            raise InputError(path, f"{topic}: velocity", f"message {k} has {len(vel)} velocities for {m} names")
        t_h.append(th)
        t_r.append(tr)
        Q.append(pos[idx])
        TAU.append(eff[idx])
        QD.append(vel[idx] if len(vel) else None)
    if k < 0:
        raise InputError(path, "--topic", f"no messages on {topic}")
    if not Q:
        raise InputError(path, "--joints", f"the message names {list(first_names)} do not give the spec's {n} joints"
                         f"{'' if names is None else ' (' + ', '.join(names) + ')'}: pass --joints NAME1,...,NAME{n}")
    if skipped:
        LOG.info(f"{path}: skipped {skipped} of {k + 1} messages on {topic} without the joints {', '.join(chosen)}")
    th = np.array(t_h, np.int64)
    if np.all(th == 0):
        LOG.warning(f"{path}: every header stamp on {topic} is zero; using the recording's receive stamps")
        th = np.array(t_r, np.int64)
    # seconds: integer seconds and nanoseconds added separately (exact to the ns for any epoch stamp)
    t = (th // 1_000_000_000).astype(float) + (th % 1_000_000_000).astype(float) * 1e-9
    cols = {"t": t, "q": np.array(Q), "tau": np.array(TAU)}
    has_v = [v is not None for v in QD]
    if all(has_v):
        cols["qd"] = np.array(QD)
    elif any(has_v):
        k = has_v.index(False)
        raise InputError(path, f"{topic}: velocity", f"empty in message {k} but recorded in others")
    return cols


def read_bag_log(path, model, topic: str = DEFAULT_TOPIC, joints=None, velocity_cutoff_hz: float = 50.0):
    """A RobotLog from a bag for `model` (the checks and velocity estimate of `read_log`)."""
    from armguard.runtime.logs.io import read_log

    return read_log(path, n=model.n, velocity_cutoff_hz=velocity_cutoff_hz, topic=topic, joints=joints,
                    names=link_names(model))


# ------------------------------------------------------------------ writing (tests, and converting a log)
def write_bag(path, log, storage: str = "sqlite3", topic: str = DEFAULT_TOPIC, names=None) -> Path:
    """Write `log` (RobotLog) as JointState messages on `topic` into a new rosbag2 folder `path` (storage
    'sqlite3' or 'mcap'), header and record stamps = log.t; names: the message's joint names (default
    joint1..n). The folder is written beside and renamed into place (nothing half-written)."""
    import shutil
    import tempfile

    _require("rosbags")
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    if path.exists():
        raise InputError(path, "<bag>", "exists")
    names = list(names or [f"joint{i + 1}" for i in range(log.n)])
    store = get_typestore(Stores.ROS2_HUMBLE)
    JS, Header, Time = (store.types[x] for x in (JOINT_STATE, "std_msgs/msg/Header", "builtin_interfaces/msg/Time"))
    plugin = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}[storage]
    tmp = Path(tempfile.mkdtemp(prefix=".bag-", dir=path.parent)) / path.name
    try:
        with Writer(tmp, version=9, storage_plugin=plugin) as w:
            conn = w.add_connection(topic, JOINT_STATE, typestore=store)
            qd = log.qd if log.qd is not None and not log.qd_estimated else None
            for k, ns in enumerate(stamps_ns(log.t)):
                msg = JS(header=Header(stamp=Time(sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000)),
                                       frame_id=""),
                         name=names, position=np.ascontiguousarray(log.q[k], float),
                         velocity=np.zeros(0) if qd is None else np.ascontiguousarray(qd[k], float),
                         effort=np.ascontiguousarray(log.tau[k], float))
                w.write(conn, int(ns), store.serialize_cdr(msg, JOINT_STATE))
        tmp.rename(path)
    finally:
        shutil.rmtree(tmp.parent, ignore_errors=True)
    return path


def stamps_ns(t) -> np.ndarray:
    """Stamps t (N,) s -> int64 ns (rounded), as a header carries them."""
    t = np.asarray(t, float)
    sec = np.floor(t)
    return sec.astype(np.int64) * 1_000_000_000 + np.rint((t - sec) * 1e9).astype(np.int64)
