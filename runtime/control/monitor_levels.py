"""The Monitor's levels after each threshold step: the collision level's latch (`_after_rule`), the contact level
below it, the level the quiet arming switches (`_set_level`) and the arming's report (`t_armed`, `armed_by`).

`MonitorLevels` is a part of `monitor.Monitor` (its base class): the methods read the monitor's rule, status and
contact level. Units: s, N m.
"""

from __future__ import annotations

import numpy as np


class MonitorLevels:
    """The collision and contact levels and the arming, as the threshold step leaves them."""

    @property
    def t_armed(self) -> float | None:
        """Stamp (s) at which the rule was armed (None: not yet)."""
        return self._arming.t_armed

    @property
    def armed_by(self) -> str | None:
        """Why it armed: "delay" (arm_after_s), "settled" (arm_settle_rate), "timeout" (arm_settle_max_s),
        "quiet" (the calibrated quiet criterion, options.arming) or "quiet-timeout" (its max_s)."""
        return self._arming.by

    def _after_rule(self, t, was, lvl=None) -> None:
        """The Status after the threshold step (was: rule.detected before it): active, threshold, the
        detection (latched), the anti-masking hold. lvl: the contact level's sigma scale (n,) (None: the noise
        model's)."""
        st, o, rule = self.status, self.opt, self.rule
        st.active = rule.active
        st.threshold[:] = rule.last_threshold
        held = self._payload is not None and self._judge_change(t, was)   # the watch's detection declared now
        if rule.detected and not was and not held:
            st.alarm, st.detected_now, st.t_detect = True, True, t
            st.joints[:] = rule.active_joints
        if o.antimasking and rule.suspicious:
            self._freeze_until = t + o.freeze_hold_s
        if self._contact is not None:
            st.contact = self._contact.update(t, self._scale if lvl is None else lvl, st.contact_joints)

    def _set_level(self, k) -> None:
        """The collision level k (n,) in place (the C rule reads the same buffers); the contact level keeps its
        own k_contact below it."""
        rule = self.rule
        rule.k[:] = k
        np.multiply(rule.k, rule.sigma, out=rule.thr)
        if self._contact is not None:
            self._contact.dk[:] = np.maximum(rule.k - self._kc, 0.0) * rule.sigma

    def contact_threshold(self) -> np.ndarray:
        """(n,) N m about mu: the contact level at the last update (a copy; the collision level's threshold
        when no contact level is set)."""
        return self.status.threshold.copy() if self._contact is None else self._contact.thr.copy()
