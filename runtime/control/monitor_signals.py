"""The Monitor's optional per-sample signals: the online noise scale (noise_adapt_s), the causal held-still mask
(the reversal band without `held`) and the inverse-dynamics residual's state-variable filter (detector "id").

`MonitorSignals` is a part of `monitor.Monitor` (its base class): the methods read the monitor's options, rule
and buffers. Units: s, rad/s, N m.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.faultcheck import TOL
from armguard.runtime.control.uncertainty import rule_scale


class MonitorSignals:
    """The signals `Monitor.update` computes only with the options that ask for them."""

    def _noise_scale(self, r, dt):
        """The threshold scale (n,) with the online noise estimate: an exponential average of ((r - mu) /
        sigma)^2 with time constant noise_adapt_s, fed only by samples within noise_gate of its own sigma on
        every joint, and not while the rule is suspicious or has detected; times the inertia scaling."""
        o, rule = self.opt, self.rule
        z2 = ((r - rule.mu) / rule.sigma) ** 2
        if self._nvar is None:
            self._nvar = np.ones(self.n)
        if not (rule.suspicious or rule.detected) and bool(np.all(z2 < o.noise_gate ** 2 * self._nvar)):
            self._nvar += min(dt / o.noise_adapt_s, 1.0) * (z2 - self._nvar)
        s = np.clip(np.sqrt(self._nvar), 1.0, o.noise_max_scale)
        s = s if self._scale is None else s * self._scale
        return rule_scale(s, None if self._terms is None else self._terms.extra, rule.thr)

    def _held(self, t, qd_des):
        """Causal: joint i held still when |qd_d,i| < 1e-3 rad/s for the last held_window_s."""
        fast = np.abs(qd_des) >= 1e-3
        self._fast_until[fast] = t
        return t - self._fast_until >= self.opt.held_window_s - TOL

    def _id_residual(self, q, qd, tau, dt):
        """tau_f - Y(q, qd_f, qdd_f) a^ with a critically damped 2nd-order state-variable filter (bandwidth w):
        x'' = w^2 (u - x) - 2 w x' on u = qd and on u = tau (same lag); semi-implicit Euler with the stamps' dt."""
        w = self.opt.id_bandwidth
        if self._svf is None:
            self._svf = [np.array(qd, float), np.zeros(self.n), np.array(tau, float), np.zeros(self.n)]
        v, a, tf, tfd = self._svf
        a += dt * (w * w * (qd - v) - 2.0 * w * a)
        v += dt * a
        tfd += dt * (w * w * (tau - tf) - 2.0 * w * tfd)
        tf += dt * tfd
        return tf - self._id(q, v, a, self.a_hat)
