"""External force events on a link: half-sine pulse, step, ramp(-and-hold).

A ForceEvent pushes on link ``link`` (1-based DH index) at ``point`` (m, in DH frame ``link``) along the
world unit vector ``direction`` with magnitude profile f(t) N:

    pulse: F sin(pi (t - start) / duration)        start <= t <= start + duration
    step:  F                                       start <= t <= start + duration (duration may be inf)
    ramp:  F (t - start) / duration                start <= t <= start + duration, then F for ``hold`` s

Applied with ``applyExternalForce`` (WORLD_FRAME; PyBullet clears external forces after each step, so it is
re-applied every physics substep), evaluated at the middle of the substep. The world point is computed
from the true q through the DH frames (``plant.frames()``). The event reports the force to the ground
truth as acting during the substep it was applied in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from armguard import validate as V
from armguard.errors import InputError

SHAPES = ("pulse", "step", "ramp")
_count = 0


def _auto_name(prefix: str) -> str:
    global _count
    _count += 1
    return f"{prefix}{_count}"


@dataclass
class ForceEvent:
    """An external force on one link; see the module docstring. Units N, s, m."""

    link: int
    magnitude: float
    direction: tuple[float, float, float] = (1.0, 0.0, 0.0)
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    start: float = 0.5
    duration: float = 0.1
    shape: str = "pulse"
    hold: float = 0.0
    name: str = ""
    is_event: bool = field(default=True, init=False)

    def __post_init__(self):
        """Validate (InputError naming the field, path 'ForceEvent'): units N, s, m."""
        where = f"ForceEvent {self.name}".strip()
        if self.shape not in SHAPES:
            raise InputError(where, "shape", f"must be one of {', '.join(SHAPES)}, got {self.shape!r}")
        V.integer(where, "link", self.link, 1)
        V.number(where, "magnitude", self.magnitude, unit="N")
        d = np.asarray(V.vector(where, "direction", self.direction, 3), dtype=float)
        norm = np.linalg.norm(d)
        if norm == 0:
            raise InputError(where, "direction", "must be non-zero")
        self._dir = d / norm
        self._point = np.asarray(V.vector(where, "point", self.point, 3, unit="m"), dtype=float)
        V.number(where, "start", self.start, 0.0, unit="s")
        if not (self.shape == "step" and self.duration == math.inf):
            V.number(where, "duration", self.duration, 0.0, lo_open=True, unit="s")
        V.number(where, "hold", self.hold, 0.0, unit="s")
        if not self.name:
            self.name = _auto_name(f"{self.shape}_")

    def profile(self, t: float) -> float:
        """Force magnitude at time t, N."""
        s = t - self.start
        if s < 0:
            return 0.0
        if self.shape == "pulse":
            return self.magnitude * math.sin(math.pi * s / self.duration) if s <= self.duration else 0.0
        if self.shape == "step":
            return self.magnitude if s <= self.duration else 0.0
        if s <= self.duration:
            return self.magnitude * s / self.duration
        return self.magnitude if s <= self.duration + self.hold else 0.0

    @property
    def end(self) -> float:
        """Time after which the event is over, s."""
        return self.start + self.duration + (self.hold if self.shape == "ramp" else 0.0)

    def attach(self, plant) -> None:
        if not 1 <= self.link <= plant.n:
            raise ValueError(f"link must be 1..{plant.n}, got {self.link}")

    def reset(self, plant) -> None:
        pass

    def world_point(self, plant) -> np.ndarray:
        """(3,) the application point in the world at the true q, m."""
        f = plant.frames()[self.link]
        return f[:3, :3] @ self._point + f[:3, 3]

    def apply(self, plant, t_start: float):
        """Apply this substep's force; returns (name, link, force (3,), point (3,)) or None."""
        mag = self.profile(t_start + 0.5 * plant.physics_dt)
        if mag == 0.0:
            return None
        force = mag * self._dir
        pt = self.world_point(plant)
        p.applyExternalForce(plant.body, self.link - 1, force.tolist(), pt.tolist(), p.WORLD_FRAME,
                             physicsClientId=plant.client)
        return (self.name, self.link, force, pt)


def pulse(link, magnitude, start, duration, direction=(1.0, 0.0, 0.0), point=(0.0, 0.0, 0.0), name=""):
    """A half-sine force pulse (peak magnitude N, duration s)."""
    return ForceEvent(link, magnitude, direction, point, start, duration, "pulse", name=name)


def step(link, magnitude, start, duration=math.inf, direction=(1.0, 0.0, 0.0), point=(0.0, 0.0, 0.0), name=""):
    """A constant force from start for duration s."""
    return ForceEvent(link, magnitude, direction, point, start, duration, "step", name=name)


def ramp(link, magnitude, start, duration, hold=0.0, direction=(1.0, 0.0, 0.0), point=(0.0, 0.0, 0.0),
         name=""):
    """A force rising linearly to magnitude over duration s, then held for hold s (the slow push)."""
    return ForceEvent(link, magnitude, direction, point, start, duration, "ramp", hold=hold, name=name)
