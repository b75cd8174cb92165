"""The monitor's hot path for the residual detector in one C call (`armguard_monitor_residual`,
runtime/model/ckernels_loop.py MONITOR_STEP): the fault checks, r = tau - tau_ref and its finiteness test, then
the threshold step with the reversal band, on the monitor's own state (the FaultCheck's and the rule's arrays).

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

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held):
        """One sample (see the module docstring for when the monitor calls this); returns mon.status."""
        st, o, cr, rule = mon.status, mon.opt, mon._crule, mon.rule
        dt = t - mon._t_prev
        # q_prev: the monitor's _q_prev (its fixed buffer; the kernel sets it to q after reading it here)
        np.concatenate((q, qd, tau, mon.a_hat, q_des, qd_des, mon._q_prev_buf, tau_ref), out=self._buf)
        if self._rule_on:
            cr._mask[:] = held
            scale = mon._scale
            if scale is None:
                cr._st.has_scale = 0
            else:
                cr._st.has_scale = 1
                cr._sc[:] = scale
        was = rule.detected
        code = self._fn(self._addr, t, dt)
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
