"""Reflex reaction law (runtime.control.reaction_laws): tau = G + K_R r pushes away from the contact."""

from __future__ import annotations

import numpy as np
import pytest

from armguard.derive.spec import load_spec
from armguard.runtime.control.reaction_laws import float_torque, reflex_torque
from armguard.sim.kinematics import forward_kinematics, joint_axes, joint_torque_of_force


def test_reflex_moves_the_contact_point_away_from_the_obstacle():
    """A force F pushes link 3 of arm3 (the obstacle pushes along F); with r = tau_ext = J^T F the reflex
    torque beyond gravity accelerates the point along F (away from the obstacle): F^T J H^-1 K_R J^T F > 0."""
    spec = load_spec("arm3")
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(-1, 1, 3)
        o, z = joint_axes(spec, forward_kinematics(spec, q))
        p = forward_kinematics(spec, q)[3][:3, 3]
        F = rng.normal(size=3) * 30
        r = joint_torque_of_force(o, z, 3, p, F)
        G = rng.normal(size=3)
        tau = reflex_torque(r, G, 2.0)
        J = np.array([joint_torque_of_force(o, z, 3, p, e) for e in np.eye(3)])   # row i: J^T e_i -> J (3, n)
        B = rng.normal(size=(3, 3))
        Hinv = B @ B.T + 0.1 * np.eye(3)            # any inertia: qdd = H^-1 (tau - G) at rest
        v = J @ Hinv @ (tau - G)                    # the contact point's acceleration from the reflex torque
        assert v @ F > 0
        assert tau - G == pytest.approx(2.0 * r)


def test_clipping_matrix_gain_and_nan_safety():
    tau = reflex_torque([10.0, -10.0], [1.0, 1.0], np.diag([3.0, 3.0]), tau_max=[20.0, 5.0])
    assert tau.tolist() == [20.0, -5.0]
    assert reflex_torque([np.nan, 1.0], [1.0, 2.0], 1.0).tolist() == [1.0, 2.0]
    assert float_torque([3.0, -40.0], tau_max=[10.0, 10.0]).tolist() == [3.0, -10.0]
