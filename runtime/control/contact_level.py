"""The contact level (k_contact, below the collision level k): reported while it holds, never latched. The
monitor's, sample by sample (`ContactLevel`, also the quiet arming's level), and the same comparison over a record
(`contact_holds`, `contact_summary`: the run's and the replay's summaries). Units: s, N m.
"""

from __future__ import annotations

import numpy as np


class ContactLevel:
    """The monitor's contact level after each step of its ThresholdRule `rule`: |r - mu| > the rule's last
    threshold - (k - k_contact) sigma s (the same band and scale s as the collision level) for persistence_s;
    `update` returns whether it holds now (never latched) and writes the joints that hold into `joints`."""

    def __init__(self, rule, k_contact, persistence_s: float, dt0: float):
        n = len(rule.mu)
        kc = np.broadcast_to(np.asarray(k_contact, float), (n,))
        self.rule, self.persistence_s, self.dt0 = rule, persistence_s, dt0
        self.dk = np.maximum(rule.k - kc, 0.0) * rule.sigma        # N m
        self.held, self.thr = np.zeros(n), np.zeros(n)
        self.reset()

    def reset(self) -> None:
        self.held[:] = 0.0
        self._t = None

    def update(self, t, scale, joints) -> bool:
        dt = self.dt0 if self._t is None else t - self._t
        self._t = t
        np.subtract(self.rule.last_threshold, self.dk if scale is None else self.dk * scale, out=self.thr)
        h = self.held
        h += dt
        h *= self.rule.deviation > self.thr
        on = h >= self.persistence_s * (1 - 1e-6)
        joints[:] = on
        return bool(on.any())


def contact_holds(t, r, threshold, mu, sigma, k, k_contact, persistence_s, armed_from=None,
                  scale=None) -> np.ndarray:
    """(N, n) bool: the contact level holds, from a record of the residual r (N, n), the collision threshold the
    monitor applied (N, n, N m about mu) and the stamps t (N,): |r - mu| > threshold - (k - k_contact) sigma s
    for persistence_s (the monitor's own comparison, `ContactLevel`); s (N, n): the slow class's scale (None: 1;
    the noise model's is not in the record)."""
    r, thr = np.asarray(r, float), np.asarray(threshold, float)
    dk = (np.asarray(k, float) - np.asarray(k_contact, float)) * sigma
    over = np.abs(r - np.asarray(mu, float)) > thr - (dk if scale is None else dk * np.asarray(scale, float))
    if armed_from is not None:
        over &= (np.asarray(t, float) >= armed_from - 1e-9)[:, None]
    dts = np.diff(np.asarray(t, float), prepend=np.nan)
    held = np.zeros(over.shape[1])
    out = np.zeros(over.shape, bool)
    for i in range(len(over)):
        held = (held + (dts[i] if np.isfinite(dts[i]) else 0.0)) * over[i]
        out[i] = held >= persistence_s * (1 - 1e-6) - 1e-12
    return out


def contact_summary(t, holds) -> dict:
    """Episodes (rising edges of any joint holding), their start stamps and the joints (1-based)."""
    any_ = np.asarray(holds, bool).any(axis=1)
    rise = np.flatnonzero(any_ & ~np.r_[False, any_[:-1]])
    return {"latched": False, "episodes": int(len(rise)), "t_s": [round(float(t[i]), 4) for i in rise[:50]],
            "joints": (np.flatnonzero(np.asarray(holds, bool).any(axis=0)) + 1).tolist()}
