"""The closed form of a point at the tool: its position from the DH forward kinematics and its position Jacobian by
central differences, independent of the generated dynamics (tests of the payload terms and the payload watch)."""

from __future__ import annotations

import numpy as np

from armguard.derive.kinematics import fk_numeric


def point(spec, q, c):
    """(3,) the point c (last DH frame) in DH frame 0 at q."""
    T = fk_numeric(spec, q)[-1]
    return T[:3, :3] @ c + T[:3, 3]


def jacobian(spec, q, c, h=1e-6):
    """(3, n) d point / d q by central differences."""
    J = np.zeros((3, len(q)))
    for i in range(len(q)):
        dq = np.zeros(len(q))
        dq[i] = h
        J[:, i] = (point(spec, q + dq, c) - point(spec, q - dq, c)) / (2 * h)
    return J
