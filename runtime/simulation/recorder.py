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
        keys = (VECTORS + MONITOR + (("r_mom",) if momentum else ()) + (("noise_gain",) if noise_gain else ())
                + ("threshold",)) if record else ()
        # one row per step holds every vector: a step is one write (np.concatenate into the row), not 15;
        # arrays() hands out contiguous copies of the columns
        self._keys = keys
        self._block = np.zeros((N, len(keys) * n)) if record else None
        self.v = {k: self._block[:, i * n:(i + 1) * n] for i, k in enumerate(keys)}
        self._zero = np.zeros(n)
        self._nan = np.full(n, np.nan)
        self._momentum, self._gain = momentum, noise_gain
        if record:
            self.v["threshold"][:] = np.nan      # rows the monitor gave no threshold for (braking) stay NaN
        self.t_meas = np.zeros(N) if record else None
        self.adapt = np.zeros(N, dtype=bool)
        self.alarm = np.zeros(N, dtype=bool)
        self.a_t, self.a_log = [], []
        self._thr_seen = False

    def native(self) -> tuple[np.ndarray | None, bool, bool]:
        """(the record rows (N, width) or None, has r_mom, has noise_gain): what the calm steps write into."""
        return self._block, self._momentum, self._gain

    def threshold_seen(self) -> None:
        """A step recorded the monitor's threshold (the calm steps do)."""
        self._thr_seen = True

    def step(self, k, t, qm, qdm, tau_mon, qdes, qddes, qdddes, plant, cmd, tau_d, r, eps, r_mom, ng, thr=None):
        if not self.record:
            return
        if thr is None:
            thr = self._nan
        else:
            self._thr_seen = True
        q, qd = plant.true_state
        row = (q, qd, qdes, cmd, tau_d, r, eps, qm, qdm, tau_mon, qddes, qdddes)   # VECTORS + MONITOR order
        if self._momentum:
            row = row + (self._zero if r_mom is None else r_mom,)
        if self._gain:
            row = row + (self._zero if ng is None else ng,)
        np.concatenate(row + (thr,), out=self._block[k])
        self.t_meas[k] = t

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
        log = {k: np.ascontiguousarray(a[:steps]) for k, a in self.v.items() if k != "threshold" or self._thr_seen}
        log["adapt"] = self.adapt[:steps]
        log["alarm"] = self.alarm[:steps]
        if self.t_meas is not None:
            log["t_meas"] = self.t_meas[:steps]
        return log
