"""The plant's PyBullet body: the arm loaded from its URDF, reloaded when the payload attaches, and the
effective joint inertia sampled from it (`ArmBody`, a base of `sim.plant.Plant`).

Set-up (each item says why it matters):

- URDF from ``armguard.sim.urdf`` loaded with ``URDF_USE_INERTIA_FROM_FILE`` and a fixed base;
- ``changeDynamics`` linearDamping = angularDamping = jointDamping = 0, sleeping disabled
  (a still multibody would otherwise be put to sleep), maxJointVelocity raised from 100 rad/s;
- the default velocity motors disabled (VELOCITY_CONTROL with force 0), torques by TORQUE_CONTROL.

Payload: attaching it *reloads* the arm from a URDF whose last link carries the payload (state kept,
obstacles re-bound), because PyBullet's ``calculateInverseDynamics`` / ``calculateMassMatrix`` build
their model on the first call and never see a later ``changeDynamics``. So every PyBullet function,
and ``armguard.sim.readback``, stays exact after the attach; ``plant.body`` changes then.

The methods read the plant's spec, n, joints, payload, obstacles, client keyword (``_cid``), URDF options
(``_urdf_kw``, ``urdf_text``) and state (``_q``, ``_qd``); they set body, payload_link and the motors' forces.
Units: rad, rad/s, kg m^2.
"""

from __future__ import annotations

import os
import tempfile
import warnings

import numpy as np
import pybullet as p

from armguard.sim.urdf import urdf_string


class ArmBody:
    """The arm's PyBullet multibody of a `sim.plant.Plant`: load, payload reload, inertia sampling."""

    @staticmethod
    def _display_available() -> bool:
        if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
            return True
        warnings.warn("gui=True but no display: using p.DIRECT", RuntimeWarning, stacklevel=3)
        return False

    def _load(self, text: str) -> int:
        fd, tmp = tempfile.mkstemp(prefix=f"armguard_{self.spec.name}_", suffix=".urdf")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            return p.loadURDF(tmp, basePosition=[0, 0, 0], useFixedBase=True,
                              flags=p.URDF_USE_INERTIA_FROM_FILE, **self._cid)
        finally:
            os.unlink(tmp)

    def _load_arm(self, with_payload: bool) -> None:
        """(Re)load the arm with or without the payload; keeps q, qd and re-binds the obstacles."""
        state = None
        if self.body is not None:
            state = (self._q.copy(), self._qd.copy())
            p.removeBody(self.body, **self._cid)
        text = urdf_string(self.spec, payload=self.payload, **self._urdf_kw) if with_payload else self.urdf_text
        self.body = self._load(text)
        self.payload_link = self.n if with_payload else None
        self._payload_attached = with_payload
        nlinks = p.getNumJoints(self.body, **self._cid)
        for link in range(-1, nlinks):
            p.changeDynamics(self.body, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                             maxJointVelocity=1000.0, **self._cid)
        p.changeDynamics(self.body, -1, activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, **self._cid)
        p.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, forces=self._zeros, **self._cid)
        self._motor = [0.0] * self.n
        if state is not None:
            for j in self.joints:
                p.resetJointState(self.body, j, float(state[0][j]), float(state[1][j]), **self._cid)
            for thing in self.obstacles:
                if hasattr(thing, "rebind"):
                    thing.rebind(self)

    def _sample_inertia_diagonal(self, samples: int = 64) -> np.ndarray:
        """(n,) 0.8 x the smallest effective joint inertia 1 / (H^-1)_ii over random configurations within
        the limits, kg m^2 (what a torque on joint i alone accelerates, the other joints free)."""
        rng = np.random.default_rng(0)
        lim = self.spec.limits()
        eff = [1.0 / np.diag(np.linalg.inv(p.calculateMassMatrix(
            self.body, rng.uniform(lim["q_min"], lim["q_max"]).tolist(), **self._cid)))
            for _ in range(samples)]
        return 0.8 * np.min(eff, axis=0)

    @property
    def payload_attached(self) -> bool:
        """True once the payload is part of the last link."""
        return self._payload_attached
