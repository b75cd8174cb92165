"""The ROS 2 monitor's logic without ROS: JointState samples in, the flags and diagnostics the node publishes out.

`MonitorCore.feed(t, names, position, velocity, effort)` maps the message's joints to the spec's (`bags.joint_map`:
the spec's link names, `<prefix>1..n`, or an explicit list), applies the stamp rule (`stamp_action`), runs one
`Monitor.update` (the same object `armguard replay` and the sim loop run) and leaves in the core:

  dev (n,) N m         residual - mu (status.residual - calibration mu)
  thr (n,) N m         threshold about mu (status.threshold)
  over (n,) bool       |dev| > thr now, armed only
  contact              any joint over its threshold at this sample (not latched)
  collision            the monitor's latched detection (Status.alarm), kept until `reset`, across gaps
  t_collision, collision_joints (n,) bool   stamp (s) and joints of the detection
  fault                None or {"kind", "joint", "t_s"}: latched until `reset`
  level, message       the diagnostic: OK (0), WARN (1) contact, ERROR (2) collision or fault
  changed              level/message or the set of joints over threshold changed at this sample

`flags` is the one place where a Status becomes (contact, collision); a two-level rule (contact and
collision thresholds) maps there. numpy only; the rclpy node (`node.py`) publishes these fields.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.monitor import Monitor
from armguard.runtime.logs.bags import joint_map

OK, WARN, ERROR, STALE = 0, 1, 2, 3
GAP_FACTOR = 3.0       # a step longer than GAP_FACTOR nominal steps (and GAP_MIN_S) is a gap
GAP_MIN_S = 0.010      # s


def gap_limit_s(dt0: float) -> float:
    """The longest step (s) that is not a gap: max(3 dt0, 10 ms), the rule replay applies to a log's steps."""
    return max(GAP_FACTOR * dt0, GAP_MIN_S)


def stamp_action(t: float, t_prev: float | None, gap_s: float) -> str:
    """What to do with a sample stamped t (s) after the last one used, t_prev (None: none yet):
    'ok'; 'drop' when t is not after t_prev (out of order or repeated: counted, never fed to the monitor,
    whose fault check would stop on it); 'restart' when t - t_prev > gap_s (the monitor restarts and re-arms,
    as replay restarts at a segment boundary; a latched collision or fault stays latched)."""
    if t_prev is None:
        return "ok"
    if not t > t_prev:
        return "drop"
    return "restart" if t - t_prev > gap_s else "ok"


def flags(st, mu, dev, over) -> tuple[bool, bool]:
    """(contact, collision) of a Status: contact = the Monitor's own contact level when its Status has one
    (Status.contact, Status.contact_joints), else some |residual - mu| > threshold at this sample (armed);
    collision = the latched alarm. Writes dev (n,) = residual - mu and over (n,) bool (the contact joints)."""
    np.subtract(st.residual, mu, out=dev)
    level = getattr(st, "contact", None)
    if level is not None:
        over[:] = st.contact_joints
        return bool(level), st.alarm
    np.greater(np.abs(dev), st.threshold, out=over)
    if not st.armed:
        over[:] = False
        return False, st.alarm
    return bool(over.any()), st.alarm


class MonitorCore:
    """One Monitor fed by JointState samples; see the module docstring.

    model: armguard Model; calibration: a Calibration (thresholds file); options: MonitorOptions; a_hat: (p_b,)
    or None (the calibration's, else the nominal spec's); joints: explicit message names in spec order, or None;
    gap_s: the gap rule (default `gap_limit_s(options.dt0)`)."""

    def __init__(self, model, calibration, options, a_hat=None, joints=None, gap_s=None):
        self.model, self.options, self.a_hat = model, options, a_hat
        self.n = n = model.n
        self.spec_names = [lk.name for lk in model.spec.links]
        self.explicit = joints
        self.gap_s = gap_limit_s(options.dt0) if gap_s is None else float(gap_s)
        self.names = None                      # the message names of joints 1..n, once known
        self._idx = {}
        self.dev, self.thr = np.zeros(n), np.zeros(n)
        self.over = np.zeros(n, bool)
        self.counts = {"samples": 0, "dropped_out_of_order": 0, "restarts_after_gap": 0, "skipped_other_joints": 0,
                       "skipped_no_effort": 0, "resets": 0, "reloads": 0}
        self.set_calibration(calibration)

    # ------------------------------------------------------------------ state
    def set_calibration(self, calibration) -> None:
        """New thresholds: a fresh Monitor (history forgotten, re-armed after arm_after_s)."""
        self.calibration = calibration
        self.mon = Monitor(self.model, calibration, self.options, a_hat=self.a_hat)
        self.mu = np.asarray(self.mon.rule.mu, float)
        self._clear()

    def reset(self) -> str:
        """Clear a latched collision or fault and forget the history; returns what was cleared."""
        what = (f"fault {self.fault['kind']}" if self.fault else
                f"collision at t = {self.t_collision:.6f} s" if self.collision else "nothing latched")
        self.mon.reset()
        self._clear()
        self.counts["resets"] += 1
        return what

    def _clear(self):
        self.t = None
        self.t_prev = None
        self.contact = self.collision = False
        self.t_collision = None
        self.collision_joints = np.zeros(self.n, bool)
        self.fault = None
        self.dev[:] = 0.0
        self.thr[:] = self.mon.status.threshold
        self.over[:] = False
        self.level, self.message = OK, "waiting for joint states"
        self._key = None
        self.changed = True

    @property
    def idle(self) -> bool:
        """No collision or fault latched and no joint over its threshold (thresholds may be reloaded)."""
        return not (self.collision or self.fault or self.contact)

    # ------------------------------------------------------------------ one sample
    def index(self, names) -> np.ndarray | None:
        """Positions (n,) in `names` of the spec's joints 1..n, or None when the message lacks them."""
        key = tuple(names)
        idx = self._idx.get(key)
        if idx is None:
            if self.names is None:
                self.names = joint_map(key, self.n, self.spec_names, self.explicit)
            where = {s: i for i, s in enumerate(key)}
            idx = (np.array([where[s] for s in self.names], int)
                   if self.names is not None and all(s in where for s in self.names) else False)
            self._idx[key] = idx
        return None if idx is False else idx

    def feed(self, t, names, position, velocity, effort, desired=None) -> bool:
        """One JointState sample: stamp t (s), names, position (rad), velocity (rad/s, may be empty), effort
        (N m); desired: (q_des, qd_des, qdd_des) in spec order or None. True when the sample was used."""
        idx = self.index(names)
        if idx is None:
            self.counts["skipped_other_joints"] += 1
            return False
        m = len(names)
        eff = np.asarray(effort, float)
        if len(eff) != m:
            self.counts["skipped_no_effort"] += 1
            return False
        act = stamp_action(t, self.t_prev, self.gap_s)
        if act == "drop":
            self.counts["dropped_out_of_order"] += 1
            return False
        self.counts["samples"] += 1
        if self.fault is not None:
            return True
        if act == "restart":
            self.counts["restarts_after_gap"] += 1
            self.mon.reset()
        self.t_prev = self.t = t
        q = np.asarray(position, float)[idx]
        vel = np.asarray(velocity, float)
        qd = vel[idx] if len(vel) == m else None
        if desired is None:
            st = self.mon.update(t, q, qd, eff[idx])
        else:
            st = self.mon.update(t, q, qd, eff[idx], desired[0], desired[1], desired[2])
        if st.fault is not None:
            self.fault = dict(st.fault)
            self.contact = False
            self.over[:] = False
        else:
            self.contact, alarm = flags(st, self.mu, self.dev, self.over)
            self.thr[:] = st.threshold
            if st.detected_now and not self.collision:
                self.collision, self.t_collision = True, float(st.t_detect)
                self.collision_joints[:] = st.joints
        self._diagnose(st)
        return True

    def _diagnose(self, st) -> None:
        key = (self.fault is not None, self.collision, st.armed, self.over.tobytes())
        self.changed = key != self._key
        if not self.changed:
            return
        self._key = key
        if self.fault is not None:
            j = self.fault.get("joint")
            self.level = ERROR
            self.message = (f"fault: {self.fault['kind']}" + ("" if j is None else f" on joint {self.names[j - 1]}")
                            + f" at t = {self.fault['t_s']:.6f} s; the arm must stop; reset to resume")
        elif self.collision:
            self.level = ERROR
            self.message = (f"collision at t = {self.t_collision:.6f} s on joints "
                            f"{', '.join(self.joint_names(self.collision_joints))}; reset to resume")
        elif self.contact:
            self.level, self.message = WARN, f"contact: {', '.join(self.joint_names(self.over))} over threshold"
        elif not st.armed:
            self.level = OK
            a = self.options.arming
            self.message = (f"arming: the rule arms {self.options.arm_after_s:g} s after the first sample" if not a
                            else f"arming: at the unarmed level until quiet for {a['quiet_s']:g} s "
                                 f"(at most {a['max_s']:g} s after the first sample)")
        else:
            self.level, self.message = OK, "OK"

    def joint_names(self, mask) -> list[str]:
        return [self.names[i] for i in np.flatnonzero(mask)]

    def values(self) -> dict:
        """Key-value pairs for the diagnostic status (strings)."""
        out = {"detector": self.options.detector, "t": "" if self.t is None else f"{self.t:.6f}",
               "collision": str(self.collision).lower(), "contact": str(self.contact).lower(),
               "t_collision": "" if self.t_collision is None else f"{self.t_collision:.6f}",
               "collision_joints": ",".join(self.joint_names(self.collision_joints)) if self.names else "",
               "fault": "" if self.fault is None else str(self.fault["kind"]),
               "armed": str(bool(self.mon.status.armed)).lower(), "gap_s": f"{self.gap_s:g}"}
        out.update({k: str(v) for k, v in self.counts.items()})
        return out
