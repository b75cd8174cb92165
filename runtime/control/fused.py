"""The monitor's hot path in one C call: for the residual detector (`FusedResidual`, `armguard_monitor_residual`,
runtime/model/ckernels_step.py MONITOR_STEP) the fault checks, r = tau - tau_ref and its finiteness test, then
the threshold step with the reversal band; for the momentum observer (`FusedMomentum`, MONITOR_MOMENTUM) the
observer's terms and recursion in place of the subtraction; for the residual detector with the prefilter and/or
the observer alongside (`FusedResidualX`, MONITOR_X) the moving averages and the observer's recursion between
the subtraction and the threshold step, in Monitor.update's order. On the monitor's own state (the
FaultCheck's, the observer's, the moving averages' and the rule's arrays).

`Monitor.update` takes it for a sample when every piece it skips is idle there: the residual detector (or "none",
which computes eps for the record with the rule off) with the caller's reference torque (the simulator passes the
controller's tau_d), the C threshold step, no lagged reference (the prefilter and the observer alongside only
through FusedResidualX, from two joints on), no online noise estimate, fault checks on, the rule already armed,
`held` given (or no reversal band), a desired state, and no noise-gain update due at this sample. Any other
sample runs `Monitor.update`'s own sequence, on the same state, so the two paths mix freely within a run. The
decisions are the same; the Status is the same, bit for bit (tests/test_control_kernels.py, and 13 logged
scenarios). One difference by construction: the residual's finiteness test sums r in order, which numpy also does
below 8 joints; from 8 joints on numpy sums pairwise, and a sum that overflows for one order and not the other (a
residual near 1e308 N m) could fault on one path only.
"""

from __future__ import annotations

import ctypes

import numpy as np

from armguard.runtime.control.faultcheck import TOL, decode

ACT = 65536


def _kernel(mon, name):
    """A monitor kernel of the model library, int name(struct*, double t, double dt), typed for ctypes."""
    fn = getattr(mon.model.lib, name)
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double]
    return fn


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
                and getattr(mon.model.lib, "armguard_monitor_residual", None) is not None)

    def __init__(self, mon):
        fn = _kernel(mon, "armguard_monitor_residual")
        cr, fc = mon._crule, mon.faults
        self._buf = fc._fin_all
        self._st = _Mon(fc=fc._c_st, br=cr._addr, r=mon._r.ctypes.data, q_prev=mon._q_prev_buf.ctypes.data,
                        held=cr._mask.ctypes.data, scale=cr._sc.ctypes.data, rule_on=int(mon.detect))
        self.rule_on = mon.detect
        self.kernel, self.state = fn, ctypes.addressof(self._st)
        self._keep = (mon._r, mon._q_prev_buf, cr._mask, cr._sc)

    momentum = False

    def prepare(self, mon) -> None:
        """Before the kernel runs on the monitor's state (here, or in the simulator's fast loop): the state the
        kernel keeps a C copy of, handed to it (none here)."""

    def take_back(self, mon) -> None:
        """After the kernel ran past the fault checks: that state handed back (none here)."""

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held):
        """One sample (see the module docstring for when the monitor calls this); returns mon.status."""
        # q_prev: the monitor's _q_prev (its fixed buffer; the kernel sets it to q after reading it here)
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, mon._q_prev_buf, tau_ref), held)

    def _run(self, mon, t, parts, held):
        cr = mon._crule
        dt = t - mon._t_prev
        np.concatenate(parts, out=self._buf)
        if self.rule_on:
            cr._mask[:] = held
            scale = mon._rscale
            if scale is None:
                cr._st.has_scale = 0
            else:
                cr._st.has_scale = 1
                cr._sc[:] = scale
        was = mon.rule.detected
        return self.post(mon, t, self.kernel(self.state, t, dt), was)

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
        if not self.rule_on:                     # detector "none": eps for the record, the rule off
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


def _addr(a) -> int:
    return a.__array_interface__["data"][0]


def _observer_fields(obs, a_obs) -> tuple[dict, tuple]:
    """A MomentumObserver's pointers for the kernels' structs (its generated call, input block, estimate,
    outputs, gain and integral) and the arrays they point into (kept alive by the caller)."""
    f = obs.f
    blk = f.leading_inputs(3)
    fields = dict(f=f.fn_address, arg=f.work[0], res=f.work[1], iw=f.work[2], w=f.work[3], f_in=_addr(blk),
                  a_obs=_addr(a_obs), p=_addr(f.outputs[0]), beta=_addr(f.outputs[1]), K=_addr(obs.K),
                  integral=_addr(obs.integral))
    return fields, (blk, a_obs, f.outputs, obs.K, obs.integral, obs.r)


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
                and getattr(mon.model.lib, "armguard_monitor_momentum", None) is not None)

    def __init__(self, mon):
        fn = _kernel(mon, "armguard_monitor_momentum")
        cr, fc, obs = mon._crule, mon.faults, mon.observer
        self._buf = fc._fin_des
        fields, keep = _observer_fields(obs, mon._a_obs)
        self._st = _MonM(fc=fc._c_st, br=cr._addr, p0=0, r=_addr(obs.r), q_prev=_addr(mon._q_prev_buf),
                         held=_addr(cr._mask), scale=_addr(cr._sc), pb=mon.model.p_b, **fields)
        self.kernel, self.state = fn, ctypes.addressof(self._st)
        self.rule_on = True
        self._obs, self._p0 = obs, None
        self._keep = keep + (mon._q_prev_buf, cr._mask, cr._sc)

    def prepare(self, mon) -> None:
        obs = self._obs
        if obs.p0 is not self._p0:                # set at the observer's first sample (never a fused one)
            self._st.p0 = obs.p0.__array_interface__["data"][0]
            self._p0 = obs.p0

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held):
        self.prepare(mon)
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, mon._q_prev_buf), held)


class _MA(ctypes.Structure):
    """armguard_ma: a detectors.MovingAverage's arrays, and its count (the C copy of MovingAverage.k)."""
    _fields_ = [("m", ctypes.c_int), ("k", ctypes.c_long)] + [(k, ctypes.c_void_p) for k in ("ring", "sum", "out")]


class _MonX(ctypes.Structure):
    """armguard_monx."""
    _fields_ = ([("base", _Mon), ("pre", ctypes.c_void_p)]
                + [(k, ctypes.c_void_p) for k in ("f", "arg", "res", "iw", "w", "f_in", "a_obs", "p", "beta", "p0",
                                                   "K", "integral", "r_mom", "pre_mom")])


def _ma(a) -> _MA | None:
    if a is None:
        return None
    return _MA(m=a.m, k=a.k, ring=a.ring.ctypes.data, sum=a.sum.ctypes.data, out=a.out.ctypes.data)


class FusedResidualX(FusedResidual):
    """The residual detector's sample with the prefilter and/or the observer alongside
    (`armguard_monitor_residual_x`): Monitor.update's sequence for them, in one call. Taken for the same samples
    as FusedResidual. The MovingAverages' counts live in Python (`MovingAverage.k`): they are handed to the
    kernel before each sample and taken back after it, so fused and unfused samples mix."""

    @staticmethod
    def eligible(mon) -> bool:
        o = mon.opt
        obs = mon.observer_alongside
        return (o.detector in ("residual", "none") and mon._crule is not None and mon.a_ref is None
                and (mon._pre is not None or obs is not None) and mon.n >= 2 and o.noise_adapt_s is None
                and mon.faults._c is not None and (obs is None or obs.f.leading_inputs(3) is not None)
                and getattr(mon.model.lib, "armguard_monitor_residual_x", None) is not None)

    def __init__(self, mon):
        fn = _kernel(mon, "armguard_monitor_residual_x")
        cr, fc, obs = mon._crule, mon.faults, mon.observer_alongside
        self._buf = fc._fin_all
        base = _Mon(fc=fc._c_st, br=cr._addr, r=mon._r.ctypes.data, q_prev=mon._q_prev_buf.ctypes.data,
                    held=cr._mask.ctypes.data, scale=cr._sc.ctypes.data, rule_on=int(mon.detect))
        self._pre, self._pre_mom = mon._pre, mon._pre_mom
        self._cpre, self._cpre_mom = _ma(mon._pre), _ma(mon._pre_mom)
        st = _MonX(base=base, pre=0 if self._cpre is None else ctypes.addressof(self._cpre),
                   pre_mom=0 if self._cpre_mom is None else ctypes.addressof(self._cpre_mom))
        keep = [mon._r, mon._q_prev_buf, cr._mask, cr._sc]
        if obs is not None:
            fields, kept = _observer_fields(obs, mon._a_obs)
            for name, value in fields.items():
                setattr(st, name, value)
            st.r_mom = _addr(obs.r)
            keep += list(kept)
        self._st = st
        self.rule_on = mon.detect
        self.kernel, self.state = fn, ctypes.addressof(st)
        self._obs, self._p0 = obs, None
        self._keep = tuple(keep)
        # status.r_mom as Monitor.update sets it: the observer's residual, through its prefilter when there is one
        self._r_mom = None if obs is None else (obs.r if mon._pre_mom is None else mon._pre_mom.out)

    def prepare(self, mon) -> None:
        """Before the kernel: the counts of the moving averages and the observer's p0 into the C state."""
        if self._cpre is not None:
            self._cpre.k = self._pre.k
        if self._cpre_mom is not None:
            self._cpre_mom.k = self._pre_mom.k
        obs = self._obs
        if obs is not None and obs.p0 is not self._p0:      # set at the observer's first sample (never a fused one)
            self._st.p0 = obs.p0.__array_interface__["data"][0]
            self._p0 = obs.p0

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held):
        self.prepare(mon)
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, mon._q_prev_buf, tau_ref), held)

    def take_back(self, mon) -> None:
        if self._cpre is not None:
            self._pre.k = self._cpre.k
        if self._cpre_mom is not None:
            self._pre_mom.k = self._cpre_mom.k
        if self._r_mom is not None:
            mon.status.r_mom = self._r_mom

    def post(self, mon, t, code, was):
        if not 0 < code < ACT:                    # the checks passed: the filters and the observer ran
            self.take_back(mon)
        return super().post(mon, t, code, was)
