"""Calibration statistics, the persistence rule, the reversal band, the momentum observer."""

import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.control.calibration import CalibrationError, calibrate, load_calibration, residual_stats
from armguard.runtime.control.detectors import ThresholdRule, reversal_band
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate


def test_calibration_statistics_known_distribution(tmp_path):
    rng = np.random.default_rng(0)
    mu, sd = np.array([0.5, -1.0, 2.0]), np.array([0.1, 2.0, 0.5])
    r = mu + sd * rng.standard_normal((200_000, 3))
    m, s = residual_stats(r)
    np.testing.assert_allclose(m, mu, atol=4 * sd.max() / np.sqrt(len(r)))
    np.testing.assert_allclose(s, sd, rtol=0.01)
    cal = calibrate(r, "arm3", "residual", np.zeros(21), [f"p{i}" for i in range(21)], skip_s=0.2)
    path = tmp_path / "cal.json"
    cal.save(path)
    back = load_calibration(path)
    assert back.mu == cal.mu and back.sigma == cal.sigma and back.samples == 200_000


@pytest.mark.parametrize("edit,field", [
    (lambda d: d.pop("sigma"), "sigma"),
    (lambda d: d.update(sigma=[1.0, -1.0, 1.0]), "sigma"),
    (lambda d: d.update(mu=[1.0, "x", 1.0]), "mu"),
    (lambda d: d.update(colour="red"), "colour"),
])
def test_bad_thresholds_file_named_with_field(tmp_path, edit, field, capsys):
    cal = calibrate(np.random.default_rng(1).normal(size=(100, 3)), "arm3", "residual", None, [], 0.2)
    path = tmp_path / "t.json"
    cal.save(path)
    d = json.loads(path.read_text())
    edit(d)
    path.write_text(json.dumps(d))
    with pytest.raises(CalibrationError) as err:
        load_calibration(path)
    assert err.value.field == field and str(path) in str(err.value)
    assert main(["run", "--scenario", "converge", "--thresholds", str(path), "--out", str(tmp_path / "o")]) == 2
    assert field in capsys.readouterr().err and not (tmp_path / "o").exists()


def test_single_spike_does_not_trigger_sustained_does():
    rule = ThresholdRule(mu=[0, 0], sigma=[1, 1], k=[3, 3], persistence=3)
    quiet, spike = np.zeros(2), np.array([0.0, 5.0])
    seq = [quiet, spike, quiet, spike, spike, quiet, quiet]          # at most 2 in a row
    assert not any(rule.update(x) for x in seq)
    assert not rule.update(spike) and not rule.update(spike)
    assert rule.update(spike)                                          # the 3rd consecutive sample
    assert rule.update(quiet)                                          # latched


def test_persistence_is_per_joint_and_two_sided():
    rule = ThresholdRule(mu=[1.0, 0], sigma=[0.5, 1], k=[4, 3], persistence=2)
    alternate = [np.array([3.5, 0.0]), np.array([1.0, -3.5])]         # joint 1 then joint 2, never twice
    assert not any(rule.update(x) for x in alternate * 3)
    assert not rule.update(np.array([-1.1, 0.0]))                      # |(-1.1) - 1| = 2.1 > 4 * 0.5
    assert rule.update(np.array([-1.5, 0.0]))                          # second in a row, below mu


def test_reversal_band_only_near_zero_velocity_while_moving():
    band = reversal_band(np.array([3.0, 1.5]), np.array([0.0, 0.5]), v_w=0.05)
    assert band[0] == pytest.approx(6.0) and band[1] < 1e-40
    moving, held = reversal_band(np.array([3.0, 3.0]), np.zeros(2), 0.05, held=np.array([False, True]))
    assert moving == pytest.approx(6.0) and held == 0.0                 # a held joint keeps the plain band


def test_stick_band_opens_only_for_a_joint_measured_still_near_a_reversal():
    fc = np.array([2.0, 2.0, 2.0])
    qd_des = np.array([0.02, 1.5, 0.02])          # near a reversal, fast (a clamp), near a reversal
    qd_meas = np.array([0.0, 0.0, 0.5])           # stuck, stopped by a clamp, moving
    plain = reversal_band(fc, qd_des, 0.05)
    band = reversal_band(fc, qd_des, 0.05, qd_meas=qd_meas, stick=2.0)
    # stuck near a reversal: + stick Fc exp(-(qd_d / v_stick)^2) on top of the plain band
    assert band[0] - plain[0] == pytest.approx(2.0 * 2.0 * np.exp(-(0.02 / 0.5) ** 2))
    assert band[1] - plain[1] < 1e-3 * fc[1]       # a joint stopped while it should move fast: ~no extra band
    assert band[2] - plain[2] < 1e-9               # a joint measured moving (10 x the width): no static term
    assert np.array_equal(reversal_band(fc, qd_des, 0.05, qd_meas=qd_meas), plain)     # stick = 0: off
    held = reversal_band(fc, qd_des, 0.05, held=np.array([True, False, False]), qd_meas=qd_meas, stick=2.0)
    assert held[0] == 0.0                          # a held joint keeps no band at all


def test_momentum_observer_is_first_order_low_pass_of_external_torque():
    """De Luca: r_dot = K_O (tau_ext - r). Exact model (no adaptation), a step force on link 3."""
    K = 50.0
    sc = load_scenario("converge").replace(
        duration=2.0, controller={"initial": "nominal", "gamma": 0.0, "composite": "none", "adapt": False},
        # an oracle test of the observer: the plant IS the nominal model, ideal sensors (not a method claim)
        plant={"perturb": False, "sensors": {"counts_per_rev": 0, "velocity": "true", "delay_steps": 0}},
        events=({"shape": "step", "link": 3, "magnitude": 20.0, "direction": [0, 0, -1],
                 "point": [-0.1, 0, 0], "start": 1.0, "duration": 1.0},))
    res = simulate(sc, detector="none", record_momentum=True, momentum_gain=K)
    tau_ext, r = res.log["tau_ext"], res.log["r_mom"]
    expect = np.zeros_like(r)               # the same first-order filter applied to the true tau_ext
    for k in range(1, len(r)):
        expect[k] = expect[k - 1] + K * res.dt * (tau_ext[k - 1] - expect[k - 1])
    after = res.t > 1.0
    scale = np.abs(tau_ext[after]).max()
    assert np.abs(r - expect)[after].max() < 0.03 * scale
    assert np.abs(r[res.t < 1.0]).max() < 0.03 * scale                  # no contact: residual near 0
    k63 = np.searchsorted(res.t, 1.0 + 1.0 / K)                        # one time constant after onset
    assert r[k63, 2] / tau_ext[k63, 2] == pytest.approx(1 - np.exp(-1), abs=0.05)


def test_momentum_calibration_is_of_the_observer_residual_on_a_free_run():
    """`calibrate --detector momentum` pools De Luca's residual of collision-free runs (no detector in the
    loop): equal to the statistics of the observer recorded alongside the same seeded run."""
    from armguard.runtime.experiments.runs import calibrate_scenario
    from armguard.runtime.model import load_model

    m = load_model("arm3")
    sc = load_scenario("cup").replace(duration=1.5, obstacles=())
    cal = calibrate_scenario(sc, m, m.nominal_base_params, detector="momentum", repeats=1)
    ref = simulate(sc.replace(seed=100), model=m, a0=m.nominal_base_params, detector="none", record_momentum=True)
    r = ref.log["r_mom"][ref.t > 0.2]
    np.testing.assert_allclose(cal.mu, r.mean(axis=0), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(cal.sigma, r.std(axis=0, ddof=1), rtol=1e-9)
    assert cal.detector == "momentum" and cal.samples == len(r)
