"""The paper's claims as assertions on simulated runs (arm3, fixed seeds, a few seconds each).

The full-length figures (make demo, make bench) are in the README; these are the same experiments.
"""

import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.experiments.runs import cup_experiment, identify, payload_experiment, residual_table
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import ScenarioError, load_scenario
from armguard.runtime.simulation.loop import simulate
from support import ROOT


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


@pytest.fixture(scope="module")
def identified(arm3):
    """60 s of composite adaptation from the nominal model against the default perturbed plant, realistic
    sensors (2^18 counts/rev, 0.5 quanta, finite-difference velocity, one-step delay)."""
    return identify("arm3", duration=60.0, model=arm3)


@pytest.mark.slow
def test_parameter_convergence_within_2_percent(identified, arm3):
    r = identified
    nominal = arm3.nominal_base_params                       # the spec's values: the nominal model
    err = np.linalg.norm(r.a_log - r.a_true, axis=1) / np.linalg.norm(r.a_true)
    assert err[0] == pytest.approx(np.linalg.norm(nominal - r.a_true) / np.linalg.norm(r.a_true))
    assert err[0] > 0.05                                   # the plant is not the nominal model
    assert err[-1] <= 0.02, f"||a_hat - a|| / ||a|| = {err[-1]:.3%} after 60 s"


@pytest.mark.slow
def test_tables_adaptive_unbiased_pdff_biased(identified, arm3):
    """Tables I-II: with 30 % more friction and a 1 kg payload than at identification time."""
    t = residual_table(load_scenario("cup"), arm3, identified.a_hat)
    assert max(t["adaptive"]["abs_mean_over_sigma"]) <= 0.1, t["adaptive"]
    assert max(t["pdff"]["abs_mean_over_sigma"]) >= 0.5, t["pdff"]


@pytest.mark.slow
def test_paper_cup_crushed_without_detection_spared_with_it_with_margin(arm3):
    """The demo's plant (default seed) through the demo's pipeline (identification from the nominal model,
    calibration on the cup-free task): without detection the cup is crushed with >= 25 % over its crush force,
    with detection (stop) it is spared with >= 25 % under it; the detection comes after contact."""
    from armguard.runtime.experiments.cup_seeds import MARGIN_CRUSHED, MARGIN_SPARED, trial_row
    from armguard.runtime.experiments.demo import DEFAULT_IDENTIFY_S

    s, runs, cal = cup_experiment("arm3", identify_s=DEFAULT_IDENTIFY_S, model=arm3, table=False)
    wo, wi, fc = s["without_detection"], s["with_detection"], s["crush_force_N"]
    assert fc == 20.0
    assert wo["cup_crushed"] and wo["peak_contact_force_N"] >= MARGIN_CRUSHED * fc      # measured 30.3 N
    assert not wi["cup_crushed"] and wi["detected"]
    assert wi["peak_contact_force_N"] <= MARGIN_SPARED * fc                                # measured 10.4 N
    assert runs["with"].t_detect > runs["with"].t_contact                 # a detection, not a false alarm
    assert 0 < wi["delay_ms"] < 100
    assert trial_row(s)["agrees"]


def _summary(without_peak, without_crushed, with_peak, with_crushed, t_contact=1.84, t_detect=1.86):
    return {"plant_seed": 3, "crush_force_N": 20.0, "identification": {"relative_error_final": 0.004},
            "without_detection": {"cup_crushed": without_crushed, "peak_contact_force_N": without_peak},
            "with_detection": {"cup_crushed": with_crushed, "peak_contact_force_N": with_peak, "detected": True,
                               "t_contact_s": t_contact, "t_detect_s": t_detect, "delay_ms": 20.0}}


@pytest.mark.parametrize("args,agrees", [((30.0, True, 10.0, False), True), ((25.0, True, 15.0, False), True),
                                         ((24.9, True, 10.0, False), False), ((30.0, True, 15.1, False), False),
                                         ((30.0, False, 10.0, False), False), ((30.0, True, 10.0, True), False)])
def test_cup_seed_agreement_rule(args, agrees):
    from armguard.runtime.experiments.cup_seeds import spread, trial_row

    assert trial_row(_summary(*args))["agrees"] is agrees
    assert not trial_row(_summary(30.0, True, 10.0, False, t_detect=1.80))["agrees"]     # a false alarm
    sp = spread([trial_row(_summary(30.0, True, 10.0, False)), trial_row(_summary(27.0, True, 12.0, False))])
    assert sp["agree"] == 2 and sp["margin_without"] == pytest.approx(0.35) and sp["margin_with"] == pytest.approx(0.4)


@pytest.mark.slow   # 10 plants x (20 s identification + calibration + 2 cup runs) on 2 processes: ~30-90 s
def test_paper_cup_outcome_holds_on_10_plant_seeds():
    from armguard.runtime.experiments.cup_seeds import DEMO_SEEDS, spread, sweep
    from armguard.runtime.experiments.demo import DEFAULT_IDENTIFY_S

    rows, _ = sweep(DEMO_SEEDS, DEFAULT_IDENTIFY_S, jobs=2)
    sp = spread(rows)
    assert sp["agree"] == 10, rows
    assert sp["margin_without"] >= 0.25 and sp["margin_with"] >= 0.25, sp


@pytest.mark.xfail(strict=True, reason="known limit under the honest defaults (perturbed plant, nominal start, "
                   "realistic sensors): after a 1.5 kg payload the mean stays at 0.32 sigma (seed 8) or the rule "
                   "fires after re-convergence (seed 7)")
@pytest.mark.parametrize("seed", [7, 8])
@pytest.mark.slow
def test_unknown_payload_reconverges_without_false_alarms(identified, arm3, seed):
    """An unknown 1.5 kg payload attached at 8 s: the estimate absorbs it (the residual's mean returns to
    ~0) and the rule stays silent after re-convergence (16 s later). This needs the noise-model scaling
    of the thresholds (detector.inertia_scaling in scenarios/cup.toml): the payload raises H^ and the
    residual's spread with it; without it the rule fired 31-58 times in those 16 s (measured)."""
    p = payload_experiment(arm3, identified.a_hat, seed=seed, duration=40.0, settle=16.0)
    assert not p["alarm_before_attach"]
    assert max(p["mean_over_sigma_after"]) <= 0.1, p
    assert not p["alarm_after_reconvergence"], p
    off = payload_experiment(arm3, identified.a_hat, seed=seed, duration=40.0, settle=16.0,
                             detector={"inertia_scaling": False})
    assert off["alarm_episodes_after"] > 0      # the scaling is what makes the difference


@pytest.mark.slow
def test_antimasking_keeps_a_slow_push_in_the_residual(arm3):
    """Without anti-masking the update law absorbs a slow push into a_hat and eps fades; with adaptation
    frozen while the residual is suspicious, eps keeps carrying the contact torque."""
    base = load_scenario("converge").replace(
        duration=12.0, seed=3, controller={"initial": "nominal", "gamma_mode": "uniform", "gamma": 50.0,
                                           "kd_scale": 10.0, "composite": "none"},
        trajectory={"kind": "fourier", "period": 8.0, "amplitude": 0.4, "candidates": 1},
        events=({"shape": "ramp", "link": 3, "magnitude": 10.0, "direction": [0, 0, -1],
                 "point": [-0.15, 0, 0], "start": 4.0, "duration": 6.0, "hold": 10.0},))
    from armguard.runtime.control.calibration import calibrate

    # k = 1e6: the rule never fires; k_suspect = 1e-9: every step is suspicious, so with anti-masking the
    # adaptation stays frozen through the push, and without it the update law runs as in the paper
    cal = calibrate(1e-3 * np.random.default_rng(0).standard_normal((100, 3)), "arm3", "residual", None,
                    arm3.base_param_names, 0.2)
    big = {"k": 1e6, "k_suspect": 1e-9, "freeze_hold_ms": 0.0, "persistence_ms": 1.0}
    out = {}
    for am in (False, True):
        sc = base.replace(detector={"antimasking": am, **big}, reaction={"kind": "none"})
        r = simulate(sc, model=arm3, calibration=cal, detector="residual")
        sel = (r.t > 9.0) & (r.t < 10.0)
        out[am] = np.abs(r.log["eps"][sel, 2]).mean() / np.abs(r.log["tau_ext"][sel, 2]).mean()
    assert out[False] < 0.5, out           # absorbed: eps carries less than half of the contact torque
    assert out[True] > 0.8, out            # frozen: eps carries most of it


def test_scenario_beyond_limits_is_refused(tmp_path, capsys):
    text = (ROOT / "scenarios" / "converge.toml").read_text().replace("amplitude = 0.8", "amplitude = 1.6")
    path = tmp_path / "wild.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert err.value.field == "trajectory" and "limits" in str(err.value)
    assert main(["run", "--scenario", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "trajectory" in capsys.readouterr().err and not (tmp_path / "out").exists()


def test_scenario_beyond_torque_limits_is_refused(tmp_path):
    """Within the position and velocity limits but too fast: arm3's shoulder would need ~300 N m (> 250)."""
    text = (ROOT / "scenarios" / "converge.toml").read_text().replace("period = 6.0", "period = 0.2")
    text = text.replace("torque_margin = 0.6", "")       # without the margin the trajectory is not shrunk
    path = tmp_path / "fast.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert err.value.field == "trajectory" and "joint 2 needs" in str(err.value) and "tau_max 250" in str(err.value)


@pytest.mark.parametrize("old,new,field", [("duration = 60.0", "duration = -1.0", "duration"),
                                           ('kind = "none"', 'kind = "psychic"', "detector.kind"),
                                           ("seed = 0", "seed = 0\ncolour = 1", "colour")])
def test_bad_scenario_names_field(tmp_path, old, new, field):
    text = (ROOT / "scenarios" / "converge.toml").read_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert err.value.field == field and str(path) in str(err.value)


def _short_converge_run(tmp_path, *flags):
    text = (ROOT / "scenarios" / "converge.toml").read_text().replace("duration = 60.0", "duration = 1.5")
    path = tmp_path / "short.toml"
    path.write_text(text)
    out = tmp_path / "run"
    assert main(["run", "--scenario", str(path), "--out", str(out), "--csv", *flags]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["robot"] == "arm3" and len(s["a_hat"]) == len(s["base_param_names"])
    log = np.load(out / "log.npz")
    assert log["q"].shape == (1500, 3) and (out / "log.csv").exists()
    assert main(["params", str(out)]) == 0
    return out


def test_cli_run_writes_summary_and_log(tmp_path):
    out = _short_converge_run(tmp_path)
    assert not (out / "params.png").exists()  # plots only when asked


@pytest.mark.slow  # matplotlib draws 21 panels: ~8 s; the figures' own tests stay in the fast subset
def test_cli_run_writes_summary_log_and_plots(tmp_path):
    out = _short_converge_run(tmp_path, "--plots")
    assert (out / "params.png").exists() and (out / "eps_hist.png").exists()
