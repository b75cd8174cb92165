"""The default thresholds over long free motion on a plant that changes: each arm calibrated with
`armguard calibrate ROBOT --out thr.json` (no option; reused from studies/default_arms.py's work folder), then
SECONDS of the identify motion (seed 7, not seen by calibration) from the calibrated estimate on a plant with
friction +30 % (viscous and Coulomb) and Stribeck (Fs = 1.5 Fc) from the start, and a 1 kg payload attached at
half time. Reaction none, so that every false alarm is counted: a false alarm is an episode (rising edge) of the
collision rule's condition. A copy of the run with force pulses (60 N, 60 ms, every 20 s from 10 s on, the
middle and the distal link in turn, world x and y in turn) gives the detection rate alongside: a pulse is
detected when an episode starts within [start, start + 60 ms + 200 ms]. A fault brakes the arm and ends a run (a
pulse that drives a wrist past its velocity limit): that pulse is reported as stopped by the fault, with the time
from its start, and the pulse run is made again without it, so that the pulses after it are judged too.

    nice -n 5 .venv/bin/python studies/changed_plant_long.py [--robots arm3] [--seconds 600]
        [--work /tmp/armguard_default_arms] [--out studies/out/changed_plant_long.json] [--rule JSON]

--rule merges rule fields into the file's rule, e.g. the payload allowance of `armguard calibrate --payload 1`
and the Coulomb margin: --rule '{"payload_kg": 1.0, "coulomb_margin": 0.2}' (runtime/control/uncertainty.py;
the terms are not part of the tail fit, so this is the file calibration writes with them).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROBOTS = ("planar2", "arm3", "puma560", "ur5", "panda")
GRACE_S = 0.2


def scenario(robot, seconds, pulses):
    from armguard.runtime.scenarios.scenario import load_scenario

    sc = load_scenario("identify", robot_override=robot)
    plant = {"friction_scale_v": 1.3, "friction_scale_c": 1.3, "stribeck": 1.5,
             "payload": {"mass": 1.0, "com": [0.0, 0.0, 0.05], "attach_time": seconds / 2}}
    return sc.replace(duration=seconds, seed=7, plant=plant, controller={"initial": "calibrated"},
                      detector={"kind": "residual"}, reaction={"kind": "none"}, events=tuple(pulses))


def pulses(n, seconds):
    out, links, dirs = [], (math.ceil(n / 2), n), ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    t, i = 10.0, 0
    while t + 1.0 < seconds:
        out.append({"shape": "pulse", "link": links[i % 2], "magnitude": 60.0, "direction": dirs[(i // 2) % 2],
                    "start": t, "duration": 0.06})
        t += 20.0
        i += 1
    return out


def episodes(t, active):
    a = np.asarray(active, bool)
    return t[np.flatnonzero(a & ~np.r_[False, a[:-1]])]


def arm(robot, seconds, work: Path, rule=None):
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.model import load_model
    from armguard.runtime.simulation.loop import simulate

    sys.path.insert(0, str(Path(__file__).parent))
    from default_arms import armguard

    m = load_model(robot)
    thr = work / robot / "thr.json"
    if not thr.exists():
        thr.parent.mkdir(parents=True, exist_ok=True)
        armguard("calibrate", robot, "--out", str(thr))
    cal = load_calibration(thr, m, detector="residual")
    if rule:                                  # a remedy: rule fields edited (e.g. {"friction_margin": 1.0})
        import dataclasses

        cal = dataclasses.replace(cal, rule={**cal.rule, **rule})
    t0 = time.time()
    free = simulate(scenario(robot, seconds, ()), model=m, calibration=cal, record=True)
    ep = episodes(free.t, free.log["alarm"])
    half = seconds / 2
    ps, stops, fault_out = pulses(m.n, seconds), [], None
    while True:
        hit = simulate(scenario(robot, seconds, ps), model=m, calibration=cal, record=True)
        f = hit.fault
        if f is None:
            break
        # a fault brakes the arm and ends the run: the pulse under which it came is a stop (delay from its start);
        # the run is made again without it, so that the pulses after it are still judged
        under = [p for p in ps if p["start"] <= f["t_s"] < p["start"] + p["duration"] + GRACE_S]
        if not under:
            fault_out = f                     # a fault outside any pulse: reported, the run ends there
            break
        stops.append({**f, "pulse_start_s": under[0]["start"], "link": under[0]["link"],
                      "delay_ms": round((f["t_s"] - under[0]["start"]) * 1e3, 1)})
        ps = [p for p in ps if p is not under[0]]
    eh = episodes(hit.t, hit.log["alarm"])
    ps = [p for p in ps if p["start"] < hit.t[-1]]      # the pulses the run reached
    det = [any(p["start"] <= e < p["start"] + p["duration"] + GRACE_S for e in eh) for p in ps]
    delays = [min(e - p["start"] for e in eh if p["start"] <= e < p["start"] + p["duration"] + GRACE_S) * 1e3
              for p, d in zip(ps, det) if d]
    inside = lambda e: any(p["start"] <= e < p["start"] + p["duration"] + GRACE_S for p in ps)   # noqa: E731
    return {"robot": robot, "seconds": seconds, "false_alarms": int(len(ep)),
            "false_alarms_before_payload": int((ep < half).sum()),
            "false_alarms_after_payload": int((ep >= half).sum()),
            "false_alarm_times_s": ep[:60].round(3).tolist(), "fault": free.fault, "fault_pulses": fault_out,
            "pulses": len(ps) + len(stops), "detected": int(sum(det)), "fault_stops": stops,
            "median_delay_ms": float(np.median(delays)) if delays else None,
            "false_alarms_in_pulse_run": int(sum(not inside(e) for e in eh)),
            # each such episode's time after the latest pulse's start (s; None before the first pulse)
            "pulse_run_false_alarms_after_pulse_s": [
                round(float(e - max([p["start"] for p in ps if p["start"] <= e], default=math.nan)), 3)
                for e in eh if not inside(e)][:60],
            "wall_s": time.time() - t0}


def _stops(stops) -> str:
    return ", ".join(f"{x['kind']} j{x['joint']} {x['delay_ms']:.0f} ms into the pulse at {x['pulse_start_s']:.0f} s"
                     for x in stops) or "-"


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--work", default="/tmp/armguard_default_arms")
    ap.add_argument("--out", default="studies/out/changed_plant_long.json")
    ap.add_argument("--rule", default="", help='JSON of rule fields to change, e.g. \'{"friction_margin": 1.0}\'')
    a = ap.parse_args(argv)
    rule = json.loads(a.rule) if a.rule else None
    rows = []
    print("| arm | false alarms (free, before / after the payload) | pulses detected | stopped by a fault | "
          "median delay, ms | false alarms in the pulse run | fault |")
    print("|---|---|---|---|---|---|---|")
    for robot in a.robots.split(","):
        r = arm(robot, a.seconds, Path(a.work), rule)
        rows.append(r)
        print(f"| {robot} | {r['false_alarms']} ({r['false_alarms_before_payload']} / "
              f"{r['false_alarms_after_payload']}) | {r['detected']}/{r['pulses']} | "
              f"{_stops(r['fault_stops'])} | "
              f"{r['median_delay_ms'] or float('nan'):.0f} | "
              f"{r['false_alarms_in_pulse_run']} | {r['fault'] or r['fault_pulses'] or '-'} |")
        sys.stdout.flush()
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
