"""Geometry and scoring helpers of runtime/experiments/reactions.py (no simulation)."""

from __future__ import annotations

import numpy as np
import pytest

from armguard.derive.spec import load_spec
from armguard.runtime.experiments.reactions import HALF, MOVES, force_figures, placement, quintic_time
from armguard.sim.kinematics import forward_kinematics, joint_axes


def _capsule_to_box(spec, q, link, center):
    """Distance (m) from link's capsule axis (sampled) to the axis-aligned box of half extent HALF."""
    fr = forward_kinematics(spec, q)
    o, _ = joint_axes(spec, fr)
    b = o[link] if link < spec.n else fr[spec.n][:3, 3]
    pts = o[link - 1] + np.linspace(0, 1, 201)[:, None] * (b - o[link - 1])
    return float(np.linalg.norm(np.maximum(np.abs(pts - center) - HALF, 0.0), axis=1).min())


@pytest.mark.parametrize("robot", sorted(MOVES))
def test_box_is_met_at_the_planned_point_of_the_path(robot):
    spec = load_spec(robot)
    q0, q1, link, s, frac = MOVES[robot][:5]
    center, _, q_touch = placement(spec, q0, q1, link, s, frac)
    q0, q1 = np.array(q0), np.array(q1)
    assert _capsule_to_box(spec, q_touch, link, center) == pytest.approx(0.04, abs=2e-3)     # capsule radius
    assert _capsule_to_box(spec, q0 + (frac - 0.1) * (q1 - q0), link, center) > 0.045        # clear before
    assert _capsule_to_box(spec, q0 + (frac + 0.1) * (q1 - q0), link, center) < 0.035        # pressed in after


def test_quintic_time():
    for f in (0.1, 0.315, 0.5, 0.8):
        tau = quintic_time(f)
        assert 10 * tau**3 - 15 * tau**4 + 6 * tau**5 == pytest.approx(f, abs=1e-9)


def test_force_figures_peak_and_held_window():
    class R:
        t = np.arange(1, 3001) * 1e-3
        t_contact = 1.0
        log = {"contact_force": np.zeros((3000, 2))}
    R.log["contact_force"][1000:1100, 1] = 300.0             # a 300 N peak right after contact
    R.log["contact_force"][2800:, 0] = 50.0                 # 50 N over the last 0.2 s
    f = force_figures(R)
    assert f["peak_N"] == 300.0
    assert f["held_N"] == pytest.approx(50.0)
    assert force_figures(R, window=1.0)["held_N"] == pytest.approx(0.0)   # last 0.2 s of [1.0, 2.0] s


def test_cup_boundary_is_the_last_speed_spared_before_the_first_crush():
    from armguard.runtime.experiments.cup_speed import cup_boundary

    rows = [{"detector": "residual", "reaction": "stop", "approach_speed_mps": v, "crushed": c, "false_alarm": False}
            for v, c in ((0.3, True), (0.1, False), (0.2, False), (0.25, True), (0.35, False))]
    b = cup_boundary(rows, "stop")
    assert (b["spared_up_to_mps"], b["first_crushed_mps"]) == (0.2, 0.25)     # 0.35 spared again: not counted
    assert cup_boundary(rows, "float")["spared_up_to_mps"] is None


def test_shipped_clamp_scenario_matches_the_experiment():
    from armguard.runtime.scenarios.scenario import load_scenario

    sc = load_scenario("clamp")
    q0, q1, link, s, frac, t_clamp = MOVES["arm3"][:6]
    center, _, _ = placement(load_spec("arm3"), q0, q1, link, s, frac)
    assert sc.obstacles[0]["center"] == pytest.approx(center, abs=1e-5)
    assert sc.trajectory["points"] == [list(q0), list(q1)] and sc.trajectory["segment_time"] == t_clamp


def test_free_standing_hand_recoils_after_the_hit():
    """The impact case's obstacle: a 0.6 kg hand hanging free (gravity cancelled) is pushed away by the hit."""
    from armguard.runtime.experiments.reactions import move_scenario
    from armguard.runtime.model import load_model
    from armguard.runtime.simulation.loop import simulate

    model = load_model("arm3")
    q0, q1, link, s, frac, _, t_impact = MOVES["arm3"]
    center, _, _ = placement(model.spec, q0, q1, link, s, frac)
    ob = {"kind": "free", "region": "hand", "center": [float(x) for x in center], "half_extents": [HALF] * 3}
    sc = move_scenario("arm3", t_impact, obstacles=(ob,)).replace(duration=1.6)
    r = simulate(sc, model=model, detector="none")
    out = r.obstacles["free1"]
    assert r.t_contact is not None and out["mass"] == pytest.approx(0.6)
    assert 20.0 < out["peak_force"] < 280.0
    f = r.log["contact_force"].sum(axis=1)
    assert f[-100:].max() == 0.0                  # it has flown off: no contact at the end
    assert out["displacement"] > 0.05             # m
