"""Physical consistency of the adaptive estimate: keep H^(q) >= rho H_nom(q) at the poses the arm visits.

The update law (eq. 4, or the composite least-squares law) fits the data it sees. A direction of the
parameters that the task hardly excites can drift to values no arm has. Measured on arm3 (the detection
benchmark's free runs, perturbed plant, 5 s warm-up from the identified estimate):
- in 5 of 12 runs the warmed-up H^(q) was indefinite somewhere on the task;
- in eval024 at every pose: H^_11 = -0.46 kg m^2 where the plant has 0.098. The waist's inertia is a small
  difference of large base parameters (YY1, XX2, ZZ2, ...).

When the waist then breaks away from stick-slip at 46 rad/s^2, the reference torque and the momentum
observer are off by ~20 N m, and every detector raised a false alarm.

The prior used here comes from the nominal model alone: no direction of the arm's inertia is below rho times
the spec's, H(q, a) >= rho H_nom(q). The default rho = 0.5 holds for every plant of sim/perturb.py (masses,
moments +-25 %, COM +-2 cm; a payload only adds inertia). Measured over 100 plants x 20 random poses, the
smallest generalised eigenvalue of (H_true, H_nom) was arm3 0.70, panda 0.67, puma560 0.60, ur5 0.53.

The constraint at one pose q is convex in a, because v^T H(q, a) v = g(q, v) . a is linear. Its most-violated
direction is the generalised eigenvector v of (H^, H_nom) with the smallest eigenvalue w < rho. The step is
the projection onto the half-space g . a >= rho v^T H_nom v in the metric of the update's gain P (p_b, p_b):

    a <- a + P g (rho v^T H_nom v - g . a) / (g^T P g),     g = v^T (Y(q, 0, v) - Y(q, 0, 0))   (p_b,)

The true parameters lie in the half-space. So the step cannot increase the distance (a - a_true)^T P^-1
(a - a_true), and the update law's Lyapunov argument survives. P is the least-squares covariance of the
composite law, or Gamma^-1 of the gradient law. Like the law itself, the step moves the poorly determined
directions most.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.options import ControllerOptions

DEFAULT_FLOOR = ControllerOptions().inertia_floor    # rho: H^(q) >= rho H_nom(q)


class InertiaFloor:
    """project(a, q, P) in place, one step per violated direction (at most 8 n; each step can uncover the next
    direction, and alternating half-space steps converge linearly), until the smallest generalised eigenvalue
    is within 1e-6 of rho; returns the steps taken.

    Cost: two bound H calls and one Cholesky test when H^(q) - rho H_nom(q) is positive definite (the usual
    case). Otherwise a generalised eigenproblem and two regressor calls per step. a (p_b,), q (n,) rad, P (p_b,
    p_b) or (p_b,) (a diagonal gain). A non-finite q or a is left alone (0 steps): the monitor's fault check
    stops the arm on it in the same sample."""

    def __init__(self, model, rho: float = DEFAULT_FLOOR):
        if not (0.0 < float(rho) < 1.0):
            raise ValueError(f"inertia floor rho must be in (0, 1), got {rho!r}")
        self.model, self.rho = model, float(rho)
        self.steps = 0                       # projection steps taken so far (diagnostics)
        self._zero = np.zeros(model.n)
        self._h = _bound_H(model)

    def _H(self, q, a) -> np.ndarray:
        """H(q, a) (n, n) through the model's bound H call (the same C function as model.H, so the same bits;
        one bound call costs a tenth of a checked one). Returns a new array."""
        qb, ab, Hb, call = self._h
        qb[:] = q
        ab[:] = a
        call()
        return Hb.copy()

    def _gen_min(self, Ha, Hn):
        """(w, v): the smallest generalised eigenvalue of (Ha, Hn) and its eigenvector, v^T Hn v = 1."""
        Li = np.linalg.inv(np.linalg.cholesky(Hn))
        w, V = np.linalg.eigh(Li @ Ha @ Li.T)
        return float(w[0]), Li.T @ V[:, 0]

    def project(self, a, q, P) -> int:
        m, rho = self.model, self.rho
        q = np.asarray(q, float)
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(a))):
            return 0
        Hn = self._H(q, m.nominal_base_params)    # the nominal model's inertia (the prior, never the plant's)
        taken = 0
        for _ in range(8 * m.n):
            Ha = self._H(q, a)
            try:
                np.linalg.cholesky(Ha - rho * Hn)
                break                         # H^ - rho H_nom is positive definite: nothing to do
            except np.linalg.LinAlgError:
                pass
            w, v = self._gen_min(Ha, Hn)
            if not np.isfinite(w) or w >= rho * (1.0 - 1e-6):
                break
            g = v @ (m.regressor(q, self._zero, v) - m.regressor(q, self._zero, self._zero))
            Pg = P * g if np.ndim(P) == 1 else P @ g
            den = float(g @ Pg)
            if not den > 0.0:
                break
            # target a little inside the set, so that round-off does not leave it on the boundary
            a += Pg * ((rho * (1.0 + 1e-9) * float(v @ Hn @ v) - float(g @ a)) / den)
            taken += 1
        self.steps += taken
        return taken


def _bound_H(model):
    """(q buffer, a buffer, H buffer, call) for model's H, bound to this floor's own arrays (a fast call slot
    of the library while the floor lives; with every slot taken, the 5-argument entry: the same bits)."""
    f = model.functions["H"]
    qb, ab = np.zeros(model.n), np.zeros(model.p_b)
    Hb = np.zeros((model.n, model.n), order="F")
    return qb, ab, Hb, f.bind(qb, ab, out=Hb)
