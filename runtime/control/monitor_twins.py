"""The Monitor's interface to its C twins and batch callers: the fused C sample (control.native_monitor), the
simulator's calm steps (simulation.calm_steps), the replay's kernel and batch (runtime.logs).

`MonitorTwins` is a part of `monitor.Monitor` (its base class): why a sample can or cannot take the fused step,
the fixed state the C points into, the per-sample bookkeeping before and after a C twin ran samples, and the
batch checks and observer terms a replay computes ahead. Units: s, rad, rad/s, N m.
"""

from __future__ import annotations

from armguard.runtime.control.faultcheck import TOL, decode
from armguard.runtime.control.monitor_status import Status
from armguard.runtime.control.native_monitor import ACT, MonitorNative


class MonitorTwins:
    """The methods the monitor's C twins and batch callers use (see the module docstring)."""

    def batch_ok(self, t, q, qd, tau, q_des=None, qd_des=None) -> int:
        """How many leading samples (arrays (N,) and (N, n)) pass the checks that a batch can run ahead,
        vectorised: the stateless ones and the consistency integral (`FaultCheck.batch_ok`). Feed exactly
        those samples next, with update(..., prechecked=True); the sample at the returned index with
        prechecked=False (it runs the full check and faults as it would streaming)."""
        return self.faults.batch_ok(t, q, qd, tau, self.a_hat, q_des, qd_des, self._t_prev)

    def momentum_terms_batch(self, q, qd):
        """The momentum observer's (p, beta) (N, n) for N samples on its fixed estimate, or None when the
        detector is not the momentum observer or its estimate follows a live one (observer_model 'live')."""
        if self.observer is None or self._a_obs is self.a_hat:
            return None
        return self.observer.terms_batch(q, qd, self._a_obs)

    def why_not_fused(self, tau_ref, held, qd, q_des, qd_des, prechecked=False, momentum_terms=None) -> str:
        """Why the next sample cannot take the fused C step (control.native_monitor), "" when it can: the step
        covers a sample whose every skipped piece is idle there (its set-up: `native_monitor.*.supports`).
        `update` tests the same conditions inline."""
        fz, o = self._fused, self.opt
        if fz is None:
            return "no fused step for this set-up"
        if tau_ref is None and not fz.momentum:
            return "no reference torque"
        if momentum_terms is not None or prechecked:
            return "a batch caller's precomputed terms or checks"
        if self.detect and not self.status.armed:
            return "the rule is not armed yet"
        if held is None and o.reversal_band:
            return "the reversal band without `held`"
        if qd is None or q_des is None or qd_des is None:
            return "no measured velocity or desired state"
        if not o.check_faults:
            return "fault checks off"
        if self._t_prev is None:
            return "the first sample"
        if self._periodic and self._samples % o.gain_every == 0:
            return "a periodic update (noise gain, uncertainty terms) is due"
        if self._following:
            return "a load change is being followed (payload_watch.py)"
        return ""

    def native(self) -> MonitorNative:
        """The state the monitor's C twins point into (control.native_monitor, the simulator's calm steps, the replay's
        kernel): fixed arrays and objects, the same for the monitor's life."""
        return MonitorNative(self._crule, self.faults.native(), self._r, self._q_prev_buf, self._a_obs, self._pre,
                             self._pre_mom, self._fused, self._track_ng, self._periodic)

    def clock(self) -> tuple:
        """(t_prev, t0, q_prev, samples, the rule's scale, anti-masking hold end): the per-sample bookkeeping a C
        twin reads before it runs samples (see native_ran)."""
        return self._t_prev, self._t0, self._q_prev, self._samples, self._rscale, self._freeze_until

    def native_ran(self, t_prev, samples: int, t0=None, q_prev=None) -> None:
        """The bookkeeping after a C twin ran samples: the last sample's stamp, the sample count, and (the
        replay's kernel) the first stamp and the previous q."""
        self._t_prev, self._samples = t_prev, samples
        if t0 is not None:
            self._t0 = t0
        if q_prev is not None:
            self._q_prev = q_prev

    def set_periodic(self, ng, scale, rscale) -> None:
        """Take the values `periodic_update(..., commit=False)` returned (a C twin ran the sample)."""
        self._ng, self._scale, self._rscale = ng, scale, rscale

    @property
    def noise_gain(self):
        """The noise gain (n,) of the last update (None: not tracked)."""
        return self._ng

    def fault(self, kind, joint, t):
        """Stop on a fault found outside `update` (a C twin's): status.fault (joint 0-based or None)."""
        return self._fault(kind, joint, t)

    def native_sample_done(self, t, code, was, rule_on) -> Status:
        """A fused sample's bookkeeping after its kernel returned `code` (fault code, -(1 + j) for a non-finite
        residual at joint j, ACT when the rule holds, else 0; was: rule.detected before it); returns status."""
        st, o, rule = self.status, self.opt, self.rule
        if 0 < code < ACT:                        # a fault: the checks come first, nothing else ran
            kind, joint = decode(code)
            self._fault(kind, joint, t)
            return st
        self._t_prev = t
        st.noise_gain = self._ng
        self._samples += 1
        if code < 0:
            self._fault("residual", -code - 1, t)
            return st
        if rule_on:                                # detector "none": eps for the record, the rule off
            self._crule.after(code)
            self._after_rule(t, was)
        st.suspicious = rule.suspicious
        st.freeze = (o.antimasking and (rule.detected or t <= self._freeze_until + TOL)) or st.estimate is not None
        return st
