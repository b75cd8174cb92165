"""The defaults on the five shipped arms, as a user meets them: `armguard calibrate ROBOT --out thr.json` (no
other option), then `armguard run ROBOT --scenario S --thresholds thr.json` of the `identify` motion
(initial = "calibrated", [detector] kind only, default reaction) with one pulse (60 N, 60 ms at 5 s) on the
middle link (ceil(n/2)) or the distal link (n), in world x or y; one run per pulse (the stop reaction ends a
run's judgement at its first detection). Prints one table per arm: false alarm (a detection before the
contact), detected, delay, the contact level's episodes before the pulse, the peak external joint torque
(ground truth, read back for the table only).

    nice -n 5 .venv/bin/python studies/default_arms.py [--robots arm3] [--work /tmp/armguard_default_arms]
        [--magnitude 60] [--duration-ms 60] [--out studies/out/default_arms.json] [--payload-watch KG]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

ROBOTS = ("planar2", "arm3", "puma560", "ur5", "panda")
SCENARIO = """name = "identify_pulse"
robot = "{robot}"
description = "The identify motion from the calibrated estimate, one pulse."
duration = {duration}
control_dt = 0.001
seed = {seed}

[trajectory]
kind = "fourier"
period = 6.0
harmonics = 5
amplitude = 0.8
torque_margin = 0.6
candidates = 8

[controller]
kind = "adaptive"
initial = "calibrated"
composite = "ls"
kd_scale = 40.0

[detector]
kind = "{detector}"

[[event]]
shape = "pulse"
link = {link}
magnitude = {magnitude}
direction = {direction}
start = {start}
duration = {pulse_s}
"""
DIRS = {"x": [1.0, 0.0, 0.0], "y": [0.0, 1.0, 0.0]}


def armguard(*args):
    exe = Path(sys.executable).with_name("armguard")
    r = subprocess.run([str(exe), *args], capture_output=True, text=True)
    if r.returncode not in (0, 4):
        raise RuntimeError(f"armguard {' '.join(args)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r.returncode


def arm(robot, work: Path, magnitude, pulse_ms, detector="residual", seed=0, start=5.0, duration=8.0, thr=None,
        calibrate_args=()):
    from armguard.runtime.model import load_model

    n = load_model(robot).n
    work.mkdir(parents=True, exist_ok=True)
    if thr is None:
        thr = work / "thr.json"
        if not thr.exists():
            armguard("calibrate", robot, "--out", str(thr), *calibrate_args)
    rows = []
    for where, link in (("middle", math.ceil(n / 2)), ("distal", n)):
        for dname, d in DIRS.items():
            tag = f"{where}_{dname}_{detector}_s{seed}"
            toml = work / f"{tag}.toml"
            toml.write_text(SCENARIO.format(robot=robot, duration=duration, seed=seed, link=link, magnitude=magnitude,
                                            direction=d, start=start, pulse_s=pulse_ms * 1e-3, detector=detector))
            out = work / f"run_{tag}"
            code = armguard("run", robot, "--scenario", str(toml), "--thresholds", str(thr), "--out", str(out))
            s = json.loads((out / "summary.json").read_text())
            log = np.load(out / "log.npz")
            tau_ext = np.abs(log["tau_ext"]).max(axis=0) if "tau_ext" in log else None
            t_c = s["t_contact_s"]
            td = s["t_detect_s"]
            false_alarm = bool(s["detected"] and (t_c is None or td < t_c))
            cont = (s.get("levels") or {}).get("contact") or {}
            before = [x for x in cont.get("t_s", []) if t_c is None or x < t_c]
            rows.append({"pulse": f"link {link} ({where}), {dname}", "link": link, "direction": dname,
                         "false_alarm": false_alarm, "t_detect_s": td, "t_contact_s": t_c,
                         "detected": bool(s["detected"] and not false_alarm),
                         "delay_ms": None if false_alarm or not s["detected"] else s["delay_ms"],
                         "contact_episodes_before": len(before), "exit": code, "fault": s.get("fault"),
                         "peak_tau_ext_Nm": None if tau_ext is None else float(tau_ext.max())})
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--work", default="/tmp/armguard_default_arms")
    ap.add_argument("--magnitude", type=float, default=60.0)
    ap.add_argument("--duration-ms", type=float, default=60.0)
    ap.add_argument("--detectors", default="residual")
    ap.add_argument("--out", default="studies/out/default_arms.json")
    ap.add_argument("--payload-watch", default=None, metavar="KG",
                    help="passed to `armguard calibrate` (0: the payload watch off; default: calibrate's own)")
    a = ap.parse_args(argv)
    res = {}
    for robot in a.robots.split(","):
        for det in a.detectors.split(","):
            rows = arm(robot, Path(a.work) / robot, a.magnitude, a.duration_ms, det,
                       calibrate_args=() if a.payload_watch is None else ("--payload-watch", a.payload_watch))
            res[f"{robot}/{det}"] = rows
            print(f"\n{robot}, {det} detector: `armguard calibrate {robot} --out thr.json`, then the identify "
                  f"motion with one {a.magnitude:g} N / {a.duration_ms:g} ms pulse at 5 s per run")
            print("| pulse | false alarm before contact | detected | delay, ms | contact-level episodes before "
                  "| peak tau_ext, N m |")
            print("|---|---|---|---|---|---|")
            for r in rows:
                fa = f"yes, at {r['t_detect_s']:.3f} s" if r["false_alarm"] else "0"
                d = "—" if r["delay_ms"] is None else f"{r['delay_ms']:.0f}"
                print(f"| {r['pulse']} | {fa} | {'yes' if r['detected'] else 'no'} | {d} | "
                      f"{r['contact_episodes_before']} | {r['peak_tau_ext_Nm']:.1f} |")
            sys.stdout.flush()
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
