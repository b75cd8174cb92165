"""Preallocated per-step record of a simulated run (N steps, n joints); trimmed to the steps done.

Arrays (N, n) unless noted: q, qd (true state after the step), q_des (the desired state given to the
controller), tau_a (the command sent to the plant), tau_d, r (the detector's residual), eps (tau_a - tau_d),
r_mom (momentum observer, when run), noise_gain; and for the log format (runtime.logs.io): the monitor's
inputs t_meas (N,), q_meas, qd_meas, tau_mon (the torque the monitor saw), qd_des, qdd_des.
adapt, alarm (N,) bool. threshold (N, n): the threshold the monitor applied about mu at each step (N m: k sigma
with the inertia scaling and the reversal band, `Monitor.update`'s status.threshold), when the loop passes it
(`step(..., thr=st.threshold)`); absent from the log otherwise. Units: rad, rad/s, N m, s.
"""

from __future__ import annotations

import numpy as np

VECTORS = ("q", "qd", "q_des", "tau_a", "tau_d", "r", "eps")
MONITOR = ("q_meas", "qd_meas", "tau_mon", "qd_des", "qdd_des")


class Recorder:
    def __init__(self, N: int, n: int, record: bool, momentum: bool, noise_gain: bool):
        self.record, self.N, self.n = record, N, n
        keys = VECTORS + MONITOR + (("r_mom",) if momentum else ()) if record else ()
        # one row per step holds every vector: a step is one write (np.concatenate into the row), not 13;
        # arrays() hands out contiguous copies of the columns
        self._keys = keys
        self._block = np.zeros((N, len(keys) * n)) if record else None
        self.v = {k: self._block[:, i * n:(i + 1) * n] for i, k in enumerate(keys)}
        self._zero = np.zeros(n)
        self.noise_gain = np.zeros((N, n)) if (record and noise_gain) else None
        self.t_meas = np.zeros(N) if record else None
        self.adapt = np.zeros(N, dtype=bool)
        self.alarm = np.zeros(N, dtype=bool)
        self.a_t, self.a_log = [], []
        self.threshold = np.full((N, n), np.nan) if record else None
        self._thr_seen = False

    def step(self, k, t, qm, qdm, tau_mon, qdes, qddes, qdddes, plant, cmd, tau_d, r, eps, r_mom, ng, thr=None):
        if not self.record:
            return
        if thr is not None:
            self.threshold[k] = thr
            self._thr_seen = True
        q, qd = plant.true_state
        row = (q, qd, qdes, cmd, tau_d, r, eps, qm, qdm, tau_mon, qddes, qdddes)   # VECTORS + MONITOR order
        if len(self._keys) > len(row):
            row = row + (self._zero if r_mom is None else r_mom,)
        np.concatenate(row, out=self._block[k])
        self.t_meas[k] = t
        if self.noise_gain is not None and ng is not None:
            self.noise_gain[k] = ng

    def braking(self, k, plant):
        """A braking step: the true state only (no controller, no monitor)."""
        if not self.record:
            return
        q, qd = plant.state()
        self.v["q"][k], self.v["qd"][k] = q, qd
        for key in ("q_des", "q_meas"):
            self.v[key][k] = q
        self.t_meas[k] = np.nan

    def estimate(self, t, a_hat):
        self.a_t.append(t)
        self.a_log.append(a_hat.copy())

    def arrays(self, steps: int) -> dict:
        log = {k: np.ascontiguousarray(a[:steps]) for k, a in self.v.items()}
        log["adapt"] = self.adapt[:steps]
        log["alarm"] = self.alarm[:steps]
        if self.noise_gain is not None:
            log["noise_gain"] = self.noise_gain[:steps]
        if self.t_meas is not None:
            log["t_meas"] = self.t_meas[:steps]
        if self._thr_seen:
            log["threshold"] = self.threshold[:steps]
        return log
