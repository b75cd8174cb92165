"""The torque-controlled plant: one-step accelerations, friction, payload, clients, time, rendering."""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest

from armguard.derive.spec import ROBOTS_DIR, load_spec
from armguard.sim import reference
from armguard.sim.friction import Friction
from armguard.sim.plant import Plant
from armguard.sim.urdf import Payload

ROBOTS = sorted(path.stem for path in ROBOTS_DIR.glob("*.toml"))
PAYLOAD = Payload(mass=1.5, com=(0.02, -0.01, 0.05), inertia=(3e-3, 2e-3, 4e-3, 2e-4, -1e-4, 3e-4))


def _runtime_model(robot):
    from armguard.runtime import load_model

    return load_model(robot)


def _test_plant(robot, **kwargs):
    """A plant whose step is explicit at every test state: the largest control period in 1e-3, 1e-4,
    1e-5 s at which no joint is viscously stiff and the stiff-Coulomb band (see plant docstring) lies well
    below qd_max. arm3, planar2, panda: 1 ms; the light ur5 / puma560 wrists (no rotor inertia in the
    spec; H/Fv < 1 ms) need 0.1 ms."""
    spec = load_spec(robot)
    for dt in (1e-3, 1e-4, 1e-5):
        plant = Plant(spec, control_dt=dt, **kwargs)
        if np.all(1.5 * plant._v_implicit + 0.2 < spec.limits()["qd_max"]):
            return plant
        plant.close()
    raise AssertionError(f"{robot}: no control period makes the friction explicit")


def _states(plant, seed, k=20):
    """Random (q, qd, qdd) within the limits, every |qd_i| past the stiff-friction band (and 0.2 rad/s)."""
    spec = plant.spec
    rng = np.random.default_rng(seed)
    lim = spec.limits()
    floor = np.maximum(0.2, 1.5 * plant._v_implicit)
    for _ in range(k):
        speed = rng.uniform(floor, lim["qd_max"]) * rng.choice([-1.0, 1.0], spec.n)
        yield rng.uniform(lim["q_min"], lim["q_max"]), speed, rng.uniform(-5.0, 5.0, spec.n)


def _one_step_acc(plant, q, qd, tau):
    plant.reset(q, qd)
    plant.step(tau)
    return (plant.state()[1] - qd) / plant.control_dt


@pytest.mark.parametrize("robot", ROBOTS)
def test_one_step_acceleration_runtime_model(robot):
    """tau = ID(q, qd, qdd_des) with friction, one step -> (qd1 - qd0) / dt = qdd_des.

    PyBullet integrates semi-implicitly (qd += qdd h with qdd at the step's start), so the only error
    is rounding."""
    model = _runtime_model(robot)
    with _test_plant(robot) as plant:
        for q, qd, qdd in _states(plant, 10):
            assert not plant.implicit_joints(qd).any()
            tau = np.asarray(model.inverse_dynamics(q, qd, qdd, friction=True))
            np.testing.assert_allclose(_one_step_acc(plant, q, qd, tau), qdd, atol=1e-6)


@pytest.mark.parametrize("robot", ROBOTS)
def test_one_step_acceleration_reference(robot):
    with _test_plant(robot) as plant:
        for q, qd, qdd in _states(plant, 11, k=5):
            tau = reference.inverse_dynamics(plant.spec, q, qd, qdd, friction=True)
            np.testing.assert_allclose(_one_step_acc(plant, q, qd, tau), qdd, atol=1e-6)


@pytest.mark.parametrize("robot", ["planar2", "arm3", "panda"])
def test_one_millisecond_suffices(robot):
    """These arms need no finer step than the 1 kHz control period."""
    with _test_plant(robot) as plant:
        assert plant.control_dt == 1e-3


# The pure-Python reference dynamics make the 6- and 7-joint arms cost 3-4 s each: they run in `make test`;
# the fast subset keeps the two small arms.
_HOLD_SLOW = {"panda", "puma560", "ur5", "panda_with_hand"}


@pytest.mark.parametrize(
    "robot", [pytest.param(r, marks=pytest.mark.slow) if r in _HOLD_SLOW else r for r in ROBOTS])
def test_holding_still_is_stable(robot):
    """Gravity-compensated arm at rest with the smooth Coulomb friction: no chatter, no blow-up (the
    stiff-friction joints are integrated implicitly)."""
    with Plant(robot) as plant:
        q = np.linspace(-0.4, 0.4, plant.n)
        plant.reset(q)
        z = np.zeros(plant.n)
        speeds = []
        for k in range(300):
            tau = reference.inverse_dynamics(plant.spec, plant.state()[0], z, z)
            push = 1.5 * plant.friction.Fc + 0.05  # N m: breaks friction, so each joint crosses qd = 0
            tau = tau + (push * np.sin(2 * np.pi * 4.0 * plant.t) if k < 200 else 0.0)
            plant.step(tau)
            speeds.append(plant.state()[1])
        tail = np.array(speeds[250:])
        assert np.max(np.abs(speeds)) < 20.0  # bounded (explicit friction reached the 1000 rad/s clamp)
        def kinetic(k):
            qd = speeds[k]
            return 0.5 * qd @ reference.mass_matrix(plant.spec, plant.state()[0]) @ qd
        assert kinetic(299) <= kinetic(200) * 1.05 + 1e-9  # friction only dissipates (gravity compensated)
        flips = np.sum(np.diff(np.sign(np.round(tail, 9)), axis=0) != 0, axis=0)
        assert np.all(flips <= 2), flips  # no chatter


def test_friction_model_and_scaling():
    spec = load_spec("arm3")
    f = Friction.from_spec(spec, scale_v=2.0, scale_c=0.5)
    qd = np.array([0.3, -0.2, 1e-4])
    fv = np.array([lk.Fv for lk in spec.links])
    fc = np.array([lk.Fc for lk in spec.links])
    np.testing.assert_allclose(f.torque(qd), 2 * fv * qd + 0.5 * fc * np.tanh(qd / 0.01))
    s = Friction.from_spec(spec, stribeck=1.5, vs=0.05)
    np.testing.assert_allclose(s.torque(np.array([1e-3, 0.0, -10.0]))[[1, 2]], [0.0, -fv[2] * 10 - fc[2]],
                               atol=1e-9)
    plain = Friction.from_spec(spec)
    assert s.torque(np.array([0.03, 0, 0]))[0] > plain.torque(np.array([0.03, 0, 0]))[0] + 0.3 * fc[0]
    np.testing.assert_allclose(s.params(), plain.params())  # [Fv, Fc] stay the spec's
    # the plant applies it: with zero torque at rest on a gravity-free arm nothing moves; moving decelerates
    with Plant("planar2", friction=Friction.from_spec(load_spec("planar2"), scale_c=3.0)) as plant:
        q, qd = np.zeros(2), np.array([0.5, -0.5])
        acc = _one_step_acc(plant, q, qd, np.zeros(2))
        expect = reference.forward_dynamics(plant.spec, q, qd, -plant.friction.torque(qd))
        np.testing.assert_allclose(acc, expect, atol=1e-6)


def test_time_steps_substeps_and_reset():
    with Plant("arm3", control_dt=2e-3, physics_substeps=4) as plant:
        assert plant.physics_dt == pytest.approx(5e-4)
        plant.reset(np.array([0.1, 0.2, 0.3]))
        for _ in range(5):
            plant.step(np.zeros(3))
        assert plant.steps == 5 and plant.t == pytest.approx(0.01)
        assert len(plant.log.t) == 5
        plant.reset(np.array([0.1, 0.2, 0.3]), np.array([0.0, 0.1, 0.0]))
        assert plant.steps == 0 and plant.t == 0.0 and len(plant.log.t) == 0
        q, qd = plant.state()
        np.testing.assert_allclose(q, [0.1, 0.2, 0.3])
        np.testing.assert_allclose(qd, [0.0, 0.1, 0.0])


def test_plants_coexist():
    """Two plants in one process have separate physics clients and do not disturb each other."""
    tau = np.array([5.0, -3.0, 1.0])
    with Plant("arm3") as alone:
        alone.reset(np.array([0.2, 0.1, -0.3]))
        for _ in range(50):
            alone.step(tau)
        ref = alone.state()[0]
    a, b = Plant("arm3"), Plant("arm3", friction="none")
    try:
        assert a.client != b.client
        a.reset(np.array([0.2, 0.1, -0.3]))
        b.reset(np.array([-1.0, 0.5, 0.5]))
        for _ in range(50):
            a.step(tau)
            b.step(-tau)
        np.testing.assert_array_equal(a.state()[0], ref)
    finally:
        a.close()
        b.close()


def test_payload_attached_later_changes_the_dynamics():
    spec = load_spec("arm3")
    pl = Payload(PAYLOAD.mass, PAYLOAD.com, PAYLOAD.inertia, attach_time=0.01)
    extra = (pl.mass, pl.com, pl.inertia_matrix())
    q, qd, tau = np.array([0.3, -0.5, 0.8]), np.array([0.2, -0.4, 0.6]), np.array([10.0, 40.0, 10.0])
    with Plant(spec, payload=pl) as plant:
        acc0 = _one_step_acc(plant, q, qd, tau)
        assert not plant.payload_attached
        fr = plant.friction.torque(qd)
        np.testing.assert_allclose(acc0, reference.forward_dynamics(spec, q, qd, tau - fr), atol=1e-6)
        plant.reset(q, qd)
        for _ in range(10):
            plant.step(np.zeros(3))
        plant.reset(q, qd)
        plant.steps = 10  # jump the clock to the attach time
        plant.step(tau)
        assert plant.payload_attached
        acc1 = (plant.state()[1] - qd) / plant.control_dt
        np.testing.assert_allclose(acc1, reference.forward_dynamics(spec, q, qd, tau - fr, extra_last=extra),
                                   atol=1e-6)
        plant.reset(q, qd)
        assert not plant.payload_attached


def test_render_png(tmp_path):
    with Plant("arm3") as plant:
        plant.reset(np.array([0.3, -0.4, -1.0]))
        path = plant.render(tmp_path / "arm.png", width=160, height=120)
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 500
        from armguard.sim.render import snapshot
        img = snapshot(plant, width=64, height=48)
        assert img.shape == (48, 64, 3) and img.dtype == np.uint8 and img.std() > 0


@pytest.mark.skipif(bool(os.environ.get("DISPLAY")), reason="a display exists: would open a window")
def test_gui_without_display_falls_back_to_direct():
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        with Plant("planar2", gui=True) as plant:
            assert not plant.gui
    assert any("no display" in str(x.message) for x in w)
