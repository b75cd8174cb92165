"""The defaults on logs of every shipped arm: realistic logs (the simulated sensors, then logs.io.degrade: gaps of
up to 9 ms, 4 per s, stamps jittered by 20 us, no desired trajectory) of the identify motion (adaptive from the
nominal model) on each arm. Parameters from `identify` (logs.identify.identify_log) on a first collision-free
log (FREE, seed 11). Two ways to the thresholds, as a user would:
  until   `replay LOG --calibrate-until T/2` on a second log (seed 12): the rule chosen on its first half
  log     `calibrate --log FREE` (logs.calibrate.calibrate_log), then `replay LOG --thresholds`
Both on the momentum detector (replay's default). False alarms are counted on LOG's second half (outside the
injections); injections: 60 N, 100 ms contacts on the middle and distal links, world x and y, every 4 s in
the second half (logs.inject).

    nice -n 5 .venv/bin/python studies/log_defaults.py [--robots arm3] [--seconds 40]
        [--out studies/out/log_defaults.json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROBOTS = ("planar2", "arm3", "puma560", "ur5", "panda")


def free_log(model, seconds, seed):
    from armguard.runtime.experiments.adaptive_identification import identification_scenario
    from armguard.runtime.logs.io import degrade, run_log
    from armguard.runtime.simulation.loop import simulate

    sc = identification_scenario(model.name, duration=seconds, seed=seed)
    return degrade(run_log(simulate(sc, model=model)), seed=seed)


def arm(robot, seconds):
    from armguard.runtime.control.monitor import MonitorOptions
    from armguard.runtime.logs.calibrate import calibrate_log
    from armguard.runtime.logs.identify import identify_log
    from armguard.runtime.logs.inject import parse_injection
    from armguard.runtime.logs.replay import replay
    from armguard.runtime.model import load_model

    m = load_model(robot)
    free = free_log(m, seconds, 11)
    a = np.asarray(identify_log(free, m)["base_params"], float)
    log = free_log(m, seconds, 12)
    half = log.t[0] + seconds / 2
    links = (math.ceil(m.n / 2), m.n)
    inj = [parse_injection(f"link={links[i % 2]},force=60,start={half + 2 + 4 * i:.3f},duration=0.1,"
                           f"direction={'xy'[(i // 2) % 2]}", m.n) for i in range(int((seconds / 2 - 3) // 4))]
    opts = MonitorOptions(detector="momentum", dt0=float(np.median(np.diff(log.t))))
    out = {"robot": robot, "seconds": seconds}
    cal = calibrate_log(free, m, "momentum", (), a, source="free log, seed 11")
    for name, kw in (("until", {"calibrate_until": seconds / 2}), ("log", {"calibration": cal})):
        res = replay(log, m, opts, a_hat=a, injections=inj, **kw)
        s = res.summary
        # false alarms on the second half only (the "until" window is its first half; the same span for "log")
        fa = [x for x in s["false_alarm_times_s"] if x >= half]
        det = [i["detected"] for i in s["injections"]]
        slow = (res.calibration.rule or {}).get("slow_scale")      # sigma's slow class (None: off)
        peaks = []          # per injection: the largest |r - mu| / threshold over it (+50 ms) and its joint
        for j in inj:
            sel = (res.t >= j.start) & (res.t < j.start + j.duration + 0.05)
            ratio = np.abs(res.residual[sel] - res.mu) / res.threshold[sel] if sel.any() else np.zeros((1, m.n))
            peaks.append({"link": j.link, "peak": round(float(ratio.max()), 3),
                          "joint": int(np.unravel_index(np.argmax(ratio), ratio.shape)[1]) + 1})
        d = [i["delay_ms"] for i in s["injections"] if i["detected"]]
        out[name] = {"false_alarms_second_half": len(fa), "injections": len(det), "detected": int(sum(det)),
                     "median_delay_ms": float(np.median(d)) if d else None, "rule": s.get("rule"),
                     "k": [round(x, 2) for x in s["k"]], "fault": s["fault"], "peaks": peaks,
                     "slow_scale": slow and [round(x, 2) for x in slow]}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--seconds", type=float, default=40.0)
    ap.add_argument("--out", default="studies/out/log_defaults.json")
    a = ap.parse_args(argv)
    rows = []
    print("| arm | thresholds from | false alarms (second half) | injections detected | median delay, ms | fault |")
    print("|---|---|---|---|---|---|")
    for robot in a.robots.split(","):
        r = arm(robot, a.seconds)
        rows.append(r)
        for name in ("until", "log"):
            x = r[name]
            how = "--calibrate-until T/2" if name == "until" else "calibrate --log FREE"
            dl = "–" if x["median_delay_ms"] is None else f"{x['median_delay_ms']:.0f}"
            print(f"| {robot} | {how} | {x['false_alarms_second_half']} | {x['detected']}/{x['injections']} | {dl} | "
                  f"{x['fault'] or '-'} |")
        sys.stdout.flush()
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
