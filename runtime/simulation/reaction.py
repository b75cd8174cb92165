"""What the simulated arm does after a detection or a fault (the sim's side of the monitor's status).

  stop   the desired trajectory is replaced by a hold at the measured position, delay_s after detection
  float  gravity compensation only, tau = clip(G^(q), +-tau_max), delay_s after detection
  none   keep tracking (open-loop evaluation)
  brake  on a fault, whatever the kind: velocity motors driven to zero at up to tau_max (Plant.brake_step),
         since the sensors can no longer be trusted; the run ends brake_s later.
Units: s, rad, N m.
"""

from __future__ import annotations

import numpy as np

BRAKE_S = 0.5   # s of braking simulated after a fault


class Reaction:
    """State machine of the reaction. desired(k, traj) -> (q_d, qd_d, qdd_d); command(...) -> tau or None."""

    def __init__(self, kind: str, delay_s: float, dt: float, n: int, tau_max):
        self.kind, self.n = kind, n
        self.delay_steps = int(round(delay_s / dt))
        self.tau_max = np.asarray(tau_max, float)
        self.k_detect = None          # step of the detection
        self.k_fault = None           # step of the fault
        self.hold = None              # (n,) hold position of 'stop'
        self._zero = np.zeros(n)

    def detected(self, k: int) -> None:
        if self.k_detect is None:
            self.k_detect = k

    def fault(self, k: int) -> None:
        if self.k_fault is None:
            self.k_fault = k

    @property
    def braking(self) -> bool:
        return self.k_fault is not None

    def _reacting(self, k):
        return self.k_detect is not None and k >= self.k_detect + self.delay_steps

    def desired(self, k, q_des, qd_des, qdd_des):
        """The desired state of step k: the trajectory's, or the hold once 'stop' has reacted."""
        if self.hold is None:
            return q_des[k], qd_des[k], qdd_des[k]
        return self.hold, self._zero, self._zero

    def after_monitor(self, k, qm) -> None:
        """Engage the hold at the measured position once the stop reaction is due (same step as detection
        when delay is 0: the next step tracks the hold)."""
        if self.kind == "stop" and self.hold is None and self._reacting(k):
            self.hold = qm.copy()

    def command(self, k, qm, model, a_hat):
        """Float's torque (gravity compensation on the estimate) once due, else None (use the controller's)."""
        if self.kind == "float" and self._reacting(k):
            return np.clip(model.G(qm, a_hat), -self.tau_max, self.tau_max)
        return None
