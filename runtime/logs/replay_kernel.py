"""The replay's fast path: the momentum observer and the threshold rule over a whole log in one C loop.

`run_fast(mon, t, q, qd, tau, P, B, q_des)` feeds samples to a fresh or running `Monitor` exactly as
`Monitor.update` would, sample by sample, and leaves the monitor in the state streaming would leave it in:
  1. the stuck/tracking checks (they need only q, q_des and t) run ahead, sample by sample, in Python;
  2. the stateless checks and the consistency integral run ahead, vectorised (`Monitor.batch_ok`);
  3. the samples that pass go through `armguard_momentum_rule` (runtime/native/csrc/observer.c): the observer's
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
from armguard.runtime.native.band import MAXN

_Dp = ctypes.POINTER(ctypes.c_double)
_I = ctypes.POINTER(ctypes.c_int)
_L = ctypes.POINTER(ctypes.c_long)
_A = ctypes.c_void_p
_ARGTYPES = ((ctypes.c_long, ctypes.c_int) + (_A,) * 7 + (_A, ctypes.c_double, _A, _I) + (_A,) * 3
             + (_Dp, _I, _A, _A, _A, _L, ctypes.c_int))


def supports(mon) -> tuple[bool, str]:
    """Whether the replay's C loop covers this monitor's samples: (ok, the first reason why not)."""
    why = next(_reasons(mon), "")
    return not why, why


def eligible(mon) -> bool:
    return next(_reasons(mon), None) is None


def _reasons(mon):
    """The reasons the C loop does not cover this monitor, in order, each formatted only when it holds (the
    replay asks once per segment)."""
    o, nat = mon.opt, mon.native()
    if o.detector != "momentum":
        yield f"detector {o.detector!r} (the loop is the momentum observer's)"
    if nat.a_obs is mon.a_hat:
        yield "the observer on the live estimate (observer_model 'live')"
    if o.reversal_band:
        yield "the reversal band"
    if nat.track_noise_gain or o.noise_adapt_s is not None or o.slow_scale is not None:
        yield "noise-model scaling"
    if nat.periodic:
        yield "the uncertainty terms of the threshold (their periodic update)"
    if o.k_suspect is not None or o.antimasking:
        yield "the suspicion band / anti-masking"
    if o.arm_settle_rate is not None:
        yield "arming on settling"
    if o.arming is not None:
        yield "the calibrated quiet arming"
    if o.payload_watch_kg > 0:
        yield "the payload watch"
    if nat.pre is not None:
        yield "a prefilter"
    if mon.status.fault is not None:
        yield "the monitor has faulted"
    if mon.n > MAXN:
        yield f"more than {MAXN} joints"
    if getattr(mon.model.lib, "armguard_momentum_rule", None) is None:
        yield "the library lacks armguard_momentum_rule"


def _kernel(lib):
    """armguard_momentum_rule with its argument types (set once per library). The arrays go as addresses
    (c_void_p from `ndarray.ctypes.data`, cheaper than a `data_as` cast per argument: the replay calls it once
    per segment, and a log with a gap every 0.25 s has 80 segments in 20 s); the scalars it writes back go by
    reference."""
    f = lib.armguard_momentum_rule
    if f.argtypes != _ARGTYPES:
        f.restype, f.argtypes = ctypes.c_long, _ARGTYPES
    return f


def _p(a):
    """The address of a C-contiguous array's data, as `_kernel`'s pointer arguments take it."""
    return a.ctypes.data


def run_fast(mon, t, q, qd, tau, P, B, q_des=None, qd_des=None):
    """Feed the leading samples that pass every check to `mon`; returns (R, T, A, m): residual (m, n), threshold
    (m, n), active (m,) of the first m samples. m < N: the caller feeds samples m.. to `mon.update` (the first
    of them runs the full check and faults, unless the monitor has already faulted: a non-finite residual at
    sample m). P, B: the observer's (p, beta) (N, n) from `Monitor.momentum_terms_batch`."""
    o, st, obs, rule = mon.opt, mon.status, mon.observer, mon.rule
    t = np.ascontiguousarray(t, float)
    N, n = len(t), mon.n
    R, T, A = np.zeros((N, n)), np.zeros((N, n)), np.zeros(N, bool)
    snap = mon.faults.snapshot()
    ok = _prechecks(mon, t, q, qd, tau, q_des, qd_des, N) if o.check_faults else N
    # the C loop over the samples that passed every check run ahead
    t_prev, t0_mon, _, samples, _, _ = mon.clock()
    dt = np.diff(t[:ok], prepend=(t[0] - o.dt0) if t_prev is None else t_prev) if ok else np.zeros(0)
    if ok and t_prev is None:
        dt[0] = o.dt0                                # exactly as update() takes it (not t0 - (t0 - dt0))
    t0 = t[0] if t0_mon is None else t0_mon
    armed = np.ascontiguousarray((t[:ok] - t0) >= o.arm_after_s - TOL, np.uint8) if mon.detect else \
        np.zeros(ok, np.uint8)
    tau_c = np.ascontiguousarray(tau[:ok], float)
    P, B = np.ascontiguousarray(P[:ok]), np.ascontiguousarray(B[:ok])
    have = ctypes.c_int(obs.p0 is not None)
    p0 = obs.p0.copy() if obs.p0 is not None else np.zeros(n)
    hmax, det = ctypes.c_double(rule.hmax), ctypes.c_int(int(rule.detected))
    joints, kdet = np.zeros(n, np.uint8), ctypes.c_long(-1)
    act = np.zeros(ok, np.uint8)
    mu, thr, K = (np.ascontiguousarray(x, float) for x in (rule.mu, rule.thr, obs.K))
    done = 0
    if ok:
        done = _kernel(mon.model.lib)(
            ok, n, _p(dt), _p(tau_c), _p(P), _p(B), _p(K), _p(mu), _p(thr), _p(armed),
            rule.persistence_s * (1 - rule.tol), _p(p0), ctypes.byref(have), _p(obs.integral), _p(obs.r),
            _p(rule.held), ctypes.byref(hmax), ctypes.byref(det), _p(R), _p(act), _p(joints),
            ctypes.byref(kdet), int(o.check_faults))
    # the monitor's state after the samples the C loop took
    if done or ok:
        if obs.p0 is None:
            obs.p0 = p0
        last = (done if done < ok else ok) - 1      # the last sample whose update completed
        A[:done] = act[:done]
        T[:done] = rule.thr
        samples += done + (done < ok)
        if done < ok:                                # sample `done` has a non-finite residual: a fault there
            if o.check_faults:                       # the checks' state after that sample, as streaming
                mon.faults.restore(snap)
                _prechecks(mon, t, q, qd, tau, q_des, qd_des, done + 1)
            tp, qp = _prev(mon, t, q, done + 1)       # update() set them before the observer
            mon.native_ran(tp, samples, t0=t0 if t0_mon is None else None, q_prev=qp)
            mon.fault("residual", int(np.flatnonzero(~np.isfinite(obs.r))[0]), t[done])
            st.t, st.detected_now = t[done], False
            return R[:done], T[:done], A[:done], done
        if last >= 0:
            tp, qp = _prev(mon, t, q, last + 1)
            mon.native_ran(tp, samples, t0=t0, q_prev=qp)
            rule.hmax, rule.detected = hmax.value, bool(det.value)
            any_armed = bool(armed[:done].any())
            if any_armed:
                rule.took_native(hmax.value, R[int(np.flatnonzero(armed[:done])[-1])])
                st.active = bool(act[last])
                st.threshold[:] = rule.thr
                st.armed = True
            if kdet.value >= 0:
                st.alarm, st.t_detect = True, float(t[kdet.value])
                st.joints[:] = joints.astype(bool)
            st.t = t[last]
            st.detected_now = kdet.value == last
            st.suspicious, st.freeze = rule.suspicious, False
            st.r_mom, st.noise_gain = st.residual, mon.noise_gain
    return R[:done], T[:done], A[:done], done


def _stuck_ahead(mon, t, q, qd, tau, q_des, upto) -> int:
    """Run the stuck/tracking check (which needs q, qd, tau, q_des and t) over samples [0, upto); the first that
    fails it, or upto. Running it again on that sample (the streaming full check) gives the same answer."""
    fc, qp = mon.faults, mon.clock()[2]
    for k in range(upto):
        if fc.stuck(t[k], q[k], q_des[k], qp, qd[k], tau[k], mon.a_hat) is not None:
            return k
        qp = q[k]
    return upto


def _prechecks(mon, t, q, qd, tau, q_des, qd_des, upto) -> int:
    """How many leading samples of [0, upto) pass every check a batch can run ahead: the stateless ones and
    the consistency integral (`Monitor.batch_ok`) and, with a desired position, stuck/tracking. The checks'
    state is left as streaming leaves it after the last of them."""
    snap = mon.faults.snapshot()
    des = q_des is not None
    ok = mon.batch_ok(t[:upto], q[:upto], qd[:upto], tau[:upto], q_des[:upto] if des else None,
                      qd_des[:upto] if des else None)
    if not des:
        return ok
    s = _stuck_ahead(mon, t, q, qd, tau, q_des, ok)
    if s < ok:                                       # stuck first: both states as after sample s - 1
        mon.faults.restore(snap)
        mon.batch_ok(t[:s], q[:s], qd[:s], tau[:s], q_des[:s], qd_des[:s])
        _stuck_ahead(mon, t, q, qd, tau, q_des, s)
    return s


def _prev(mon, t, q, m):
    t_prev, _, q_prev = mon.clock()[:3]
    qp = np.array(q[m - 1], float) if m > 0 else q_prev
    return t[m - 1] if m > 0 else t_prev, qp
