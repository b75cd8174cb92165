"""The Monitor's side of the payload watch (payload_watch.py): following a load change (or a friction drift) the
watch explained, the residual the rule judges meanwhile, and its end.

Payload watch (payload_watch_kg > 0, payload_watch.py; a plain calibration turns it on): a sample the collision
rule holds whose residual a load of at most payload_watch_kg within payload_watch_radius of the flange explains is
a load change, not a collision: the watch follows it (st.payload_kg; st.estimate: the estimate with the load that
an adaptive controller should take over the change's onset, with st.freeze set meanwhile; the simulator does both)
and the rule judges the residual less the load's torque, or the live one, until the live estimate has absorbed it
(Monitor.load_changes lists them).
A loop that ignores st.estimate keeps the watch's protection from the alarm, not the controller's quick hold.

`MonitorPayload` is a part of `monitor.Monitor` (its base class): the methods read the monitor's options, rule,
status and buffers; `Monitor._after_rule` calls `_judge_change`, which starts a following and judges its onset.
Units: s, rad, rad/s, N m.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.payload_watch import EXPLAINED_MIN, OVERSHOOT, PayloadWatch


class MonitorPayload:
    """Following a change the payload watch explained (see the module docstring)."""

    def _init_payload(self, model, o) -> None:
        """The watch (None without payload_watch_kg or a detector) and its state; `reset` clears the state."""
        self._payload = PayloadWatch.from_options(model, o, self.a_hat) if self.detect else None
        self._des = None                    # the desired state (q_d, qd_d, qdd_d) of this sample, for the watch
        self._following = False             # the watch follows a load change (the Python path then)
        self._latch = False                 # ... and the detection it held, to latch at this sample
        self._restore = None                # the estimate to hand back when the watch drops a change it had taken
        self._r_live = np.zeros(self.n)     # the residual detector's residual on the live estimate meanwhile
        self._r_raw = None                  # this sample's residual on the start's estimate, while following

    def _reset_payload(self) -> None:
        st = self.status
        st.payload_kg, st.payload_changes, st.estimate = None, 0, None
        if self._payload is not None:
            self._payload.reset()
            self._following = self._latch = False
            self._restore = None
            if self._pre_live is not None:
                self._pre_live.reset()

    def _judge_change(self, t, was) -> bool:
        """After the threshold step (was: rule.detected before it): a sample the rule holds that the watch explains
        is not active (an onset sample, or the start of a following); a detection the watch held and then
        dropped is declared at this sample. True when it declared one (st.alarm is then set)."""
        st, rule, w = self.status, self.rule, self._payload
        st.payload_kg, st.estimate, self._restore = None, self._restore, None
        if self._following:
            st.payload_kg = float(w.theta[0])
            st.estimate = w.handover(t)
            if rule.active and w.in_onset(t) and w.explains(self._r_raw, rule.mu, st.threshold, *self._des,
                                                            overshoot=OVERSHOOT, mix=self._mix()):
                st.active = False                   # the change's onset: each sample judged on its own fit
                if not was:
                    rule.detected = False
        elif rule.active and self._des is not None and w.explains(st.residual, rule.mu, st.threshold, *self._des,
                                                                  mix=self._mix()):
            st.active = False                       # a load change (payload_watch.py): followed from now on
            st.payload_kg = w.mass_kg
            st.payload_changes += 1
            if not was:
                rule.detected = False
            w.start(t, self.a_hat, st.threshold, rule.active_joints, st.residual - rule.mu)
            if self._pre_live is not None:
                self._pre_live.take(self._pre)      # the live residual's window so far: the rule's own
            self._following = True
        if not self._latch:
            return False
        self._latch = False                         # the watch dropped an onset: its detection stands
        st.active = True                            # the condition it held is declared at this sample
        if not st.alarm:
            st.alarm, st.detected_now, st.t_detect = True, True, t
            st.joints[:] = w.joints
        rule.detected = True
        return True

    @property
    def following_load(self) -> bool:
        """The payload watch follows a load change (payload_watch.py): the samples take the Python path."""
        return self._following

    @property
    def load_changes(self) -> list:
        """The load changes the payload watch followed: [{t_start_s, t_end_s (None: still followed), mass_kg (the
        following fit's latest)}]."""
        w = self._payload
        return [] if w is None else [{"t_start_s": a, "t_end_s": b, "mass_kg": m} for a, b, m in w.changes]

    def _follow(self, t, r, dt) -> np.ndarray:
        """A sample while the watch follows a load change: the residual the rule judges (r - G theta), and the end
        of the following once the live residual has stayed within the collision level (payload_watch.py)."""
        w, rule = self._payload, self.rule
        live = self._r_live if self.opt.detector == "residual" else None
        if live is not None and self._pre_live is not None:
            live = self._pre_live.update(live)
        self._r_raw = r
        rc = w.correct(r, rule.mu, self.status.threshold, *self._des, dt, rule.active, t)
        if not w.confirmed and (w.fell(r, rc, rule.mu, self.status.threshold) or
                                (w.undecided(t) and w.explained() < EXPLAINED_MIN)):
            # not a load (a pulse that ended, or a residual the fit does not explain): the detection the watch
            # held since its start stands now, judged on the live residual (its prefilter's window with it)
            self._stop_following(t, load=False, live=True)
            self._latch = True
            return rc
        if w.undecided(t):
            w.confirm()                             # a load: its estimate to the controller from now on
        elif w.confirmed and not w.in_onset(t) and w.explained() < EXPLAINED_MIN:
            # taken for a load, but past the onset the fit no longer explains the residual (a friction change
            # the load's torque mimicked at first): the controller gets back its estimate without what the watch
            # gave it and adapts on, and the rule judges the plain residual from the next sample (a frozen held
            # change's: the prefilter's window is already that of the residual on the start's estimate)
            frozen = w.frozen
            self._restore = w.take_back(self.a_hat)
            self._stop_following(t, load=False, live=not frozen)
            return rc
        thr = self.status.threshold
        if live is None:
            e = rc - rule.mu
        else:
            dl = np.abs(live - rule.mu)
            if w.live_quiet(t, bool(np.all(dl <= thr))):
                self._stop_following(t, load=True, live=True)
                return rc
            # the rule holds a joint only where neither explanation keeps it within: the fitted change (rc) nor the
            # live estimate, which adapts to what the fit's columns leave out (a friction drift; a held load's
            # estimate from the onset's end on)
            e = np.where(np.abs(rc - rule.mu) <= dl, rc, live) - rule.mu
        return rule.mu + w.judged(e, thr)             # the load model's resolution on top (LOAD_MARGIN)

    def _stop_following(self, t, load, live) -> None:
        """The following ends at stamp t (load: the change stays listed as a load); live: the rule judges the residual
        on the live estimate from the next sample, so its prefilter continues from the live residual's window."""
        self._payload.stop(t, load=load)
        self._following = False
        if live and self._pre is not None and self._pre_live is not None:
            self._pre.take(self._pre_live)

    def _mix(self):
        """(K_D + H^(q) Lambda) H^(q)^-1 (n, n) at this sample's state, the closed loop's first answer to a torque
        step (payload_watch.py), or None without the controller's gains."""
        if self._kd is None or self._lam is None or self._des is None:
            return None
        H = self.model.H(self._des[0], self.a_hat)
        return (np.diag(self._kd) + H * self._lam[None, :]) @ np.linalg.inv(H)

    def desired_now(self, q, qd, q_des, qd_des, qdd_des) -> None:
        """The state of this sample for the payload watch: the desired one (the measured q, qd and no
        acceleration where it is not given). The simulator's calm steps call it before their sample's bookkeeping."""
        z = self._zeros
        self._des = ((q, z if qd is None else qd, z) if q_des is None else
                     (q_des, z if qd_des is None else qd_des, z if qdd_des is None else qdd_des))
