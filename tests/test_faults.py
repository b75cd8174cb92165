"""In the loop: sensor faults injected by a scenario end in a brake, never in a runaway; the
fault is reported (summary.json) and `armguard run` exits 4. Short arm3 runs (1.5 s, fault at 0.8 s)."""

import json

import numpy as np
import pytest

from armguard.cli import main
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import ScenarioError, load_scenario
from armguard.runtime.simulation.loop import simulate
from support import ROOT


@pytest.fixture(scope="module")
def arm3():
    return load_model("arm3")


def _sc(fault, velocity="fd", detector="none"):
    return load_scenario("cup").replace(
        duration=1.5, obstacles=(), seed=4, controller={"initial": "true"},
        trajectory={"kind": "fourier", "period": 4.0, "amplitude": 0.4, "candidates": 1},
        detector={"kind": detector}, faults=(fault,),
        plant={"sensors": {"counts_per_rev": 131072, "velocity": velocity, "delay_steps": 1,
                           "qd_noise": 0.01 if velocity == "true" else 0.0}})


@pytest.mark.parametrize("velocity", ["fd", "true"])
@pytest.mark.parametrize("kind,duration,magnitude,expect,within_s", [
    ("nan", 0.05, 0.0, {"nonfinite_q"}, 0.003),
    ("stuck", 1.0, 0.0, {"stuck", "consistency"}, 0.3),
    ("spike", 0.0, 0.05, {"velocity_limit", "consistency"}, 0.003),
    ("dropout", 0.3, 0.0, {"stuck", "consistency"}, 0.3),
])
def test_fault_kinds_end_in_a_brake(arm3, kind, duration, magnitude, expect, within_s, velocity):
    f = {"kind": kind, "joint": 2, "start": 0.8, "duration": duration, "magnitude": magnitude}
    r = simulate(_sc(f, velocity), model=arm3)
    assert r.fault is not None and r.fault["kind"] in expect, r.fault
    assert 0.8 <= r.fault["t_s"] <= 0.8 + within_s
    k = int(round(r.fault["t_s"] / r.dt))
    q = r.log["q"]
    assert np.abs(q[:k] - r.log["q_des"][:k]).max() < 0.5     # true excursion before the fault (measured <= 0.31)
    assert np.abs(q[k:] - q[k]).max() < 0.1                  # no runaway: the brake stops it within 0.1 rad
    assert np.abs(r.log["qd"][-1]).max() < 0.01               # and the arm is still at the end
    assert len(r.t) == k + 500                                # braked for 0.5 s, then the run ends


@pytest.mark.parametrize("velocity", ["fd", pytest.param("true", marks=pytest.mark.slow)])
def test_small_faults_measured_outcomes(arm3, velocity):
    """A 20 ms extra delay on one joint is tolerated: no fault and no runaway (measured on the perturbed default
    plant: tracking error 0.042-0.046 rad against 0.022 rad without the extra delay); a 20 ms dropout
    too with a separate velocity sensor; with a finite-difference velocity the jump after it reads as
    a velocity beyond 1.5 qd_max, a fault (measured: 6 rad/s for 0.3 rad/s motion)."""
    base = simulate(_sc({"kind": "delay", "joint": 3, "start": 0.8, "duration": 0.5, "magnitude": 0.0}, velocity),
                    model=arm3)
    r = simulate(_sc({"kind": "delay", "joint": 3, "start": 0.8, "duration": 0.5, "magnitude": 0.02}, velocity),
                 model=arm3)
    track, track0 = (np.abs(x.log["q"] - x.log["q_des"]).max() for x in (r, base))
    assert base.fault is None and r.fault is None and track < 0.1 and track0 < 0.05, (track, track0)
    r = simulate(_sc({"kind": "dropout", "joint": 1, "start": 0.8, "duration": 0.02}, velocity), model=arm3)
    if velocity == "true" or r.fault is None:
        # with the default sensor chain the fd jump after the dropout may stay under 1.5 qd_max: then no
        # fault, and the arm must still track (measured after the honest-defaults change: no fault with fd)
        assert r.fault is None and np.abs(r.log["q"] - r.log["q_des"]).max() < 0.1
    else:
        assert r.fault["kind"] == "velocity_limit" and np.abs(r.log["qd"][-1]).max() < 0.01


def test_stuck_encoder_without_the_monitor_would_run_away(arm3):
    """The reference for the test above: the same stuck encoder with the fault checks off runs away."""
    from armguard.runtime.simulation import loop

    orig = loop.monitor_for

    def no_checks(*a, **kw):
        m = orig(*a, **kw)
        m.opt.check_faults = False
        return m

    loop.monitor_for = no_checks
    try:
        r = simulate(_sc({"kind": "stuck", "joint": 1, "start": 0.8, "duration": 0.7}), model=arm3)
    finally:
        loop.monitor_for = orig
    assert r.fault is None and np.abs(r.log["q"] - r.log["q_des"]).max() > 1.0


def test_run_exits_4_with_the_fault_in_summary(tmp_path, capsys):
    sc = tmp_path / "f.toml"
    sc.write_text((ROOT / "scenarios" / "converge.toml").read_text().replace("duration = 60.0", "duration = 1.0")
                  + '\n[[fault]]\nkind = "nan"\njoint = 2\nstart = 0.5\nduration = 0.1\n')
    assert main(["run", "--scenario", str(sc), "--out", str(tmp_path / "o")]) == 4
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["fault"] == {"kind": "nonfinite_q", "joint": 2, "t_s": pytest.approx(0.5, abs=1.5e-3)}  # 1-step delay
    assert "fault" in capsys.readouterr().out
    assert (tmp_path / "o" / "armlog.npz").exists()


@pytest.mark.parametrize("text,field", [
    ('kind = "melt"\njoint = 1\nstart = 0.1', "fault[1].kind"),
    ('kind = "nan"\njoint = 0\nstart = 0.1', "fault[1].joint"),
    ('kind = "nan"\njoint = 4\nstart = 0.1', "fault[1].joint"),
    ('kind = "nan"\njoint = 1\nstart = 5.0', "fault[1].start"),
    ('kind = "nan"\njoint = 1', "fault[1].start"),
    ('kind = "nan"\njoint = 1\nstart = 0.1\nduration = -1.0', "fault[1].duration"),
    ('kind = "spike"\njoint = 1\nstart = 0.1\nmagnitude = 90.0', "fault[1].magnitude"),
    ('kind = "delay"\njoint = 1\nstart = 0.1\nmagnitude = 5.0', "fault[1].magnitude"),
    ('kind = "nan"\njoint = 1\nstart = 0.1\ncolour = 1', "fault[1].colour"),
])
def test_bad_fault_tables_are_named(tmp_path, text, field, capsys):
    sc = tmp_path / "f.toml"
    sc.write_text((ROOT / "scenarios" / "converge.toml").read_text().replace("duration = 60.0", "duration = 1.0")
                  + f"\n[[fault]]\n{text}\n")
    with pytest.raises(ScenarioError) as e:
        load_scenario(sc)
    assert e.value.field == field
    assert main(["run", "--scenario", str(sc), "--out", str(tmp_path / "o")]) == 2
    assert field in capsys.readouterr().err


def _frozen_while_desired_moved(r, travel=0.05, stuck_s=0.03):
    """Joints (0-based) whose reading stayed bit-identical for stuck_s while the desired position moved more than
    `travel` since the freeze: where the former rule (frozen + desired travel) declared a stuck encoder."""
    qm, qdes, t = r.log["q_meas"], r.log["q_des"], r.t
    changed, at, hit = np.full(qm.shape[1], t[0]), qdes[0].copy(), set()
    for k in range(1, len(t)):
        moved = qm[k] != qm[k - 1]
        changed[moved], at[moved] = t[k], qdes[k][moved]
        hit |= set(np.flatnonzero(~moved & (t[k] - changed >= stuck_s - 1e-9) & (np.abs(qdes[k] - at) > travel)))
    return hit


@pytest.mark.parametrize("encoders", ["noise-free", "default"])
def test_a_joint_held_by_stiction_is_not_a_stuck_encoder(encoders):
    """puma560, the identify motion on a plant whose friction rose 30 % with a Stribeck effect (Fs = 1.5 Fc):
    the wrist sticks while its desired position moves on (measured with noise-free encoders: the former rule,
    frozen + desired travel, faulted on joint 4 at 0.279 s; frozen + desired travel and away from the reading,
    on joint 5 at 0.837 s). The torque beyond gravity stays within 1.9 Fc^ < 2 Fc^ (static friction holds
    it) and each hold ends within 64 ms, so no fault (studies/stuck_vs_still.py --cases still,torque)."""
    plant = {"friction_scale_v": 1.3, "friction_scale_c": 1.3, "stribeck": 1.5}
    if encoders == "noise-free":
        plant["sensors"] = {"q_noise_quanta": 0.0}
    sc = load_scenario("identify", "puma560").replace(duration=1.2, plant=plant)
    r = simulate(sc)
    assert r.fault is None, r.fault
    if encoders == "noise-free":
        assert {3, 4} <= _frozen_while_desired_moved(r)       # the stiction holds did happen


def test_a_stuck_light_wrist_encoder_is_still_caught():
    """puma560 joint 5's encoder frozen at 0.8 s: the light wrist runs away under a torque only 1.8 Fc^ beyond
    gravity, which static friction could hold, so the torque does not tell; the freeze lasting stuck_hold_s
    more does (measured 274 ms after the injection; the former rule: 82 ms)."""
    f = {"kind": "stuck", "joint": 5, "start": 0.8, "duration": 0.7}
    sc = load_scenario("identify", "puma560").replace(
        duration=1.5, seed=4, controller={"initial": "true"}, detector={"kind": "none"}, faults=(f,),
        trajectory={"kind": "fourier", "period": 4.0, "amplitude": 0.4, "candidates": 1},
        plant={"sensors": {"counts_per_rev": 131072, "velocity": "fd", "delay_steps": 1}})
    r = simulate(sc)
    assert r.fault is not None and r.fault["kind"] == "stuck" and r.fault["joint"] == 5, r.fault
    assert 0.8 < r.fault["t_s"] <= 0.8 + 0.35
