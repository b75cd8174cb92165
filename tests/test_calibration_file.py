"""The self-describing thresholds file (format 2): every field, round trip, and mismatch refusal on every path
(load_calibration, Monitor API, armguard run, armguard replay, armguard calibrate --log)."""

import dataclasses
import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.control.calibration import Calibration, CalibrationError, load_calibration
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.control.thresholds import RULE_KEYS, calibration_from_segments
from armguard.runtime.model import load_model


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


def _cal(model, dets=("residual", "momentum", "id"), scale=(0.3, 0.5, 0.4)):
    rng = np.random.default_rng(0)
    segs = {d: [(rng.standard_normal((6000, model.n)) * s, np.zeros((6000, model.n))) for _ in range(2)]
            for d, s in zip(dets, scale)}
    return calibration_from_segments(segs, dets[0], model, model.nominal_base_params, 1e-3, 0.1,
                                     source="synthetic", params_source="the nominal spec", scenario="synthetic")


def test_every_field_present_and_round_trip(arm3, tmp_path):
    cal = _cal(arm3)
    cal.save(tmp_path / "thr.json")
    data = json.loads((tmp_path / "thr.json").read_text())
    assert set(data) == set(Calibration.__dataclass_fields__)
    assert data["format"] == 2 and data["spec_sha256"] == arm3.spec.sha256 and data["robot"] == "arm3"
    assert set(data["rule"]) == set(RULE_KEYS)
    assert data["params_source"] and data["data"]["seconds"] > 10 and data["data"]["segments"] == 2
    assert set(data["sections"]) == {"momentum", "id"}
    for sec in data["sections"].values():
        assert set(sec["rule"]) == set(RULE_KEYS)
    back = load_calibration(tmp_path / "thr.json", arm3)
    a, b = dataclasses.asdict(back), json.loads(json.dumps(dataclasses.asdict(cal)))
    assert json.loads(json.dumps(a)) == b
    mom = load_calibration(tmp_path / "thr.json", arm3, detector="momentum")
    assert mom.detector == "momentum" and mom.sigma == pytest.approx(data["sections"]["momentum"]["sigma"])
    assert mom.rule["k"] == data["sections"]["momentum"]["rule"]["k"]


def _write(tmp_path, cal, edit=None, name="thr.json"):
    d = json.loads(json.dumps(dataclasses.asdict(cal)))
    if edit:
        edit(d)
    (tmp_path / name).write_text(json.dumps(d))
    return tmp_path / name


@pytest.mark.parametrize("edit, field", [
    (lambda d: d["rule"].__setitem__("k_contact", [x * 2 + 1 for x in d["rule"]["k"]]), "rule.k_contact"),
    (lambda d: d["rule"].pop("persistence_s"), "rule.persistence_s"),
    (lambda d: d["rule"].__setitem__("reversal_band", 1), "rule.reversal_band"),
    (lambda d: d.pop("rule"), "rule"),
    (lambda d: d["sections"]["momentum"].__setitem__("sigma", [1.0, -1.0, 1.0]), "sections.momentum.sigma"),
    (lambda d: d["rule"].__setitem__("k", [3.0, 3.0]), "rule.k"),
])
def test_bad_rule_fields_refused(arm3, tmp_path, edit, field):
    with pytest.raises(CalibrationError) as e:
        load_calibration(_write(tmp_path, _cal(arm3), edit), arm3)
    assert e.value.field == field


def test_mismatch_refused_by_the_loader(arm3, tmp_path):
    one = _write(tmp_path, _cal(arm3, ("residual",), (0.3,)), name="res.json")
    with pytest.raises(CalibrationError, match="not momentum"):
        load_calibration(one, arm3, detector="momentum")
    with pytest.raises(CalibrationError) as e:
        load_calibration(one, load_model("planar2"))
    assert e.value.field == "robot"
    bad_hash = _write(tmp_path, _cal(arm3), lambda d: d.__setitem__("spec_sha256", "0" * 64), "hash.json")
    with pytest.raises(CalibrationError) as e:
        load_calibration(bad_hash, arm3)
    assert e.value.field == "spec_sha256"
    with pytest.raises(CalibrationError) as e:
        load_calibration(one, arm3, params=arm3.nominal_base_params * 1.1)
    assert e.value.field == "a_hat"
    assert load_calibration(one, arm3, params=arm3.nominal_base_params).detector == "residual"


def test_monitor_uses_the_file_as_it_is_and_refuses_a_mismatch(arm3):
    cal = _cal(arm3)
    mon = Monitor(arm3, cal)                                  # no options: the file's detector and rule
    assert mon.opt.detector == "residual" and mon.opt.k == cal.rule["k"] and mon.opt.prefilter_s == 8e-3
    assert mon.opt.reversal_band and mon.opt.k_contact == cal.rule["k_contact"]
    mom = Monitor(arm3, cal, MonitorOptions(detector="momentum"))   # a section of the file
    assert mon.rule.sigma.tolist() == pytest.approx(list(cal.sigma))
    assert mom.rule.sigma.tolist() == pytest.approx(cal.sections["momentum"]["sigma"])
    assert mom.opt.k == cal.sections["momentum"]["rule"]["k"]
    one = _cal(arm3, ("residual",), (0.3,))
    with pytest.raises(CalibrationError, match="momentum"):
        Monitor(arm3, one, MonitorOptions(detector="momentum"))
    with pytest.raises(CalibrationError, match="parameters"):
        Monitor(arm3, one, MonitorOptions(detector="residual"), a_hat=arm3.nominal_base_params * 1.2)
    with pytest.raises(CalibrationError, match="robot"):
        Monitor(load_model("planar2"), one, MonitorOptions(detector="residual"))


def test_cli_run_refuses_a_mismatch(arm3, tmp_path, capsys):
    one = _write(tmp_path, _cal(arm3, ("residual",), (0.3,)), name="res.json")
    assert main(["run", "arm3", "--scenario", "cup", "--detector", "momentum", "--thresholds", str(one),
                 "--out", str(tmp_path / "r1")]) == 2
    assert "not momentum" in capsys.readouterr().err and not (tmp_path / "r1").exists()
    assert main(["run", "planar2", "--scenario", "identify", "--thresholds", str(one),
                 "--out", str(tmp_path / "r2")]) == 2
    assert "robot" in capsys.readouterr().err


def _free_log(model, tmp_path, seconds=20.0, seed=3):
    from armguard.runtime.logs.io import run_log, write_log
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    sc = load_scenario("cup").replace(duration=seconds, obstacles=(), seed=seed, events=(),
                                      trajectory={"kind": "fourier", "period": 4.0, "amplitude": 0.4,
                                                  "candidates": 1},
                                      controller={"initial": "true"}, detector={"kind": "none"})
    return write_log(tmp_path / f"free{seed}.csv", run_log(simulate(sc, model=model)))


def test_calibrate_log_then_replay_and_refusals(arm3, tmp_path, capsys):
    free = _free_log(arm3, tmp_path)
    par = tmp_path / "params.json"
    assert main(["identify", str(free), "--robot", "arm3", "--out", str(par)]) == 0
    thr = tmp_path / "thr.json"
    assert main(["calibrate", "--log", str(free), "--robot", "arm3", "--params", str(par), "--out", str(thr)]) == 0
    cal = load_calibration(thr, arm3)
    assert cal.format == 2 and cal.detector == "momentum" and set(cal.detectors) == {"momentum", "id", "residual"}
    assert cal.data["seconds"] > 19 and cal.params_source == f"--params {par}"
    # the log's velocity reaches the rule choice: every section weighed sigma's slow class (thresholds.choose_rule)
    assert all("slow class" in cal.for_detector(d).rule["origin"] for d in cal.detectors)
    other = _free_log(arm3, tmp_path, seconds=6.0, seed=8)
    out = tmp_path / "rep"
    assert main(["replay", str(other), "--robot", "arm3", "--thresholds", str(thr), "--params", str(par),
                 "--out", str(out), "--no-plots",
                 "--inject", "link=3,force=100,start=3.0,duration=0.2,direction=x"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["detector"] == "momentum" and s["rule"] == "calibrated" and s["k"] == pytest.approx(cal.rule["k"])
    assert s["injections"][0]["detected"] and "contact" in s["levels"]
    # mismatches: a detector the file lacks, other parameters, another robot's log
    one = tmp_path / "mom.json"
    assert main(["calibrate", "--log", str(free), "--robot", "arm3", "--detector", "momentum", "--params", str(par),
                 "--out", str(one)]) == 0
    assert main(["replay", str(other), "--robot", "arm3", "--thresholds", str(one), "--detector", "id",
                 "--params", str(par), "--out", str(tmp_path / "x1"), "--no-plots"]) == 2
    assert "not id" in capsys.readouterr().err
    p = tmp_path / "p.json"
    p.write_text(json.dumps({"a_hat": (arm3.nominal_base_params * 1.3).tolist()}))
    assert main(["replay", str(other), "--robot", "arm3", "--thresholds", str(one), "--params", str(p),
                 "--out", str(tmp_path / "x2"), "--no-plots"]) == 2
    assert "a_hat" in capsys.readouterr().err
    assert main(["calibrate", "--log", str(free), "--robot", "planar2", "--out", str(tmp_path / "x3.json")]) == 2
    assert not (tmp_path / "x3.json").exists()
    assert main(["calibrate", "--log", str(free), "--robot", "arm3", "--false-alarm-rate", "0",
                 "--out", str(tmp_path / "x4.json")]) == 2
