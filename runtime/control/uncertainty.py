"""Threshold terms that follow the model's uncertainty on a plant that changes after calibration.

Calibration measures the residual of the plant it ran on; a plant whose friction drifts or that picks up a tool
or a part makes a model error the calibrated k sigma does not cover. The adaptive estimate absorbs such a change
over seconds; until it has, the residual carries the error. These terms widen the threshold by a bound on it,
computed from the nominal model and the live estimate only (never from the plant):

    e_i(t) = viscous_margin |Fv^_i qd_i|                       viscous friction drifting by that fraction
           + coulomb_margin |Fc^_i|                             Coulomb friction drifting by that fraction (on
                                                                top of the friction band's own friction_margin)
           + P_i(t)                                             a payload of payload_kg at the tool
           + adapt_margin |Y(q_d, qd_d, qdd_d) (a^(t) - a^(t - adapt_window_s))|_i     the estimate in motion

    P_i(t) = |tau_0,i| + sqrt(sum_j (tau_j,i)^2),  tau_0 = Y(q_d, qd_d, qdd_d) da(m, 0),
             tau_j = Y(q_d, qd_d, qdd_d) (da(m, R e_j) - da(m, 0)),  j = x, y, z of the last DH frame

where da(m, c) (p_b,) are the base parameters of a point mass m (kg) at c (m, last DH frame): P bounds, to
first order in R, the torque (gravity and inertial, at the desired state) of a payload whose centre of mass lies
anywhere within R = payload_radius of the flange, i.e. the part of the model error the adaptive law has yet to
absorb after such a payload is attached (its full torque just after attachment, less as the estimate follows).

The adaptation term: while the estimate moves, the torque it has moved by over the last window measures how far
the model is from the plant in this state (a transient in progress); it vanishes once the estimate has settled.

The monitor evaluates the terms every `every` samples (with the noise gain, Monitor.update and the simulator's
fast loop alike) and holds them in between as max(e_k, 2 e_k - e_(k-1)) (a linear extrapolation to the next
evaluation, never below the value at the last one). Units: N m, kg, m, s.
"""

from __future__ import annotations

import numpy as np

PARAMS_PER_LINK = 12          # m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ, Fv, Fc (derive/spec.py Link.params)


def payload_params(model, mass: float, com=(0.0, 0.0, 0.0)) -> np.ndarray:
    """(p_b,) base parameters of a point mass `mass` (kg) at `com` (3,) m in the last DH frame: the change of
    the base parameters when it is fixed to the last link (first moment m c, inertia m (|c|^2 I - c c^T) about
    the frame origin), so that Y(q, qd, qdd) payload_params(...) is its joint torque (n,) N m."""
    c = np.asarray(com, float)
    if c.shape != (3,) or not np.all(np.isfinite(c)) or not np.isfinite(mass):
        raise ValueError(f"payload mass and com (3,) must be finite, got {mass!r}, {com!r}")
    full = np.zeros(model.p)
    b = (model.n - 1) * PARAMS_PER_LINK
    io = mass * (c @ c * np.eye(3) - np.outer(c, c))
    full[b:b + 10] = [mass, *(mass * c), io[0, 0], io[0, 1], io[0, 2], io[1, 1], io[1, 2], io[2, 2]]
    return model.base_params(full)


def payload_bound(model, q, qd, qdd, mass: float, radius: float) -> np.ndarray:
    """P (n,) N m of the module docstring at one state (q, qd, qdd) (n,): the torque bound of a payload `mass`
    within `radius` of the flange (a reference form; PayloadTerm evaluates the same with preallocated vectors)."""
    return PayloadTerm(model, mass, radius).evaluate(model.functions["inverse_dynamics"], q, qd, qdd)


class PayloadTerm:
    """The payload bound's parameter vectors da(m, 0) and da(m, R e_j) - da(m, 0), j = x, y, z."""

    def __init__(self, model, mass: float, radius: float):
        d0 = payload_params(model, mass)
        self.vectors = [d0] + [payload_params(model, mass, radius * e) - d0 for e in np.eye(3)]

    def evaluate(self, f, q, qd, qdd) -> np.ndarray:
        """P (n,) with the generated inverse dynamics f (tau = Y a for a parameter vector a)."""
        t0 = np.abs(np.asarray(f(q, qd, qdd, self.vectors[0]), float))
        lin = np.zeros_like(t0)
        for v in self.vectors[1:]:
            lin += np.asarray(f(q, qd, qdd, v), float) ** 2
        return t0 + np.sqrt(lin)


class UncertaintyTerms:
    """The per-joint threshold offset e (n,) N m of the module docstring, for one Monitor.

    update(q_d, qd_d, qdd_d, qd, a_hat, t) evaluates the terms (desired state, measured velocity (n,), the live
    estimate (p_b,), stamp s) and returns the held offset `extra` (n,), the buffer the monitor adds to the
    thresholds until the next evaluation."""

    def __init__(self, model, viscous_margin=0.0, coulomb_margin=0.0, payload_kg=0.0, payload_radius=0.1,
                 adapt_margin=0.0, adapt_window_s=1.0):
        self.model = model
        names = model.base_param_names
        self.fv_idx = np.array([names.index(f"Fv{i + 1}") for i in range(model.n)])
        self.fc_idx = np.array([names.index(f"Fc{i + 1}") for i in range(model.n)])
        self.viscous_margin, self.coulomb_margin = float(viscous_margin), float(coulomb_margin)
        self.adapt_margin, self.adapt_window_s = float(adapt_margin), float(adapt_window_s)
        self.payload = PayloadTerm(model, payload_kg, payload_radius) if payload_kg > 0 else None
        self._f = model.functions["inverse_dynamics"]
        self.extra = np.zeros(model.n)
        self.reset()

    @classmethod
    def from_options(cls, model, o):
        """The terms a MonitorOptions `o` asks for, or None when every one is off."""
        if not (o.viscous_margin > 0 or o.coulomb_margin > 0 or o.payload_kg > 0 or o.adapt_margin > 0):
            return None
        return cls(model, o.viscous_margin, o.coulomb_margin, o.payload_kg, o.payload_radius, o.adapt_margin,
                   o.adapt_window_s)

    def reset(self) -> None:
        self.extra[:] = 0.0
        self._last = None
        self._snap, self._snap_t = [], []

    def evaluate(self, q_d, qd_d, qdd_d, qd, a_hat, t) -> np.ndarray:
        """e (n,) N m at this state (not held)."""
        a_hat = np.asarray(a_hat, float)
        e = np.zeros(self.model.n)
        if self.viscous_margin > 0:
            e += self.viscous_margin * np.abs(a_hat[self.fv_idx] * np.asarray(qd, float))
        if self.coulomb_margin > 0:
            e += self.coulomb_margin * np.abs(a_hat[self.fc_idx])
        if self.payload is not None:
            e += self.payload.evaluate(self._f, q_d, qd_d, qdd_d)
        if self.adapt_margin > 0:
            e += self.adapt_margin * self._moved(q_d, qd_d, qdd_d, a_hat, t)
        return e

    def _moved(self, q_d, qd_d, qdd_d, a_hat, t) -> np.ndarray:
        """|Y (a^(t) - a^(t - w))| from snapshots at the evaluations (the oldest within the window)."""
        self._snap.append(a_hat.copy())
        self._snap_t.append(t)
        while len(self._snap_t) > 1 and t - self._snap_t[1] >= self.adapt_window_s - 1e-9:
            del self._snap[0], self._snap_t[0]
        return np.abs(np.asarray(self._f(q_d, qd_d, qdd_d, a_hat - self._snap[0]), float))

    def update(self, q_d, qd_d, qdd_d, qd, a_hat, t) -> np.ndarray:
        """Evaluate, then hold: extra = max(e_k, 2 e_k - e_(k-1)); returns the buffer `extra`."""
        e = self.evaluate(q_d, qd_d, qdd_d, qd, a_hat, t)
        if self._last is None:
            self.extra[:] = e
        else:
            np.maximum(e, 2.0 * e - self._last, out=self.extra)
        self._last = e
        return self.extra


def rule_scale(noise_scale, extra, thr0):
    """The scale (n,) the threshold rule multiplies k sigma by so that it applies k sigma s + e: s + e / (k sigma)
    (s: the noise model's scale or 1). None when there is neither."""
    if extra is None:
        return noise_scale
    s = 1.0 if noise_scale is None else noise_scale
    return s + extra / thr0
