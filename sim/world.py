"""Obstacles in the arm's workspace: a paper cup on a stand, a rigid wall, a soft (body-like) object, fixed or
free-standing (free to recoil: FreeObject).

Each obstacle is added with ``plant.add(obstacle)`` and reports what it does to the arm to the plant's
ground truth as (name, link (1-based), force on the arm (3,) N, world point (3,) m).

Rigid obstacles (the wall, the cup's stand) use PyBullet's own contacts, read after each substep with
``getContactPoints``: force on the arm = normalForce * contactNormalOnB + the two lateral friction forces
(the normal on B points from the obstacle towards the arm).

Compliant obstacles (the cup, soft objects) use an explicit penalty contact instead of PyBullet's
``contactStiffness``: measured here, PyBullet applies that stiffness per manifold point (a box resting
on 4 points sank Mg / (4 k)), so the force-travel rate of a capsule on a cup would jump between k and 4k
as points come and go, and a cup standing on a stand would be two such springs in series. Instead the
native arm-obstacle collision is switched off and, before each substep, ``getClosestPoints`` gives the
penetration depth delta (m) of each arm link into the obstacle; the force

    F = max(0, k delta + c d(delta)/dt) along the contact normal          (k N/m, c N s/m)

is applied to the arm link with ``applyExternalForce`` (and the opposite force to the obstacle if it can
move). So the force rises over millimetres at exactly k, as a real cup's or a body region's does.
The penalty contact is frictionless. Stability of the explicit spring needs k h^2 / m_eff << 1 (skull,
150 N/mm, 1 kg, h = 1 ms: 0.15).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pybullet as p

# the demo's placement lives beside the cup (no PyBullet there: the scenario loader validates with it)
from armguard.sim.cup_placement import CupPlacement, cup_placement, default_cup_placement  # noqa: F401

# ISO/TS 15066:2016 Annex A, Table A.2: effective spring constants of body regions, N/mm
# (also in Behrens et al., Front. Robot. AI 8:667818, 2022, which reviews the data behind it).
ISO_TS_15066_K = {
    "skull": 150.0, "face": 75.0, "neck": 50.0, "back": 35.0, "chest": 25.0, "belly": 10.0,
    "pelvis": 25.0, "upper_arm": 30.0, "lower_arm": 40.0, "hand": 75.0, "thigh": 50.0, "lower_leg": 60.0,
}

# ISO/TS 15066:2016 Annex A, Table A.3: effective masses of body regions for transient contact, kg.
ISO_TS_15066_MASS = {
    "skull": 4.4, "face": 4.4, "neck": 1.2, "back": 40.0, "chest": 40.0, "belly": 40.0, "pelvis": 40.0,
    "upper_arm": 3.0, "lower_arm": 2.0, "hand": 0.6, "thigh": 75.0, "lower_leg": 75.0,
}

# Crush force of an empty single-wall paper cup, N. A side-wall crush test (platen moved across the
# cup at constant speed, peak force recorded) gives 12-15 N for 180 g/m^2 board, 18-22 N for 230 g/m^2
# (the usual drink cup) and 24-30 N for 280 g/m^2 (zhibeichang.com, "纸杯的侧壁厚度决定了什么?强度实验结果",
# 2025-11-07). We take the 230 g/m^2 value, 20 N: an arm presses the rim or side wall, not a flat
# platen on the whole rim, so the lateral figure is the relevant (and the conservative) one.
CUP_CRUSH_FORCE = 20.0
# Effective stiffness of the cup between the arm and its stand, N/m: chosen so that the crush force
# is reached after ~8 mm of travel (2.5 N/mm), as a cup wall gives way over millimetres.
CUP_STIFFNESS = 2500.0


def _robot_links(plant) -> range:
    return range(-1, p.getNumJoints(plant.body, physicsClientId=plant.client))


def _dh_link(plant, pb_link: int) -> int:
    """PyBullet link index -> 1-based DH link (base -> 0; the payload link counts as the last link)."""
    return min(pb_link + 1, plant.n)


def _contacts(plant, body: int, name: str) -> list:
    """Native contacts between the arm and body: [(name, link, force on arm (3,) N, point (3,) m)]."""
    out = []
    for c in p.getContactPoints(bodyA=plant.body, bodyB=body, physicsClientId=plant.client):
        link = _dh_link(plant, c[3])
        if c[9] <= 0.0 or link == 0:
            continue
        f = c[9] * np.asarray(c[7]) + c[10] * np.asarray(c[11]) + c[12] * np.asarray(c[13])
        out.append((name, link, f, np.asarray(c[5])))
    return out


def _force_sum(contribs) -> float:
    return float(np.linalg.norm(np.sum([c[2] for c in contribs], axis=0))) if contribs else 0.0


class _Penalty:
    """Explicit spring-damper contact between the arm and one obstacle body (see the module docstring)."""

    def __init__(self, plant, body: int, stiffness: float, damping: float, movable: bool):
        self.plant, self.body, self.k, self.c, self.movable = plant, body, stiffness, damping, movable
        self.enable(True)

    def enable(self, on: bool) -> None:
        """Switch the penalty force on or off; the native collision with the arm stays off either way."""
        for link in _robot_links(self.plant):
            p.setCollisionFilterPair(self.plant.body, self.body, link, -1, 0, physicsClientId=self.plant.client)
        self.on = on
        self.depth: dict = {}

    def apply(self, name: str) -> list:
        """Compute and apply this substep's forces; returns the ground-truth contributions."""
        if not self.on:
            return []
        plant, cid = self.plant, {"physicsClientId": self.plant.client}
        out, depth = [], {}
        for c in p.getClosestPoints(plant.body, self.body, 0.0, **cid):
            d = -c[8]
            link = _dh_link(plant, c[3])
            if d <= 0.0 or link == 0:
                continue
            key = (c[3], c[4])
            rate = (d - self.depth.get(key, 0.0)) / plant.physics_dt
            depth[key] = d
            mag = max(0.0, self.k * d + self.c * rate)
            if mag == 0.0:
                continue
            f = mag * np.asarray(c[7])
            pa = np.asarray(c[5])
            p.applyExternalForce(plant.body, c[3], f.tolist(), pa.tolist(), p.WORLD_FRAME, **cid)
            if self.movable:
                p.applyExternalForce(self.body, c[4], (-f).tolist(), list(c[6]), p.WORLD_FRAME, **cid)
            out.append((name, link, f, pa))
        self.depth = depth
        return out


@dataclass
class PaperCup:
    """A ~10 g paper cup standing on a fixed rigid stand (box) whose top is at z = stand_top (m, world).

    position: (x, y) of the cup axis, m. The cup is a free cylinder (radius, height m; thin-walled
    inertia) resting on the stand with PyBullet's rigid contact; towards the arm it is a penalty contact
    of ``stiffness`` N/m and ``damping`` N s/m. ``crushed`` once that force exceeds ``crush_force`` N;
    with collapse=True the cup then stops resisting, as a crushed cup does.
    """

    position: tuple[float, float]
    stand_top: float
    height: float = 0.09
    radius: float = 0.035
    mass: float = 0.010
    crush_force: float = CUP_CRUSH_FORCE
    stiffness: float = CUP_STIFFNESS
    damping: float = 5.0
    friction: float = 0.5
    stand_half: tuple[float, float] = (0.08, 0.08)
    collapse: bool = True
    name: str = "cup"
    peak_force: float = field(default=0.0, init=False)
    crushed: bool = field(default=False, init=False)
    crush_time: float | None = field(default=None, init=False)

    def attach(self, plant) -> None:
        cid = {"physicsClientId": plant.client}
        x, y = self.position
        hx, hy = self.stand_half
        hz = 0.5 * self.stand_top
        box = p.createCollisionShape(p.GEOM_BOX, halfExtents=[hx, hy, hz], **cid)
        vbox = p.createVisualShape(p.GEOM_BOX, halfExtents=[hx, hy, hz], rgbaColor=[0.45, 0.3, 0.2, 1], **cid)
        self.stand = p.createMultiBody(0.0, box, vbox, [x, y, hz], **cid)
        cyl = p.createCollisionShape(p.GEOM_CYLINDER, radius=self.radius, height=self.height, **cid)
        vcyl = p.createVisualShape(p.GEOM_CYLINDER, radius=self.radius, length=self.height,
                                   rgbaColor=[0.95, 0.95, 0.92, 1], **cid)
        self._home = [x, y, self.stand_top + 0.5 * self.height]
        self.body = p.createMultiBody(self.mass, cyl, vcyl, self._home, **cid)
        p.changeDynamics(self.body, -1, lateralFriction=self.friction, linearDamping=0.0, angularDamping=0.0,
                         activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, **cid)
        p.changeDynamics(self.stand, -1, lateralFriction=self.friction, **cid)
        self._plant = plant
        self._contact = _Penalty(plant, self.body, self.stiffness, self.damping, movable=True)
        self.reset(plant)

    def reset(self, plant) -> None:
        cid = {"physicsClientId": plant.client}
        r, h, m = self.radius, self.height, self.mass
        p.setCollisionFilterGroupMask(self.body, -1, 1, -1, **cid)
        p.changeDynamics(self.body, -1, mass=m, localInertiaDiagonal=[m * (r * r / 2 + h * h / 12)] * 2 + [m * r * r],
                         **cid)
        p.resetBasePositionAndOrientation(self.body, self._home, [0, 0, 0, 1], **cid)
        p.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0], **cid)
        self._contact.enable(True)
        self.peak_force, self.crushed, self.crush_time = 0.0, False, None

    def rebind(self, plant) -> None:
        """The arm was reloaded (payload attach): switch its native collisions with the cup off again."""
        self._contact.enable(self._contact.on)

    def before_substep(self, plant, t_start: float) -> list:
        out = self._contact.apply(self.name)
        f = _force_sum(out)
        self.peak_force = max(self.peak_force, f)
        if not self.crushed and f > self.crush_force:
            self.crushed, self.crush_time = True, t_start
            if self.collapse:
                self._crumple(plant)
        return out

    def _crumple(self, plant) -> None:
        """The crushed cup stops resisting and stays where it is (static, touching nothing): a 10 g
        rigid body pressed by 20 N into a rigid stand would otherwise be shot off when the force goes."""
        cid = {"physicsClientId": plant.client}
        self._contact.enable(False)
        p.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0], **cid)
        p.changeDynamics(self.body, -1, mass=0.0, **cid)
        p.setCollisionFilterGroupMask(self.body, -1, 0, 0, **cid)

    def after_substep(self, plant, t_start: float) -> list:
        return _contacts(plant, self.stand, self.name)

    def displacement(self) -> float:
        """Distance the cup has moved from where it stood, m."""
        pos, _ = p.getBasePositionAndOrientation(self.body, physicsClientId=self._plant.client)
        return float(np.linalg.norm(np.asarray(pos) - np.asarray(self._home)))

    def outcome(self) -> dict:
        """{'crushed': bool, 'peak_force': N, 'crush_force': N, 'crush_time': s or None, 'displacement': m}."""
        return {"crushed": self.crushed, "peak_force": self.peak_force, "crush_force": self.crush_force,
                "crush_time": self.crush_time, "displacement": self.displacement()}


@dataclass
class RigidWall:
    """A fixed rigid box: center (3,) m, half_extents (3,) m, yaw rad about world z; PyBullet contacts."""

    center: tuple[float, float, float]
    half_extents: tuple[float, float, float]
    yaw: float = 0.0
    name: str = "wall"
    colour: tuple = (0.6, 0.6, 0.65, 1.0)
    peak_force: float = field(default=0.0, init=False)

    def _make(self, plant) -> int:
        cid = {"physicsClientId": plant.client}
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(self.half_extents), **cid)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=list(self.half_extents), rgbaColor=list(self.colour),
                                  **cid)
        orn = p.getQuaternionFromEuler([0.0, 0.0, self.yaw])
        return p.createMultiBody(0.0, shape, vis, list(self.center), orn, **cid)

    def attach(self, plant) -> None:
        self.body = self._make(plant)

    def reset(self, plant) -> None:
        self.peak_force = 0.0

    def after_substep(self, plant, t_start: float) -> list:
        out = _contacts(plant, self.body, self.name)
        self.peak_force = max(self.peak_force, _force_sum(out))
        return out


@dataclass
class SoftObject(RigidWall):
    """A fixed box with penalty contact of stiffness N/m and damping N s/m, e.g. a human body region."""

    stiffness: float = 25e3
    damping: float = 30.0
    name: str = "soft"
    colour: tuple = (0.9, 0.7, 0.6, 1.0)

    @classmethod
    def body_region(cls, region: str, center, half_extents=(0.05, 0.05, 0.05), damping: float = 30.0,
                    name: str = "") -> SoftObject:
        """A SoftObject with the ISO/TS 15066 effective spring constant of region (see ISO_TS_15066_K)."""
        k = ISO_TS_15066_K[region] * 1e3
        return cls(center=tuple(center), half_extents=tuple(half_extents), stiffness=k, damping=damping,
                   name=name or region)

    def attach(self, plant) -> None:
        self.body = self._make(plant)
        self._contact = _Penalty(plant, self.body, self.stiffness, self.damping, movable=False)

    def reset(self, plant) -> None:
        self.peak_force = 0.0
        self._contact.enable(True)

    def rebind(self, plant) -> None:
        """The arm was reloaded (payload attach): switch its native collisions with the object off again."""
        self._contact.enable(self._contact.on)

    def before_substep(self, plant, t_start: float) -> list:
        out = self._contact.apply(self.name)
        self.peak_force = max(self.peak_force, _force_sum(out))
        return out

    def after_substep(self, plant, t_start: float) -> list:
        return []


@dataclass
class FreeObject(SoftObject):
    """A free-standing (unsupported, free to recoil) box of ``mass`` kg with a penalty contact of stiffness N/m:
    ISO/TS 15066's transient-contact model of a body region (effective mass and spring constant, Annex A).

    Gravity on it is cancelled each substep (it hangs in the air, like a hand held there: an arm's own muscles
    do that); once hit it moves off freely (no damping, no support), so the force on the arm is the transient
    of the two-body impact. mass: default ISO_TS_15066_MASS['hand'] (0.6 kg).
    """

    mass: float = 0.6
    name: str = "free"

    @classmethod
    def body_region(cls, region: str, center, half_extents=(0.05, 0.05, 0.05), damping: float = 30.0,
                    name: str = "", mass: float | None = None) -> FreeObject:
        """A FreeObject with the ISO/TS 15066 spring constant and effective mass of region."""
        return cls(center=tuple(center), half_extents=tuple(half_extents), stiffness=ISO_TS_15066_K[region] * 1e3,
                   damping=damping, name=name or region,
                   mass=ISO_TS_15066_MASS[region] if mass is None else float(mass))

    def _make(self, plant) -> int:
        cid = {"physicsClientId": plant.client}
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(self.half_extents), **cid)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=list(self.half_extents), rgbaColor=list(self.colour),
                                  **cid)
        body = p.createMultiBody(self.mass, shape, vis, list(self.center), **cid)
        p.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0,
                         activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, **cid)
        return body

    def attach(self, plant) -> None:
        self.body = self._make(plant)
        self._plant = plant
        self._contact = _Penalty(plant, self.body, self.stiffness, self.damping, movable=True)
        self._g = [0.0, 0.0, self.mass * 9.81]

    def reset(self, plant) -> None:
        cid = {"physicsClientId": plant.client}
        p.resetBasePositionAndOrientation(self.body, list(self.center), [0, 0, 0, 1], **cid)
        p.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0], **cid)
        super().reset(plant)

    def before_substep(self, plant, t_start: float) -> list:
        cid = {"physicsClientId": plant.client}
        pos, _ = p.getBasePositionAndOrientation(self.body, **cid)
        p.applyExternalForce(self.body, -1, self._g, list(pos), p.WORLD_FRAME, **cid)
        return super().before_substep(plant, t_start)

    def displacement(self) -> float:
        """Distance the object has moved from where it stood, m."""
        pos, _ = p.getBasePositionAndOrientation(self.body, physicsClientId=self._plant.client)
        return float(np.linalg.norm(np.asarray(pos) - np.asarray(self.center)))

    def outcome(self) -> dict:
        return {"peak_force": self.peak_force, "displacement": self.displacement(), "mass": self.mass}
