"""The streaming collision monitor: one object the simulator, a replayed log and a user's 1 kHz loop all call.

    mon = Monitor(model, load_calibration("thr.json", model))     # the file's detector and rule, as it is
    for each sample:  st = mon.update(t, q, qd, tau[, q_des, qd_des, qdd_des])
        st.alarm (latched collision), st.active (the rule's condition now), st.joints (which joints
        triggered), st.contact (the contact level holds now, not latched), st.contact_joints,
        st.residual (n,) N m, st.threshold (n,) N m about mu, st.fault (None or {"kind", "joint", "t_s"}),
        st.freeze (tell an adaptive controller to stop adapting).

A calibration that carries a rule (format 2, `thresholds.choose_rule`) decides k, k_contact, persistence,
prefilter, bands, arming, observer gain and id bandwidth (`thresholds.apply_rule` over `options`, which give the
rest: fault checks, gains of the noise model, dt0). A calibration for another detector than options.detector
(a file's, or any format-2 one), or for other parameters than `a_hat` (format 2), is refused (CalibrationError).

Arming (arming.py): a rule calibration chose carries its arming (options.arming, the quiet criterion): from
min_s the rule runs at k_unarmed >= k, and at k once the k-level condition has not held for quiet_s (at max_s
at the latest); without it, armed arm_after_s after the first sample (or once the estimate settled).

Two levels: the collision level (k, latched: st.alarm, the reaction) and the contact level (k_contact <= k:
|r_i - mu_i| > k_contact,i sigma_i s_i + b_i for the persistence time; st.contact while it holds, never latched).

Residuals (options.detector):
  "residual"  the paper's eps = tau_a - tau_d (eq. 10-11), tau_d = H^(q_d) qdd_d + C^(q_d, qd_d) qd_d + G^(q_d)
              (eq. 15) on the estimate; needs the desired trajectory. A caller that already has the
              controller's tau_d passes it as `tau_ref` (the sim does; bit-identical to the controller).
              With reference_lag_s the reference uses a lagged estimate a_ref (anti-masking).
  "momentum"  De Luca's generalized-momentum observer on the estimate (DESIGN sec. 1), dt from the stamps.
  "id"        inverse-dynamics residual tau_f - Y(q, qd_f, qdd_f) a^, with qd_f, qdd_f (and tau_f, for the
              same lag) from a critically damped second-order state-variable filter of bandwidth id_bandwidth.
  "none"      eps is computed (when a desired trajectory is given), the rule is off; faults still checked.

Threshold rule (eq. 13-14 + persistence, `detectors.ThresholdRule`): |r_i - mu_i| > k_i sigma_i s_i + b_i for
persistence_s of consecutive samples, where s_i is the noise-model scaling (inertia_scaling: (K_D + Lambda
H^_ii(q)) / its calibration mean) and b_i the friction band (reversal_band: 2 Fc^_i exp(-(qd_d,i / v_w)^2)
+ the static-friction term stick_band Fc^_i where the joint is measured near still at a low desired speed
+ friction_margin Fc^_i; `detectors.reversal_band`). The last two keep a plant whose friction rose with a
Stribeck effect after calibration free of false alarms (scripts/changed_plant.py; defaults 2.0 and 0.3). The
uncertainty terms e_i (viscous_margin, coulomb_margin, payload_kg, adapt_margin; uncertainty.py) add to k_i
sigma_i s_i: evaluated every gain_every samples, they reach the rule as part of its scale. Time is taken
from the stamps: dt = t_k - t_(k-1) (dt0 for the first sample), never assumed, so gaps and jitter are handled.

Payload watch (payload_watch_kg > 0; a plain calibration turns it on): a residual a load change explains is
followed, not alarmed on (st.payload_kg, st.estimate, Monitor.load_changes; monitor_payload.py).

Prefilter (prefilter_s, off by default): the rule, the calibration (which records status.residual) and
status.r_mom see the causal moving average of the residual over round(prefilter_s / dt0) samples
(`prefilter.MovingAverage`). The finite-difference velocity's noise is a differenced sequence whose average
telescopes (variance ~ 1/m^2); a step passes after m samples. Calibrate k with it: the slow model error does
not average out (README, Known limits).

Faults (fail safe, checked before anything else): a non-finite q, qd, tau, desired state, residual or
estimate; q beyond [q_min - q_margin, q_max + q_margin]; |qd| > qd_factor qd_max; a non-increasing stamp;
a stuck encoder (a reading frozen bit for bit while the desired position moves away, told from a joint held
still by its torque and velocity; faultcheck.py); a tracking error |q - q_d| > tracking_max (when set); q
inconsistent with the integral of qd (|q - q_anchor - sum qd dt| beyond consistency_max, re-anchored every
consistency_window_s: a jump or a reading that disagrees with the velocity). A fault latches: status.fault =
{"kind", "joint" (1-based), "t_s"}; NaN never passes silently (`NaN > thr` is False, so it is tested first).
The checks themselves live in `faultcheck.FaultCheck`.

Units: s, rad, rad/s, rad/s^2, N m. The returned Status is reused between calls (copy arrays to keep them).
The class's parts: the Status (monitor_status.py), the optional and periodic signals (monitor_signals.py), the
levels after each threshold step and the arming's report (monitor_levels.py), the payload watch's side
(monitor_payload.py), the interface of its C twins and batch callers (monitor_twins.py).
"""

from __future__ import annotations

import math

import numpy as np

from armguard.runtime.control.arming import Arming
from armguard.runtime.control.contact_level import ContactLevel
from armguard.runtime.control.detectors import (
    BandRuleC,
    MomentumObserver,
    SlowClass,
    ThresholdRule,
    reversal_band,
)
from armguard.runtime.control.faultcheck import TOL, FaultCheck
from armguard.runtime.control.monitor_levels import MonitorLevels
from armguard.runtime.control.monitor_payload import MonitorPayload
from armguard.runtime.control.monitor_signals import MonitorSignals
from armguard.runtime.control.monitor_status import Status
from armguard.runtime.control.monitor_twins import MonitorTwins
from armguard.runtime.control.native_monitor import FusedMomentum, FusedResidual, FusedResidualX
from armguard.runtime.control.options import MonitorOptions, prefilter_samples  # noqa: F401 (re-exported)
from armguard.runtime.control.prefilter import MovingAverage
from armguard.runtime.control.thresholds import calibrated_options
from armguard.runtime.control.uncertainty import UncertaintyTerms

_sum = np.add.reduce   # without the ndarray-method wrapper


class Monitor(MonitorSignals, MonitorLevels, MonitorPayload, MonitorTwins):
    """Streaming collision detector and fault monitor on a compiled Model; see the module docstring.

    model: armguard Model. calibration: a Calibration (mu, sigma, a_hat, noise_gain) or None (mu = 0,
    sigma = 1: thresholds in N m). a_hat: the estimate (p_b,); pass the adaptive controller's live array
    to follow it (it is read, never written), else calibration.a_hat, else the nominal spec's base parameters.
    use_c: the threshold step (reversal band + rule) in one C call (`detectors.BandRuleC`) when the model's
    library has it; False runs the Python reference (same decisions to round-off, tested).
    """

    def __init__(self, model, calibration=None, options: MonitorOptions | None = None, a_hat=None,
                 use_c: bool = True):
        self.model = model
        o = options
        if o is None:
            o = MonitorOptions(detector=calibration.detector) if calibration is not None else MonitorOptions()
        if o.detector not in ("residual", "momentum", "id", "none"):
            raise ValueError(f"detector must be residual, momentum, id or none, got {o.detector!r}")
        n = self.n = model.n
        if calibration is not None and (calibration.robot != model.name or len(calibration.mu) != n):
            from armguard.runtime.control.calibration import CalibrationError

            raise CalibrationError(calibration.scenario or "<calibration>", "robot",
                                   f"the calibration is for {calibration.robot!r} (n={len(calibration.mu)}), "
                                   f"not {model.name!r} (n={n})")
        given = a_hat is not None
        if a_hat is None:
            a_hat = (np.array(calibration.a_hat, float) if calibration is not None and calibration.a_hat is not None
                     else model.nominal_base_params.copy())
        a_hat = np.asarray(a_hat, float)
        if a_hat.shape != (model.p_b,):
            raise ValueError(f"a_hat needs shape ({model.p_b},), got {a_hat.shape}")
        if calibration is not None:
            o = calibrated_options(model, calibration, o, a_hat if given else None)
            if o.detector in (calibration.sections or {}) and o.detector != calibration.detector:
                calibration = calibration.for_detector(o.detector)
        self.opt = o
        self.calibration = calibration
        self.a_hat = a_hat                              # live reference when the caller mutates it
        mu, sigma = (np.zeros(n), np.ones(n)) if calibration is None else (calibration.mu, calibration.sigma)
        # time-based persistence: update() always passes dt, so the step count (1) is unused
        quiet = o.arming if o.detector != "none" else None
        self._k_armed = np.broadcast_to(np.asarray(o.k, float), (n,)).copy()
        # quiet arming: the rule runs at k_unarmed until armed (arming.py), then at k
        self.rule = ThresholdRule(mu, sigma, o.k if quiet is None else quiet["k_unarmed"], 1, k_suspect=o.k_suspect,
                                  persistence_s=o.persistence_s,
                                  suspect_s=o.persistence_s if o.suspect_s is None else o.suspect_s)
        self.detect = o.detector != "none"
        self._id = model.functions["inverse_dynamics"]
        self._H = model.functions["H"]
        a_obs = self.a_hat if o.observer_model == "live" else self.a_hat.copy()
        self._a_obs = a_obs
        self.observer = MomentumObserver(model, o.observer_gain, o.dt0) if o.detector == "momentum" else None
        self.observer_alongside = (MomentumObserver(model, o.observer_gain, o.dt0)
                                   if o.also_momentum and o.detector != "momentum" else None)
        self.a_ref = self.a_hat.copy() if (o.reference_lag_s and o.detector in ("residual", "none")) else None
        self._fc_idx = np.array([model.base_param_names.index(f"Fc{i + 1}") for i in range(n)])
        self._kd = None if o.kd is None else np.broadcast_to(np.asarray(o.kd, float), (n,)).copy()
        self._lam = None if o.lam is None else np.broadcast_to(np.asarray(o.lam, float), (n,)).copy()
        self._ng_cal = None
        if o.inertia_scaling and calibration is not None and calibration.noise_gain is not None:
            self._ng_cal = np.asarray(calibration.noise_gain, float)
        self._track_ng = self._kd is not None and self._lam is not None and (self._ng_cal is not None
                                                                               or o.track_noise_gain)
        self.faults = FaultCheck(model, o)
        self._terms = UncertaintyTerms.from_options(model, o) if self.detect else None
        self._init_payload(model, o)
        self._periodic = self._track_ng or self._terms is not None     # the every-gain_every-samples step
        band = (dict(v_w=o.reversal_velocity, stick=o.stick_band, v_stick=o.stick_velocity, w_stick=o.stick_width,
                     margin=o.friction_margin) if o.reversal_band else None)
        self._crule = BandRuleC.from_rule(model, self.rule, self.a_hat, self._fc_idx, band) if use_c else None
        self._contact = None if o.k_contact is None else ContactLevel(self.rule, o.k_contact, o.persistence_s, o.dt0)
        self._kc = None if o.k_contact is None else np.broadcast_to(np.asarray(o.k_contact, float), (n,)).copy()
        self._zeros = np.zeros(n)
        self._slow = (None if o.slow_scale is None else      # sigma's slow class (detectors.SlowClass)
                      SlowClass(np.broadcast_to(np.asarray(o.slow_scale, float), (n,)) - 1.0, o.slow_velocity,
                                o.slow_hold_s))
        self._arming = Arming(o.arm_after_s, o.arm_settle_rate, o.arm_settle_window_s, o.arm_settle_max_s, quiet)
        self._quiet = None if quiet is None else ContactLevel(self.rule, self._k_armed, o.persistence_s, o.dt0)
        self._quiet_joints = np.zeros(n, bool)
        self.status = Status(n)
        if self._contact is None:
            self.status.contact = None     # the rule has no contact level (a file without one, or k only)
        if self.observer is not None:
            self.status.residual = self.observer.r                 # the observer updates it in place
        self._r = self.status.residual
        m = prefilter_samples(o)
        self._pre = MovingAverage(n, m) if m > 1 else None       # the residual the rule sees: status.residual
        self._pre_mom = MovingAverage(n, m) if m > 1 and self.observer_alongside is not None else None
        if self._pre is not None:
            self.status.residual = self._pre.out
        self._pre_live = MovingAverage(n, m) if m > 1 and self._payload is not None else None
        self._q_prev_buf = np.zeros(n)
        self._fused = None
        if use_c:
            kind = next((k for k in (FusedResidual, FusedMomentum, FusedResidualX) if k.eligible(self)), None)
            self._fused = None if kind is None else kind(self)
        self.reset()

    @property
    def observer_estimate(self) -> np.ndarray:
        """The parameters (p_b,) the momentum observer runs on (a copy): the estimate at construction
        ('identified') or the live one ('live')."""
        return self._a_obs.copy()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget the history (observer, filters, rule, alarm, fault); keep calibration and options."""
        n, st = self.n, self.status
        self.rule.reset()
        for f in (self._pre, self._pre_mom):
            if f is not None:
                f.reset()
        for obs in (self.observer, self.observer_alongside):
            if obs is not None:
                obs.reset()
        self._t_prev = None
        self._t0 = None
        self._freeze_until = -math.inf
        self._scale = None                  # the noise model's threshold scale (n,) or None
        self._rscale = None                 # the rule's: the noise scale and the uncertainty terms (rule_scale)
        if self._terms is not None:
            self._terms.reset()
        self._nvar = None                   # online noise estimate, (n,) in calibrated sigma^2 units
        self._ng = None if self._kd is None or self._lam is None else self._kd + self._lam
        self._samples = 0
        self._arming.reset()
        if self._quiet is not None:
            self._set_level(self._arming.quiet["k_unarmed"])
            self._quiet.reset()
        self._svf = None
        if self._slow is not None:
            self._slow.reset()
        self._q_prev = None
        self.faults.reset()
        self._fast_until = np.full(n, -math.inf)
        st.alarm = st.active = st.detected_now = st.freeze = st.suspicious = st.armed = st.contact = False
        st.contact_joints[:] = False
        if self._contact is not None:
            self._contact.reset()
        else:
            st.contact = None
        st.t_detect, st.fault = None, None
        self._reset_payload()
        st.joints[:] = False
        st.residual[:] = 0.0
        st.threshold[:] = self.rule.thr

    def restart(self) -> None:
        """A segment boundary (a gap in the samples): the observer, the filters, the persistence, the
        fault checks' history and the arming delay start again from the next sample, as after reset(); the
        latched detection (alarm, t_detect, joints) and a fault are kept."""
        st = self.status
        kept = (st.alarm, st.t_detect, st.joints.copy(), st.fault)
        self.reset()
        st.alarm, st.t_detect, st.fault = kept[0], kept[1], kept[3]
        st.joints[:] = kept[2]
        self.rule.detected = kept[0]        # the first detection stays the latched one

    # ------------------------------------------------------------------ the hot path
    def update(self, t, q, qd, tau, q_des=None, qd_des=None, qdd_des=None, tau_ref=None, held=None,
               prechecked=False, momentum_terms=None) -> Status:
        """One sample at stamp t (s): measured q (n,) rad, qd (n,) rad/s (None: backward difference),
        torque tau (n,) N m (commanded or measured joint torque), optional desired q_d, qd_d, qdd_d (n,).
        tau_ref: the reference torque tau_d of the residual detector if the caller has it. held: (n,) bool
        joints held still (reversal band off there); default: |qd_d| small over the last held_window_s.
        A batch caller (replay) that has run `batch_ok` over its samples passes prechecked=True for the
        samples it cleared, and the observer's (p, beta) from `momentum_terms_batch` (same numbers)."""
        st, o = self.status, self.opt
        st.t = t
        st.detected_now = False
        if st.fault is not None:
            return st
        if self._payload is not None:
            self.desired_now(q, qd, q_des, qd_des, qdd_des)
        t_prev = self._t_prev
        fz = self._fused
        # why_not_fused(...) == "", inline (the hot path: no call); tests/test_native_gates.py holds them equal
        if (fz is not None and (tau_ref is not None or fz.momentum) and momentum_terms is None and not prechecked
                and (st.armed or not self.detect) and (held is not None or not o.reversal_band)
                and qd is not None and q_des is not None and qd_des is not None and o.check_faults
                and t_prev is not None and not (self._periodic and self._samples % o.gain_every == 0)
                and not self._following):
            return fz.update(self, t, q, qd, tau, q_des, qd_des, tau_ref,   # one C call (control.native_monitor)
                             False if held is None else held, t - t_prev, self._rscale)
        dt = o.dt0 if t_prev is None else t - t_prev
        if qd is None:
            qd = np.zeros(self.n) if self._q_prev is None else (np.asarray(q, float) - self._q_prev) / dt
        if o.check_faults and not (prechecked and q_des is None) and self._check(t, dt, q, qd, tau, q_des,
                                                                                 qd_des, prechecked):
            return st
        self._t_prev = t
        if self._q_prev is None:
            self._q_prev = self._q_prev_buf     # a fixed buffer: the fused step writes it in place
        self._q_prev[:] = q
        if self._t0 is None:
            self._t0 = t
        kind = o.detector
        r = self._r
        if kind == "momentum":
            self.observer.update(q, qd, tau, self._a_obs, dt, momentum_terms)   # writes status.residual in place
        elif kind == "id":
            r[:] = self._id_residual(q, qd, tau, dt)
        elif q_des is not None:                       # residual (or none: eps for the record)
            if self._following:                       # on the estimate frozen at the change; the live one aside
                np.subtract(tau, tau_ref if tau_ref is not None else self._id(q_des, qd_des, qdd_des, self.a_hat),
                            out=self._r_live)
                np.subtract(tau, self._id(q_des, qd_des, qdd_des, self._payload.a0), out=r)
            elif self.a_ref is not None:
                np.subtract(tau, self._id(q_des, qd_des, qdd_des, self.a_ref), out=r)
            elif tau_ref is not None:
                np.subtract(tau, tau_ref, out=r)
            else:
                np.subtract(tau, self._id(q_des, qd_des, qdd_des, self.a_hat), out=r)
        if self._pre is not None:
            r = self._pre.update(r)                   # = status.residual
        if self.observer_alongside is not None:
            st.r_mom = self.observer_alongside.update(q, qd, tau, self._a_obs, dt)
            if self._pre_mom is not None:
                st.r_mom = self._pre_mom.update(st.r_mom)
        elif kind == "momentum":
            st.r_mom = r
        if self._periodic and self._samples % o.gain_every == 0:
            self.periodic_update(t, q, qd, q_des, qd_des, qdd_des)
        st.noise_gain = self._ng
        self._samples += 1
        if o.check_faults and not math.isfinite(_sum(r)):
            self._fault("residual", int(np.flatnonzero(~np.isfinite(r))[0]), t)
            return st
        rule = self.rule
        if self._following:
            r = self._follow(t, r, dt)
        scale = self._rscale if o.noise_adapt_s is None else self._noise_scale(r, dt)
        lvl = self._scale
        if self._slow is not None:
            lvl = self._slow.update(qd, dt)
            scale = lvl if scale is None else lvl * scale
            lvl = lvl if self._scale is None else lvl * self._scale
        if self.detect and (st.armed or self._arming.ready(t, t - self._t0, self.a_hat)):
            st.armed = self._quiet is None or st.armed
            band = None
            if self._crule is not None:                 # one C call: band + rule (detectors.BandRuleC)
                qdd = self._zeros if qd_des is None else qd_des
                if held is None:
                    held = self._held(t, qdd) if o.reversal_band else False
                was = rule.detected
                self._crule.update(r, qdd, qd, held, scale, dt)
            else:                                         # the Python reference
                if o.reversal_band:
                    qdd = np.zeros(self.n) if qd_des is None else qd_des
                    if held is None:
                        held = self._held(t, qdd)
                    band = reversal_band(self.a_hat[self._fc_idx], qdd, o.reversal_velocity, held,
                                         qd_meas=qd, stick=o.stick_band, v_stick=o.stick_velocity,
                                         w_stick=o.stick_width, margin=o.friction_margin)
                was = rule.detected
                rule.update(r, band, scale, dt)
            self._after_rule(t, was, lvl)
            if not st.armed and self._arming.observe(t, t - self._t0, self._quiet.update(t, lvl,
                                                                                            self._quiet_joints)):
                self._set_level(self._k_armed)
                st.armed = True
        st.suspicious = rule.suspicious
        if self.a_ref is not None and not (rule.suspicious or rule.detected):
            self.a_ref += (dt / o.reference_lag_s) * (self.a_hat - self.a_ref)
        st.freeze = (o.antimasking and (rule.detected or t <= self._freeze_until + TOL)) or st.estimate is not None
        return st

    # ------------------------------------------------------------------ pieces
    def _check(self, t, dt, q, qd, tau, q_des, qd_des, prechecked=False) -> bool:
        """Fault checks (`faultcheck.FaultCheck`); True (and status.fault set) on a fault."""
        f = self.faults.check(t, dt, q, qd, tau, self.a_hat, q_des, qd_des, self._q_prev, prechecked=prechecked)
        if f is None:
            return False
        self._fault(f[0], f[1], t)
        return True

    def _fault(self, kind, joint, t):
        st = self.status
        st.fault = {"kind": kind, "joint": None if joint is None else joint + 1, "t_s": float(t)}
        st.freeze = True
        return st.fault
