"""Backward Euler on the viscously stiff joints of the plant (`sim.friction_step`, see its docstring): the viscous
friction a 1 ms explicit step cannot integrate (ur5 joint 6, puma560 joints 5-6). Units: rad/s, N m, s."""

from __future__ import annotations

import numpy as np
import pybullet as p


def implicit_viscous(plant, tau, v, f, visc) -> np.ndarray:
    """(n,) the friction torque to apply this substep: f (n,) N m with Fv w on the joints A = visc (n,) bool,
    w their end-of-step velocity by backward Euler (H, h = C qd + G from PyBullet at the plant's q, velocity v).

    PyBullet's step gives w = v + h_t H^-1 (tau - h - f_eff); with f_eff = Fv_A w_A on A and f
    elsewhere, w_A solves (I + h_t (H^-1)_AA diag(Fv_A)) w_A = v_A + h_t [H^-1 (tau - h - f_off)]_A.
    """
    n, dt, cid = plant.n, plant.physics_dt, plant.client_kw
    q = plant.q_now.tolist()
    H = np.array(p.calculateMassMatrix(plant.body, q, **cid))
    r = tau - np.array(p.calculateInverseDynamics(plant.body, q, v.tolist(), plant.zeros, **cid))
    idx = np.array([i for i in range(n) if visc[i]])
    rhs = np.zeros((n, 1 + idx.size))
    rhs[:, 0] = r - np.where(visc, 0.0, f)
    rhs[idx, 1 + np.arange(idx.size)] = 1.0
    x = np.linalg.solve(H, rhs)
    fv = plant.friction.Fv[idx]
    A = np.eye(idx.size) + dt * x[idx, 1:] * fv
    w = np.linalg.solve(A, v[idx] + dt * x[idx, 0])
    # the velocity motor takes the Coulomb level (up to Fc, opposing the motion) in the same step: include
    # it, or w (and Fv w) is overestimated and a joint driven above Fc never breaks away (ur5 joint 6 stayed
    # stuck at tau = 3 Fc); a joint whose Coulomb-corrected w reverses sticks (w = 0)
    fc = np.asarray(plant.motor, float)[idx]
    if np.any(fc > 0):
        w_c = np.linalg.solve(A, v[idx] + dt * (x[idx, 0] - x[idx, 1:] @ (fc * np.sign(w))))
        w = np.where(np.sign(w_c) == np.sign(w), w_c, 0.0)
    out = f.copy()
    out[idx] = fv * w
    return out
