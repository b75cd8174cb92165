"""The arming criterion calibration chooses (control/arming_choice.py, the quiet criterion of control/arming.py):
chosen from the calibration runs' start transients, recorded in the thresholds file, used by the Monitor by
default, refused when malformed, and absent from an older file (which then arms after the fixed delay)."""

import dataclasses
import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.control import arming_choice as AC
from armguard.runtime.control.arming import arming_time
from armguard.runtime.control.calibration import CalibrationError, load_calibration
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.control.thresholds import calibration_from_segments
from armguard.runtime.model import load_model

DT = 1e-3
RULE = {"k": [3.0, 3.0, 3.0], "persistence_s": 5e-3, "prefilter_s": 8e-3, "reversal_band": False}


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


def _start(n=3, N=3000, bursts=(), joint=1, seed=0):
    """A unit-sigma start of N samples with bursts (t0, t1, level in sigma) on one joint."""
    r = np.random.default_rng(seed).standard_normal((N, n)) * 0.3
    t = np.arange(N) * DT
    for t0, t1, lv in bursts:
        r[(t >= t0) & (t < t1), joint] = lv
    return r


def test_chosen_from_the_transients():
    """A transient over k with an 80 ms dip inside it, ending at 0.3 s: the quiet window outlasts the dip (2 x),
    the unarmed level covers 1.5 x its peak, the bound is 3 x the latest arming; without transients the floors."""
    mu, sg = np.zeros(3), np.ones(3)
    starts = [(_start(bursts=((0.0, 0.10, 5.0), (0.18, 0.30, 8.0))), None), (_start(seed=1), None)]
    a = AC.choose_arming(starts, DT, mu, sg, RULE)
    assert a["calibration"]["transient_end_s"][0] == pytest.approx(0.299, abs=2e-3)
    assert a["calibration"]["transient_end_s"][1] == 0.0
    assert a["calibration"]["longest_gap_s"] == pytest.approx(0.084, abs=3e-3)     # 80 ms + the persistence
    assert a["quiet_s"] == pytest.approx(2 * a["calibration"]["longest_gap_s"], rel=1e-3)
    assert a["max_s"] == pytest.approx(3 * (0.299 + max(a["quiet_s"], AC.QUIET_FLOOR_S)), abs=1e-2)
    assert a["k_unarmed"][1] == pytest.approx(1.5 * 8.0, rel=1e-6)
    assert a["k_unarmed"][0] == a["k_unarmed"][2] == pytest.approx(6.0)            # 2 x k (noise only there)
    assert a["min_s"] == pytest.approx(0.013)
    quiet = AC.choose_arming([(_start(bursts=()), None)] * 2, DT, mu, sg, RULE)
    assert quiet["quiet_s"] == AC.QUIET_FLOOR_S and quiet["max_s"] == AC.MAX_FLOOR_S
    assert quiet["k_unarmed"] == pytest.approx([6.0] * 3)


def _feed(arm3, r, arming, k=3.0, kc=2.0, after=0.2):
    """Monitor (residual detector, sigma 1) fed the residual r (N, n) directly: tau - tau_ref = r."""
    o = MonitorOptions(detector="residual", k=k, k_contact=kc, check_faults=False, arming=arming, arm_after_s=after)
    mon = Monitor(arm3, None, o, use_c=False)
    q = np.zeros(arm3.n)
    out = {"alarm": None, "contact": []}
    for i, ri in enumerate(r):
        st = mon.update((i + 1) * DT, q, q, ri, q, q, q, tau_ref=np.zeros(arm3.n))
        if st.alarm and out["alarm"] is None:
            out["alarm"] = st.t_detect
        if st.contact:
            out["contact"].append(st.t)
    return mon, out


ARM = {"min_s": 0.013, "quiet_s": 0.1, "max_s": 1.0, "k_unarmed": [6.0, 6.0, 6.0]}


def test_monitor_quiet_arming(arm3):
    """A 5 sigma start transient (60 ms) fires the fixed 0.2 s delay's... no: it fires a rule armed at 20 ms; the
    quiet criterion arms after it (no alarm) and then catches a 4 sigma contact at 0.5 s."""
    r = np.zeros((800, 3))
    r[:60, 1] = 5.0
    r[500:540, 2] = 4.0
    mon, out = _feed(arm3, r, None, after=0.02)
    assert out["alarm"] == pytest.approx(0.025, abs=2e-3)               # the fixed delay fires at the transient
    mon, out = _feed(arm3, r, ARM)
    assert mon.armed_by == "quiet" and mon.t_armed == pytest.approx(0.060 + 0.1, abs=2e-3)
    assert out["alarm"] == pytest.approx(0.505, abs=2e-3)               # the contact, at k
    t_off, by = arming_time(np.arange(1, 801) * DT, _held(r, 3.0), ARM)   # the offline twin (bench)
    assert by == "quiet" and t_off == pytest.approx(mon.t_armed, abs=1.5e-3)


def _held(r, k, P=5):
    over = np.abs(r) > k
    run = np.zeros(r.shape[1])
    out = np.zeros(len(r), bool)
    for i, o in enumerate(over):
        run = (run + 1) * o
        out[i] = (run >= P).any()
    return out


def test_unarmed_time_is_not_blind(arm3):
    """Before arming: an 8 sigma contact fires at k_unarmed = 6; a 4 sigma one does not, but the contact level
    (k_contact 2) reports it; a residual that never settles arms at max_s and fires there."""
    r = np.zeros((400, 3))
    r[30:90, 0] = 8.0
    _, out = _feed(arm3, r, ARM)
    assert out["alarm"] == pytest.approx(0.035, abs=2e-3)
    r = np.zeros((400, 3))
    r[30:90, 0] = 4.0
    mon, out = _feed(arm3, r, ARM)
    assert out["alarm"] is None and out["contact"] and min(out["contact"]) < 0.05
    assert mon.t_armed == pytest.approx(0.090 + 0.1, abs=2e-3)
    r = np.full((1500, 3), 4.0)
    mon, out = _feed(arm3, r, ARM)
    assert mon.armed_by == "quiet-timeout" and mon.t_armed == pytest.approx(1.0, abs=2e-3)
    assert out["alarm"] == pytest.approx(1.0 + 0.005, abs=2e-3)      # the persistence, counted from arming


def _cal(model, starts=True):
    rng = np.random.default_rng(0)
    dets = ("residual", "momentum", "id")
    segs = {d: [(rng.standard_normal((6000, model.n)) * 0.3, np.zeros((6000, model.n))) for _ in range(2)]
            for d in dets}
    st = None
    if starts:
        st = {d: [(_start(bursts=((0.0, 0.12 * (j + 1), 3.0),)) * 0.3, np.zeros((3000, model.n))) for j in range(2)]
              for d in dets}
    return calibration_from_segments(segs, "residual", model, model.nominal_base_params, 1e-3, 0.1, starts=st,
                                     source="synthetic", params_source="the nominal spec", scenario="synthetic")


def test_recorded_and_used_by_default(arm3, tmp_path):
    cal = _cal(arm3)
    cal.save(tmp_path / "thr.json")
    data = json.loads((tmp_path / "thr.json").read_text())
    a = data["rule"]["arming"]
    assert a["kind"] == "quiet" and set(a) == set(AC.ARMING_FIELDS)
    assert a["calibration"]["transient_end_s"] == pytest.approx([0.119, 0.239], abs=2e-3)   # from the data
    assert set(data["sections"]["momentum"]["rule"]["arming"]) == set(AC.ARMING_FIELDS)
    back = load_calibration(tmp_path / "thr.json", arm3)
    mon = Monitor(arm3, back)                                  # the plain API: the file's arming
    assert mon.opt.arming == {k: a[k] for k in ("min_s", "quiet_s", "max_s", "k_unarmed")}
    mom = Monitor(arm3, load_calibration(tmp_path / "thr.json", arm3, detector="momentum"))
    assert mom.opt.arming["k_unarmed"] == data["sections"]["momentum"]["rule"]["arming"]["k_unarmed"]


def test_older_file_without_arming_arms_after_the_delay(arm3, tmp_path):
    cal = _cal(arm3, starts=False)
    cal.save(tmp_path / "old.json")
    assert "arming" not in json.loads((tmp_path / "old.json").read_text())["rule"]
    mon = Monitor(arm3, load_calibration(tmp_path / "old.json", arm3))
    assert mon.opt.arming is None and mon.opt.arm_after_s == pytest.approx(0.2)
    q = np.zeros(3)
    for i in range(300):
        mon.update((i + 1) * DT, q, q, np.zeros(3), q, q, q, tau_ref=np.zeros(3))
    assert mon.armed_by == "delay" and mon.t_armed == pytest.approx(0.2, abs=1.5e-3)


def _bad(d, key, value):
    if value is None:
        d["rule"]["arming"].pop(key)
    else:
        d["rule"]["arming"][key] = value


@pytest.mark.parametrize("key, value, field", [
    ("kind", "rate", "rule.arming.kind"),
    ("k_unarmed", [1.0, 1.0, 1.0], "rule.arming.k_unarmed"),        # below k
    ("k_unarmed", [6.0, 6.0], "rule.arming.k_unarmed"),
    ("max_s", 0.001, "rule.arming.max_s"),                          # below min_s
    ("quiet_s", -1.0, "rule.arming.quiet_s"),
    ("quiet_s", None, "rule.arming.quiet_s"),
    ("extra", 1, "rule.arming.extra"),
])
def test_malformed_arming_refused(arm3, tmp_path, capsys, key, value, field):
    d = json.loads(json.dumps(dataclasses.asdict(_cal(arm3))))
    _bad(d, key, value)
    p = tmp_path / "thr.json"
    p.write_text(json.dumps(d))
    with pytest.raises(CalibrationError) as e:
        load_calibration(p, arm3)
    assert e.value.field == field and str(p) in str(e.value)
    code = main(["run", "arm3", "--scenario", "cup", "--thresholds", str(p), "--out", str(tmp_path / "o")])
    assert code == 2 and field in capsys.readouterr().err
    assert not (tmp_path / "o" / "summary.json").exists()
