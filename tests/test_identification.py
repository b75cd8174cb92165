"""The method is never told the answer; identification converges on every shipped arm.

- no-truth setup: changing the plant (perturbation seed, or a plant spec of its own) changes nothing the
  method computes: a0, K_D, Lambda, Gamma^-1, the composite gain and the trajectory;
- the default plant is the nominal spec perturbed physically (valid inertias) and differs from it;
- a plant spec with other kinematics is refused (exit 2);
- convergence on every shipped robot: short runs (fixed seeds), the error against the PyBullet read-back
  at least halves; loose bounds for the short time (60 s figures: studies/measure_identification.py);
- not converged -> `armguard calibrate` exits 3 and writes no thresholds.
"""

import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.derive.spec import ROBOTS_DIR, _check_inertia, load_spec
from armguard.runtime import load_model
from armguard.runtime.scenarios.build import nominal_base_params, setup_of
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate
from armguard.sim.perturb import check_same_kinematics, perturbed_spec
from support import ROBOTS

PLANTS = ROBOTS_DIR / "plants"


def _setup(robot, plant):
    m = load_model(robot)
    sc = load_scenario("identify", robot_override=robot).replace(duration=5.0, plant=plant,
                                                                  trajectory={"candidates": 2})
    return m, setup_of(sc, m)


@pytest.mark.parametrize("robot", ["arm3", pytest.param("panda", marks=pytest.mark.slow)])
def test_setup_does_not_see_the_plant(robot):
    own = {"arm3": "arm3_as_built.toml", "panda": "panda_with_hand.toml"}[robot]
    m, ref = _setup(robot, {})
    for plant in ({"seed": 7}, {"perturb": False}, {"spec": str(PLANTS / own)}):
        _, other = _setup(robot, plant)
        assert other.keys() == ref.keys()
        for key in ref:
            assert np.array_equal(np.asarray(other[key]), np.asarray(ref[key])), (plant, key)
    assert np.allclose(ref["a0"], nominal_base_params(m))
    truth = m.base_params(perturbed_spec(m.spec).params())
    assert np.linalg.norm(truth - ref["a0"]) / np.linalg.norm(truth) > 0.05   # the start is not the answer


def test_perturbed_plant_is_physical_and_seeded():
    for robot in ROBOTS:
        nom = load_spec(robot)
        a, b, c = perturbed_spec(nom, 1), perturbed_spec(nom, 1), perturbed_spec(nom, 2)
        assert a.links == b.links and a.links != c.links
        check_same_kinematics(nom, a)
        for ln, lp in zip(nom.links, a.links):
            assert 0.74 * ln.mass <= lp.mass <= 1.26 * ln.mass
            assert np.abs(np.subtract(lp.com, ln.com)).max() <= 0.02 + 1e-12
            _check_inertia("x", "inertia", lp.inertia)          # PD and triangle inequality
            assert lp.Fv >= 0 and lp.Fc >= 0


def test_plant_with_other_kinematics_is_refused(tmp_path, capsys):
    src = (ROBOTS_DIR / "arm3.toml").read_text().replace("a = 0.45", "a = 0.47", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(src)
    with pytest.raises(Exception) as ei:
        check_same_kinematics(load_spec("arm3"), load_spec(bad))
    assert getattr(ei.value, "exit_code", None) == 2 and "a" in str(ei.value)
    assert main(["run", "arm3", "--scenario", "converge", "--plant", str(bad), "--out", str(tmp_path / "r")]) == 2
    assert "kinematics must match" in capsys.readouterr().err


SHORT = {"planar2": 6.0, "arm3": 8.0, "puma560": 6.0, "ur5": 6.0, "panda": 6.0}


@pytest.mark.parametrize("robot", [pytest.param(r, marks=pytest.mark.slow) if r in ("puma560", "ur5", "panda") else r
                                   for r in ROBOTS])
def test_identification_converges_short(robot):
    m = load_model(robot)
    sc = load_scenario("identify", robot_override=robot).replace(duration=SHORT[robot], seed=0)
    r = simulate(sc, model=m, record=False)
    err = np.linalg.norm(r.a_log - r.a_true, axis=1) / np.linalg.norm(r.a_true)
    assert np.all(np.isfinite(err))
    assert err[-1] < 0.5 * err[0], (robot, err[0], err[-1])
    assert err[-1] < 0.08, (robot, err[-1])


def test_not_converged_exits_3_without_thresholds(tmp_path, capsys):
    out = tmp_path / "cal.json"
    assert main(["calibrate", "planar2", "--out", str(out), "--identify", "2", "--repeats", "1"]) == 3
    assert not out.exists()
    assert "did not converge" in capsys.readouterr().err


def test_saturating_gains_are_not_converged():
    from armguard.runtime.experiments.adaptive_identification import identify_robot

    m = load_model("planar2")
    _, ident, setup = identify_robot(m, duration=11.0, overrides={"controller": {"kd": 5000.0}})
    assert not ident["converged"]
    assert ident["saturation_fraction"] > 0.01
    assert any("saturated" in r for r in ident["reasons"])
    json.dumps(ident)
