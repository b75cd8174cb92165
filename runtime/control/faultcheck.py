"""The monitor's fault checks (fail safe): what makes a sample untrustworthy, sample by sample or over a log.

A fault is (kind, joint) with joint 0-based or None:
  timestamp            a non-increasing stamp (dt <= 0)
  nonfinite_q/qd/tau   NaN or inf in a measurement;  nonfinite_estimate  in the estimate a_hat
  position_limit       q beyond [q_min - q_margin, q_max + q_margin];  velocity_limit  |qd| > qd_factor qd_max
  nonfinite_desired    NaN or inf in the desired q_d or qd_d
  consistency          |q - (q_anchor + sum qd dt)| > consistency_max, re-anchored every consistency_window_s
                       (a jump, or a position reading that disagrees with the velocity reading)
  stuck                a reading frozen bit for bit for stuck_s while the desired position moved by more than
                       stuck_travel since it last changed (stiction holds a joint still far less far)
  tracking             |q - q_d| > tracking_max (when set)
The first five are stateless (`stateless_ok` runs them over a whole log at once); the rest need history.
NaN never passes silently (`NaN > thr` is False, so the comparisons are written to fail on NaN).
Units: s, rad, rad/s, N m. Options: the Monitor's MonitorOptions (q_margin, qd_factor, ...).
"""

from __future__ import annotations

import math

import numpy as np

TOL = 1e-9   # s, tolerance of time comparisons (float stamps k * dt)
_sum, _max, _any = np.add.reduce, np.maximum.reduce, np.logical_or.reduce   # without ndarray-method wrappers


class FaultCheck:
    """Fault checks of one Monitor (model: limits and sizes; opt: MonitorOptions). check() -> fault or None."""

    def __init__(self, model, opt):
        self.opt, n = opt, model.n
        self.n = n
        lim = model.spec.limits()
        q_lo = np.asarray(lim["q_min"], float) - opt.q_margin
        q_hi = np.asarray(lim["q_max"], float) + opt.q_margin
        qd_max = opt.qd_factor * np.asarray(lim["qd_max"], float)
        # |x - mid| > half on x = (q, qd): the position and velocity limits in one comparison
        self._mid = np.concatenate([(q_lo + q_hi) / 2, np.zeros(n)])
        self._half = np.concatenate([(q_hi - q_lo) / 2, qd_max])
        self._fin = np.zeros(3 * n + model.p_b)
        self._tmp2n = np.zeros(2 * n)
        self._bn = np.zeros(n, bool)
        self._t1 = np.zeros(n)
        self.reset()

    def reset(self) -> None:
        n = self.n
        self._integral_qd = np.zeros(n)
        self._anchor_t = None
        self._changed_at = np.zeros(n)
        self._qdes_at_change = np.zeros(n)

    def stateless_ok(self, t, q, qd, tau, a_hat, q_des=None, qd_des=None, t_prev=None) -> int:
        """How many leading samples (t (N,), the others (N, n)) pass the stateless checks, vectorised; the first
        sample's step is taken from t_prev (the monitor's last stamp; dt0 before it if None). Those samples
        may skip them in check(stateless=False); the sample at the returned index then faults in check()."""
        t = np.asarray(t, float)
        N = len(t)
        if N == 0:
            return 0
        prev = (t[0] - self.opt.dt0) if t_prev is None else t_prev
        bad = ~(np.diff(t, prepend=prev) > 0.0)
        x = np.hstack([np.asarray(q, float), np.asarray(qd, float)])
        bad |= ~np.isfinite(np.asarray(tau, float)).all(axis=1)
        bad |= ~(np.abs(x - self._mid) - self._half <= 0.0).all(axis=1)      # NaN fails too
        if q_des is not None:
            des = np.hstack([np.asarray(q_des, float), np.asarray(qd_des, float)])
            bad |= ~np.isfinite(des).all(axis=1)
        if not np.all(np.isfinite(a_hat)):
            return 0
        first = np.flatnonzero(bad)
        return int(first[0]) if len(first) else N

    def check(self, t, dt, q, qd, tau, a_hat, q_des, qd_des, q_prev, stateless=True):
        """(kind, joint) of the first fault of this sample, or None. Cheap on the hot path: one sum over q, qd,
        tau and the estimate (NaN and inf propagate through a sum); one max of |(q, qd) - mid| - half; the
        culprit is located only when one fails. stateless=False skips what `stateless_ok` already checked.
        q_prev: the previous sample's q (None at the first)."""
        if stateless:
            f = self._stateless(dt, q, qd, tau, a_hat, q_des, qd_des)
            if f is not None:
                return f
        return self._stateful(t, dt, q, qd, q_des, q_prev)

    def _stateless(self, dt, q, qd, tau, a_hat, q_des, qd_des):
        n = self.n
        if not dt > 0.0:
            return "timestamp", None
        buf = self._fin
        np.concatenate((q, qd, tau, a_hat), out=buf)
        if not math.isfinite(_sum(buf)):
            for name, x in (("q", q), ("qd", qd), ("tau", tau)):
                bad = ~np.isfinite(np.asarray(x, float))
                if bad.any():
                    return f"nonfinite_{name}", int(np.flatnonzero(bad)[0])
            return "nonfinite_estimate", None
        z = self._tmp2n
        np.subtract(buf[:2 * n], self._mid, out=z)
        np.abs(z, out=z)
        z -= self._half
        if _max(z) > 0.0:
            j = int(np.argmax(z))
            return ("position_limit" if j < n else "velocity_limit"), j % n
        if q_des is not None and not math.isfinite(_sum(q_des) + _sum(qd_des)):
            bad = ~np.isfinite(q_des) | ~np.isfinite(qd_des)
            return "nonfinite_desired", int(np.flatnonzero(bad)[0])
        return None

    def _stateful(self, t, dt, q, qd, q_des, qp):
        o = self.opt
        # q against the integral of qd since the last anchor (re-anchored every consistency_window_s)
        acc, t1 = self._integral_qd, self._t1
        if self._anchor_t is None or t - self._anchor_t >= o.consistency_window_s:
            acc[:] = q
            self._anchor_t = t
        else:
            np.multiply(qd, dt, out=t1)
            acc += t1
            np.subtract(q, acc, out=t1)
            np.abs(t1, out=t1)
            if _max(t1) > o.consistency_max:
                return "consistency", int(np.argmax(t1))
        if q_des is not None:
            if qp is not None:
                # a reading frozen bit for bit while the desired position moved on: a stuck encoder
                same = np.equal(q, qp, out=self._bn)
                if not _any(same):                      # every reading changed: the common case, 4 calls
                    self._changed_at[:] = t
                    self._qdes_at_change[:] = q_des
                else:
                    moved = ~same
                    self._changed_at[moved] = t
                    self._qdes_at_change[moved] = q_des[moved]
                    stuck = ((t - self._changed_at >= o.stuck_s - TOL)
                             & (np.abs(q_des - self._qdes_at_change) > o.stuck_travel))
                    if stuck.any():
                        return "stuck", int(np.flatnonzero(stuck)[0])
                err = None if o.tracking_max is None else np.abs(q - q_des)
                if err is not None and (err > o.tracking_max).any():
                    return "tracking", int(np.argmax(err))
            else:
                self._changed_at[:] = t
                self._qdes_at_change[:] = q_des
        return None
