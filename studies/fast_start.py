"""Fast starts with the plain defaults, arm3: the calibrated (quiet) arming against the former fixed 0.2 s delay.

`armguard calibrate arm3 --out thr.json` (no other option), and a copy of that file without its `arming` objects
(the fixed delay arm_after_s = 0.2 s a file without one falls back to). Then `armguard run` with either file:

- cup: scenarios/cup.toml (stop reaction) with the forearm's path 1x, 1.5x, 2x as fast (segment_time 3.0, 2.0,
  1.5 s), with its 0.5 s start delay and with none (the arm moving from the first sample);
- identify: the identify motion (initial = "calibrated", reaction none: every alarm counted) with its Fourier
  period 6, 4, 3 s (1x, 1.5x, 2x), 4 s, one 60 N / 60 ms pulse on the distal link at 1.0 s (after the start) or
  at 0.02 s (inside the unarmed time: what the unarmed level k_unarmed catches);

for the residual, momentum and id detectors. Per run: the alarm before the contact (false alarm), detected, the
delay, when and why the rule armed (summary.json `armed`), the cup's peak force and whether it was crushed.

    nice -n 5 .venv/bin/python studies/fast_start.py [--work /tmp/armguard_fast_start]
        [--out studies/out/fast_start.json]          # then --summary reprints the summary table
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IDENT = """name = "identify_fast"
robot = "arm3"
description = "The identify motion from the calibrated estimate, one pulse."
duration = 4.0
control_dt = 0.001
seed = 0

[trajectory]
kind = "fourier"
period = {period}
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
kind = "residual"      # the command line's --detector chooses (a scenario's kind does not take id)

[reaction]
kind = "none"

[[event]]
shape = "pulse"
link = 3
magnitude = 60.0
direction = [1.0, 0.0, 0.0]
start = {start}
duration = 0.06
"""
SPEEDS = {"1x": (3.0, 6.0), "1.5x": (2.0, 4.0), "2x": (1.5, 3.0)}   # cup segment_time, identify period (s)
DETECTORS = ("residual", "momentum", "id")


def armguard(*args):
    exe = Path(sys.executable).with_name("armguard")
    r = subprocess.run([str(exe), *args], capture_output=True, text=True)
    if r.returncode not in (0, 4):
        raise RuntimeError(f"armguard {' '.join(args)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")


def files(work: Path):
    thr = work / "thr.json"
    if not thr.exists():
        armguard("calibrate", "arm3", "--out", str(thr))
    d = json.loads(thr.read_text())
    d["rule"].pop("arming", None)
    for sec in (d.get("sections") or {}).values():
        sec["rule"].pop("arming", None)
    delay = work / "thr_delay.json"
    delay.write_text(json.dumps(d))
    return {"calibrated (quiet)": thr, "fixed 0.2 s": delay}


def run(work, tag, toml_text, thr, detector):
    toml = work / f"{tag}.toml"
    toml.write_text(toml_text)
    out = work / f"run_{tag}"
    armguard("run", "arm3", "--scenario", str(toml), "--thresholds", str(thr), "--detector", detector,
             "--out", str(out), "-q")
    s = json.loads((out / "summary.json").read_text())
    t_c, td = s["t_contact_s"], s["t_detect_s"]
    fa = bool(s["detected"] and (t_c is None or td < t_c - 1e-9))
    cup = (s.get("obstacles") or {}).get("cup1") or {}
    arm = s.get("armed") or {}
    return {"false_alarm": fa, "t_detect_s": td, "t_contact_s": t_c, "detected": bool(s["detected"] and not fa),
            "delay_ms": None if fa or not s["detected"] else round(s["delay_ms"], 1),
            "armed_s": arm.get("t_s"), "armed_by": arm.get("by"), "crushed": cup.get("crushed"),
            "peak_N": None if not cup else round(cup["peak_force"], 2), "fault": s.get("fault")}


def summary(rows) -> str:
    """Per speed, detector and arming: false alarms (of the 4 runs), contacts detected after the start (of the 3
    cup and 1 s-pulse runs), the 0.02 s pulse detected, the arming instants (range) and the cups crushed."""
    out = ["| speed | detector | arming | false alarms | contacts after the start detected (delay, ms) | "
           "pulse at 0.02 s detected (delay, ms) | armed at, s | cups crushed |", "|---|---|---|---|---|---|---|---|"]
    keys = dict.fromkeys((r["speed"], r["detector"], r["arming"]) for r in rows)
    for sp, det, arm in keys:
        rs = [r for r in rows if (r["speed"], r["detector"], r["arming"]) == (sp, det, arm)]
        late = [r for r in rs if not r["case"].endswith("0.02 s")]
        early = [r for r in rs if r["case"].endswith("0.02 s")]
        d = [r["delay_ms"] for r in late if r["detected"]]
        e = [r["delay_ms"] for r in early if r["detected"]]
        at = [r["armed_s"] for r in rs if r["armed_s"] is not None]
        cups = [r for r in rs if r["crushed"] is not None]
        out.append(f"| {sp} | {det} | {arm} | {sum(r['false_alarm'] for r in rs)} | {len(d)}/{len(late)} "
                   f"({', '.join(f'{x:.0f}' for x in d)}) | {len(e)}/{len(early)}"
                   f"{' (' + ', '.join(f'{x:.0f}' for x in e) + ')' if e else ''} | "
                   f"{min(at):.3f}-{max(at):.3f} | {sum(bool(r['crushed']) for r in cups)}/{len(cups)} |")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", default="/tmp/armguard_fast_start")
    ap.add_argument("--out", default="studies/out/fast_start.json")
    ap.add_argument("--summary", action="store_true", help="only print the summary table of --out (no runs)")
    a = ap.parse_args(argv)
    if a.summary:
        print(summary(json.loads(Path(a.out).read_text())["rows"]))
        return
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    thr = files(work)
    cup = (ROOT / "scenarios" / "cup.toml").read_text()
    rows = []
    for speed, (seg, period) in SPEEDS.items():
        for det in DETECTORS:
            for arming, f in thr.items():
                key = "q" if arming.startswith("cal") else "d"
                for delay in (0.5, 0.0):
                    text = re.sub(r"(?m)^segment_time = .*$", f"segment_time = {seg}", cup)
                    text = re.sub(r"(?m)^start_delay = .*$", f"start_delay = {delay}", text)
                    r = run(work, f"cup_{speed}_{delay}_{det}_{key}", text, f, det)
                    rows.append({"case": f"cup, start delay {delay:g} s", "speed": speed, "detector": det,
                                 "arming": arming, **r})
                for start in (1.0, 0.02):
                    text = IDENT.format(period=period, start=start)
                    r = run(work, f"ident_{speed}_{start}_{det}_{key}", text, f, det)
                    rows.append({"case": f"identify, pulse at {start:g} s", "speed": speed, "detector": det,
                                 "arming": arming, **r})
    print("| case | speed | detector | arming | false alarm | detected | delay, ms | armed at, s (by) | cup |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        fa = f"yes, at {r['t_detect_s']:.3f} s" if r["false_alarm"] else "0"
        arm = "–" if r["armed_s"] is None else f"{r['armed_s']:.3f} ({r['armed_by']})"
        c = "–" if r["crushed"] is None else f"{'crushed' if r['crushed'] else 'spared'}, {r['peak_N']:.1f} N"
        d = "–" if r["delay_ms"] is None else f"{r['delay_ms']:.0f}"
        print(f"| {r['case']} | {r['speed']} | {r['detector']} | {r['arming']} | {fa} | "
              f"{'yes' if r['detected'] else 'no'} | {d} | {arm} | {c} |")
    print()
    print(summary(rows))
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps({"rows": rows, "thresholds": {k: str(v) for k, v in thr.items()},
                                       "arming": json.loads(thr["calibrated (quiet)"].read_text())["rule"]["arming"]},
                                      indent=1))


if __name__ == "__main__":
    main()
