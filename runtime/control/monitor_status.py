"""What `Monitor.update` returns: the Status of the last sample (one object, reused every call).

Units: s, N m; joint masks are (n,) bool.
"""

from __future__ import annotations

import numpy as np


class Status:
    """What one update returns (the same object every call; arrays are the monitor's buffers)."""

    __slots__ = ("t", "alarm", "active", "detected_now", "t_detect", "joints", "residual", "threshold",
                 "fault", "freeze", "suspicious", "r_mom", "noise_gain", "armed", "contact", "contact_joints",
                 "payload_kg", "payload_changes", "estimate")

    def __init__(self, n):
        self.t = 0.0
        self.alarm = False                 # latched: a collision was declared at or before this sample
        self.active = False                # the persistence condition holds at this sample (not latched)
        self.detected_now = False          # this sample declared the collision
        self.t_detect = None               # stamp of the detecting sample, s
        self.joints = np.zeros(n, bool)    # joints over threshold at detection (then latched)
        self.residual = np.zeros(n)        # N m
        self.threshold = np.zeros(n)       # N m about mu (k sigma scale + band)
        self.fault = None                  # None or {"kind", "joint" (1-based or None), "t_s"}
        self.freeze = False                # adaptation should be frozen for the next step
        self.suspicious = False
        self.r_mom = None                  # momentum residual alongside (also_momentum)
        self.noise_gain = None             # K_D + Lambda diag H^(q), N m s/rad (when tracked)
        self.armed = False
        self.contact = False               # the contact level holds at this sample (not latched; None: no level)
        self.contact_joints = np.zeros(n, bool)
        self.payload_kg = None             # kg: the payload watch's fit when it judged this sample a load change
        self.payload_changes = 0           # changes the payload watch started to follow (Monitor.load_changes: kept)
        self.estimate = None               # (p_b,) once it takes a change for a load: the estimate the controller holds

    def as_dict(self) -> dict:
        return {"t": self.t, "alarm": self.alarm, "active": self.active, "t_detect": self.t_detect,
                "contact": self.contact, "contact_joints": (np.flatnonzero(self.contact_joints) + 1).tolist(),
                "joints": (np.flatnonzero(self.joints) + 1).tolist(), "residual": self.residual.tolist(),
                "threshold": self.threshold.tolist(), "fault": self.fault, "freeze": self.freeze,
                "payload_kg": self.payload_kg}
