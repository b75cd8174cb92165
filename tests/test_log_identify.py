"""`armguard identify` on real-looking logs: a still joint, still rows, gaps, the prior, exit 3, option traps,
unit and sign warnings, the optional inertia floor."""

import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.logs.degrade import degrade_real, simulated_log
from armguard.runtime.logs.identify import identify_log, rows
from armguard.runtime.logs.io import RobotLog, write_log
from armguard.runtime.logs.signals import segments
from armguard.runtime.model import load_model


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


@pytest.fixture(scope="module")
def still_log(arm3):
    """A 24 s arm3 run, joint 3 held still for its first 55 %, degraded to 100 Hz with gaps, dropped rows and
    motor-current torque noise."""
    base, res = simulated_log("arm3", 24.0, seed=3, still_joint=3, still_until=0.55, model=arm3)
    return degrade_real(base, arm3.spec, 100.0, seed=4), res


def _synthetic(model, a, seconds=30.0, dt=1e-3, amp=0.5, w=(0.21, 0.33, 0.47), noise=0.05, seed=0):
    """A log whose torques are the model's own inverse dynamics on parameters a (the reference) + noise."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(seconds / dt)) * dt
    w = np.asarray(w)[:model.n]
    q = amp * np.sin(np.outer(t, w)) + 0.2
    qd = amp * w * np.cos(np.outer(t, w))
    qdd = -amp * w**2 * np.sin(np.outer(t, w))
    tau = model.inverse_dynamics(q, qd, qdd, a) + rng.normal(0, noise, q.shape)
    return RobotLog(t=t, q=q, qd=qd, tau=tau, path="<synthetic>")


def test_holdout_and_cutoff_traps_refused(arm3, still_log, tmp_path, capsys):
    path = write_log(tmp_path / "log.npz", still_log[0])
    for opt, val in (("--holdout", "0"), ("--holdout", "1.5"), ("--holdout", "-0.2"), ("--cutoff", "60"),
                     ("--cutoff", "0")):
        out = tmp_path / f"p{opt}{val}.json"
        assert main(["identify", str(path), "--robot", "arm3", "--out", str(out), opt, val]) == 2, (opt, val)
        err = capsys.readouterr().err
        assert opt in err and not out.exists(), err
    main(["identify", str(path), "--robot", "arm3", "--out", str(tmp_path / "q.json"), "--cutoff", "51"])
    assert "Nyquist" in capsys.readouterr().err


def test_still_joint_held_at_nominal_and_excited_joints_beat_it(arm3, still_log, tmp_path, capfd):
    """The fitted half never moves joint 3: it is reported unexcited, its parameters stay nominal, the held-out
    fit beats the nominal spec on joints 1-2 and is not worse on joint 3; no figure is NaN; the rows never
    straddle a gap."""
    log = still_log[0]
    path = write_log(tmp_path / "log.npz", log)
    assert main(["identify", str(path), "--robot", "arm3", "--out", str(tmp_path / "p.json"), "--holdout", "0.5"]) == 0
    text = (tmp_path / "p.json").read_text()
    d = json.loads(text)
    json.dumps(d, allow_nan=False)                                # no NaN or inf anywhere
    assert "nan" not in capfd.readouterr().err.lower()
    assert d["excitation"]["unexcited_joints"] == [3]
    v, nom = np.array(d["validation_rms_Nm"]), np.array(d["nominal_rms_Nm"])
    assert np.all(v[:2] < 0.97 * nom[:2]), (v, nom)
    assert v[2] <= 1.02 * nom[2], (v, nom)
    names = arm3.base_param_names
    a, a_nom = np.array(d["base_params"]), arm3.nominal_base_params
    for j, nm in enumerate(names):
        if nm.endswith("3"):
            assert a[j] == a_nom[j], nm
    assert sorted(d["prior"]["held_at_nominal"]) == sorted(nm for nm in names if nm.endswith("3"))
    # fitted instead of held, the still joint's parameters predict it far worse than the nominal spec
    free = identify_log(log, arm3, holdout=0.5, hold_still=False)
    print(f"joint 3 held-out RMS: held {v[2]:.3f}, fitted {free['validation_rms_Nm'][2]:.3f}, nominal {nom[2]:.3f} N m")
    assert free["validation_rms_Nm"][2] > 3 * nom[2] and free["verdict"] == "worse_than_nominal"
    r = rows(log, arm3)
    segs = segments(log.t)
    inside = np.zeros(len(r["t"]), bool)
    for s0, s1 in segs:
        inside |= (r["t"] >= log.t[s0] + 0.3 - 1e-9) & (r["t"] <= log.t[s1 - 1] - 0.3 + 1e-9)
    assert inside.all() and len(segs) > 3


def test_still_rows_are_information(arm3):
    """A slow log (|qd| < 0.25 rad/s: the former rule dropped the rows under 0.1 rad/s) of the model's own
    dynamics on parameters with 20 % more gravity: the fit finds the gravity parameters (the reference: the
    parameters the log was made with) to 2 %, and uses every row."""
    names = arm3.base_param_names
    a = arm3.nominal_base_params.copy()
    g = [names.index(nm) for nm in ("mx2", "mx3")]
    a[g] *= 1.2
    log = _synthetic(arm3, a, amp=0.5)
    assert (np.abs(log.qd) < 0.1).mean() > 0.2
    out = identify_log(log, arm3)
    est = np.array(out["base_params"])
    np.testing.assert_allclose(est[g], a[g], rtol=0.02)
    assert out["samples_fit"] + out["samples_validation"] == len(rows(log, arm3)["t"])


def test_worse_than_nominal_exits_3_naming_the_unexcited_joints(arm3, still_log, tmp_path, capfd):
    """Torques scaled by 1.6 in the fitted half only (the plant changed between the parts): the fit is worse than
    the nominal spec on the held-out half: exit 3, naming joint 3 as unexcited."""
    log = still_log[0]
    bad = log.select(np.ones(len(log.t), bool))
    half = log.t < log.t[0] + 0.5 * (log.t[-1] - log.t[0])
    bad.tau = bad.tau.copy()
    bad.tau[half] *= 1.6
    path = write_log(tmp_path / "bad.npz", bad)
    assert main(["identify", str(path), "--robot", "arm3", "--out", str(tmp_path / "p.json"), "--holdout", "0.5"]) == 3
    err = capfd.readouterr().err
    assert "worse than the nominal spec" in err and "does not excite: 3" in err
    assert json.loads((tmp_path / "p.json").read_text())["verdict"] == "worse_than_nominal"


def test_degrees_and_reversed_torque_sign_warned(arm3, tmp_path, capfd):
    log = _synthetic(arm3, arm3.nominal_base_params, w=(0.9, 1.3, 1.7))
    deg = log.select(np.ones(len(log.t), bool))
    deg.qd = np.rad2deg(log.qd)
    out = identify_log(deg, arm3)
    assert any("57.3" in w and "deg/s" in w for w in out["warnings"]), out["warnings"]
    assert identify_log(log, arm3)["warnings"] == []
    rev = log.select(np.ones(len(log.t), bool))
    rev.tau = log.tau.copy()
    rev.tau[:, 1] *= -1.0
    path = write_log(tmp_path / "rev.npz", rev)
    main(["identify", str(path), "--robot", "arm3", "--out", str(tmp_path / "p.json")])
    err = capfd.readouterr().err
    assert "joint 2: the nominal spec explains the torque with its sign flipped" in err and "reversed" in err
    assert "joint 1:" not in err and "joint 3:" not in err


def test_inertia_floor_option(arm3, still_log):
    """consistent=True: H(q, a) >= 0.5 H_nom(q) (generalised eigenvalues) at the fitted poses."""
    log = still_log[0]
    out = identify_log(log, arm3, holdout=0.5, consistent=True)
    a = np.array(out["base_params"])
    r = rows(log, arm3)
    for q in r["q"][: out["samples_fit"]: 20]:
        Hn = arm3.H(q, arm3.nominal_base_params)
        Li = np.linalg.inv(np.linalg.cholesky(Hn))
        assert np.linalg.eigvalsh(Li @ arm3.H(q, a) @ Li.T).min() >= 0.5 - 1e-6
