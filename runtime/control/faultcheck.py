"""The monitor's fault checks (fail safe): what makes a sample untrustworthy, sample by sample or over a log.

A fault is (kind, joint) with joint 0-based or None:
  timestamp            a non-increasing stamp (dt <= 0)
  nonfinite_q/qd/tau   NaN or inf in a measurement;  nonfinite_estimate  in the estimate a_hat
  position_limit       q beyond [q_min - q_margin, q_max + q_margin];  velocity_limit  |qd| > qd_factor qd_max
  nonfinite_desired    NaN or inf in the desired q_d or qd_d
  consistency          |q - (q_anchor + sum qd dt)| > consistency_max, re-anchored every consistency_window_s
                       (a jump, or a position reading that disagrees with the velocity reading)
  stuck                a stuck encoder, told from a joint that is physically still (below)
  tracking             |q - q_d| > tracking_max (when set)
The first five are stateless; the consistency integral depends only on the samples themselves. `batch_ok` runs
both over a whole log at once (a replay); stuck and tracking stay sample by sample.

Stuck encoder or still joint. A still joint (held by stiction, pinned against a wall, held by a stop) reads
bit-identical on a noise-free encoder, as a stuck one does. Joint j is a *candidate* when all hold:
  (a) its reading q_j has not changed, bit for bit, for stuck_s;
  (b) the desired position moved on, |q_d,j - q_d,j(at the last change)| > stuck_travel, and is away from the
      reading now, |q_d,j - q_j| > stuck_travel (a stop reaction holds q_d at the measured position: no candidate);
  (c) the velocity reading is exactly 0, i.e. derived from the frozen position (a finite difference, or the
      monitor's own when the caller gives none). An independent velocity sensor that reads anything else says
      the joint is still or not: the consistency check, which integrates it against q, is then the judge.
A candidate is a stuck encoder when
  (d) the commanded torque beyond the model's gravity is more than static friction can hold on a still joint,
      |tau_j - G^_j(q, a_hat)| > stuck_torque Fc^_j  (Fc^_j the estimate's Coulomb level, N m), or
  (e) it stays a candidate for stuck_hold_s (a light joint runs away under a torque friction could hold).
The physics: a still joint's friction holds at most Fs (Fs/Fc ~ 1-2, Stribeck), so |tau - G| <= Fs up to the
others' coupling; beyond it the joint must move, unless a contact holds it -- and that contact the collision
detector sees first, whose reaction (stop) then holds q_d at the reading, ending (b). With one encoder and a
finite-difference velocity nothing else tells them apart: measured (studies/stuck_vs_still.py --cases torque)
a puma560 wrist held by stiction on a plant with Stribeck shows up to 1.9 Fc^, a stuck puma560 wrist encoder
whose joint runs away 1.8 Fc^; (e) catches the latter, the holds end within 64 ms. A joint pinned against a
wall while the arm keeps pushing, with no detector or no reaction, is therefore a stuck fault (fail safe).
NaN never passes silently (`NaN > thr` is False, so the comparisons are written to fail on NaN).
Units: s, rad, rad/s, N m. Options: the Monitor's MonitorOptions (q_margin, qd_factor, stuck_s, stuck_travel,
stuck_torque, stuck_hold_s, ...).
"""

from __future__ import annotations

import ctypes
import math
from typing import NamedTuple

import numpy as np

from armguard.runtime.native.faults import FaultCheckStruct

TOL = 1e-9   # s, tolerance of time comparisons (float stamps k * dt)
_sum, _max, _any = np.add.reduce, np.maximum.reduce, np.logical_or.reduce   # without ndarray-method wrappers
_D = ctypes.POINTER(ctypes.c_double)


def _ptr(a):
    return a.ctypes.data_as(_D)


def decode(code: int):
    """(kind, joint or None) of a nonzero fault code of the C kernel (kind * 1024 + joint; 1023: no joint)."""
    j = code % 1024
    return KINDS[code // 1024], None if j == 1023 else j


KINDS = {1: "timestamp", 2: "nonfinite_q", 3: "nonfinite_qd", 4: "nonfinite_tau", 5: "nonfinite_estimate",
         6: "position_limit", 7: "velocity_limit", 8: "nonfinite_desired", 9: "consistency", 10: "stuck",
         11: "tracking"}   # the C kernel's codes


class NativeChecks(NamedTuple):
    """The fault checks' C twin as the monitor's fused kernels use it (`FaultCheck.native()`)."""
    address: int              # the armguard_fc struct; its buf is `sample`
    sample: np.ndarray        # (7n + p_b,) q | qd | tau | a_hat | q_des | qd_des | q_prev | tau_ref
    sample_des: np.ndarray    # the first 6n + p_b of it (no reference torque)


class FaultCheck:
    """Fault checks of one Monitor (model: limits and sizes; opt: MonitorOptions). check() -> fault or None.

    The hot path is one C call (`armguard_faultcheck` in the model's library: every check) after one copy of
    the sample into a bound buffer; use_c=False runs the Python reference implementation (`_stateless`,
    `_consistency`, `_stuck`), which the C is tested against. The options are read at construction."""

    def __init__(self, model, opt, use_c: bool = True):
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
        # the sample with a desired state (q, qd, tau, a_hat, q_des, qd_des, q_prev), and one more n for the
        # reference torque the fused monitor step reads after it (control.native_monitor)
        self._fin_all = np.zeros(7 * n + model.p_b)
        self._fin_des = self._fin_all[:6 * n + model.p_b]
        self._zn = np.zeros(n)
        self._tmp2n = np.zeros(2 * n)
        self._bn = np.zeros(n, bool)
        self._t1 = np.zeros(n)
        self._integral_qd = np.zeros(n)
        self._changed_at = np.zeros(n)
        self._qdes_at_change = np.zeros(n)
        self._cand_at = np.full(n, math.inf)   # since when each joint's other stuck conditions hold
        # each joint's Coulomb level Fc_i in the estimate, and the model's gravity G(q, a_b) (the static hold)
        self._fc_idx = np.array([model.base_param_names.index(f"Fc{i + 1}") for i in range(n)], np.int32)
        self._G = getattr(model, "functions", {}).get("G")
        fn = getattr(getattr(model, "_lib", None), "armguard_faultcheck", None) if use_c else None
        self._c = None
        if fn is not None:
            fn.restype = ctypes.c_int
            fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int, ctypes.c_int]
            tmax = math.inf if opt.tracking_max is None else float(opt.tracking_max)
            st = FaultCheckStruct(n=n, pb=model.p_b, mid=_ptr(self._mid), half=_ptr(self._half),
                                  acc=_ptr(self._integral_qd),
                                  anchor=0.0, anchored=0, window=float(opt.consistency_window_s),
                                  cmax=float(opt.consistency_max), changed_at=_ptr(self._changed_at),
                                  qdes_at=_ptr(self._qdes_at_change), stuck_lim=opt.stuck_s - TOL,
                                  stuck_travel=float(opt.stuck_travel), tracking_max=tmax, cand_at=_ptr(self._cand_at),
                                  fc_idx=self._fc_idx.ctypes.data_as(ctypes.POINTER(ctypes.c_int)),
                                  stuck_torque=float(opt.stuck_torque), hold_lim=float(opt.stuck_hold_s) - TOL)
            g = self._G
            if g is not None:
                st.g, st.g_arg, st.g_res, st.g_iw, st.g_w = g.fn_address, *g.work
                st.g_q, st.g_a, st.g_out = (x.ctypes.data for x in (g.inputs[0], g.inputs[1], g.outputs[0]))
            st.buf = _ptr(self._fin_des)          # one buffer: without a desired state only its head is used
            self._cst, self._c, self._c_st = st, fn, ctypes.addressof(st)
            self._fin_head = self._fin_des[:3 * n + model.p_b]
        self.reset()

    def reset(self) -> None:
        self._integral_qd[:] = 0.0       # in place: the C state points at it
        self._anchor_t = None
        self._changed_at[:] = 0.0
        self._qdes_at_change[:] = 0.0
        self._cand_at[:] = math.inf

    # ------------------------------------------------------------------ the C twin's interface
    def native(self) -> NativeChecks | None:
        """The C checks' struct and sample buffer (None: the Python reference runs, use_c=False or no kernel)."""
        return None if self._c is None else NativeChecks(self._c_st, self._fin_all, self._fin_des)

    def snapshot(self) -> tuple:
        """The checks' history (the consistency integral and anchor, the stuck test's stamps): for `restore`."""
        return (self._integral_qd.copy(), self._anchor_t, self._changed_at.copy(), self._qdes_at_change.copy(),
                self._cand_at.copy())

    def restore(self, snap: tuple) -> None:
        """The history as `snapshot` took it (in place: the C state points at these arrays)."""
        self._integral_qd[:], self._anchor_t = snap[0], snap[1]
        self._changed_at[:], self._qdes_at_change[:], self._cand_at[:] = snap[2], snap[3], snap[4]

    def stuck(self, t, q, q_des, qp, qd=None, tau=None, a_hat=None):
        """The stuck-encoder and tracking checks of one sample alone (see _stuck): a fault or None."""
        return self._stuck(t, q, q_des, qp, qd, tau, a_hat)

    @property
    def _anchor_t(self):
        """Stamp of the consistency integral's anchor (None before the first sample)."""
        if self._c is None:
            return self._anchor
        return self._cst.anchor if self._cst.anchored else None

    @_anchor_t.setter
    def _anchor_t(self, value):
        self._anchor = value
        if self._c is not None:
            self._cst.anchored = value is not None
            self._cst.anchor = 0.0 if value is None else float(value)

    def stateless_ok(self, t, q, qd, tau, a_hat, q_des=None, qd_des=None, t_prev=None) -> int:
        """How many leading samples (t (N,), the others (N, n)) pass the stateless checks, vectorised; the first
        sample's step is taken from t_prev (the monitor's last stamp; dt0 before it if None). Those samples
        are then fed to check(prechecked=True) after `batch_ok`; the sample at the returned index faults in check()."""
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

    def batch_ok(self, t, q, qd, tau, a_hat, q_des=None, qd_des=None, t_prev=None) -> int:
        """How many leading samples pass the stateless checks and the consistency integral, vectorised (a
        replay). The integral's state is left as it is after the last of them, so those samples are fed with
        check(prechecked=True) (stuck and tracking only) and the sample at the returned index runs the full
        check, as it would streaming: the same faults at the same samples (tested)."""
        m = self.stateless_ok(t, q, qd, tau, a_hat, q_des, qd_des, t_prev)
        if m == 0:
            return 0
        t = np.asarray(t, float)[:m]
        q, qd = np.asarray(q, float)[:m], np.asarray(qd, float)[:m]
        dt = np.diff(t, prepend=(t[0] - self.opt.dt0) if t_prev is None else t_prev)
        W, cmax = self.opt.consistency_window_s, self.opt.consistency_max
        k, acc, anchor = 0, self._integral_qd, self._anchor_t
        if anchor is None:                                    # the first sample anchors (no check)
            acc[:] = q[0]
            anchor, k = t[0], 1
        while k < m:
            # samples k..b are checked against this window's integral; b (t[b] - anchor >= W) re-anchors after
            b = self._window_end(t, k - 1, anchor, W)
            hi = min(b + 1, m)
            run = np.add.accumulate(np.vstack([acc, qd[k:hi] * dt[k:hi, None]]), axis=0)   # row 0: before k
            bad = np.flatnonzero((np.abs(q[k:hi] - run[1:]) > cmax).any(axis=1))
            if len(bad):                                      # fault at k + bad[0]: the state before it
                acc[:] = run[bad[0]]
                self._anchor_t = anchor
                return k + int(bad[0])
            if b < m:
                acc[:] = q[b]
                anchor, k = t[b], b + 1
            else:
                acc[:] = run[-1]
                k = m
        self._anchor_t = anchor
        return m

    @staticmethod
    def _window_end(t, a, anchor, W) -> int:
        """First index after a whose stamp re-anchors (t[k] - anchor >= W, the streaming test), or len(t)."""
        b = int(np.searchsorted(t, anchor + W, side="left"))
        b = max(b, a + 1)
        while b > a + 1 and t[b - 1] - anchor >= W:
            b -= 1
        while b < len(t) and not t[b] - anchor >= W:
            b += 1
        return b

    def check(self, t, dt, q, qd, tau, a_hat, q_des, qd_des, q_prev, prechecked=False):
        """(kind, joint) of the first fault of this sample, or None: the stateless checks (stamp, finite values,
        the (q, qd) box), the consistency integral and, with a desired position, stuck/tracking, in one C
        call. prechecked=True skips the first two (`batch_ok` ran them). q_prev: the previous sample's q
        (None at the first)."""
        if prechecked:
            return None if q_des is None else self._stuck(t, q, q_des, q_prev, qd, tau, a_hat)
        if self._c is None:
            f = self._stateless(dt, q, qd, tau, a_hat, q_des, qd_des) or self._consistency(t, dt, q, qd)
            if f is not None or q_des is None:
                return f
            return self._stuck(t, q, q_des, q_prev, qd, tau, a_hat)
        if q_des is not None:
            np.concatenate((q, qd, tau, a_hat, q_des, qd_des, self._zn if q_prev is None else q_prev),
                           out=self._fin_des)
        else:
            np.concatenate((q, qd, tau, a_hat), out=self._fin_head)
        code = self._c(self._c_st, t, dt, q_des is not None, q_prev is not None)
        return decode(code) if code else None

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
            if not np.all(np.isfinite(a_hat)):
                return "nonfinite_estimate", None
            # else finite values whose sum overflowed: the box below decides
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

    def _consistency(self, t, dt, q, qd):
        o = self.opt
        # q against the integral of qd since the last anchor; every sample is checked, and the one that
        # closes a window (consistency_window_s) re-anchors after its check, so no sample escapes it
        acc, t1 = self._integral_qd, self._t1
        if self._anchor_t is None:
            acc[:] = q
            self._anchor_t = t
            return None
        np.multiply(qd, dt, out=t1)
        acc += t1
        np.subtract(q, acc, out=t1)
        np.abs(t1, out=t1)
        if _max(t1) > o.consistency_max:
            return "consistency", int(np.argmax(t1))
        if t - self._anchor_t >= o.consistency_window_s:
            acc[:] = q
            self._anchor_t = t
        return None

    def _stuck(self, t, q, q_des, qp, qd=None, tau=None, a_hat=None):
        """Stuck encoder (the module's rule) and tracking error (need the desired position q_des). qd: the
        sample's velocity reading (None: derived from q, as the monitor does without one); tau, a_hat: the
        commanded torque and the estimate (None: no torque test, the hold time decides)."""
        o = self.opt
        if qp is None:
            self._changed_at[:] = t
            self._qdes_at_change[:] = q_des
            self._cand_at[:] = math.inf
            return None
        same = np.equal(q, qp, out=self._bn)
        if not _any(same):                      # every reading changed: the common case, 4 calls
            self._changed_at[:] = t
            self._qdes_at_change[:] = q_des
            self._cand_at[:] = math.inf
        else:
            moved = ~same
            self._changed_at[moved] = t
            self._qdes_at_change[moved] = q_des[moved]
            # frozen for stuck_s, the desired moved on and is away from the reading, the velocity derived from q
            cand = (same & (t - self._changed_at >= o.stuck_s - TOL)
                    & (np.abs(q_des - self._qdes_at_change) > o.stuck_travel)
                    & (np.abs(q_des - q) > o.stuck_travel))
            if qd is not None:
                cand &= np.asarray(qd, float) == 0.0
            self._cand_at[~cand] = math.inf
            if cand.any():
                start = cand & (self._cand_at == math.inf)
                self._cand_at[start] = t
                stuck = cand & (t - self._cand_at >= o.stuck_hold_s - TOL)
                if tau is not None and self._G is not None and not stuck.all():
                    # ... or the torque beyond gravity is more than a still joint's static friction holds
                    a = np.asarray(a_hat, float)
                    g = np.array(self._G(np.asarray(q, float), a), float).reshape(-1)
                    fc = np.maximum(a[self._fc_idx], 0.0)
                    stuck |= cand & (np.abs(np.asarray(tau, float) - g) > o.stuck_torque * fc)
                if stuck.any():
                    return "stuck", int(np.flatnonzero(stuck)[0])
        if o.tracking_max is not None:
            err = np.abs(q - q_des)
            if (err > o.tracking_max).any():
                return "tracking", int(np.argmax(err))
        return None
