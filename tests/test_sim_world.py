"""Obstacles: the paper cup (crushed without detection, spared with an instant stop), walls, soft objects."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from armguard.sim.kinematics import forward_kinematics
from armguard.sim.plant import Plant
from armguard.sim.world import (
    CUP_CRUSH_FORCE,
    ISO_TS_15066_K,
    PaperCup,
    RigidWall,
    SoftObject,
    default_cup_placement,
)

T_SWEEP = 2.0  # s, minimum-jerk sweep from q_start to q_end
KP = np.array([800.0, 800.0, 400.0])  # N m/rad
KD = np.array([80.0, 80.0, 40.0])     # N m s/rad


def _min_jerk(q0, q1, t, duration):
    s = min(max(t / duration, 0.0), 1.0)
    pos = q0 + (10 * s**3 - 15 * s**4 + 6 * s**5) * (q1 - q0)
    return pos, (30 * s**2 - 60 * s**3 + 30 * s**4) / duration * (q1 - q0)


def _pd_gravity(plant, q_des, qd_des):
    """Joint PD + gravity compensation from PyBullet's own inverse dynamics (no payload here)."""
    q, qd = plant.state()
    z = [0.0] * plant.n
    g = np.array(p.calculateInverseDynamics(plant.body, q.tolist(), z, z, physicsClientId=plant.client))
    return g + KP * (q_des - q) + KD * (qd_des - qd)


def _sweep(plant, placement, stop_on_contact=False, seconds=2.6):
    q0, q1 = np.array(placement.q_start), np.array(placement.q_end)
    plant.reset(q0)
    hold = None
    while plant.t < seconds:
        if stop_on_contact and hold is None and plant.log.in_contact:
            hold = plant.state()[0]  # an ideal, instant detector: stop where the arm is
        q_des, qd_des = (hold, np.zeros(plant.n)) if hold is not None else _min_jerk(q0, q1, plant.t, T_SWEEP)
        plant.step(_pd_gravity(plant, q_des, qd_des))


def test_default_cup_placement_geometry():
    with Plant("arm3") as plant:
        pl = default_cup_placement(plant.spec)
        fr = forward_kinematics(plant.spec, pl.q_touch)
        elbow, wrist = fr[2][:3, 3], fr[3][:3, 3]
        assert abs(elbow[2] - wrist[2]) < 1e-9  # forearm horizontal at the touch
        assert pl.stand_top + 0.09 == pytest.approx(elbow[2] - 0.04)  # cup top = forearm underside
        assert elbow[0] < pl.position[0] < wrist[0]
        assert pl.q_start[2] > pl.q_touch[2] > pl.q_end[2]  # the sweep passes through the touch
    with pytest.raises(ValueError):
        default_cup_placement(type("S", (), {"name": "planar2"})())


def test_cup_crushed_without_detection():
    with Plant("arm3") as plant:
        placement = default_cup_placement(plant.spec)
        cup = plant.add(placement.cup())
        _sweep(plant, placement)
        out = cup.outcome()
        assert out["crushed"] and out["peak_force"] > CUP_CRUSH_FORCE
        assert plant.log.first_link["cup"] == 3
        t_touch = plant.log.first_contact["cup"]
        assert 0.5 < t_touch < out["crush_time"] < T_SWEEP
        # the force rises over millimetres: ~crush_force / stiffness = 8 mm of travel takes tens of ms
        assert out["crush_time"] - t_touch > 0.02
        assert out["displacement"] < 0.01
        # after the crush the cup no longer pushes on the arm (the sweep goes on down towards its stand)
        assert cup._contact.apply(cup.name) == []


def test_cup_spared_by_an_instant_stop():
    with Plant("arm3") as plant:
        placement = default_cup_placement(plant.spec)
        cup = plant.add(placement.cup())
        _sweep(plant, placement, stop_on_contact=True)
        out = cup.outcome()
        assert not out["crushed"] and 0.0 < out["peak_force"] < CUP_CRUSH_FORCE


def test_cup_force_travel_is_the_set_stiffness():
    """Press the horizontal forearm 3 mm into the cup top, no damping: F = k * 3 mm exactly."""
    with Plant("arm3") as plant:
        placement = default_cup_placement(plant.spec)
        cup = plant.add(placement.cup(damping=0.0, stiffness=2500.0))
        q = np.array(placement.q_touch)
        # lower the whole forearm 3 mm by tilting the upper arm: elbow height z = 0.317 + 0.45 cos(q2)
        z_e = 0.317 + 0.45 * np.cos(q[1]) - 0.003
        q[1] = -np.arccos((z_e - 0.317) / 0.45)
        q[2] = -np.pi / 2 - q[1]
        plant.reset(q)
        z = [0.0] * 3
        plant.step(p.calculateInverseDynamics(plant.body, q.tolist(), z, z, physicsClientId=plant.client))
        assert cup.peak_force == pytest.approx(2500.0 * 0.003, rel=1e-3)


def test_rigid_wall_contact_logged():
    with Plant("arm3") as plant:
        # a wall in front of the arm at x = 0.6 m; the straight-up arm swings forward into it
        wall = plant.add(RigidWall(center=(0.75, 0.0, 0.8), half_extents=(0.1, 0.5, 0.5)))
        plant.reset(np.array([0.0, 0.0, 0.0]))
        q0, q1 = np.zeros(3), np.array([0.0, -0.9, 0.0])
        while plant.t < 1.0:
            plant.step(_pd_gravity(plant, *_min_jerk(q0, q1, plant.t, 0.8)))
        assert plant.log.first_contact["wall"] is not None
        assert plant.log.first_link["wall"] == 3
        assert wall.peak_force > 10.0
        assert plant.state()[0][1] > -0.9 + 0.05  # the wall stopped it


def test_soft_object_iso_regions():
    assert ISO_TS_15066_K["hand"] == 75.0 and ISO_TS_15066_K["chest"] == 25.0
    hand = SoftObject.body_region("hand", center=(0.0, 0.0, 0.0))
    assert hand.stiffness == 75e3 and hand.name == "hand"
    with Plant("arm3") as plant:
        q = np.array([0.0, -0.4, -np.pi / 2 + 0.4])
        fr = forward_kinematics(plant.spec, q)
        elbow, wrist = fr[2][:3, 3], fr[3][:3, 3]
        mid = 0.5 * (elbow + wrist)
        # chest-like block whose top is 2 mm above the forearm's underside
        top = elbow[2] - 0.04 + 0.002
        soft = plant.add(SoftObject(center=(mid[0], 0.0, top - 0.05), half_extents=(0.05, 0.05, 0.05),
                                    stiffness=25e3, damping=0.0, name="chest"))
        plant.reset(q)
        z = [0.0] * 3
        plant.step(p.calculateInverseDynamics(plant.body, q.tolist(), z, z, physicsClientId=plant.client))
        assert soft.peak_force == pytest.approx(25e3 * 0.002, rel=1e-3)
        assert plant.log.first_link["chest"] == 3
        plant.step(np.zeros(3))  # the spring pushes the arm up: the force is in the log's tau_ext
        assert plant.log.tau_ext[-1][2] != 0.0


def test_cup_reset_restores_it():
    with Plant("arm3") as plant:
        placement = default_cup_placement(plant.spec)
        cup = plant.add(PaperCup(position=placement.position, stand_top=placement.stand_top))
        _sweep(plant, placement, seconds=1.6)
        assert cup.crushed
        plant.reset(np.array(placement.q_start))
        assert not cup.crushed and cup.peak_force == 0.0 and cup.displacement() < 1e-9
        assert plant.log.first_contact["cup"] is None
