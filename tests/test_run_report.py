"""The run report (`armguard run`: summary.json and the console): an alarm at or before the first contact is a
false alarm, named with its time and joints; a delay is never negative; the reaction is reported. And
`armguard calibrate --scenario S` identifies on the plant S names."""

import json
from types import SimpleNamespace

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.simulation.loop import RunResult
from support import ROOT


def _result(t_detect, t_contact):
    z = np.zeros((1, 1))
    return RunResult(scenario="s", robot="r", controller="adaptive", detector="residual", dt=1e-3, t=np.ones(1),
                     log={}, detected=t_detect is not None, t_detect=t_detect, t_contact=t_contact, a_hat=np.ones(1),
                     a_true=np.ones(1), a_log_t=np.ones(1), a_log=z)


@pytest.mark.parametrize("t_detect,t_contact,false_alarm,delay", [
    (0.565, 5.0, True, None),          # the case: detected before the pulse
    (5.0, 5.0, True, None),            # stamped at the onset: it cannot have seen it
    (0.565, None, True, None),         # no contact at all
    (5.012, 5.0, False, 12.0),
    (None, 5.0, False, None),
    (None, None, False, None),
])
def test_false_alarm_and_delay(t_detect, t_contact, false_alarm, delay):
    r = _result(t_detect, t_contact)
    assert r.false_alarm is false_alarm
    assert r.delay_ms == (None if delay is None else pytest.approx(delay))


def _scenario(tmp_path, k):
    """arm3, 1 s of the converge motion, the residual detector with thresholds of k N m (no calibration: mu = 0,
    sigma = 1), a 150 N / 60 ms pulse on link 3 at 0.8 s (|r| before it <= 8.8 N m, after it up to 92 N m)."""
    text = (ROOT / "scenarios" / "converge.toml").read_text().replace("duration = 60.0", "duration = 1.0")
    text = text.replace('[detector]\nkind = "none"', f'[detector]\nkind = "residual"\nk = {k}')
    text += ('\n[[event]]\nshape = "pulse"\nlink = 3\nmagnitude = 150.0\nstart = 0.8\nduration = 0.06\n'
             'direction = [1.0, 0.0, 0.0]\n')
    p = tmp_path / "fa.toml"
    p.write_text(text)
    return p


def test_a_false_alarm_is_reported_with_time_joint_and_reaction(tmp_path, capsys):
    """A tiny threshold (1e-6 N m) fires at the arming time, long before the pulse: summary.json and the console
    say false alarm, when, on which joints, and that the arm was stopped; no delay is given."""
    assert main(["run", "--scenario", str(_scenario(tmp_path, 1e-6)), "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["detected"] and s["false_alarm"]
    assert s["t_contact_s"] == pytest.approx(0.8, abs=2e-3)
    assert 0.2 <= s["t_detect_s"] < 0.3                           # armed at 0.2 s
    assert s["delay_ms"] is None
    assert s["alarm_joints"] and set(s["alarm_joints"]) <= {1, 2, 3}
    assert s["reaction"] == {"kind": "stop", "delay_ms": 0.0, "t_s": pytest.approx(s["t_detect_s"])}
    joints = ", ".join(str(j) for j in s["alarm_joints"])
    assert f"FALSE ALARM at {s['t_detect_s']:.3f} s on joint" in out and joints in out
    assert "delay after contact" not in out
    assert f"stop at {s['reaction']['t_s']:.3f} s" in out


def test_a_true_detection_has_a_positive_delay(tmp_path, capsys):
    """Thresholds of 15 N m on the same run: quiet until the pulse, then detected after it (delay > 0)."""
    assert main(["run", "--scenario", str(_scenario(tmp_path, 15.0)), "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    if not s["detected"]:
        pytest.fail(f"the 60 N pulse was not detected at 15 N m: {s['residual_sigma_Nm']}")
    assert not s["false_alarm"] and s["delay_ms"] > 0.0
    assert f"yes at {s['t_detect_s']:.3f} s on joint" in out and "FALSE ALARM" not in out


def test_no_alarm_reports_no_joints_and_no_reaction_row(tmp_path, capsys):
    from armguard.runtime.run_commands import run_summary, run_table

    r = _result(None, 5.0)
    s = run_summary(r, SimpleNamespace(base_param_names=["a"]))
    assert s["false_alarm"] is False and s["alarm_joints"] is None and s["delay_ms"] is None
    table = run_table(s, tmp_path)
    row = next(line for line in table.splitlines() if line.strip().startswith("detected"))
    assert row.split()[-1] == "no"
    assert "reaction" not in table and "FALSE" not in table


# ------------------------------------------------------------------ calibrate on the scenario's plant

def test_identification_scenario_takes_the_named_plant():
    """identify_robot's scenario runs on the plant it is given (seed 7): the plant read back differs from the
    default plant's and equals that of a scenario naming seed 7 itself."""
    from armguard.runtime.experiments.adaptive_identification import describe_plant, identification_scenario
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    sc7 = identification_scenario("planar2", duration=0.02, plant={"seed": 7})
    sc1 = identification_scenario("planar2", duration=0.02)
    ref = load_scenario("identify", "planar2").replace(duration=0.02, seed=0, plant={"seed": 7})
    a7, a1, aref = (simulate(s, record=False).a_true for s in (sc7, sc1, ref))
    assert np.abs(a7 - a1).max() > 1e-3 * np.abs(a1).max()
    np.testing.assert_allclose(a7, aref, rtol=1e-9, atol=1e-12)
    assert describe_plant({"seed": 7}) == "nominal perturbed (sim/perturb.py, seed 7)"
    assert describe_plant({"spec": "p.toml"}) == "spec p.toml"


def test_calibrate_identifies_on_the_scenario_plant(tmp_path, monkeypatch, capsys):
    """`armguard calibrate --scenario S` hands S's [plant] seed to the identification (captured; the run is
    cut short by an unconverged result, exit 3)."""
    from armguard.runtime.experiments import adaptive_identification as identify

    seen = {}

    def fake(model, duration=60.0, seed=0, plant_spec=None, overrides=None, progress=False, plant=None):
        seen["plant"], seen["plant_spec"] = plant, plant_spec
        return None, {"converged": False, "reasons": ["cut short by the test"]}, {}

    monkeypatch.setattr(identify, "identify_robot", fake)
    sc = tmp_path / "s.toml"
    sc.write_text((ROOT / "scenarios" / "converge.toml").read_text() + "\n[plant]\nseed = 7\n")
    assert main(["calibrate", "arm3", "--scenario", str(sc), "--out", str(tmp_path / "thr.json")]) == 3
    assert seen["plant"] == {"seed": 7} and seen["plant_spec"] is None
