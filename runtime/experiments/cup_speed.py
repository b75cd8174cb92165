"""The paper cup against approach speed, arm3: spared or crushed per reaction and detector, and why.

Written by `python -m armguard.runtime.experiments.reactions --only cup` (and `--only why`) to bench/cup_speed.json.
Same setup as runtime/experiments/reactions.py (nominal start, perturbed plant, default sensors, thresholds from
collision-free runs of the same path); the cup, its stand, plant and sensors are scenarios/cup.toml's.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from armguard.runtime.experiments.reactions import (
    PERSISTENCE_MS,
    PREFILTER_MS,
    REACTIONS,
    RUNS_CAL,
    calibrate_move,
    point_speed,
    quintic_time,
)

CUP_Q_START = (0.0, -0.4, -0.65)  # rad: this study's start (forearm 33 deg above horizontal), as recorded
CUP_Q_END = (0.0, -0.4, -2.0)     # rad: pressed on past the cup
CUP_AS_RECORDED = ({"kind": "cup", "collapse": True},)   # the cup gives way once crushed (bench/cup_speed.json)


def cup_rows(T_list, reactions=REACTIONS, quick=False, log=print, detector="residual", prefilter_ms=None) -> list:
    """The cup scenario (arm3, cup at its default placement: forearm horizontal at q3 = -1.17 rad) with the
    forearm's move CUP_Q_START -> CUP_Q_END in T s (T varied), the cup collapsing once crushed.
    Returns rows: crushed or spared per reaction and speed."""
    from armguard.runtime.model import load_model
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate
    from armguard.sim.kinematics import forward_kinematics
    from armguard.sim.world import default_cup_placement

    model = load_model("arm3")
    base = load_scenario("cup").replace(obstacles=CUP_AS_RECORDED)
    pl = default_cup_placement(model.spec)
    fr = forward_kinematics(model.spec, np.array(pl.q_touch))
    pt = fr[2][:3, 3] + 0.30 / 0.48 * (fr[3][:3, 3] - fr[2][:3, 3])     # the forearm point above the cup's axis
    local = fr[3][:3, :3].T @ (pt - fr[3][:3, 3])
    q0 = np.array(CUP_Q_START)
    frac = float((np.array(pl.q_touch) - q0)[2] / (np.array(CUP_Q_END) - q0)[2])
    out = []
    for T in T_list:
        start = base.trajectory.get("start_delay", 0.5)
        tr = {"kind": "waypoints", "points": [list(CUP_Q_START), list(CUP_Q_END)], "segment_time": float(T),
              "start_delay": start}
        sc = dataclasses.replace(base, controller={"kind": "adaptive"}, trajectory=tr,
                                 duration=round(start + quintic_time(frac) * T + 0.8, 3))
        pre = PREFILTER_MS if prefilter_ms is None else prefilter_ms
        cal, a_cal, k = calibrate_move(sc, model, runs=1 if quick else RUNS_CAL, detector=detector, prefilter_ms=pre)
        det = {"kind": detector, "k": [float(x) for x in k], "persistence_ms": PERSISTENCE_MS, "prefilter_ms": pre}
        log(f"cup {detector} T {T:4.2f} s: calibrated k = {np.round(k, 2).tolist()} "
            f"sigma = {np.round(cal.sigma, 3).tolist()}")
        for rk in reactions:
            res = simulate(dataclasses.replace(sc, detector=det, reaction={"kind": rk}), model=model,
                           calibration=cal, a0=np.array(a_cal))
            cup = res.obstacles.get("cup1", {})
            fa = res.detected and res.t_contact is not None and res.t_detect <= res.t_contact
            tc = res.t_contact
            speed = point_speed(model.spec, 3, local, res.log["q"], res.t, tc)
            row = {"segment_time_s": T, "detector": detector, "prefilter_ms": pre, "reaction": rk,
                   "approach_speed_mps": speed,
                   "crushed": bool(cup.get("crushed")), "peak_N": round(float(cup.get("peak_force", 0.0)), 2),
                   "crush_force_N": cup.get("crush_force"), "detected": res.detected, "false_alarm": bool(fa),
                   "delay_ms": None if (not res.detected or fa) else round(res.delay_ms, 1),
                   "time_to_crush_ms": None if cup.get("crush_time") is None or tc is None
                   else round((cup["crush_time"] - tc) * 1e3, 1), "k": np.round(k, 2).tolist(), "fault": res.fault}
            out.append(row)
            sp = row["approach_speed_mps"]
            log(f"cup {detector} T {T:4.2f} s ({sp and round(sp, 3)} m/s) {rk:7s} "
                f"{'CRUSHED' if row['crushed'] else 'spared '} peak {row['peak_N']:6.1f} N "
                f"delay {row['delay_ms']} ms crush after {row['time_to_crush_ms']} ms")
    return out


def cup_why(T, log=print) -> dict:
    """Why the cup is crushed at segment time T (s): one 'none' run (residual detector, momentum observer run
    alongside, each calibrated as in cup_rows); over [contact, crush] the largest |r_i - mu_i| / (k_i sigma_i) per
    joint of both residuals, the true joint-3 torque at the crush and when it first passes the residual's
    threshold (ground truth, N m)."""
    from armguard.runtime.model import load_model
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate
    from armguard.sim.world import default_cup_placement

    model = load_model("arm3")
    base = load_scenario("cup").replace(obstacles=CUP_AS_RECORDED)
    pl = default_cup_placement(model.spec)
    q0 = np.array(CUP_Q_START)
    frac = float((np.array(pl.q_touch) - q0)[2] / (np.array(CUP_Q_END) - q0)[2])
    tr = {"kind": "waypoints", "points": [list(CUP_Q_START), list(CUP_Q_END)], "segment_time": float(T),
          "start_delay": base.trajectory.get("start_delay", 0.5)}
    sc = dataclasses.replace(base, controller={"kind": "adaptive"}, trajectory=tr,
                             duration=round(tr["start_delay"] + quintic_time(frac) * T + 0.8, 3))
    cal, a, k = calibrate_move(sc, model, detector="residual")
    calm, _, km = calibrate_move(sc, model, detector="momentum")
    det = {"kind": "residual", "k": [float(x) for x in k], "persistence_ms": PERSISTENCE_MS,
           "prefilter_ms": PREFILTER_MS}
    r = simulate(dataclasses.replace(sc, detector=det, reaction={"kind": "none"}), model=model, calibration=cal,
                 a0=np.array(a), record_momentum=True)
    cup, tc = r.obstacles["cup1"], r.t_contact
    if tc is None or cup.get("crush_time") is None:
        return {"segment_time_s": T, "crushed": False}
    w = (r.t >= tc) & (r.t <= cup["crush_time"] + 1e-9)
    thr, thr_m = k * np.array(cal.sigma), km * np.array(calm.sigma)
    z = np.abs(r.log["r"][w] - np.array(cal.mu)).max(axis=0) / thr
    zm = np.abs(r.log["r_mom"][w] - np.array(calm.mu)).max(axis=0) / thr_m
    te3 = np.abs(r.log["tau_ext"][w][:, 2])
    over = np.flatnonzero(te3 > thr[2])
    out = {"segment_time_s": T, "t_contact_s": tc, "time_to_crush_ms": round((cup["crush_time"] - tc) * 1e3, 1),
           "residual_max_over_threshold": np.round(z, 3).tolist(),
           "momentum_max_over_threshold": np.round(zm, 3).tolist(),
           "residual_threshold_Nm": np.round(thr, 3).tolist(), "momentum_threshold_Nm": np.round(thr_m, 3).tolist(),
           "tau_ext3_at_crush_Nm": round(float(te3[-1]), 3),
           "tau_ext3_passes_residual_threshold_ms": None if not over.size
           else round(float(r.t[w][over[0]] - tc) * 1e3, 1),
           "detected_ms": r.delay_ms}
    log(f"why at T {T}: {out}")
    return out


def cup_boundary(rows, reaction, detector="residual") -> dict:
    """Highest approach speed up to which the cup is spared at every speed tried with `reaction` and `detector`,
    and the lowest speed at which it is crushed."""
    rs = sorted((r for r in rows if r["reaction"] == reaction and r["detector"] == detector
                 and r["approach_speed_mps"] is not None),
                key=lambda r: r["approach_speed_mps"])
    spared_up_to, crushed_from = None, None
    for r in rs:
        if r["crushed"] or r["false_alarm"]:
            crushed_from = r["approach_speed_mps"] if r["crushed"] else crushed_from
            break
        spared_up_to = r["approach_speed_mps"]
    return {"detector": detector, "reaction": reaction, "spared_up_to_mps": spared_up_to,
            "first_crushed_mps": crushed_from}
