"""The joint friction one plant substep applies, split by stiffness (`FrictionStep`, a base of
`sim.plant.Plant`).

Stiff friction: with the spec's values some joints are stiff at 1 ms (ur5 joint 6: dt Fv / m = 2.7 with
m its effective inertia; the smooth Coulomb slope Fc / v_eps is up to ~1000 near qd = 0; and a saturated
Coulomb level can reverse a light joint within one step), where explicit friction chatters or diverges.
``friction.stiff_speeds`` gives per joint the |qd| below which that can happen (m: 0.8 x the sampled minimum
of 1/(H^-1)_ii, threshold dt * slope > 0.8 m or dt Fc > 0.8 m |qd|). Below it, the joint's Coulomb part is
applied by PyBullet's velocity motor (target 0, max force = the Coulomb level), i.e. solved implicitly
in the constraint solver: the joint sticks while the other torques stay below Fc and slips at exactly
Fc otherwise (hard Coulomb there, where the smooth law is too stiff to integrate explicitly; equal to
it to 1e-8 Fc once |qd| > 0.1 rad/s). Viscously stiff joints (ur5 6, puma560 5-6) take Fv by backward
Euler (``implicit.implicit_viscous``, H and h from PyBullet). Elsewhere friction is the explicit smooth law and
the step matches tau = ID(q, qd, qdd) exactly.

The methods read the plant's friction, n, joints, physics_dt, client keyword (``_cid``), state (``_qd``, and
``_qdl``: its plain floats) and the velocity motors' forces (``_motor``); they set the motors and count
``implicit_steps``. Units: rad/s, N m; arrays are (n,).
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from armguard.sim.friction import stiff_speeds
from armguard.sim.implicit import implicit_viscous


class FrictionStep:
    """The friction torque of a `sim.plant.Plant` substep: explicit smooth law, the Coulomb part of a slow stiff
    joint by its velocity motor, stiff viscous friction by backward Euler."""

    def _setup_friction(self) -> None:
        """Which joints can be stiff at this physics step, from the sampled inertia floor ``_h_min``."""
        self.implicit_ratio = 0.8  # explicit friction is monotone (no chatter) below dt slope / H = 1
        self._v_implicit = stiff_speeds(self.friction, self._h_min, self.physics_dt, self.implicit_ratio)
        self._viscous_stiff = np.isinf(self._v_implicit)
        self._stiff_possible = bool(np.any(self._v_implicit > 0.0))
        self._motor = [0.0] * self.n
        self._vimp_list = self._v_implicit.tolist()
        self._vstiff_list = self._viscous_stiff.tolist()
        self._fc_list = self.friction.Fc.tolist()
        self._fv_list = self.friction.Fv.tolist()

    def stiffness(self) -> tuple[np.ndarray, np.ndarray, bool]:
        """(v_implicit (n,) rad/s, viscous_stiff (n,) bool, any joint can be slow): the stiff friction's split."""
        return self._v_implicit, self._viscous_stiff, self._stiff_possible

    def implicit_joints(self, qd) -> np.ndarray:
        """(n,) bool: the joints whose friction a substep at velocity qd (rad/s) treats implicitly."""
        return np.abs(np.asarray(qd, dtype=float)) < self._v_implicit

    def _friction_torque(self, tau: np.ndarray) -> list:
        """(n,) friction torque to apply this substep, plain floats; on stiff joints the Coulomb part goes to
        a velocity motor (see the module docstring) and stiff viscous friction is taken implicitly.

        Plain floats (math.tanh) rather than numpy: for n <= 7 a handful of numpy calls cost more than the
        arithmetic (measured: the plant's friction was a third of its step time)."""
        vl = self._qdl
        fr = self.friction
        if fr.Fs is None:
            ie = 1.0 / fr.v_eps
            f = [fv * x + fc * math.tanh(x * ie) for x, fv, fc in zip(vl, self._fv_list, self._fc_list)]
        else:
            f = fr.torque(self._qd).tolist()
        if not self._stiff_possible:
            return f
        act = [abs(x) < t for x, t in zip(vl, self._vimp_list)]
        if True not in act:                              # the common case: every joint moving (no motor)
            if self._motor != self._zeros:
                p.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL,
                                            targetVelocities=self._zeros, forces=self._zeros, **self._cid)
                self._motor = list(self._zeros)
            return f
        if fr.Fs is None:
            motor = [c if a else 0.0 for a, c in zip(act, self._fc_list)]
        else:
            motor = [c if a else 0.0 for a, c in zip(act, fr.level(self._qd).tolist())]
        if motor != self._motor:
            p.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, targetVelocities=self._zeros,
                                        forces=motor, **self._cid)
            self._motor = motor
        self.implicit_steps += 1
        fv = self._fv_list
        for i, a in enumerate(act):
            if a:
                f[i] = fv[i] * vl[i]
        if any(a and s for a, s in zip(act, self._vstiff_list)):
            visc = np.array(act) & self._viscous_stiff
            return implicit_viscous(self, tau, self._qd, np.array(f), visc).tolist()
        return f
