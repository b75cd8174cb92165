"""The monitor's hot path in one C call: for the residual detector (`FusedResidual`, `armguard_monitor_residual`,
runtime/model/ckernels_step.py MONITOR_STEP) the fault checks, r = tau - tau_ref and its finiteness test, then
the threshold step with the reversal band; for the momentum observer (`FusedMomentum`, MONITOR_MOMENTUM) the
observer's terms and recursion in place of the subtraction. On the monitor's own state (the FaultCheck's, the
observer's and the rule's arrays).

`Monitor.update` takes it for a sample when every piece it skips is idle there: the residual detector (or "none",
which computes eps for the record with the rule off) with the caller's reference torque (the simulator passes
the controller's tau_d), the C threshold step, no lagged reference, no prefilter, no momentum observer
alongside, no online noise estimate, fault checks on, the rule already armed, `held` given (or no reversal
band), a desired state, and no noise-gain update due at this sample. Any other sample runs `Monitor.update`'s
own sequence, on the same state, so the two paths mix freely within a run. The decisions are the same; the
Status is the same, bit for bit (tests/test_control_kernels.py, and 13 logged scenarios). One difference by
construction: the residual's finiteness test sums r in order, which numpy also does below 8 joints; from 8
joints on numpy sums pairwise, and a sum that overflows for one order and not the other (a residual near
1e308 N m) could fault on one path only.
"""

from __future__ import annotations

import ctypes

import numpy as np

from armguard.runtime.control.faultcheck import TOL, decode

ACT = 65536


class _Mon(ctypes.Structure):
    """armguard_mon."""
    _fields_ = [(k, ctypes.c_void_p) for k in ("fc", "br", "r", "q_prev", "held", "scale")] + [
        ("rule_on", ctypes.c_int)]


class FusedResidual:
    """Bound to one Monitor; `eligible(mon)` says whether its options allow the fused step at all."""

    @staticmethod
    def eligible(mon) -> bool:
        o = mon.opt
        return (o.detector in ("residual", "none") and mon._crule is not None and mon.a_ref is None and mon._pre is None
                and mon.observer_alongside is None and o.noise_adapt_s is None and mon.faults._c is not None
                and getattr(mon.model._lib, "armguard_monitor_residual", None) is not None)

    def __init__(self, mon):
        fn = mon.model._lib.armguard_monitor_residual
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double]
        cr, fc = mon._crule, mon.faults
        self._buf = fc._fin_all
        self._st = _Mon(fc=fc._c_st, br=cr._addr, r=mon._r.ctypes.data, q_prev=mon._q_prev_buf.ctypes.data,
                        held=cr._mask.ctypes.data, scale=cr._sc.ctypes.data, rule_on=int(mon.detect))
        self._rule_on = mon.detect
        self._fn, self._addr = fn, ctypes.addressof(self._st)
        self._keep = (mon._r, mon._q_prev_buf, cr._mask, cr._sc)

    momentum = False

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held):
        """One sample (see the module docstring for when the monitor calls this); returns mon.status."""
        # q_prev: the monitor's _q_prev (its fixed buffer; the kernel sets it to q after reading it here)
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, mon._q_prev_buf, tau_ref), held)

    def _run(self, mon, t, parts, held):
        cr = mon._crule
        dt = t - mon._t_prev
        np.concatenate(parts, out=self._buf)
        if self._rule_on:
            cr._mask[:] = held
            scale = mon._scale
            if scale is None:
                cr._st.has_scale = 0
            else:
                cr._st.has_scale = 1
                cr._sc[:] = scale
        was = mon.rule.detected
        return self.post(mon, t, self._fn(self._addr, t, dt), was)

    def post(self, mon, t, code, was):
        """The sample's bookkeeping after the kernel returned `code` (was: rule.detected before it); returns
        mon.status. Also the simulator's fast loop's (simulation.fastloop), which ran the kernel itself."""
        st, o, cr, rule = mon.status, mon.opt, mon._crule, mon.rule
        if 0 < code < ACT:                        # a fault: the checks come first, nothing else ran
            kind, joint = decode(code)
            mon._fault(kind, joint, t)
            return st
        mon._t_prev = t
        st.noise_gain = mon._ng
        mon._samples += 1
        if code < 0:
            mon._fault("residual", -code - 1, t)
            return st
        if not self._rule_on:                     # detector "none": eps for the record, the rule off
            st.suspicious = rule.suspicious
            st.freeze = o.antimasking and (rule.detected or t <= mon._freeze_until + TOL)
            return st
        cr.after(code)                            # BandRuleC.update's bookkeeping, then Monitor.update's
        mon._after_rule(t, was)
        st.suspicious = rule.suspicious
        st.freeze = o.antimasking and (rule.detected or t <= mon._freeze_until + TOL)
        return st


class _MonM(ctypes.Structure):
    """armguard_monm."""
    _fields_ = ([(k, ctypes.c_void_p) for k in ("fc", "br", "f", "arg", "res", "iw", "w", "f_in", "a_obs", "p",
                                                 "beta", "p0", "K", "integral", "r", "q_prev", "held", "scale")]
                + [("pb", ctypes.c_int)])


class FusedMomentum(FusedResidual):
    """The same for the momentum observer (`armguard_monitor_momentum`): the fault checks, the observer's terms
    and recursion (MomentumObserver.update's operations in order), the finiteness test and the threshold step.
    Taken for the same samples as FusedResidual, without a reference torque and without precomputed terms."""

    momentum = True

    @staticmethod
    def eligible(mon) -> bool:
        o = mon.opt
        return (o.detector == "momentum" and mon._crule is not None and mon._pre is None
                and o.noise_adapt_s is None and mon.faults._c is not None and mon.observer is not None
                and mon.observer.f.leading_inputs(3) is not None
                and getattr(mon.model._lib, "armguard_monitor_momentum", None) is not None)

    def __init__(self, mon):
        fn = mon.model._lib.armguard_monitor_momentum
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double]
        cr, fc, obs = mon._crule, mon.faults, mon.observer
        f = obs.f
        self._buf = fc._fin_des
        addr = lambda a: a.__array_interface__["data"][0]      # noqa: E731
        blk = f.leading_inputs(3)
        self._st = _MonM(fc=fc._c_st, br=cr._addr, f=f.fn_address, arg=f._args[0], res=f._args[1], iw=f._args[2],
                         w=f._args[3], f_in=addr(blk), a_obs=addr(mon._a_obs), p=addr(f.outputs[0]),
                         beta=addr(f.outputs[1]), p0=0, K=addr(obs.K), integral=addr(obs.integral), r=addr(obs.r),
                         q_prev=addr(mon._q_prev_buf), held=addr(cr._mask), scale=addr(cr._sc), pb=mon.model.p_b)
        self._fn, self._addr = fn, ctypes.addressof(self._st)
        self._rule_on = True
        self._obs, self._p0 = obs, None
        self._keep = (blk, mon._a_obs, f.outputs, obs.K, obs.integral, obs.r, mon._q_prev_buf, cr._mask, cr._sc)

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held):
        obs = self._obs
        if obs.p0 is not self._p0:                # set at the observer's first sample (never a fused one)
            self._st.p0 = obs.p0.__array_interface__["data"][0]
            self._p0 = obs.p0
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, mon._q_prev_buf), held)
