"""The inertia floor (runtime/control/consistency.py): H^(q) >= rho H_nom(q) after the projection, no move
when the estimate is consistent, no increase of the distance to any consistent parameter vector in the
law's metric, and the controller applies it in a run."""

import numpy as np
import pytest

from armguard.runtime.control.consistency import InertiaFloor
from armguard.runtime.model import load_model
from armguard.sim.perturb import perturbed_spec


def _gen_min(model, q, a):
    Li = np.linalg.inv(np.linalg.cholesky(model.H(q)))
    return np.linalg.eigvalsh(Li @ model.H(q, a) @ Li.T)[0]


def _indefinite(model, q, rng):
    """An estimate whose H^(q) is indefinite: the nominal one moved along a random inertial direction."""
    a0 = model.nominal_base_params.copy()
    for _ in range(200):
        d = rng.normal(size=model.p_b)
        d[model.friction_mask] = 0.0
        a = a0 + d * np.abs(a0).max() * 0.5
        if _gen_min(model, q, a) < 0.0:
            return a
    pytest.fail("no indefinite estimate drawn")


def _spd(rng, p):
    A = rng.normal(size=(p, p))
    return A @ A.T / p + 0.1 * np.eye(p)


@pytest.mark.parametrize("robot", ["arm3", "panda", "ur5"])
def test_projection_restores_the_floor_and_never_moves_away_from_a_consistent_plant(robot):
    model = load_model(robot)
    rng = np.random.default_rng(3)
    lim = model.spec.limits()
    fl = InertiaFloor(model, 0.5)
    for trial in range(5):
        q = rng.uniform(lim["q_min"], lim["q_max"])
        a = _indefinite(model, q, rng)
        P = _spd(rng, model.p_b)
        # perturbed plants (masses, moments +-25 %): each satisfies the floor, so it lies in the half-space
        plants = [model.base_params(perturbed_spec(model.spec, seed=100 * trial + s).params()) for s in range(4)]
        assert all(_gen_min(model, q, t) >= 0.5 for t in plants)
        Pi = np.linalg.inv(P)
        before = [(a - t) @ Pi @ (a - t) for t in plants]
        b = a.copy()
        steps = fl.project(b, q, P)
        assert steps >= 1
        assert _gen_min(model, q, b) >= 0.5 * (1 - 2e-6)
        after = [(b - t) @ Pi @ (b - t) for t in plants]
        assert all(x <= y * (1 + 1e-12) for x, y in zip(after, before))
        # the friction columns vanish at zero speed: with a diagonal gain friction entries stay put
        c = a.copy()
        fl.project(c, q, np.ones(model.p_b))
        np.testing.assert_array_equal(c[model.friction_mask], a[model.friction_mask])


def test_a_consistent_estimate_is_left_alone():
    model = load_model("panda")
    rng = np.random.default_rng(1)
    lim = model.spec.limits()
    fl = InertiaFloor(model, 0.5)
    a = model.nominal_base_params.copy()
    for _ in range(10):
        q = rng.uniform(lim["q_min"], lim["q_max"])
        b = a.copy()
        assert fl.project(b, q, _spd(rng, model.p_b)) == 0
        np.testing.assert_array_equal(b, a)


def test_a_non_finite_state_is_left_to_the_fail_safe():
    model = load_model("arm3")
    fl = InertiaFloor(model, 0.5)
    for q, bad in ((np.array([np.nan, 0.0, 0.0]), False), (np.zeros(3), True)):
        a = model.nominal_base_params.copy()
        if bad:
            a[0] = np.inf
        b = a.copy()
        assert fl.project(b, q, np.ones(model.p_b)) == 0
        np.testing.assert_array_equal(b, a)


@pytest.mark.parametrize("rho", [0.0, 1.0, -0.5, float("nan")])
def test_the_floor_refuses_a_rho_outside_0_1(rho):
    with pytest.raises(ValueError, match="rho"):
        InertiaFloor(load_model("arm3"), rho)


def test_the_controller_projects_an_indefinite_start_in_a_run():
    """arm3 started from an estimate with H^ indefinite on a task that never moves the waist: with the floor
    (the default) the estimate at the end of a 4 s run has H^ >= rho H_nom at the last pose; with the floor
    off it stays indefinite."""
    from armguard.runtime.scenarios.build import trajectory_for
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    model = load_model("arm3")
    # the waist held still (a path of the shoulder and elbow alone): nothing in the data corrects H_11
    pts = [[0.0, 0.2, 0.6], [0.0, -0.4, 1.2], [0.0, 0.3, 0.2], [0.0, -0.2, 0.9]]
    sc = load_scenario("converge").replace(duration=4.0, events=(), obstacles=(),
                                           trajectory={"kind": "repeat", "points": pts, "segment_time": 0.8})
    tr = trajectory_for(sc, model.spec)
    a0 = model.nominal_base_params.copy()
    names = model.base_param_names
    a0[names.index("YY1")] -= 0.6          # the waist's inertia: H_11 = YY1 + ..., nominal ~0.1 kg m^2
    assert min(_gen_min(model, q, a0) for q in tr.q[::100]) < 0.0
    ends = {}
    for floor in (0.5, 0.0):
        run = simulate(sc.replace(controller={"inertia_floor": floor}), model=model, a0=a0,
                       detector="none")
        ends[floor] = _gen_min(model, run.log["q"][-1], run.a_hat)
    assert ends[0.5] >= 0.5 - 1e-6
    assert ends[0.0] < 0.0
