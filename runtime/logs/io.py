"""Robot logs: CSV or NPZ with `t, q1..qn, qd1..qn, tau1..taun` (+ optional desired trajectory, `taud*`, labels).

  t          s, strictly increasing (irregular stamps are fine: every consumer takes dt from t). A step
             longer than 3 median steps is a gap: a segment boundary (`signals.segments`), never interpolated
  q_i        rad, measured joint positions
  qd_i       rad/s, measured joint velocities (optional: estimated from q per segment when missing)
  tau_i      N m, joint torques (commanded or measured, e.g. from motor currents; a real arm's include friction)
  q_des_i    rad, desired position      (old name: qdes_i)
  qd_des_i   rad/s, desired velocity    (old name: qddes_i: the old `qddes` is the desired *velocity*)
  qdd_des_i  rad/s^2, desired acceleration (old name: qdddes_i; optional: differentiated from qd_des per
             segment when absent; qd_des likewise from q_des)
  taud_i     N m, the controller's reference torque tau_d (optional; written by `armguard run`; also tau_d_i)
  any other column (e.g. a 0/1 collision label) is kept in RobotLog.extra by name

NPZ: the same keys as arrays of shape (N,) (or (N, n) arrays under q, qd, tau, q_des, qd_des, qdd_des, taud,
or the old qdes, qddes, qdddes). Files are written with the new names. Bad files raise InputError(path,
field, problem). Writes are atomic. numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from armguard.errors import InputError
from armguard.fileio import atomic_write
from armguard.runtime.logs.bags import bag_columns, is_bag
from armguard.runtime.logs.signals import derivative, estimate_velocity, lowpass_uniform, uniform_grid  # noqa: F401

# attribute -> accepted column prefixes, the first one written
NAMES = {"q": ("q",), "qd": ("qd",), "tau": ("tau",), "q_des": ("q_des", "qdes"), "qd_des": ("qd_des", "qddes"),
         "qdd_des": ("qdd_des", "qdddes"), "tau_ref": ("taud", "tau_d")}
GROUPS = tuple(NAMES)


@dataclass
class RobotLog:
    """A log in memory; arrays (N, n) except t (N,). Optional groups are None. extra: {name: (N,)}."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray | None
    tau: np.ndarray
    q_des: np.ndarray | None = None
    qd_des: np.ndarray | None = None
    qdd_des: np.ndarray | None = None
    tau_ref: np.ndarray | None = None
    path: str = ""
    qd_estimated: bool = False
    extra: dict = field(default_factory=dict)
    derived: tuple = ()          # desired groups differentiated on reading (not written back)

    @property
    def n(self) -> int:
        return self.q.shape[1]

    @property
    def has_desired(self) -> bool:
        return self.q_des is not None and self.qd_des is not None and self.qdd_des is not None

    def columns(self) -> dict:
        """{name: (N,) array} in the file's column order (new names)."""
        out = {"t": self.t}
        for g in GROUPS:
            a = getattr(self, g)
            if a is not None and not (g == "qd" and self.qd_estimated) and g not in self.derived:
                for i in range(self.n):
                    out[f"{NAMES[g][0]}{i + 1}"] = a[:, i]
        out.update(self.extra)
        return out

    def select(self, mask) -> "RobotLog":
        """The samples where mask (N,) bool (or an index array) selects."""
        kw = {g: (None if getattr(self, g) is None else getattr(self, g)[mask]) for g in GROUPS}
        return RobotLog(t=self.t[mask], path=self.path, qd_estimated=self.qd_estimated,
                        extra={k: v[mask] for k, v in self.extra.items()}, derived=self.derived, **kw)


def _group(cols: dict, attr: str, n: int, path, required: bool):
    found = []
    for g in NAMES[attr]:
        names = [f"{g}{i + 1}" for i in range(n)]
        if g in cols and np.ndim(cols[g]) == 2:
            a = np.asarray(cols[g], float)
            if a.shape[1] != n:
                raise InputError(path, g, f"needs {n} columns, got {a.shape[1]}")
            found.append((g, a, [g]))
            continue
        have = [nm in cols for nm in names]
        if not any(have):
            continue
        if not all(have):
            raise InputError(path, names[have.index(False)], "missing (the group is incomplete)")
        found.append((g, np.column_stack([np.asarray(cols[nm], float) for nm in names]), names))
    if len(found) > 1:
        raise InputError(path, found[1][0] + "1", f"and {found[0][0]}1 name the same quantity: keep one")
    if not found:
        if required:
            raise InputError(path, f"{NAMES[attr][0]}1", "missing")
        return None, []
    return found[0][1], found[0][2]


def _joints(cols: dict) -> int:
    if "q" in cols and np.ndim(cols["q"]) == 2:
        return int(np.shape(cols["q"])[1])
    n = 0
    while f"q{n + 1}" in cols:
        n += 1
    return n


def read_log(path, n: int | None = None, velocity_cutoff_hz: float = 50.0, **bag) -> RobotLog:
    """Load a CSV or NPZ log, or a rosbag2 folder / .mcap file (`bags.bag_columns`: bag = topic, joints, names);
    with n, check the joint count. qd is estimated when missing."""
    path = Path(path)
    try:
        if is_bag(path):
            cols = bag_columns(path, n, **bag)
        elif path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as z:
                cols = {k: z[k] for k in z.files}
        else:
            with open(path, encoding="utf-8") as fh:
                header = fh.readline().strip()
            names = [h.strip().lstrip("#").strip() for h in header.split(",")]
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
            if data.shape[1] != len(names):
                raise InputError(path, "<header>", f"{len(names)} names but {data.shape[1]} columns")
            cols = {nm: data[:, i] for i, nm in enumerate(names)}
    except InputError:
        raise
    except OSError as e:
        raise InputError(path, "<file>", f"cannot read: {e.strerror or e}") from None
    except ValueError as e:
        raise InputError(path, "<file>", f"not a numeric log: {e}") from None
    if "t" not in cols:
        raise InputError(path, "t", "missing")
    nj = _joints(cols)
    if nj == 0:
        raise InputError(path, "q1", "missing")
    if n is not None and nj != n:
        raise InputError(path, "q", f"has {nj} joints, the robot has {n}")
    t = np.asarray(cols["t"], float).reshape(-1)
    if len(t) < 3:
        raise InputError(path, "t", f"needs at least 3 samples, got {len(t)}")
    if not np.all(np.isfinite(t)):
        raise InputError(path, "t", "has non-finite stamps")
    if not np.all(np.diff(t) > 0):
        k = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise InputError(path, "t", f"must be strictly increasing: sample {k + 1} (0-based; CSV line {k + 3}) has "
                         f"t = {t[k + 1]!r} after {t[k]!r} (out-of-order or repeated stamp; sort or cut the log)")
    g, used = {}, {"t"}
    for attr in GROUPS:
        g[attr], names = _group(cols, attr, nj, path, attr in ("q", "tau"))
        used.update(names)
    for name, a in g.items():
        if a is not None and a.shape[0] != len(t):
            raise InputError(path, name, f"has {a.shape[0]} rows, t has {len(t)}")
    extra = {}
    for name, a in cols.items():
        if name not in used and np.ndim(a) == 1:
            if len(a) != len(t):
                raise InputError(path, name, f"has {len(a)} rows, t has {len(t)}")
            extra[name] = np.asarray(a, float)
    derived = []
    if g["q_des"] is None and (g["qd_des"] is not None or g["qdd_des"] is not None):
        raise InputError(path, "q_des1", "the desired trajectory needs q_des* (qd_des*, qdd_des* are optional)")
    if g["q_des"] is not None and g["qd_des"] is None:
        g["qd_des"], derived = derivative(t, g["q_des"]), derived + ["qd_des"]
    if g["q_des"] is not None and g["qdd_des"] is None:
        g["qdd_des"], derived = derivative(t, g["qd_des"]), derived + ["qdd_des"]
    log = RobotLog(t=t, path=str(path), extra=extra, derived=tuple(derived), **g)
    if log.qd is None:
        log.qd = estimate_velocity(t, log.q, velocity_cutoff_hz)
        log.qd_estimated = True
    return log


def write_log(path, log: RobotLog, compress: bool = True) -> Path:
    """Write a CSV (header line of names) or NPZ (one key per column, deflated unless compress=False),
    atomically."""
    path = Path(path)
    cols = log.columns()
    if path.suffix == ".npz":
        save = np.savez_compressed if compress else np.savez
        return atomic_write(path, lambda tmp: save(tmp, **cols), suffix=".npz")
    data = np.column_stack(list(cols.values()))
    return atomic_write(path, lambda tmp: np.savetxt(tmp, data, delimiter=",", header=",".join(cols),
                                                     comments="", fmt="%.17g"))


# ------------------------------------------------------------------ from a simulated run
def run_log(res) -> RobotLog:
    """The monitor's inputs of a simulated run (RunResult recorded with record=True) as a RobotLog: the
    measured q, qd, the torque the monitor saw, the desired trajectory, the controller's tau_d, and a 0/1
    `contact` column (the arm touches anything, read back from PyBullet: a label to score with
    `armguard replay --labels contact`, never an input of the monitor)."""
    L = res.log
    ok = np.isfinite(L["t_meas"])
    ok[len(res.t):] = False
    extra = {}
    force = L.get("contact_force")
    if force is not None and len(force):
        f = np.zeros(len(ok))
        per_step = np.asarray(force, float).reshape(len(force), -1).max(axis=1)[:len(ok)]
        f[:len(per_step)] = per_step
        extra["contact"] = (f[ok] > 0.0).astype(float)
    return RobotLog(t=L["t_meas"][ok], q=L["q_meas"][ok], qd=L["qd_meas"][ok], tau=L["tau_mon"][ok],
                    q_des=L["q_des"][ok], qd_des=L["qd_des"][ok], qdd_des=L["qdd_des"][ok], tau_ref=L["tau_d"][ok],
                    path=f"<run {res.scenario}>", extra=extra)


def degrade(log: RobotLog, seed: int = 0, gaps_per_s: float = 4.0, max_gap_s: float = 9e-3,
            jitter_s: float = 20e-6, keep_desired: bool = False) -> RobotLog:
    """What a real logger delivers: missed samples (gaps of 2 .. max_gap_s, gaps_per_s of them on average),
    stamps jittered by N(0, jitter_s) (kept increasing), no desired trajectory (unless keep_desired) and no
    tau_d. Quantisation and velocity noise come from the simulated sensors themselves."""
    rng = np.random.default_rng(seed)
    N = len(log.t)
    dt = float(np.median(np.diff(log.t)))
    keep = np.ones(N, bool)
    n_gaps = rng.poisson(gaps_per_s * (log.t[-1] - log.t[0]))
    max_miss = max(int(round(max_gap_s / dt)) - 1, 1)
    last = -10
    for k0 in np.sort(rng.integers(1, N - max_miss - 1, size=n_gaps)):
        if k0 <= last + 1:                           # gaps never merge: each is at most max_gap_s
            continue
        m = int(rng.integers(1, max_miss + 1))
        keep[k0:k0 + m] = False
        last = k0 + m
    out = log.select(keep)
    t = out.t + rng.normal(0.0, jitter_s, len(out.t))
    t[0] = out.t[0]
    for k in range(1, len(t)):                       # keep strictly increasing
        if t[k] <= t[k - 1]:
            t[k] = t[k - 1] + 1e-6
    out.t = t
    out.tau_ref = None
    if not keep_desired:
        out.q_des = out.qd_des = out.qdd_des = None
    return out
