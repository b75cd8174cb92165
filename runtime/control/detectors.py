"""Collision detectors sharing one threshold rule (eq. 13-14 with persistence).

A collision is declared when |r_i - mu_i| > k_i sigma_i holds for `persistence` consecutive control
steps on any joint i, where r is the detector's residual:
  - residual (the paper, eq. 10-11 / 15-16): r = eps = tau_a - tau_d
  - momentum (De Luca & Mattone 2003 / De Luca et al. 2006): generalized-momentum observer
        r = K_O (p(t) - p(0) - int_0^t (tau + C^T qd - G - F + r) ds),  p = H(q) qd
    which follows the external joint torque as a first-order low-pass, r_dot = K_O (tau_ext - r).
mu and sigma come from a collision-free calibration run (calibration.py).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np

from armguard.runtime.model import Model
from armguard.runtime.native.band import MAXN, BandRuleStruct


class ThresholdRule:
    """|r - mu| > k sigma for `persistence` consecutive steps on any joint.

    update(r) -> bool (detected at this step, latched after). Also exposes `over` (n,) bool of the last
    step, `suspicious` (any joint above the lower band k_suspect sigma, for anti-masking) and `score`
    = max_i |r_i - mu_i| / (k_i sigma_i).
    """

    def __init__(self, mu, sigma, k, persistence: int, k_suspect=None, suspect_persistence: int | None = None,
                 persistence_s: float | None = None, suspect_s: float | None = None):
        self.mu = np.asarray(mu, float)
        self.sigma = np.asarray(sigma, float)
        n = self.mu.shape[0]
        self.k = np.broadcast_to(np.asarray(k, float), (n,)).copy()
        if np.any(self.sigma <= 0) or not np.all(np.isfinite(self.sigma)):
            raise ValueError(f"sigma must be positive and finite, got {self.sigma}")
        self.thr = self.k * self.sigma
        self.persistence = max(int(persistence), 1)
        self.suspect_persistence = self.persistence if suspect_persistence is None else max(int(suspect_persistence), 1)
        self.suspect_thr = None if k_suspect is None else np.broadcast_to(k_suspect, (n,)) * self.sigma
        self.count = np.zeros(n, dtype=np.int64)
        self.count_s = np.zeros(n, dtype=np.int64)
        self.detected = False
        self.over = np.zeros(n, dtype=bool)
        self.suspicious = False
        self._dev = np.zeros(n)
        self._thr = self.thr.copy()
        self._last_thr = self.thr
        # time-based persistence (update with dt): the condition must hold for persistence_s of stamps
        self.persistence_s = persistence_s
        self.suspect_s = persistence_s if suspect_s is None else suspect_s
        self.held = np.zeros(n)
        self.held_s = np.zeros(n)
        self._hmax = 0.0
        self._tol = 1e-6

    def reset(self):
        self.count[:] = 0
        self.count_s[:] = 0
        self.held[:] = 0.0
        self.held_s[:] = 0.0
        self._hmax = 0.0
        self.detected = False
        self.suspicious = False
        self.over[:] = False

    @property
    def active(self) -> bool:
        """The persistence condition holds at the last update (not latched)."""
        if self.persistence_s is not None:
            return bool(self._hmax >= self.persistence_s * (1 - self._tol))
        return bool(self.count.max() >= self.persistence)

    @property
    def active_joints(self) -> np.ndarray:
        """(n,) bool: the joints whose persistence condition holds at the last update."""
        if self.persistence_s is not None:
            return self.held >= self.persistence_s * (1 - self._tol)
        return self.count >= self.persistence

    @property
    def deviation(self) -> np.ndarray:
        """(n,) |r - mu| at the last update (the rule's own buffer: not a copy)."""
        return self._dev

    # ------------------------------------------------------------------ the C twins' interface
    @property
    def tol(self) -> float:
        """The relative tolerance of the time-based persistence comparison (C: pers * (1 - tol))."""
        return self._tol

    @property
    def step_threshold(self) -> np.ndarray:
        """(n,) the buffer the C band rule writes this step's threshold into (BandRuleC)."""
        return self._thr

    def took_native(self, hmax: float, last_r=None) -> None:
        """The rule after C steps wrote its arrays (held, dev, over, the step threshold): the persistence max
        `hmax`; with last_r (n,), the residual of the last armed sample of a loop on k sigma alone (the replay's
        kernel), from which dev and over are set."""
        self._hmax = hmax
        if last_r is None:
            self._last_thr = self._thr
            return
        np.abs(last_r - self.mu, out=self._dev)
        np.greater(self._dev, self.thr, out=self.over)
        self._last_thr = self.thr

    @property
    def hmax(self) -> float:
        """The longest time over the threshold (s) at the last update (time-based persistence)."""
        return self._hmax

    @hmax.setter
    def hmax(self, value: float) -> None:
        self._hmax = value

    def update(self, r, extra=None, scale=None, dt=None) -> bool:
        """One step with residual r (n,). For this step the thresholds are k sigma * scale + extra:
        `scale` (n,) multiplies sigma (noise-model scaling), `extra` (n,) N m is added (reversal band).
        With dt (s, the time since the previous sample) and persistence_s set, persistence counts time:
        each consecutive over-threshold sample adds its dt (equal to the step count on a uniform grid)."""
        if dt is not None and self.persistence_s is not None:
            return self._update_timed(r, extra, scale, dt)
        dev, thr, over = self._compare(r, extra, scale)
        count = self.count
        count += 1
        count *= over
        self._last_thr = thr
        if self.suspect_thr is not None:
            # suspicious: above the lower band (plus the same extra) for `suspect_persistence` steps
            sthr = self.suspect_thr * (1.0 if scale is None else scale) + (0.0 if extra is None else extra)
            self.count_s = np.where(dev > sthr, self.count_s + 1, 0)
            self.suspicious = bool(self.count_s.max() >= self.suspect_persistence)
        if not self.detected and count.max() >= self.persistence:
            self.detected = True
        return self.detected

    def _compare(self, r, extra, scale):
        """|r - mu| against this step's thresholds k sigma * scale + extra, into the preallocated buffers."""
        dev = self._dev
        np.subtract(r, self.mu, out=dev)
        np.abs(dev, out=dev)
        if extra is None and scale is None:
            thr = self.thr
        else:
            thr = self._thr
            np.multiply(self.thr, 1.0 if scale is None else scale, out=thr)
            if extra is not None:
                thr += extra
        over = self.over
        np.greater(dev, thr, out=over)
        return dev, thr, over

    def _update_timed(self, r, extra, scale, dt) -> bool:
        dev, thr, over = self._compare(r, extra, scale)
        held = self.held
        held += dt
        held *= over
        self._hmax = np.maximum.reduce(held)
        self._last_thr = thr
        if self.suspect_thr is not None:
            sthr = self.suspect_thr * (1.0 if scale is None else scale) + (0.0 if extra is None else extra)
            self.held_s = np.where(dev > sthr, self.held_s + dt, 0.0)
            self.suspicious = bool(self.held_s.max() >= self.suspect_s * (1 - self._tol))
        if not self.detected and self._hmax >= self.persistence_s * (1 - self._tol):
            self.detected = True
        return self.detected

    @property
    def last_threshold(self) -> np.ndarray:
        """(n,) N m about mu used at the last update (k sigma scale + extra); a buffer, copy to keep."""
        return self._last_thr

    @property
    def score(self) -> float:
        """max_i |r_i - mu_i| / threshold_i at the last update."""
        return float((self._dev / self._last_thr).max())


def reversal_band(fc_hat, qd_des, v_w: float = 0.05, held=None, qd_meas=None, stick: float = 0.0,
                  v_stick: float = 0.5, w_stick: float = 0.1, margin: float = 0.0) -> np.ndarray:
    """Extra threshold (n,) N m near velocity reversals: 2 Fc^_i exp(-(qd_d,i / v_w)^2), 0 where `held`;
    plus, with stick > 0 and the measured velocity qd_meas (n,) rad/s, a static-friction term
    stick Fc^_i exp(-(qd_i / w_stick)^2) exp(-(qd_d,i / v_stick)^2); plus margin Fc^_i everywhere (the
    friction's own uncertainty: a plant whose Coulomb level drifts by a fraction `margin` after calibration).

    While the desired velocity of joint i passes through zero the joint sticks and slips (Coulomb and
    static friction), and no smooth friction model predicts the torque within +-Fc there; the residual
    makes excursions of tens of ms (measured on arm3: up to 57 ms above 3 sigma on the waist). Widening
    the band by the estimated Coulomb level for the ~2 v_w / |qdd_d| s around each reversal removes them.
    `held` (n,) bool marks joints kept still (the loop: |qd_d| < 1e-3 rad/s throughout +-0.25 s of the
    desired trajectory): nothing slips there, so they keep the plain band and a push on a still arm stays visible.

    The static term covers a plant whose breakaway torque Fs exceeds the model's Coulomb level (Stribeck):
    a joint that is *measured* stuck near a reversal holds any torque up to Fs, so the torque swings by
    Fc + Fs instead of 2 Fc (measured on arm3 with friction +30 % and Fs = 1.5 Fc: 23 sigma on the waist at
    every reversal; on the Panda's wrist a joint stuck while the desired velocity is 0.25 rad/s, and the
    stick-slip lag after breakaway). It opens only where the joint is measured (near) still *and* the desired
    velocity is below about v_stick: a clamp that stops a joint moving faster does not open it, and the band
    it can add is bounded by stick Fc^ (the masking this costs is measured in scripts/changed_plant.py).
    """
    fc = np.abs(fc_hat)
    band = 2.0 * fc * np.exp(-(np.asarray(qd_des) / v_w) ** 2)
    if stick > 0.0 and qd_meas is not None:
        band += stick * fc * np.exp(-(np.asarray(qd_meas) / w_stick) ** 2 - (np.asarray(qd_des) / v_stick) ** 2)
    if margin > 0.0:
        band += margin * fc
    if held is not None:
        band = np.where(held, 0.0, band)
    return band


class SlowClass:
    """Sigma's slow class: the threshold's sigma_i is scaled by s_i(t) = 1 + excess_i w_i(t), with
    excess_i = sigma_slow,i / sigma_moving,i - 1 (thresholds.slow_ratio) and the slow weight

        w_i(t) = max(exp(-(qd_i(t) / v_slow)^2), w_i(t - dt) exp(-dt / hold_s))

    of the measured velocity qd (rad/s): 1 where joint i is still, held with time constant hold_s after it moves
    (the residual keeps the stiction torque for the momentum observer's 1/K_O and the prefilter's window after).

    Where a joint is still, static friction holds its torque anywhere in +-Fs, which no friction law predicts; on
    a log (no desired trajectory, so no friction band) the residual's RMS there is several times the moving one
    (Puma 560: 2.1-5.4 x). One sigma per joint sets the threshold for the still samples everywhere; the slow class
    widens it only where the joint is (just) still. A push below the breakaway torque on a still joint moves
    nothing and no sensorless monitor sees it; a collision that pins a moving joint opens the threshold by at
    most excess_i x the moving one. Shapes (n,); `weights` runs the same recursion over a record (N, n)."""

    def __init__(self, excess, v_slow: float, hold_s: float):
        self.excess = np.asarray(excess, float).copy()
        self.v, self.hold = float(v_slow), float(hold_s)
        n = len(self.excess)
        self.w, self.scale, self._now = np.zeros(n), np.ones(n), np.zeros(n)

    def reset(self) -> None:
        self.w[:] = 0.0

    def update(self, qd, dt: float) -> np.ndarray:
        """The scale s (n,) of this sample (a buffer the next call overwrites)."""
        x = np.asarray(qd, float) / self.v
        np.exp(-(x * x), out=self._now)
        self.w *= math.exp(-dt / self.hold)
        np.maximum(self.w, self._now, out=self.w)
        np.multiply(self.w, self.excess, out=self.scale)
        self.scale += 1.0
        return self.scale

    @staticmethod
    def weights(t, qd, v_slow: float, hold_s: float) -> np.ndarray:
        """w (N, n) of one segment (stamps t (N,) s, qd (N, n)), from w = 0 before its first sample: in closed form
        w_k = max_{j <= k} exp(-(qd_j / v)^2 - (t_k - t_j) / hold_s)."""
        t = (np.asarray(t, float) - t[0])[:, None] / hold_s
        x = np.asarray(qd, float) / v_slow
        return np.exp(np.maximum.accumulate(-(x * x) + t, axis=0) - t)


class BandRuleC:
    """The monitor's threshold step in one C call (`armguard_band_rule`): `reversal_band` (optional) then
    `ThresholdRule._update_timed` on the rule's own state arrays, so the rule's properties (active,
    active_joints, score, last_threshold) read the same state. `from_rule` returns None when the library
    lacks the kernel or the rule counts steps (no persistence_s): the caller then runs the Python pair,
    which stays the reference (tests/test_control_kernels.py compares them). Its C twin's buffers are public:
    `mask` (n,) uint8 (the joints held still), `scale` (n,) (the noise-model scale, see set_scale), `struct`
    (the armguard_br mirror) at `address`, which the monitor's fused kernels point at."""

    @classmethod
    def from_rule(cls, model, rule: ThresholdRule, a_hat, fc_idx, band: dict | None):
        fn = getattr(getattr(model, "_lib", None), "armguard_band_rule", None)
        if fn is None or rule.persistence_s is None or len(rule.thr) > MAXN:
            return None
        return cls(fn, rule, a_hat, fc_idx, band)

    def __init__(self, fn, rule: ThresholdRule, a_hat, fc_idx, band: dict | None):
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p] * 6 + [ctypes.c_double]
        n = len(rule.mu)
        self.rule, self._fn = rule, fn
        rule.held_s = np.ascontiguousarray(rule.held_s, float)
        self._in = np.zeros(4 * n)                       # r | qd_des | qd_meas | scale
        self._r, self._qdd, self._qd, self.scale = (self._in[i * n:(i + 1) * n] for i in range(4))
        self._in3 = self._in[:3 * n]
        self.mask = np.zeros(n, np.uint8)
        self._idx = np.ascontiguousarray(fc_idx, np.int64)
        self._susp = (np.zeros(n) if rule.suspect_thr is None
                      else np.ascontiguousarray(np.broadcast_to(rule.suspect_thr, (n,)), float))
        self._keep = (rule.mu, rule.thr, a_hat)
        b = band or {}
        st = BandRuleStruct(n=n, has_band=band is not None, has_scale=0, has_suspect=rule.suspect_thr is not None,
                            mu=rule.mu.ctypes.data, thr0=rule.thr.ctypes.data, suspect0=self._susp.ctypes.data,
                            a_hat=a_hat.ctypes.data, fc_idx=self._idx.ctypes.data,
                            v_w=b.get("v_w", 1.0), stick=b.get("stick", 0.0), v_stick=b.get("v_stick", 1.0),
                            w_stick=b.get("w_stick", 1.0), margin=b.get("margin", 0.0), pers=rule.persistence_s,
                            suspect_s=rule.suspect_s, tol=rule._tol, held=rule.held.ctypes.data,
                            held_s=rule.held_s.ctypes.data, dev=rule._dev.ctypes.data, thr=rule._thr.ctypes.data,
                            over=rule.over.view(np.uint8).ctypes.data)
        self.struct = st
        self.address = ctypes.addressof(st)
        self._ptrs = tuple(a.ctypes.data for a in (self._r, self._qdd, self._qd, self.mask, self.scale))

    def set_scale(self, scale) -> None:
        """The noise-model scale (n,) of the next C step (None: unscaled)."""
        if scale is None:
            self.struct.has_scale = 0
        else:
            self.struct.has_scale = 1
            self.scale[:] = scale

    def update(self, r, qd_des, qd_meas, held, scale, dt) -> bool:
        """One sample: residual r, desired and measured velocity (n,), held (n,) bool or a bool for all
        joints (no band there), scale (n,) or None; returns rule.detected (latched), as rule.update does."""
        np.concatenate((r, qd_des, qd_meas), out=self._in3)      # one copy into r | qd_des | qd_meas
        self.mask[:] = held
        st = self.struct
        if scale is None:
            st.has_scale = 0
        else:
            st.has_scale = 1
            self.scale[:] = scale
        return self.after(self._fn(self.address, *self._ptrs, dt))

    def after(self, act) -> bool:
        """The rule's bookkeeping after the C step (which wrote the state arrays): act, whether it held."""
        st, rule = self.struct, self.rule
        rule._hmax = st.hmax
        rule._last_thr = rule._thr
        if rule.suspect_thr is not None:
            rule.suspicious = bool(st.suspicious)
        if act:
            rule.detected = True
        return rule.detected


class MomentumObserver:
    """De Luca's generalized-momentum observer on the estimated model; residual r (n,) N m.

    Discrete form (explicit Euler, step dt): I += (tau - beta + r) dt;  r = K_O (p - p0 - I),
    with p = H^(q) qd and beta = G^ + F^(qd) - C^(q, qd)^T qd from the generated `momentum` function.
    """

    def __init__(self, model: Model, gain, dt: float):
        self.f = model.functions["momentum"]
        self.K = np.broadcast_to(np.asarray(gain, float), (model.n,)).copy()
        self.dt = float(dt)
        self.r = np.zeros(model.n)
        self.integral = np.zeros(model.n)
        self.p0 = None
        self._tmp = np.zeros(model.n)

    def reset(self):
        self.r[:] = 0.0
        self.integral[:] = 0.0
        self.p0 = None

    def terms_batch(self, q, qd, a_hat):
        """(p, beta), each (N, n), of N samples q, qd (N, n) on a fixed estimate a_hat (p_b,), in one C loop
        (unchecked: a non-finite sample gives non-finite terms; the monitor's fault check stops there)."""
        return self.f.batch(q, qd, a_hat, check=False)

    def update(self, q, qd, tau, a_hat, dt=None, terms=None) -> np.ndarray:
        """One sample; dt (s) is the time since the previous sample (default: the constructor's dt).
        terms: (p, beta) (n,) each, precomputed by `terms_batch` for this sample (then q, qd, a_hat are unused).
        Returns self.r, updated in place (copy it to keep it)."""
        if terms is None:
            f = self.f
            b = f.inputs
            b[0][:] = q
            b[1][:] = qd
            b[2][:] = a_hat
            f.raw()
            p, beta = f.outputs[0], f.outputs[1]
        else:
            p, beta = terms
        if self.p0 is None:
            self.p0 = p.copy()
        tmp = self._tmp
        np.subtract(tau, beta, out=tmp)
        tmp += self.r
        tmp *= self.dt if dt is None else dt
        self.integral += tmp
        r = self.r
        np.subtract(p, self.p0, out=r)
        r -= self.integral
        r *= self.K
        return r
