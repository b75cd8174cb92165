"""Base parameters identified from a log (a fit on the compiled regressor with the nominal spec as prior)."""

import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.logs.identify import identify_log, load_params
from armguard.runtime.logs.io import degrade, run_log, write_log
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate

TOOL = {"mass": 0.6, "com": [-0.04, 0.0, 0.02], "attach_time": 0.0}   # on the flange, not in the spec


pytestmark = pytest.mark.slow     # closed-loop runs of tens of seconds each


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


def _run(model, sensors=None, seconds=24.0):
    plant = {"payload": TOOL}
    if sensors:
        plant["sensors"] = sensors
    sc = load_scenario("converge").replace(duration=seconds, seed=2, plant=plant,
                                           controller={"initial": "true", "gamma": 0.0})
    return simulate(sc, model=model, detector="none")


def _err(a, ref):
    return np.linalg.norm(a - ref) / np.linalg.norm(ref)


def test_noise_free_log_recovers_the_plants_base_parameters(arm3):
    """The plant carries a 0.6 kg tool the spec lacks; truth = PyBullet read-back. <= 2 %."""
    r = _run(arm3)
    out = identify_log(run_log(r), arm3)
    a = np.array(out["base_params"])
    assert _err(a, r.a_true) <= 0.02, _err(a, r.a_true)
    assert _err(arm3.nominal_base_params, r.a_true) > 0.05           # the nominal spec is visibly off
    assert np.all(np.array(out["validation_rms_Nm"]) < 0.2 * np.array(out["nominal_rms_Nm"]))


def test_noisy_irregular_log_beats_the_nominal_spec(arm3, tmp_path):
    """17-bit encoders, 0.02 rad/s velocity noise, gaps to 9 ms, stamp jitter: the fit still beats the nominal
    spec on every joint's held-out torque, and the file serves as --params and as an initial estimate."""
    r = _run(arm3, {"counts_per_rev": 131072, "velocity": "true", "qd_noise": 0.02})
    log = degrade(run_log(r), seed=5)
    path = write_log(tmp_path / "log.csv", log)
    assert main(["identify", str(path), "--robot", "arm3", "--out", str(tmp_path / "p.json")]) == 0
    d = json.loads((tmp_path / "p.json").read_text())
    v, nom = np.array(d["validation_rms_Nm"]), np.array(d["nominal_rms_Nm"])
    assert np.all(v < nom), (v, nom)
    assert d["excitation"]["unexcited_joints"] == [] and d["samples_validation"] > 100 and d["verdict"] == "ok"
    a = load_params(tmp_path / "p.json", arm3)
    assert _err(a, r.a_true) < _err(arm3.nominal_base_params, r.a_true)
    sc = load_scenario("converge").replace(duration=0.3)
    res = simulate(sc, model=arm3, a0=a, detector="none", record=False)
    assert res.fault is None and np.allclose(res.a_log[0], a)


def test_smooth_coulomb_sign_beats_the_regressors_sharp_one(arm3, monkeypatch):
    """Every row kept: tanh(qd_f / 0.01 rad/s) for Coulomb's column against the regressor's tanh(qd_f / 1e-3).
    With one noise class per joint (V_SLOW = 0) the smooth sign recovers the plant's parameters better
    (noise-free log); with the default slow class the rows near rest, where the two signs differ, are weighted
    by their own residual, and the sharp sign is then no worse than the smooth one was."""
    import armguard.runtime.logs.identify as ident

    r = _run(arm3)
    log = run_log(r)

    def err():
        return _err(np.array(identify_log(log, arm3)["base_params"]), r.a_true)

    default = err()
    monkeypatch.setattr(ident, "V_SIGN", 1e-3)
    sharp_default = err()
    monkeypatch.setattr(ident, "V_SLOW", 0.0)
    sharp = err()
    monkeypatch.setattr(ident, "V_SIGN", 0.01)
    smooth = err()
    print(f"parameter error, one noise class: smooth sign {smooth:.4f}, sharp sign {sharp:.4f}; with the slow "
          f"class: smooth {default:.4f}, sharp {sharp_default:.4f}")
    assert smooth < 0.75 * sharp, (smooth, sharp)
    assert sharp_default < 1.1 * smooth and default < 1.1 * smooth, (default, sharp_default, smooth)
