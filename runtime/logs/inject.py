"""Semi-synthetic contacts on a recorded log: add the joint torques J_L(q)^T F of a contact force F at the
origin of link L's DH frame, in world direction x, y or z, to the logged torques over a time window.

This is the usual test of a detector on real noise: the torque a contact would need appears in the log
as it would in the motor torques of a stiff position loop (the arm's motion itself is not changed).
The geometric Jacobian comes from the DH spec in numpy (sim.kinematics: tau_j = z_j . ((p - o_j) x F),
joints j <= L). Units: N, N m, s; link L is 1-based.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from armguard.errors import InputError
from armguard.sim.kinematics import forward_kinematics, joint_axes, joint_torque_of_force

DIRECTIONS = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0),
              "-x": (-1.0, 0.0, 0.0), "-y": (0.0, -1.0, 0.0), "-z": (0.0, 0.0, -1.0)}


@dataclass(frozen=True)
class Injection:
    link: int                 # 1-based
    force: float              # N
    start: float              # s, on the log's clock
    duration: float           # s
    direction: str = "x"      # world x | y | z (or -x, -y, -z)

    def window(self, t):
        return (t >= self.start) & (t < self.start + self.duration)

    def as_dict(self) -> dict:
        return {"link": self.link, "force_N": self.force, "start": self.start, "duration": self.duration,
                "direction": self.direction}


def parse_injection(text: str, n: int, where="--inject") -> Injection:
    """'link=L,force=N,start=S,duration=D,direction=x|y|z' -> Injection (InputError naming the field)."""
    fields = {}
    for part in filter(None, (p.strip() for p in text.split(","))):
        m = re.fullmatch(r"(\w+)=(.+)", part)
        if not m:
            raise InputError(where, text, f"'{part}' is not key=value")
        fields[m.group(1)] = m.group(2).strip()
    known = {"link", "force", "start", "duration", "direction"}
    for k in fields:
        if k not in known:
            raise InputError(where, k, f"unknown (allowed: {', '.join(sorted(known))})")
    for k in ("link", "force", "start"):
        if k not in fields:
            raise InputError(where, k, "missing")
    try:
        link = int(fields["link"])
        force, start = float(fields["force"]), float(fields["start"])
        duration = float(fields.get("duration", 0.2))
    except ValueError as e:
        raise InputError(where, text, f"not a number: {e}") from None
    if not 1 <= link <= n:
        raise InputError(where, "link", f"must be in 1..{n}, got {link}")
    if not (np.isfinite(force) and np.isfinite(start) and np.isfinite(duration)) or duration <= 0 or start < 0:
        raise InputError(where, "start/duration/force", "finite, start >= 0 and duration > 0 needed")
    if abs(force) > 1e4:
        raise InputError(where, "force", f"beyond 10 kN: {force}")
    d = fields.get("direction", "x")
    if d not in DIRECTIONS:
        raise InputError(where, "direction", f"must be x, y or z (or -x, -y, -z), got {d!r}")
    return Injection(link=link, force=force, start=start, duration=duration, direction=d)


def contact_torque(spec, q, link: int, force_vec) -> np.ndarray:
    """(n,) J_L(q)^T F for a force (3,) N at the origin of DH frame `link` (1-based) at q (n,) rad."""
    frames = forward_kinematics(spec, q)
    origins, dirs = joint_axes(spec, frames)
    return joint_torque_of_force(origins, dirs, link, frames[link][:3, 3], force_vec)


def inject(log, spec, injections) -> tuple[np.ndarray, np.ndarray]:
    """(tau (N, n) with the contacts added, tau_ext (N, n) the added torques). The log is not changed."""
    tau_ext = np.zeros_like(log.tau)
    for inj in injections:
        F = inj.force * np.asarray(DIRECTIONS[inj.direction])
        for k in np.flatnonzero(inj.window(log.t)):
            tau_ext[k] += contact_torque(spec, log.q[k], inj.link, F)
    return log.tau + tau_ext, tau_ext
