"""The Monitor's side of the payload watch (payload_watch.py): following a load change (or a friction drift) the
watch explained, the residual the rule judges meanwhile, and its end.

`MonitorPayload` is a part of `monitor.Monitor` (its base class): the methods read the monitor's options, rule,
status and buffers; `Monitor._after_rule` starts a following and judges its onset. Units: s, rad, rad/s, N m.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.payload_watch import EXPLAINED_MIN


class MonitorPayload:
    """Following a change the payload watch explained (see the module docstring)."""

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
            # the load's torque mimicked at first): the controller gets its estimate of the start back and adapts
            # again, and the rule judges the plain residual from the next sample (the prefilter's window is already
            # that of the residual on the start's estimate)
            self._restore = w.take_back(self.a_hat)
            self._stop_following(t, load=False, live=not w.hold)
            return rc
        if live is not None and w.live_quiet(t, bool(np.all(np.abs(live - rule.mu) <= self.status.threshold))):
            self._stop_following(t, load=True, live=True)
        return rc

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
