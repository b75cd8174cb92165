"""Robust to change after calibration: identify and calibrate on the plant as it is, then evaluate on
a plant whose friction rose 30 % with a Stribeck effect (Fs = 1.5 Fc, vs = 0.05 rad/s) and which carries an
unknown 1 kg payload from the start of the evaluation; force pulses (60 N, 60 ms, on a random link every
PULSE_EVERY s) measure detection (masking) alongside the false alarms.

Usage: python studies/changed_plant.py ROBOT EVAL_SECONDS OUT.json [--ident S] [--variants a,b,...]
Variants (the remedies, each measured with the same identification, calibration and evaluation seeds):
  none    the calibrated rule as it is (k sigma + 5 ms persistence + reversal band + inertia scaling)
  stick   + the static-friction term of the reversal band (detector.stick_band = 2 Fc^ where the joint is
          measured below ~0.3 rad/s and the desired velocity below ~0.5 rad/s: Stribeck / stick-slip)
  warm    + arming 2 s after the start (the adaptive estimate absorbs the unknown payload first)
  margin  + 0.3 Fc^ on every joint's threshold (friction drift after calibration)
  stick+warm
  all     stick + warm + margin (the monitor's defaults are stick and margin; warm is a per-task choice)
  all8    all, armed 8 s after the start instead of 2 s (the first pulse comes at 10 s)
  settle  all, and armed only once the adaptive estimate has settled (detector.arm_settle_rate = 0.5 %/s over
          1 s, observable; at least 2 s, at most 15 s): on the unchanged plant the estimate moves <= 0.25 %/s
          from the start, on the changed one 10.8 %/s at 2 s, 0.95 %/s at 5 s, 0.1 %/s at 10 s (measured)
  all+noise  all, with the online noise estimate (detector.noise_adapt_s = 5 s, thresholds raised at most 2x)
An alarm episode (rising edge of the threshold rule) starting within [onset, onset + 0.25 s] of a pulse is a
detection; every other episode is a false alarm. Thresholds: the paper's k (4 sigma joint 1, 3 others);
reaction none (the run goes on after an alarm). Calibration sees only the unchanged plant.
"""
import argparse
import json
import os
import time

import numpy as np

from armguard.runtime import load_model
from armguard.runtime.experiments.adaptive_identification import identify_robot
from armguard.runtime.experiments.runs import calibrate_scenario
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate

PULSE_EVERY = 20.0
OFF = {"stick_band": 0.0, "friction_margin": 0.0}           # the band's friction terms off (defaults: 2.0, 0.3)
STICK = {"stick_band": 2.0, "stick_width": 0.3}
VARIANTS = {"none": OFF, "stick": {**OFF, **STICK}, "warm": {**OFF, "arm_after_s": 2.0},
            "margin": {**OFF, "friction_margin": 0.3}, "stick+warm": {**OFF, **STICK, "arm_after_s": 2.0},
            "all": {**STICK, "arm_after_s": 2.0, "friction_margin": 0.3},
            "all8": {**STICK, "arm_after_s": 8.0, "friction_margin": 0.3},
            "settle": {**STICK, "arm_after_s": 2.0, "friction_margin": 0.3, "arm_settle_rate": 0.005},
            "all+noise": {**STICK, "arm_after_s": 2.0, "friction_margin": 0.3, "noise_adapt_s": 5.0,
                          "noise_max_scale": 2.0}}
CHANGE = {"friction_scale_v": 1.3, "friction_scale_c": 1.3, "stribeck": 1.5,
          "payload": {"mass": 1.0, "com": [0.0, 0.0, 0.05], "attach_time": 0.0}}


def score(r, starts, dt):
    alarm = r.log["alarm"].astype(int)
    rise = np.flatnonzero(np.diff(np.r_[0, alarm]) == 1) * dt
    hit, false, fa_t = np.zeros(len(starts), bool), 0, []
    for t in rise:
        k = np.flatnonzero((t >= starts) & (t <= starts + 0.25))
        if len(k):
            hit[k[0]] = True
        else:
            false += 1
            fa_t.append(round(float(t), 3))
    return hit, false, fa_t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("robot")
    ap.add_argument("eval_s", type=float)
    ap.add_argument("out")
    ap.add_argument("--ident", type=float, default=60.0)
    ap.add_argument("--variants", default="none,stick,warm,margin,stick+warm,all")
    ap.add_argument("--force", type=float, default=60.0, help="pulse force, N")
    ap.add_argument("--pulse-every", type=float, default=PULSE_EVERY, help="s between pulses")
    a = ap.parse_args()
    m = load_model(a.robot)
    t0 = time.time()
    _, ident, _ = identify_robot(m, duration=a.ident)
    a_hat = np.array(ident["a_hat"])
    task = {"kind": "fourier", "period": 8.0, "amplitude": 0.4, "candidates": 1, "torque_margin": 0.5}
    det = {"kind": "residual", "persistence_ms": 5.0, "reversal_band": True, "inertia_scaling": True}
    ctrl = {"initial": "nominal", "forgetting": 0.05}
    base = load_scenario("identify", robot_override=a.robot).replace(
        trajectory=task, detector=det, controller=ctrl, reaction={"kind": "none"}, seed=11)
    cal = calibrate_scenario(base.replace(duration=20.0), m, a_hat, repeats=2)
    rng = np.random.default_rng(5)
    starts = np.arange(10.0, a.eval_s - 1.0, a.pulse_every)
    events = [{"shape": "pulse", "link": int(rng.integers(2, m.n + 1)), "magnitude": a.force,
               "direction": rng.normal(size=3).round(3).tolist(), "point": [0.0, 0.0, 0.0], "start": float(s),
               "duration": 0.06} for s in starts]
    res = {"robot": a.robot, "eval_s": a.eval_s, "ident_s": a.ident, "identification_converged": ident["converged"],
           "relative_error_vs_plant_at_identification": ident["relative_error_vs_plant"], "change": CHANGE,
           "pulses": int(len(starts)),
           "pulse": f"{a.force:g} N, 60 ms, random link 2..n and direction, every {a.pulse_every:g} s from 10 s",
           "sigma_Nm": list(cal.sigma), "variants": {},
           "how": "studies/changed_plant.py: identify 60 s + calibrate 2 x 20 s on the unchanged perturbed plant "
                  "(seed 11), evaluate on the changed plant (seed 12), reaction none"}
    for name in a.variants.split(","):
        ev = base.replace(duration=a.eval_s, plant=CHANGE, events=tuple(events), seed=12,
                          detector={**det, **VARIANTS[name]})
        tv = time.time()
        r = simulate(ev, model=m, calibration=cal, a0=np.array(cal.a_hat), record=False)
        hit, false, fa_t = score(r, starts, ev.control_dt)
        err = float(np.linalg.norm(r.a_hat - r.a_true) / np.linalg.norm(r.a_true))
        res["variants"][name] = {"detector": {**det, **VARIANTS[name]}, "false_alarms": int(false),
                                 "false_alarms_per_hour": false / a.eval_s * 3600.0, "first_false_alarms_s": fa_t[:20],
                                 "detected": int(hit.sum()), "detection_rate": float(hit.mean()) if len(hit) else None,
                                 "relative_error_vs_plant_at_end": err, "armed": r.armed,
                                 "wall_s": time.time() - tv}
        print(name, json.dumps(res["variants"][name]), flush=True)
    res["wall_s"] = time.time() - t0
    tmp = a.out + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(res, fh, indent=1)
    os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
