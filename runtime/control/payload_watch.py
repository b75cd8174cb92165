"""The payload watch: a collision-level detection that a rigid load at the tool explains is not latched.

A load picked up (or put down) after calibration adds its torque to the residual until the adaptive estimate
has absorbed it, which takes tens of seconds (studies/changed_plant_long.py). A load of mass m (kg) with its
centre of mass at c (m, last DH frame) adds Y(q, qd, qdd) da(m, c) (uncertainty.payload_params); to first order
in c (its inertia about the frame origin, m (|c|^2 I - c c^T) <= m R^2, is left out)

    tau_p = G(q, qd, qdd) theta,   theta = (m, m c_x, m c_y, m c_z),   G (n, 4) = Y (q, qd, qdd) [e_m e_x e_y e_z]

with e_m the base parameters of a unit mass at the frame origin and e_x, e_y, e_z those of a unit first moment.
When the collision rule's condition has held for its persistence time (the sample it would latch), the watch
fits theta to the residual the rule saw, weighted by the rule's threshold thr (n,) N m about mu:

    min_theta sum_i ((r_i - mu_i - (G theta)_i) / thr_i)^2    s.t.   |m| <= max_kg,   |m c| <= radius |m|

(both signs of m: a load picked up, or one the estimate had absorbed and that was put down), and the detection
stands unless the best theta explains the residual below the collision level on every joint:
|r_i - mu_i - (G theta)_i| <= thr_i. Otherwise the sample is reported as a load change (Status.payload_kg, the
fitted m) and the watch follows it:

- the residual detector's reference is taken on the estimate frozen at the change, a0 (the live one is in an
  adaptation transient until it has absorbed the load); the momentum and id residuals are used as they are;
- the following fit adds a friction drift to the load: theta (4 + 2n,) = (m, m c, y_v, y_c), each joint's
  viscous and Coulomb coefficient changed by y_v,i friction_share |Fv^_i| and y_c,i friction_share |Fc^_i|,
  |y| <= 1 (Fv^, Fc^ from the monitor's estimate at its construction; the columns Y e_Fv_i = qd_i, Y e_Fc_i =
  sgn(qd_i) act on joint i alone). One sample cannot tell these apart from any residual below their bound, so the
  start's test above uses the load's columns alone; over time a friction drift shows its sgn(qd) pattern;
- theta is re-fitted at every sample by exponentially weighted least squares on r - mu = G theta (memory
  MEMORY_S), over the change's first ONSET_S and then the samples where the rule did not hold (a contact is not
  fitted);
- the rule judges the corrected residual r - G theta (a contact during the change latches as usual); over the
  first ONSET_S a sample the rule holds is also judged on its own bounded load fit, as at the start, with the
  unexplained part allowed OVERSHOOT times the load's torque on top of thr: the closed loop's response to a load
  overshoots its torque, by up to about 2x, before the controller holds the load;
- until it has decided, the detection the rule made at the start is only held: it latches (at the sample the
  watch decides) when the residual falls below FALL of its peak (both in units of the start's threshold) and
  below the threshold before DECIDE_S to where neither the fit nor the start's residual explains it (a pulse that
  ended: a load's residual settles at its torque), or when at DECIDE_S the fit explains less than EXPLAINED_MIN
  of the weighted residual's energy since the start (`explained`). A contact that looks like a load is therefore
  detected late, by up to DECIDE_S (Monitor.load_changes lists the changes followed; the dropped onsets are in
  PayloadWatch.rejected);
- a change it has taken for a load whose fitted mass is at least HOLD_MIN_KG is held: the monitor hands the
  controller a0 + da(s theta) as its estimate, s ramping from 0 to 1 over RAMP_S, with its adaptation frozen
  (Status.estimate, Status.freeze), until the first sample past the onset; the adaptation resumes from there.
  The ramp is a bumpless transfer: handed over in one step, the feedforward adds the load's torque while the
  feedback still pushes against the sag it caused, the residual on a0 nearly doubles for the loop's time
  constant, and the fit, which sees it, overshoots the load (the Panda: 1.41 kg fitted for 1 kg, and a false
  alarm at the onset, studies/changed_plant_long.py). The hold itself: the adaptive law alone takes tens of
  seconds over a load, with a tracking error 10-20 times the usual one meanwhile, which no fit of the residual
  follows, while from the handed estimate it has only what the fit's columns leave out to learn. Not before it
  has decided: an estimate handed over early in the onset makes the residual look like the load it was given. A
  lighter change (a friction drift) is left to the adaptation, which runs on (it absorbs a friction drift in
  seconds; an increment handed over from the fit raised a false alarm on the Panda's start,
  studies/changed_plant_long.py);
- with the residual detector, the rule holds a joint during a following only where both the corrected residual
  and the residual on the live estimate are beyond the collision level (Monitor: per joint, the one nearer mu);
- while it follows, joint i's collision level is thr_i + LOAD_MARGIN |G theta|_i (the rule judges the residual
  scaled by thr / (thr + LOAD_MARGIN |G theta|)): the load model (a point mass and its first moment, the load's
  own inertia left out, theta fitted over MEMORY_S) leaves a few % of the load's torque unexplained, which a
  threshold calibrated without a load does not cover (planar2, 1 kg: joint 2's load torque is 37 thresholds and
  the fit left up to 2, 5 %, studies/changed_plant_long.py). A contact must exceed that much more meanwhile
  (1 kg at planar2's tool: 0.75 N m on joint 2);
- past the onset, a change whose fit explains less than EXPLAINED_MIN is dropped: the controller gets back the
  estimate it had (take_back), and the rule judges the plain residual from the next sample;
- it stops following once the detector's residual on the live estimate has been within the collision level for
  QUIET_S (the adaptation then resumes from the estimate with the load).
A load heavier than max_kg, or a contact, leaves a corrected residual over the collision level: it latches.

What it cannot tell apart (docs/calibration.md, "The payload watch"): a force on the tool that a load of at most
max_kg within radius of the flange would make, i.e. a push along gravity of at most max_kg g near the flange.
The default max_kg (thresholds.STRUCTURE) is half the weight equivalent of the 60 N design contact (3 kg),
so that such a contact at the tool is never taken for a load; the contact level (not latched) still reports it.

Solver: the two convex problems (m >= 0, m <= 0) in x = (R m, m c) (a truncated second-order cone; with the
friction drift, times the box |y| <= 1), load_cone.solve_cone. Units: N m, kg, m.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.load_cone import solve_cone
from armguard.runtime.control.uncertainty import PARAMS_PER_LINK, payload_params

MEMORY_S = 5.0           # s, the following fit's memory
QUIET_S = 2.0            # s the live residual stays within the collision level before the following ends
SOLVE_EVERY = 10         # samples between the following fit's solves (its sums are updated every sample) ...
ONSET_S = 2.0            # s: ... every sample over the change's first ONSET_S, which are all fitted
EXPLAINED_MIN = 0.7      # the share of the onset's residual the fit must explain to be taken for a load ...
DECIDE_S = 0.3           # s: ... judged this long after the start
FALL = 0.3               # a residual falling below this share of its peak (and the threshold) before then: a pulse
HOLD_MIN_KG = 0.25       # kg: a change fitted with a load of at least this is held (see handover), others are not
OVERSHOOT = 1.0          # over ONSET_S, the unexplained residual may reach this times the load's torque as well
RAMP_S = 0.5             # s: a held load's estimate is handed over in a ramp this long (handover)
LOAD_MARGIN = 0.1        # while following, the collision level is raised by this share of the fitted load's torque


class PayloadWatch:
    """The watch of one Monitor: explains(r, mu, thr, q, qd, qdd) -> bool, and the last fit (mass_kg, com_m)."""

    def __init__(self, model, max_kg: float, radius: float, a_hat=None, friction_share: float = 0.0):
        if not (max_kg > 0 and radius >= 0 and friction_share >= 0):
            raise ValueError(f"payload watch needs max_kg > 0, radius >= 0 and friction_share >= 0, got {max_kg!r}, "
                             f"{radius!r}, {friction_share!r}")
        self.model, self.max_kg, self.radius = model, float(max_kg), float(radius)
        e_m = payload_params(model, 1.0)
        # first moments: payload_params(1, c) - e_m is linear in c apart from the inertia m |c|^2 terms; take the
        # first-moment entries alone (unit mc along each axis, no inertia)
        full = np.zeros(model.p)
        b = (model.n - 1) * PARAMS_PER_LINK
        cols = [e_m]
        for j in range(3):
            full[:] = 0.0
            full[b + 1 + j] = 1.0
            cols.append(model.base_params(full))
        if friction_share > 0 and a_hat is not None:
            # friction drift: a change of each joint's viscous and Coulomb coefficient by up to friction_share of
            # the estimate's, one column each scaled so that its coefficient lies in [-1, 1]
            names, a = model.base_param_names, np.asarray(a_hat, float)
            for i in range(model.n):
                for key in ("Fv", "Fc"):
                    e = np.zeros(model.p_b)
                    j = names.index(f"{key}{i + 1}")
                    e[j] = friction_share * abs(a[j])
                    cols.append(e)
        self._cols = cols
        self.hold = self._released = False
        self.d = d = len(cols)
        self._f = model.functions["inverse_dynamics"]
        self._G = np.zeros((model.n, d))
        self._x = {1.0: np.zeros(d), -1.0: np.zeros(d)}
        self.mass_kg, self.com_m, self.early = None, None, False
        self._Q, self._c, self.theta = np.zeros((d, d)), np.zeros(d), np.zeros(d)
        self._out = np.zeros(model.n)
        self.load_torque = np.zeros(model.n)   # G theta (n,) N m at the last following sample (correct())
        self.following, self.a0, self._quiet_since, self.confirmed = False, None, None, False
        self.changes = []                   # [t start, t end or None, the fit's mass kg] of each followed change
        self.rejected = []                  # the same of the onsets the fit did not take for a load

    @classmethod
    def from_options(cls, model, o, a_hat=None):
        """The watch a MonitorOptions `o` asks for (payload_watch_kg > 0), or None; a_hat (p_b,): the estimate
        whose friction coefficients scale the friction drift it allows (payload_watch_friction of each)."""
        kg = getattr(o, "payload_watch_kg", 0.0) or 0.0
        return (cls(model, kg, o.payload_watch_radius, a_hat, getattr(o, "payload_watch_friction", 0.0))
                if kg > 0 else None)

    def reset(self) -> None:
        for x in self._x.values():
            x[:] = 0.0
        self.mass_kg, self.com_m = None, None
        self.following, self.a0, self._quiet_since = False, None, None
        self.changes, self.rejected = [], []

    # ------------------------------------------------------------------ following a change
    def start(self, t, a_hat, thr, joints, e=None) -> None:
        """Follow the change just explained (explains() returned True at stamp t): freeze the estimate a0 and seed
        the fit with that sample's (the fit keeps the sign of m found there); e (n,): that sample's residual less mu
        (for fell())."""
        R = max(self.radius, 1e-9)
        self._sign = s = 1.0 if (self.mass_kg or 0.0) >= 0 else -1.0
        x = np.zeros(self.d) if self.early else self._x[s]     # the early response's fit is not the load's size
        self._xf = x.copy()
        self.theta[:] = [s * x[0] / R, *(s * x[1:])]
        A = self._scaled(self._G, thr)
        self._Q[:] = A.T @ A
        self._c[:] = self._Q @ x
        self._n, self._t_start = 0, float(t)
        self._S = float(x @ self._Q @ x)    # the weighted sum of |W (r - mu)|^2 (the seed: its own fit)
        self.confirmed = self.hold = False
        self._given = np.zeros(self.d)              # what handover() gave the controller last
        self._t_given = None                        # ... and the stamp of its first handover (RAMP_S)
        self._released = False                      # ... and it has given its last: the adaptation runs
        self.joints = np.array(joints, bool)        # the joints over threshold at the start (for a detection)
        self._peak = 0.0
        self._thr0 = np.maximum(np.array(thr, float), 1e-12)   # the threshold at the start (fell())
        self._e0 = None if e is None else np.array(e, float)
        self.a0 = np.array(a_hat, float)
        self.following, self._quiet_since = True, None
        self.changes.append([float(t), None, float(self.mass_kg)])

    def _scaled(self, G, thr) -> np.ndarray:
        """W G' (n, 4): the regressor in x = s (R m, m c), rows weighted by 1 / thr."""
        w = 1.0 / np.maximum(np.asarray(thr, float), 1e-12)
        A = G * w[:, None]
        A[:, 0] /= max(self.radius, 1e-9)
        return A * getattr(self, "_sign", 1.0)

    def correct(self, r, mu, thr, q, qd, qdd, dt, over, t) -> np.ndarray:
        """The corrected residual r - G theta (n,) of one following sample (r: the detector's residual, on a0 for
        the residual detector); over: the rule held at the last sample (the fit then keeps its theta)."""
        G = self.regressor(q, qd, qdd)
        onset = t - self._t_start <= ONSET_S
        if onset or not over:
            A = self._scaled(G, thr)
            w = 1.0 / np.maximum(np.asarray(thr, float), 1e-12)
            lam = np.exp(-dt / MEMORY_S)
            self._Q *= lam
            self._Q += A.T @ A
            self._c *= lam
            b = (np.asarray(r, float) - mu) * w
            self._c += A.T @ b
            self._S = self._S * lam + float(b @ b)
            self._n += 1
            if onset or self._n % SOLVE_EVERY == 0:
                R, s = max(self.radius, 1e-9), self._sign
                self._xf = x = solve_cone(self._Q, self._c, self._xf, R * self.max_kg)
                self.theta[:] = [s * x[0] / R, *(s * x[1:])]
                self.changes[-1][2] = float(self.theta[0])
        np.matmul(G, self.theta, out=self.load_torque)
        np.subtract(r, self.load_torque, out=self._out)
        return self._out

    def judged(self, e, thr) -> np.ndarray:
        """The residual e (n,) about mu that the rule judges while following: e / (1 + LOAD_MARGIN |G theta| / thr),
        i.e. beyond thr (n,) exactly where |e| > thr + LOAD_MARGIN |G theta| (G theta from the last correct())."""
        return e / (1.0 + LOAD_MARGIN * np.abs(self.load_torque) / np.maximum(thr, 1e-12))

    def live_quiet(self, t, quiet: bool) -> bool:
        """The live residual within the collision level at stamp t (quiet); True once it has been for QUIET_S."""
        if not quiet:
            self._quiet_since = None
            return False
        if self._quiet_since is None:
            self._quiet_since = t
        return t - self._quiet_since >= QUIET_S

    def explained(self) -> float:
        """The share of the weighted residual's energy the following fit explains, 1 - |W (r - mu - G theta)|^2 /
        |W (r - mu)|^2 over the fitted samples (with the fit's memory)."""
        x = self._xf
        left = self._S - 2.0 * float(x @ self._c) + float(x @ self._Q @ x)
        return 1.0 - left / self._S if self._S > 0 else 0.0

    def fell(self, r, rc, mu, thr) -> bool:
        """The residual r (n,) fell below FALL times the largest it reached since the start, and below the threshold
        thr, to where neither the fit nor the start explains it (it is nearer mu than the fit's torque, r - rc, and
        than the residual at the start): a pulse that ended. The fall is measured in units of the threshold at the
        start (a threshold that widens, e.g. the friction band at a reversal, is not a residual that fell). A load's
        residual settles at its torque, G theta, which may be below the threshold after an overshoot that was not;
        a swing on top of it (a reversal's friction) that the fit took for more load falls back to where it was."""
        thr = np.asarray(thr, float)
        e = np.asarray(r, float) - mu
        x = float(np.max(np.abs(e) / self._thr0))
        self._peak = max(self._peak, x)
        d = e / thr
        if not (x < FALL * self._peak and float(np.max(np.abs(d))) < 1.0):
            return False
        dd = float(d @ d)
        dc = (np.asarray(rc, float) - mu) / thr
        if float(dc @ dc) < dd:
            return False
        if self._e0 is None:
            return True
        ds = (e - self._e0) / thr
        return float(ds @ ds) >= dd

    def undecided(self, t) -> bool:
        """Not yet confirmed as a load, and at least DECIDE_S into the following: time to decide."""
        return self.following and not self.confirmed and t - self._t_start >= DECIDE_S

    def in_onset(self, t) -> bool:
        """Within ONSET_S of the followed change's start: the rule's samples are judged by explains() (each on its
        own fit) as well, while the following fit gathers the change."""
        return self.following and t - self._t_start <= ONSET_S

    def confirm(self) -> None:
        """The change followed is taken for a load (DECIDE_S after its start); held when its fitted mass is at least
        HOLD_MIN_KG (a friction drift alone is left to the adaptation)."""
        self.confirmed = True
        self.hold = abs(float(self.theta[0])) >= HOLD_MIN_KG

    def handover(self, t):
        """(p_b,) the estimate the controller should take at stamp t, or None. A held change: a0 + da(s theta) at
        every confirmed sample of the onset and at the first sample past it (the adaptation frozen meanwhile), with
        s = min(1, (t - t_1) / RAMP_S) from the first of them, t_1 (a bumpless transfer); the adaptation resumes from
        there. A lighter change (a friction drift) is left to the adaptation, which runs on."""
        if not (self.confirmed and self.hold) or self._released:
            return None
        if self._t_given is None:
            self._t_given = float(t)
        share = min(1.0, (t - self._t_given) / RAMP_S) if RAMP_S > 0 else 1.0
        self._released = not self.in_onset(t)
        if self._released:
            share = 1.0
        np.multiply(self.theta, share, out=self._given)
        return self.a0 + self._da(self._given)

    @property
    def frozen(self) -> bool:
        """A held change whose estimate the controller takes with its adaptation frozen (the onset's, until the
        first sample past it)."""
        return self.hold and not self._released

    def take_back(self, a_hat):
        """(p_b,) the estimate the controller should go back to when the watch drops a change, or None: a held
        change's a0 while the adaptation is frozen; past that, the live estimate a_hat without what was handed over
        (not what the adaptation learnt since)."""
        if self.frozen:
            return None if self.a0 is None else self.a0.copy()
        if not self._released:
            return None
        return a_hat - self._da(self._given)

    def _da(self, theta) -> np.ndarray:
        out = np.zeros(self.model.p_b)
        for th, e in zip(theta, self._cols):
            out += th * e
        return out

    def estimate(self) -> np.ndarray:
        """(p_b,) a0 + da(theta): the frozen estimate with the followed load's base parameters (all of it, as the
        ramp of handover() ends)."""
        return self.a0 + self._da(self.theta)

    def stop(self, t, load=True) -> None:
        """The following ends at stamp t (load False: the onset's fit did not take it for a load; it is dropped from
        `changes`)."""
        self.following, self.a0 = False, None
        if self.changes and self.changes[-1][1] is None:
            self.changes[-1][1] = float(t)
            if not load:
                self.rejected.append(self.changes.pop())

    def regressor(self, q, qd, qdd) -> np.ndarray:
        """G (n, 4) at (q, qd, qdd): the torque of a unit mass at the last frame's origin and of unit first
        moments along its x, y, z."""
        G = self._G
        for j, e in enumerate(self._cols):
            G[:, j] = self._f(q, qd, qdd, e)
        return G

    def explains(self, r, mu, thr, q, qd, qdd, overshoot=0.0, mix=None) -> bool:
        """True when a load within the bounds explains r (n,) about mu (n,) below thr (n,) on every joint, at the
        state (q, qd, qdd) (desired where known): |r - mu - G theta| <= thr + overshoot |G theta|; the fit is kept
        in mass_kg, com_m. mix (n, n): also try the closed loop's first response to the load, mix G theta
        (Monitor: (K_D + H^ Lambda) H^-1, the feedback's answer to the sag the load starts; `early` is then set)."""
        G = self.regressor(q, qd, qdd)
        self.early = False
        if self._explains(G, r, mu, thr, overshoot):
            return True
        if mix is not None and self._explains(mix @ G, r, mu, thr, overshoot):
            self.early = True
            return True
        return False

    def _explains(self, G, r, mu, thr, overshoot) -> bool:
        thr = np.asarray(thr, float)
        if not np.all(thr > 0):
            return False
        w = 1.0 / thr
        dev = (np.asarray(r, float) - np.asarray(mu, float)) * w
        R = max(self.radius, 1e-9)
        A = G[:, :4] * w[:, None]
        A[:, 0] /= R                      # x = (R m, m c): the cone ||x[1:]|| <= x[0]
        # the load's columns alone: on one sample the friction columns (one per joint and coefficient) would absorb
        # any residual up to their bound; the following fit, over time, tells a friction drift by its sgn(qd) pattern
        Q, c = A.T @ A, A.T @ dev
        best, best_x, best_s = np.inf, None, 1.0
        for s in (1.0, -1.0):
            x = solve_cone(Q, c * s, self._x[s][:4], R * self.max_kg)
            self._x[s][:4], self._x[s][4:] = x, 0.0
            tau = s * (A @ x)
            worst = float(np.max(np.abs(dev - tau) / (1.0 + overshoot * np.abs(tau))))
            if worst < best:
                best, best_x, best_s = worst, x, s
        m = best_s * best_x[0] / R
        self.mass_kg = float(m)
        self.com_m = (best_x[1:4] * best_s / m).tolist() if abs(m) > 1e-12 else [0.0, 0.0, 0.0]
        return best <= 1.0
