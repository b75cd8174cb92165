"""The replay's fast path: the momentum observer and the threshold rule over a whole log in one C loop.

`run_fast(mon, t, q, qd, tau, P, B, q_des)` feeds samples to a fresh or running `Monitor` exactly as
`Monitor.update` would, sample by sample, and leaves the monitor in the state streaming would leave it in:
  1. the stuck/tracking checks (they need only q, q_des and t) run ahead, sample by sample, in Python;
  2. the stateless checks and the consistency integral run ahead, vectorised (`Monitor.batch_ok`);
  3. the samples that pass go through `armguard_momentum_rule` (runtime.model.ckernels): the observer's
     recursion and the time-based k sigma rule with persistence, the same operations in the same order;
  4. from the first sample that fails a check (or whose residual is non-finite) on, `Monitor.update`.
Bit-identical to the streaming Monitor (tests/test_replay.py), measured in `make bench` (bench/replay.json).
Used when the options allow it (`eligible`): momentum detector on a fixed estimate, no friction band, no
noise-model scaling, no suspicion band or anti-masking, no prefilter. Everything else takes the streaming path.
"""

from __future__ import annotations

import ctypes

import numpy as np

from armguard.runtime.control.faultcheck import TOL

_D = ctypes.POINTER(ctypes.c_double)
_U8 = ctypes.POINTER(ctypes.c_ubyte)
_I = ctypes.POINTER(ctypes.c_int)
_L = ctypes.POINTER(ctypes.c_long)


def eligible(mon) -> bool:
    o = mon.opt
    return (o.detector == "momentum" and mon._a_obs is not mon.a_hat and not o.reversal_band
            and not mon._track_ng and o.noise_adapt_s is None and o.k_suspect is None and not o.antimasking
            and o.arm_settle_rate is None and o.arming is None and mon._pre is None   # no prefilter in C
            and mon.status.fault is None
            and getattr(mon.model._lib, "armguard_momentum_rule", None) is not None)


def _kernel(lib):
    f = lib.armguard_momentum_rule
    f.restype = ctypes.c_long
    f.argtypes = ([ctypes.c_long, ctypes.c_int] + [_D] * 7 + [_U8, ctypes.c_double, _D, _I] + [_D] * 4
                  + [_I, _D, _U8, _U8, _L, ctypes.c_int])
    return f


def _p(a, t=_D):
    return a.ctypes.data_as(t)


def run_fast(mon, t, q, qd, tau, P, B, q_des=None, qd_des=None):
    """Feed the leading samples that pass every check to `mon`; returns (R, T, A, m): residual (m, n), threshold
    (m, n), active (m,) of the first m samples. m < N: the caller feeds samples m.. to `mon.update` (the first
    of them runs the full check and faults, unless the monitor has already faulted: a non-finite residual at
    sample m). P, B: the observer's (p, beta) (N, n) from `Monitor.momentum_terms_batch`."""
    o, st, obs, rule = mon.opt, mon.status, mon.observer, mon.rule
    t = np.ascontiguousarray(t, float)
    N, n = len(t), mon.n
    R, T, A = np.zeros((N, n)), np.zeros((N, n)), np.zeros(N, bool)
    snap = _snapshot(mon.faults)
    ok = _prechecks(mon, t, q, qd, tau, q_des, qd_des, N) if o.check_faults else N
    # the C loop over the samples that passed every check run ahead
    t_prev = mon._t_prev
    dt = np.diff(t[:ok], prepend=(t[0] - o.dt0) if t_prev is None else t_prev) if ok else np.zeros(0)
    if ok and t_prev is None:
        dt[0] = o.dt0                                # exactly as update() takes it (not t0 - (t0 - dt0))
    t0 = t[0] if mon._t0 is None else mon._t0
    armed = np.ascontiguousarray((t[:ok] - t0) >= o.arm_after_s - TOL, np.uint8) if mon.detect else \
        np.zeros(ok, np.uint8)
    tau_c = np.ascontiguousarray(tau[:ok], float)
    P, B = np.ascontiguousarray(P[:ok]), np.ascontiguousarray(B[:ok])
    have = ctypes.c_int(obs.p0 is not None)
    p0 = obs.p0.copy() if obs.p0 is not None else np.zeros(n)
    hmax, det = ctypes.c_double(rule._hmax), ctypes.c_int(int(rule.detected))
    joints, kdet = np.zeros(n, np.uint8), ctypes.c_long(-1)
    act = np.zeros(ok, np.uint8)
    mu, thr, K = (np.ascontiguousarray(x, float) for x in (rule.mu, rule.thr, obs.K))
    done = 0
    if ok:
        done = _kernel(mon.model._lib)(
            ok, n, _p(dt), _p(tau_c), _p(P), _p(B), _p(K), _p(mu), _p(thr), _p(armed, _U8),
            rule.persistence_s * (1 - rule._tol), _p(p0), ctypes.byref(have), _p(obs.integral), _p(obs.r),
            _p(rule.held), ctypes.byref(hmax), ctypes.byref(det), _p(R), _p(act, _U8), _p(joints, _U8),
            ctypes.byref(kdet), int(o.check_faults))
    # the monitor's state after the samples the C loop took
    if done or ok:
        if obs.p0 is None:
            obs.p0 = p0
        last = (done if done < ok else ok) - 1      # the last sample whose update completed
        A[:done] = act[:done]
        T[:done] = rule.thr
        mon._samples += done + (done < ok)
        if done < ok:                                # sample `done` has a non-finite residual: a fault there
            if o.check_faults:                       # the checks' state after that sample, as streaming
                _restore(mon.faults, snap)
                _prechecks(mon, t, q, qd, tau, q_des, qd_des, done + 1)
            mon._t_prev, mon._q_prev = _prev(mon, t, q, done + 1)   # update() set them before the observer
            if mon._t0 is None:
                mon._t0 = t0
            mon._fault("residual", int(np.flatnonzero(~np.isfinite(obs.r))[0]), t[done])
            st.t, st.detected_now = t[done], False
            return R[:done], T[:done], A[:done], done
        if last >= 0:
            mon._t_prev, mon._q_prev = _prev(mon, t, q, last + 1)
            mon._t0 = t0
            rule._hmax, rule.detected = hmax.value, bool(det.value)
            any_armed = bool(armed[:done].any())
            if any_armed:
                k_last = int(np.flatnonzero(armed[:done])[-1])
                np.abs(R[k_last] - rule.mu, out=rule._dev)
                np.greater(rule._dev, rule.thr, out=rule.over)
                rule._last_thr = rule.thr
                st.active = bool(act[last])
                st.threshold[:] = rule.thr
                st.armed = True
            if kdet.value >= 0:
                st.alarm, st.t_detect = True, float(t[kdet.value])
                st.joints[:] = joints.astype(bool)
            st.t = t[last]
            st.detected_now = kdet.value == last
            st.suspicious, st.freeze = rule.suspicious, False
            st.r_mom, st.noise_gain = st.residual, mon._ng
    return R[:done], T[:done], A[:done], done


def _stuck_ahead(mon, t, q, qd, tau, q_des, upto) -> int:
    """Run the stuck/tracking check (which needs q, qd, tau, q_des and t) over samples [0, upto); the first that
    fails it, or upto. Running it again on that sample (the streaming full check) gives the same answer."""
    fc, qp = mon.faults, mon._q_prev
    for k in range(upto):
        if fc._stuck(t[k], q[k], q_des[k], qp, qd[k], tau[k], mon.a_hat) is not None:
            return k
        qp = q[k]
    return upto


def _prechecks(mon, t, q, qd, tau, q_des, qd_des, upto) -> int:
    """How many leading samples of [0, upto) pass every check a batch can run ahead: the stateless ones and
    the consistency integral (`Monitor.batch_ok`) and, with a desired position, stuck/tracking. The checks'
    state is left as streaming leaves it after the last of them."""
    snap = _snapshot(mon.faults)
    des = q_des is not None
    ok = mon.batch_ok(t[:upto], q[:upto], qd[:upto], tau[:upto], q_des[:upto] if des else None,
                      qd_des[:upto] if des else None)
    if not des:
        return ok
    s = _stuck_ahead(mon, t, q, qd, tau, q_des, ok)
    if s < ok:                                       # stuck first: both states as after sample s - 1
        _restore(mon.faults, snap)
        mon.batch_ok(t[:s], q[:s], qd[:s], tau[:s], q_des[:s], qd_des[:s])
        _stuck_ahead(mon, t, q, qd, tau, q_des, s)
    return s


def _snapshot(fc):
    return (fc._integral_qd.copy(), fc._anchor_t, fc._changed_at.copy(), fc._qdes_at_change.copy(),
            fc._cand_at.copy())


def _restore(fc, snap):
    fc._integral_qd[:], fc._anchor_t = snap[0], snap[1]
    fc._changed_at[:], fc._qdes_at_change[:], fc._cand_at[:] = snap[2], snap[3], snap[4]


def _prev(mon, t, q, m):
    qp = np.array(q[m - 1], float) if m > 0 else mon._q_prev
    return t[m - 1] if m > 0 else mon._t_prev, qp
