"""The monitor's hot path in one C call: for the residual detector (`FusedResidual`, `armguard_monitor_residual`,
runtime/native/csrc/monitor.c) the fault checks, r = tau - tau_ref and its finiteness test, then
the threshold step with the reversal band; for the momentum observer (`FusedMomentum`, `armguard_monitor_momentum`) the
observer's terms and recursion in place of the subtraction; for the residual detector with the prefilter and/or
the observer alongside (`FusedResidualX`, `armguard_monitor_residual_x`) the moving averages and the observer's
recursion between the subtraction and the threshold step, in Monitor.update's order. On the monitor's own state (the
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
from typing import NamedTuple

import numpy as np

from armguard.runtime.native.monitor import (
    MomentumMonitorStruct,
    MonitorStruct,
    MovingAverageStruct,
    ResidualXStruct,
)

ACT = 65536          # a kernel's return when the rule holds


class MonitorNative(NamedTuple):
    """What a Monitor's C twins point into (`Monitor.native()`): fixed arrays and objects."""
    rule: object                # detectors.BandRuleC, or None (the Python rule)
    checks: object              # faultcheck.NativeChecks, or None (the Python checks)
    r: np.ndarray               # (n,) the residual
    q_prev: np.ndarray          # (n,) the previous q (its fixed buffer)
    a_obs: np.ndarray           # (p_b,) the observer's estimate
    pre: object                 # prefilter.MovingAverage of the residual, or None
    pre_mom: object             # the same of the observer's residual alongside, or None
    fused: object               # the monitor's fused sample (a class below), or None
    track_noise_gain: bool      # the noise gain is updated every gain_every samples
    periodic: bool              # the every-gain_every-samples update runs (noise gain or uncertainty terms)


def supports_native(mon, kernel: str) -> tuple[bool, str]:
    """The conditions every fused sample needs: (ok, why not)."""
    nat = mon.native()
    if nat.rule is None:
        return False, "the threshold rule runs in Python (no C band rule: counted persistence or no kernel)"
    if nat.checks is None:
        return False, "the fault checks run in Python"
    if mon.opt.noise_adapt_s is not None:
        return False, "the online noise estimate (noise_adapt_s) has no C form"
    if mon.opt.slow_scale is not None:
        return False, "sigma's slow class (slow_scale) has no C form"
    if getattr(mon.model.lib, kernel, None) is None:
        return False, f"the library lacks {kernel}"
    return True, ""


def _observer_ok(obs) -> tuple[bool, str]:
    if obs is not None and obs.f.leading_inputs(3) is None:
        return False, "the observer's inputs are not one block"
    return True, ""


def _kernel(mon, name):
    """A monitor kernel of the model library, int name(struct*, double t, double dt), typed for ctypes."""
    fn = getattr(mon.model.lib, name)
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double]
    return fn


class FusedResidual:
    """Bound to one Monitor; `supports(mon)` says whether its options allow the fused step at all, and why not."""

    KERNEL = "armguard_monitor_residual"

    @classmethod
    def supports(cls, mon) -> tuple[bool, str]:
        o, nat = mon.opt, mon.native()
        if o.detector not in ("residual", "none"):
            return False, f"detector {o.detector!r}"
        if mon.a_ref is not None:
            return False, "a lagged reference (reference_lag_s)"
        if nat.pre is not None or mon.observer_alongside is not None:
            return False, "a prefilter or the observer alongside (FusedResidualX)"
        return supports_native(mon, cls.KERNEL)

    @classmethod
    def eligible(cls, mon) -> bool:
        return cls.supports(mon)[0]

    def __init__(self, mon):
        fn = _kernel(mon, self.KERNEL)
        nat = mon.native()
        cr, fc = nat.rule, nat.checks
        self._buf = fc.sample
        self._st = MonitorStruct(fc=fc.address, br=cr.address, r=nat.r.ctypes.data, q_prev=nat.q_prev.ctypes.data,
                                 held=cr.mask.ctypes.data, scale=cr.scale.ctypes.data, rule_on=int(mon.detect))
        self.rule_on = mon.detect
        self.kernel, self.state = fn, ctypes.addressof(self._st)
        self._rule, self._q_prev = cr, nat.q_prev
        self._keep = (nat.r, nat.q_prev, cr.mask, cr.scale)

    momentum = False
    takes_back = False                           # state the kernel keeps a C copy of, handed back (take_back)

    def prepare(self, mon) -> None:
        """Before the kernel runs on the monitor's state (here, or in the simulator's calm steps): the state the
        kernel keeps a C copy of, handed to it (none here)."""

    def take_back(self, mon) -> None:
        """After the kernel ran past the fault checks: that state handed back (none here)."""

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held, dt, scale):
        """One sample (see the module docstring for when the monitor calls this): dt the time since the previous
        sample (s), scale the noise-model scale (n,) or None; returns mon.status."""
        # q_prev: the monitor's previous q (its fixed buffer; the kernel sets it to q after reading it here)
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, self._q_prev, tau_ref), held, dt, scale)

    def _run(self, mon, t, parts, held, dt, scale):
        np.concatenate(parts, out=self._buf)
        if self.rule_on:
            cr = self._rule
            cr.mask[:] = held
            if scale is None:                     # BandRuleC.set_scale, inline (per sample)
                cr.struct.has_scale = 0
            else:
                cr.struct.has_scale = 1
                cr.scale[:] = scale
        was = mon.rule.detected
        code = self.kernel(self.state, t, dt)
        if self.takes_back and not 0 < code < ACT:     # the checks passed: the filters and the observer ran
            self.take_back(mon)
        return mon.native_sample_done(t, code, was, self.rule_on)

    def post(self, mon, t, code, was):
        """The sample's bookkeeping after the kernel returned `code` (was: rule.detected before it); returns
        mon.status. The simulator's calm steps', which ran the kernel themselves."""
        if self.takes_back and not 0 < code < ACT:
            self.take_back(mon)
        return mon.native_sample_done(t, code, was, self.rule_on)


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
    KERNEL = "armguard_monitor_momentum"

    @classmethod
    def supports(cls, mon) -> tuple[bool, str]:
        if mon.opt.detector != "momentum":
            return False, f"detector {mon.opt.detector!r}"
        if mon.native().pre is not None:
            return False, "a prefilter"
        ok, why = _observer_ok(mon.observer)
        if not ok:
            return ok, why
        return supports_native(mon, cls.KERNEL)

    def __init__(self, mon):
        fn = _kernel(mon, self.KERNEL)
        nat, obs = mon.native(), mon.observer
        cr, fc = nat.rule, nat.checks
        self._buf = fc.sample_des
        fields, keep = _observer_fields(obs, nat.a_obs)
        self._st = MomentumMonitorStruct(fc=fc.address, br=cr.address, p0=0, r=_addr(obs.r), q_prev=_addr(nat.q_prev),
                                         held=_addr(cr.mask), scale=_addr(cr.scale), pb=mon.model.p_b, **fields)
        self.kernel, self.state = fn, ctypes.addressof(self._st)
        self.rule_on = True
        self._rule, self._q_prev = cr, nat.q_prev
        self._obs, self._p0 = obs, None
        self._keep = keep + (nat.q_prev, cr.mask, cr.scale)

    def prepare(self, mon) -> None:
        obs = self._obs
        if obs.p0 is not self._p0:                # set at the observer's first sample (never a fused one)
            self._st.p0 = obs.p0.__array_interface__["data"][0]
            self._p0 = obs.p0

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held, dt, scale):
        self.prepare(mon)
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, self._q_prev), held, dt, scale)


def _ma(a) -> MovingAverageStruct | None:
    if a is None:
        return None
    return MovingAverageStruct(m=a.m, k=a.k, ring=a.ring.ctypes.data, sum=a.sum.ctypes.data, out=a.out.ctypes.data)


class FusedResidualX(FusedResidual):
    """The residual detector's sample with the prefilter and/or the observer alongside
    (`armguard_monitor_residual_x`): Monitor.update's sequence for them, in one call. Taken for the same samples
    as FusedResidual. The MovingAverages' counts live in Python (`MovingAverage.k`): they are handed to the
    kernel before each sample and taken back after it, so fused and unfused samples mix."""

    KERNEL = "armguard_monitor_residual_x"
    takes_back = True

    @classmethod
    def supports(cls, mon) -> tuple[bool, str]:
        o, nat, obs = mon.opt, mon.native(), mon.observer_alongside
        if o.detector not in ("residual", "none"):
            return False, f"detector {o.detector!r}"
        if mon.a_ref is not None:
            return False, "a lagged reference (reference_lag_s)"
        if nat.pre is None and obs is None:
            return False, "neither a prefilter nor the observer alongside (FusedResidual)"
        if mon.n < 2:
            return False, "one joint (the kernel's moving average sums rows as numpy does from two joints on)"
        ok, why = _observer_ok(obs)
        if not ok:
            return ok, why
        return supports_native(mon, cls.KERNEL)

    def __init__(self, mon):
        fn = _kernel(mon, self.KERNEL)
        nat, obs = mon.native(), mon.observer_alongside
        cr, fc = nat.rule, nat.checks
        self._buf = fc.sample
        base = MonitorStruct(fc=fc.address, br=cr.address, r=nat.r.ctypes.data, q_prev=nat.q_prev.ctypes.data,
                             held=cr.mask.ctypes.data, scale=cr.scale.ctypes.data, rule_on=int(mon.detect))
        self._pre, self._pre_mom = nat.pre, nat.pre_mom
        self._cpre, self._cpre_mom = _ma(nat.pre), _ma(nat.pre_mom)
        st = ResidualXStruct(base=base, pre=0 if self._cpre is None else ctypes.addressof(self._cpre),
                             pre_mom=0 if self._cpre_mom is None else ctypes.addressof(self._cpre_mom))
        keep = [nat.r, nat.q_prev, cr.mask, cr.scale]
        if obs is not None:
            fields, kept = _observer_fields(obs, nat.a_obs)
            for name, value in fields.items():
                setattr(st, name, value)
            st.r_mom = _addr(obs.r)
            keep += list(kept)
        self._st = st
        self.rule_on = mon.detect
        self.kernel, self.state = fn, ctypes.addressof(st)
        self._rule, self._q_prev = cr, nat.q_prev
        self._obs, self._p0 = obs, None
        self._keep = tuple(keep)
        # status.r_mom as Monitor.update sets it: the observer's residual, through its prefilter when there is one
        self._r_mom = None if obs is None else (obs.r if nat.pre_mom is None else nat.pre_mom.out)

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

    def update(self, mon, t, q, qd, tau, q_des, qd_des, tau_ref, held, dt, scale):
        self.prepare(mon)
        return self._run(mon, t, (q, qd, tau, mon.a_hat, q_des, qd_des, self._q_prev, tau_ref), held, dt, scale)

    def take_back(self, mon) -> None:
        if self._cpre is not None:
            self._pre.k = self._cpre.k
        if self._cpre_mom is not None:
            self._pre_mom.k = self._cpre_mom.k
        if self._r_mom is not None:
            mon.status.r_mom = self._r_mom

