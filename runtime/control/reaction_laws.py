"""Reaction torque laws after a detection, as pure functions for the loop to call (numpy only).

reflex (De Luca, Albu-Schaeffer, Haddadin, Hirzinger, IROS 2006, "Collision detection and safe reaction with
the DLR-III lightweight manipulator arm", sec. V): with the momentum residual r (n,) N m, which estimates the
external joint torque tau_ext, command
    tau = G^(q) + K_R r,        K_R (n,) or (n, n) dimensionless, positive definite
so that the arm moves along the direction of the external torque, i.e. away from the contact (the
closed loop H qdd + ... = tau_ext + K_R r with r -> tau_ext gives a net push (1 + K_R) tau_ext along the
direction the contact pushes). float (gravity compensation) is the K_R = 0 case.
"""

from __future__ import annotations

import numpy as np


def reflex_torque(r, gravity, gain, tau_max=None) -> np.ndarray:
    """(n,) N m: gravity (n,) N m + gain * r, clipped to +-tau_max (n,) if given. gain: scalar, (n,) or (n, n).
    A non-finite input gives the gravity term alone (never a NaN torque)."""
    r = np.asarray(r, float)
    g = np.asarray(gravity, float)
    K = np.asarray(gain, float)
    push = K @ r if K.ndim == 2 else K * r
    if not np.all(np.isfinite(push)):
        push = np.zeros_like(g)
    tau = g + push
    if tau_max is not None:
        tm = np.asarray(tau_max, float)
        tau = np.minimum(np.maximum(tau, -tm), tm)
    return tau


def float_torque(gravity, tau_max=None) -> np.ndarray:
    """(n,) N m: gravity compensation only (the 'float' reaction)."""
    return reflex_torque(np.zeros_like(np.asarray(gravity, float)), gravity, 0.0, tau_max)
