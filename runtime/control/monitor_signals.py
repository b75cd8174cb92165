"""The Monitor's optional signals: the noise gain and the uncertainty terms every gain_every samples
(`periodic_update`), the online noise scale (noise_adapt_s), the causal held-still mask (the reversal band without
`held`) and the inverse-dynamics residual's state-variable filter (detector "id").

`MonitorSignals` is a part of `monitor.Monitor` (its base class): the methods read the monitor's options, rule
and buffers. Units: s, rad/s, N m.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.faultcheck import TOL
from armguard.runtime.control.uncertainty import rule_scale


class MonitorSignals:
    """The signals `Monitor.update` computes only with the options that ask for them."""

    def periodic_update(self, t, q, qd, q_des, qd_des, qdd_des, commit=True):
        """Every gain_every samples: the noise gain K_D + Lambda diag H^(q) (and its threshold scale) and the
        uncertainty terms (uncertainty.py) at the desired state (the measured one without it); returns
        (noise gain, noise scale, rule scale). commit: keep them (the calm steps commit after their kernel:
        set_periodic)."""
        o = self.opt
        ng, scale = self._ng, self._scale
        if self._track_ng:
            # q and a_hat passed this sample's fault checks: the unchecked call (the same kernel, no copies)
            H = self._H.fast(q, self.a_hat) if o.check_faults else self.model.H(q, self.a_hat)
            ng = self._kd + self._lam * np.diag(H)
            if self._ng_cal is not None:
                scale = ng / self._ng_cal
        extra = None
        if self._terms is not None:
            z = self._zeros
            qs = (q, qd, z) if q_des is None else (q_des, z if qd_des is None else qd_des,
                                                   z if qdd_des is None else qdd_des)
            extra = self._terms.update(*qs, qd, self.a_hat, t)
        rscale = rule_scale(scale, extra, self.rule.thr)
        if commit:
            self._ng, self._scale, self._rscale = ng, scale, rscale
        return ng, scale, rscale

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
