"""The true parameters read back from PyBullet equal the spec's (and the spec's plus a payload's)."""

from __future__ import annotations

import numpy as np
import pytest

from armguard.derive.spec import ROBOTS_DIR, load_spec
from armguard.sim.friction import Friction
from armguard.sim.plant import Plant
from armguard.sim.readback import inertial_params, true_base_params, true_params
from armguard.sim.urdf import Payload

ROBOTS = sorted(path.stem for path in ROBOTS_DIR.glob("*.toml"))
PAYLOAD = Payload(mass=2.0, com=(0.03, -0.02, 0.06), inertia=(4e-3, 3e-3, 5e-3, 3e-4, -2e-4, 1e-4))
TOL = 1e-9


def _runtime_model(robot):
    from armguard.runtime import load_model

    return load_model(robot)


def _with_payload(spec, payload):
    a = spec.params().copy()
    last = 12 * (spec.n - 1)
    a[last:last + 10] += payload.params()
    return a


@pytest.mark.parametrize("robot", ROBOTS)
def test_readback_equals_spec(robot):
    spec = load_spec(robot)
    with Plant(spec) as plant:
        got = true_params(plant)
    assert got.shape == (len(spec.param_names()),)
    np.testing.assert_allclose(got, spec.params(), rtol=0, atol=TOL)


@pytest.mark.parametrize("robot", ROBOTS)
def test_readback_with_payload_from_start(robot):
    spec = load_spec(robot)
    with Plant(spec, payload=PAYLOAD) as plant:
        np.testing.assert_allclose(true_params(plant), _with_payload(spec, PAYLOAD), rtol=0, atol=TOL)


def test_readback_payload_attached_mid_run_and_friction_scaling():
    spec = load_spec("arm3")
    pl = Payload(PAYLOAD.mass, PAYLOAD.com, PAYLOAD.inertia, attach_time=0.005)
    fr = Friction.from_spec(spec, scale_v=1.2, scale_c=0.8)
    with Plant(spec, payload=pl, friction=fr) as plant:
        expect = spec.params().reshape(spec.n, 12)
        expect[:, 10] *= 1.2
        expect[:, 11] *= 0.8
        np.testing.assert_allclose(true_params(plant), expect.reshape(-1), atol=TOL)
        for _ in range(4):
            plant.step(np.zeros(3))
        assert not plant.payload_attached
        np.testing.assert_allclose(inertial_params(plant), expect[:, :10], atol=TOL)
        plant.step(np.zeros(3))
        plant.step(np.zeros(3))
        assert plant.payload_attached
        with_pl = expect.copy()
        with_pl[-1, :10] += pl.params()
        np.testing.assert_allclose(true_params(plant), with_pl.reshape(-1), atol=TOL)


@pytest.mark.parametrize("robot", ROBOTS)
def test_base_params_via_runtime(robot):
    model = _runtime_model(robot)
    with Plant(robot) as plant:
        np.testing.assert_allclose(true_base_params(plant, model), model.nominal_base_params, rtol=1e-9, atol=1e-9)
    with Plant(robot, payload=PAYLOAD) as plant:
        spec = plant.spec
        np.testing.assert_allclose(true_base_params(plant, model), model.base_params(_with_payload(spec, PAYLOAD)),
                                   rtol=1e-9, atol=1e-9)
