"""Robot logs: CSV or NPZ with `t, q1..qn, qd1..qn, tau1..taun` (+ optional `qdes*, qddes*, qdddes*`, `taud*`).

  t        s, strictly increasing (irregular stamps and gaps are fine: every consumer takes dt from t)
  q_i      rad, measured joint positions
  qd_i     rad/s, measured joint velocities (optional: estimated from q when missing, `estimate_velocity`)
  tau_i    N m, joint torques (commanded or measured; a real arm's include friction)
  qdes_i, qddes_i, qdddes_i   desired position, velocity, acceleration (rad, rad/s, rad/s^2), optional,
                              needed by the paper's residual
  taud_i   N m, the controller's reference torque tau_d (optional; written by `armguard run`)

NPZ: the same keys as arrays of shape (N,) (or (N, n) arrays under q, qd, tau, qdes, qddes, qdddes, taud).
Bad files raise InputError(path, field, problem). Writes are atomic. numpy only.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from armguard.errors import InputError
from armguard.fileio import atomic_write
from armguard.runtime.logs.bags import bag_columns, is_bag

GROUPS = ("q", "qd", "tau", "qdes", "qddes", "qdddes", "taud")
ATTR = {"q": "q", "qd": "qd", "tau": "tau", "qdes": "q_des", "qddes": "qd_des", "qdddes": "qdd_des",
        "taud": "tau_ref"}


@dataclass
class RobotLog:
    """A log in memory; arrays (N, n) except t (N,). Optional groups are None."""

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

    @property
    def n(self) -> int:
        return self.q.shape[1]

    @property
    def has_desired(self) -> bool:
        return self.q_des is not None and self.qd_des is not None and self.qdd_des is not None

    def columns(self) -> dict:
        """{name: (N,) array} in the file's column order."""
        out = {"t": self.t}
        for g in GROUPS:
            a = getattr(self, ATTR[g])
            if a is not None and not (g == "qd" and self.qd_estimated):
                for i in range(self.n):
                    out[f"{g}{i + 1}"] = a[:, i]
        return out

    def select(self, mask) -> "RobotLog":
        """The samples where mask (N,) bool is true."""
        kw = {ATTR[g]: (None if getattr(self, ATTR[g]) is None else getattr(self, ATTR[g])[mask]) for g in GROUPS}
        return RobotLog(t=self.t[mask], path=self.path, qd_estimated=self.qd_estimated, **kw)


def _group(cols: dict, g: str, n: int, path, required: bool):
    names = [f"{g}{i + 1}" for i in range(n)]
    if g in cols and np.ndim(cols[g]) == 2:
        a = np.asarray(cols[g], float)
        if a.shape[1] != n:
            raise InputError(path, g, f"needs {n} columns, got {a.shape[1]}")
        return a
    have = [nm in cols for nm in names]
    if not any(have):
        if required:
            raise InputError(path, names[0], "missing")
        return None
    if not all(have):
        raise InputError(path, names[have.index(False)], "missing (the group is incomplete)")
    return np.column_stack([np.asarray(cols[nm], float) for nm in names])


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
        raise InputError(path, "t", f"must be strictly increasing (row {k + 2}: {t[k + 1]!r} after {t[k]!r})")
    g = {ATTR[name]: _group(cols, name, nj, path, name in ("q", "tau")) for name in GROUPS}
    for name, a in g.items():
        if a is not None and a.shape[0] != len(t):
            raise InputError(path, name, f"has {a.shape[0]} rows, t has {len(t)}")
    desired = [g["q_des"] is not None, g["qd_des"] is not None, g["qdd_des"] is not None]
    if any(desired) and not all(desired):
        raise InputError(path, "qdes", "the desired trajectory needs qdes*, qddes* and qdddes* together")
    log = RobotLog(t=t, path=str(path), **g)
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


# ------------------------------------------------------------------ zero-phase filtering on irregular stamps
def uniform_grid(t, dt=None):
    """A uniform grid over [t0, t_end] at dt (default: the median step), s."""
    dt = float(np.median(np.diff(t))) if dt is None else float(dt)
    return np.arange(t[0], t[-1] + 0.5 * dt, dt), dt


def lowpass_uniform(x, dt, cutoff_hz, order: int = 4):
    """Zero-phase low-pass of x (N, ...) sampled at dt: |H(f)|^2 = 1 / (1 + (f / fc)^(2 order)) applied in
    the frequency domain (the magnitude of a forward-backward Butterworth, no phase), with odd-reflection
    padding against edge effects."""
    x = np.asarray(x, float)
    N = x.shape[0]
    pad = min(N - 1, max(int(3.0 / (cutoff_hz * dt)), 8))
    head = 2 * x[0] - x[pad:0:-1]
    tail = 2 * x[-1] - x[-2:-pad - 2:-1]
    y = np.concatenate([head, x, tail], axis=0)
    f = np.fft.rfftfreq(y.shape[0], dt)
    H = 1.0 / (1.0 + (f / cutoff_hz) ** (2 * order))
    Y = np.fft.rfft(y, axis=0) * H.reshape((-1,) + (1,) * (y.ndim - 1))
    return np.fft.irfft(Y, n=y.shape[0], axis=0)[pad:pad + N]


def estimate_velocity(t, q, cutoff_hz: float = 50.0):
    """qd (N, n) rad/s from positions q (N, n) rad at stamps t (N,) s: resampled to the median step, zero-phase
    low-passed at cutoff_hz, differentiated (central differences), interpolated back to t."""
    tu, dt = uniform_grid(t)
    qu = np.column_stack([np.interp(tu, t, q[:, i]) for i in range(q.shape[1])])
    qf = lowpass_uniform(qu, dt, cutoff_hz)
    vu = np.gradient(qf, dt, axis=0)
    return np.column_stack([np.interp(t, tu, vu[:, i]) for i in range(q.shape[1])])


# ------------------------------------------------------------------ from a simulated run
def run_log(res) -> RobotLog:
    """The monitor's inputs of a simulated run (RunResult recorded with record=True) as a RobotLog: the
    measured q, qd, the torque the monitor saw, the desired trajectory, the controller's tau_d."""
    L = res.log
    ok = np.isfinite(L["t_meas"])
    ok[len(res.t):] = False
    return RobotLog(t=L["t_meas"][ok], q=L["q_meas"][ok], qd=L["qd_meas"][ok], tau=L["tau_mon"][ok],
                    q_des=L["q_des"][ok], qd_des=L["qd_des"][ok], qdd_des=L["qdd_des"][ok], tau_ref=L["tau_d"][ok],
                    path=f"<run {res.scenario}>")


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
