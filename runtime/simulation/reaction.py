"""What the simulated arm does after a detection or a fault (the sim's side of the monitor's status).

`[reaction] kind` of a scenario, engaged delay_ms after the detection step:

  stop    the desired trajectory is replaced by a hold at the measured position; the controller keeps running
          (it holds the arm there against whatever pushes, at up to tau_max). The other kinds replace the desired
          trajectory by the same hold for the controller and the monitor, but do not use the controller's torque.
  brake   every joint's velocity motor is driven to zero velocity at up to tau_max (Plant.brake: PyBullet
          VELOCITY_CONTROL, no torque command), as on a fault
  float   gravity compensation on the estimate, tau = clip(G^(q), +-tau_max) (N m): the arm yields to the contact
  reflex  De Luca et al., IROS 2006, sec. V: tau = clip(G^(q) + K_R r, +-tau_max), r (n,) N m the momentum
          residual (an estimate of tau_ext), K_R = `[reaction] gain` (scalar or (n,), dimensionless, >= 0;
          default REFLEX_GAIN): the arm is pushed along the external torque, away from the contact.
          float is the K_R = 0 case (control.reaction_laws.reflex_torque).
  none    keep tracking (open-loop evaluation)
float and reflex take an optional joint damping `[reaction] damping` D (scalar or (n,), N m s/rad, >= 0; default
0, the pure laws): tau = G^(q) + K_R r - D qd_meas. Measured on the panda (bench/reactions.json): without it the
light wrist joints run into their velocity limits, and the gravity error of the estimate lets the arm sink back.
On a fault, whatever the kind: brake (the sensors can no longer be trusted); the run ends BRAKE_S later.

The residual of the reflex is the monitor's: status.residual when the detector is the momentum observer, else
status.r_mom (the observer run alongside; the loop turns it on for reflex). An observer needs the torque the
motors really apply: once float or reflex has replaced the controller's torque, `monitor_torque` hands the
monitor the torque applied over the previous period instead of the controller's (unused) tau_a.
Units: s, rad, N m.
"""

from __future__ import annotations

import math

import numpy as np

from armguard.errors import InputError
from armguard.runtime.control.options import REACTION_KINDS, ReactionOptions
from armguard.runtime.control.reaction_laws import float_torque, reflex_torque

BRAKE_S = 0.5                       # s of braking simulated after a fault
KINDS = REACTION_KINDS
REFLEX_GAIN = ReactionOptions().gain     # K_R, dimensionless: commanded torque K_R r on top of gravity compensation
DAMPING = ReactionOptions().damping      # D, N m s/rad: none (the pure laws)


def reaction_gain(table: dict, n: int, where="<scenario>", key="gain") -> np.ndarray:
    """(n,) K_R (key 'gain') or D (key 'damping') of a [reaction] table: scalar or n numbers, finite and >= 0,
    else InputError (path, field); missing: the ReactionOptions default."""
    g = table.get(key, getattr(ReactionOptions(), key))
    vals = g if isinstance(g, (list, tuple)) else [g]
    for i, x in enumerate(vals):
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) or x < 0:
            fld = f"reaction.{key}" + (f"[{i}]" if isinstance(g, (list, tuple)) else "")
            raise InputError(where, fld, f"must be a finite number >= 0, got {x!r}")
    if isinstance(g, (list, tuple)) and len(g) != n:
        raise InputError(where, f"reaction.{key}", f"needs 1 or {n} entries, got {len(g)}")
    return np.broadcast_to(np.asarray(g, float), (n,)).copy()


class Reaction:
    """State machine of the reaction. desired(k, traj) -> (q_d, qd_d, qdd_d); command(...) -> tau or None;
    apply(plant, cmd) steps the plant (or brakes it)."""

    def __init__(self, kind: str, delay_s: float, dt: float, n: int, tau_max, gain=REFLEX_GAIN,
                 damping=DAMPING, where="<scenario>"):
        if kind not in KINDS:
            raise InputError(where, "reaction.kind", f"must be one of {', '.join(KINDS)}, got {kind!r}")
        if not (isinstance(delay_s, (int, float)) and math.isfinite(delay_s) and delay_s >= 0):
            raise InputError(where, "reaction.delay_ms", f"must be a finite number >= 0 ms, got {delay_s!r}")
        self.kind, self.n = kind, n
        self.delay_steps = int(round(delay_s / dt))
        self.tau_max = np.asarray(tau_max, float)
        self.gain = reaction_gain({"gain": gain if np.ndim(gain) == 0 else list(gain)}, n, where)
        self.damping = reaction_gain({"damping": damping if np.ndim(damping) == 0 else list(damping)}, n, where,
                                     "damping")
        self._damped = bool(np.any(self.damping > 0))
        self.qd = np.zeros(n)         # the latest measured velocity, rad/s (damping)
        self.k_detect = None          # step of the detection
        self.k_fault = None           # step of the fault
        self.hold = None              # (n,) hold position of 'stop'
        self.r = np.zeros(n)          # reflex: the latest momentum residual, N m
        self.applied = None           # (n,) torque applied over the last period when it is not the controller's
        self._zero = np.zeros(n)

    @classmethod
    def from_options(cls, o: ReactionOptions, dt: float, n: int, tau_max, detector: str,
                     where="<scenario>") -> "Reaction":
        """The reaction of options `o` at period dt (s) ('none' when the detector is 'none'); InputError on a
        bad value."""
        d = o.delay_ms
        delay_s = d * 1e-3 if isinstance(d, (int, float)) and not isinstance(d, bool) else d
        return cls(o.kind if detector != "none" else "none", delay_s, dt, n, tau_max, o.gain, o.damping, where=where)

    @property
    def needs_momentum(self) -> bool:
        """The reflex needs the momentum residual (the monitor runs the observer alongside)."""
        return self.kind == "reflex"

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

    def monitor_torque(self, tau_a):
        """The torque the monitor should see this step: tau_a, or the torque float/reflex applied over the last
        period (the controller's tau_a is no longer what the motors do)."""
        return tau_a if self.applied is None else self.applied

    def after_monitor(self, k, qm, status=None, qdm=None) -> None:
        """Engage the hold at the measured position once the reaction is due (same step as detection when delay
        is 0: the next step tracks the hold); keep the reflex's residual from the status. Under brake, float and
        reflex the hold is only the desired state the controller and the monitor see (the arm no longer tracks
        the trajectory: the monitor's stuck-encoder check must not compare a braked arm with a moving q_d)."""
        if self.kind != "none" and self.hold is None and self._reacting(k):
            self.hold = qm.copy()
        if qdm is not None and self._damped:
            self.qd[:] = qdm
        if self.kind == "reflex" and status is not None:
            r = status.r_mom if status.r_mom is not None else status.residual
            if r is not None:
                self.r[:] = r

    def command(self, k, qm, model, a_hat):
        """float's / reflex's torque (gravity compensation on the estimate a_hat, + K_R r, - D qd) once due, else
        None (use the controller's). brake and stop: None (brake acts in `apply`)."""
        if self.kind in ("float", "reflex") and self._reacting(k):
            g = model.G(qm, a_hat)
            if self._damped:
                g = g - self.damping * self.qd
            if self.kind == "float":
                return float_torque(g, self.tau_max)
            return reflex_torque(self.r, g, self.gain, self.tau_max)
        return None

    def respond(self, k, status, qm, qdm, model, a_hat, plant, tau_ctrl):
        """Step k's whole reaction to the monitor's status, in order: a fault (returns None: the plant is not
        stepped, the loop brakes), a detection, the hold and the reflex's residual (`after_monitor`), the torque
        (`command`, else the controller's tau_ctrl), the plant step (`apply`). Returns the command applied."""
        if status.fault is not None:
            self.fault(k)
            return None
        if status.detected_now:
            self.detected(k)
        self.after_monitor(k, qm, status, qdm)
        cmd = self.command(k, qm, model, a_hat)
        reacted = cmd is not None
        if not reacted:
            cmd = tau_ctrl
        self.apply(k, plant, cmd, reacted)
        return cmd

    def apply(self, k, plant, cmd, reacted: bool) -> None:
        """Step the plant with cmd (reacted: cmd came from `command`), or brake it once 'brake' is due."""
        if self.kind == "brake" and self._reacting(k):
            plant.brake()
            return
        self.applied = np.array(cmd, float) if reacted else None
        plant.step(cmd)
