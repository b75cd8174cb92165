"""The log study: identify and replay on degraded simulated logs of every shipped arm, through the CLI.

    python -m armguard.runtime.logs.study [--robots planar2,arm3,...] [--rates 100,1000] [--seconds 40]

Per arm and sample rate, two runs of `degrade.simulated_log` (perturbed plant with a tool the spec lacks):
  identification log  the last joint held still for the first 55 % of the run; degraded (`degrade_real`:
                      gaps of 20 ms .. 0.8 s, 1 % dropped rows, motor-current torque noise); `armguard
                      identify --holdout 0.5` (the fitted half never moves the last joint)
  monitoring log      another run (all joints move), degraded the same way, with contacts of CONTACT_N at the
                      last link in its last 60 % and their 0/1 `collision` column; `armguard replay
                      --params <identified> --calibrate-until <40 %> --labels collision`, the parameters
                      from `armguard identify` on the whole identification log (default holdout 0.25: the
                      last joint moves in its fitted part; the nominal spec if that exits 3)
Printed: identify's held-out RMS against the nominal spec's (excited joints: the largest ratio fit/nominal;
the others: the largest ratio), its exit status and unexcited joints; replay's segments, faults, false alarms
(rising edges outside labels, and scored by the label rule), contacts detected and the median delay.
Then the replay's defaults against two variants on the same monitoring log (`ablations`): the friction band
off, and a 5 ms persistence without the two-sample minimum; then identify's held-out RMS per joint
(`joints_table`).
Runtime: about 1-2 min per arm and rate on one core (the UR5's simulation is the slowest).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROBOTS = ("planar2", "arm3", "puma560", "ur5", "panda")
CONTACT_N = 60.0


def study(robot, rate_hz, seconds=40.0, seed=0, workdir=None) -> dict:
    from armguard.cli import main
    from armguard.runtime.logs.degrade import contact_plan, degrade_real, simulated_log
    from armguard.runtime.logs.io import write_log
    from armguard.runtime.model import load_model

    model = load_model(robot)
    n = model.n
    wd = Path(workdir or tempfile.mkdtemp(prefix=f"logstudy-{robot}-"))
    base, _ = simulated_log(robot, seconds, seed, still_joint=n, still_until=0.55, model=model)
    ilog = degrade_real(base, model.spec, rate_hz, seed=seed + 10)
    write_log(wd / "ident.npz", ilog)
    rc_id = main(["identify", str(wd / "ident.npz"), "--robot", robot, "--out", str(wd / "params.json"),
                  "--holdout", "0.5"])
    d = json.loads((wd / "params.json").read_text())
    val, nom = np.array(d["validation_rms_Nm"]), np.array(d["nominal_rms_Nm"])
    un = d["excitation"]["unexcited_joints"]
    exc = [i for i in range(n) if i + 1 not in un]
    # the parameters the monitor runs on: identify on the whole identification log (its last quarter held out,
    # so the last joint moves in the fitted part); the nominal spec if that fit is refused
    rc_full = main(["identify", str(wd / "ident.npz"), "--robot", robot, "--out", str(wd / "params_full.json")])
    params = ["--params", str(wd / "params_full.json")] if rc_full == 0 else []
    full = json.loads((wd / "params_full.json").read_text())
    mon, _ = simulated_log(robot, seconds, seed + 1, model=model)
    plan = contact_plan(0.45 * seconds, seconds - 1.0, 6, n, CONTACT_N, seed=seed)
    mlog = degrade_real(mon, model.spec, rate_hz, seed=seed + 20, contacts=plan)
    write_log(wd / "monitor.npz", mlog)
    rc_rep = main(["replay", str(wd / "monitor.npz"), "--robot", robot, "--out", str(wd / "replay"),
                   *params, "--calibrate-until", str(0.4 * seconds),
                   "--labels", "collision", "--no-plots"])
    s = json.loads((wd / "replay" / "summary.json").read_text())
    lab = s["labelled"]
    variants = ablations(wd / "monitor.npz", model, wd / "params_full.json" if rc_full == 0 else None,
                         0.4 * seconds)
    return {"robot": robot, "rate_hz": rate_hz, "seconds": seconds, "identify_exit": rc_id, "unexcited": un,
            "excited_ratio_max": float(np.max(val[exc] / nom[exc])) if exc else None,
            "other_ratio_max": float(np.max(val[[i - 1 for i in un]] / nom[[i - 1 for i in un]])) if un else None,
            "val_rms": val.tolist(), "nom_rms": nom.tolist(),
            "identify_full_exit": rc_full, "full_val_over_nom": (np.array(full["validation_rms_Nm"])
                                                                 / np.array(full["nominal_rms_Nm"])).tolist(),
            "replay_exit": rc_rep, "segments": s["segments"], "gaps": s["gaps"], "fault": s["fault"],
            "false_alarms": s["false_alarms"], "labelled": lab, "minutes": s["duration_s"] / 60.0,
            "calibration_used_s": s["calibration_used_s"], "variants": variants, "workdir": str(wd)}


def ablations(path, model, params, until) -> dict:
    """The replay's defaults against two variants on the same log file (read as `replay` reads it): the
    friction band off, and the requested 5 ms persistence without the two-sample minimum:
    {name: [edges, scored false alarms, detected]}."""
    from dataclasses import replace
    from types import SimpleNamespace

    from armguard.runtime.logs.commands import DEFAULT_DETECTOR, DEFAULTS, _options
    from armguard.runtime.logs.identify import load_params
    from armguard.runtime.logs.io import read_log
    from armguard.runtime.logs.replay import replay

    log = read_log(path, n=model.n)
    a_hat = None if params is None else load_params(params, model)
    base = dict(detector=DEFAULT_DETECTOR, k=None, persistence_ms=DEFAULTS.persistence_ms,   # `armguard replay`'s
                observer_gain=DEFAULTS.observer_gain, arm_after=DEFAULTS.arm_after_s,
                prefilter_ms=DEFAULTS.prefilter_ms)
    out = {}
    for name, band, pers in (("default", "auto", None), ("band off", "off", None), ("5 ms persistence", "auto", 5e-3)):
        o = _options(SimpleNamespace(**base, reversal_band=band), model, log)
        if pers is not None:
            o = replace(o, persistence_s=pers)
        s = replay(log, model, o, a_hat=a_hat, calibrate_until=until, labels="collision").summary
        out[name] = [s["false_alarms"], s["labelled"]["false_alarms"], s["labelled"]["detected"]]
    return out


def variants_table(rows) -> str:
    """Scored false alarms and contacts detected per replay variant (`ablations`)."""
    from armguard.console import grid_table

    names = list(rows[0]["variants"])
    head = ["arm", "Hz"] + [f"{nm}: false alarms (edges / scored), detected" for nm in names]
    body = [[r["robot"], str(int(r["rate_hz"]))] + [f"{v[0]} / {v[1]}, {v[2]} of 6" for v in r["variants"].values()]
            for r in rows]
    return grid_table(head, body)


def joints_table(rows) -> str:
    """Held-out RMS per joint of `identify --holdout 0.5`: the fit's / the nominal spec's (N m), and their ratio
    (* marks an unexcited joint, held at the nominal spec)."""
    from armguard.console import grid_table, num

    n = max(len(r["val_rms"]) for r in rows)
    head = ["arm", "Hz"] + [f"joint {i + 1}: identified / nominal, N m (ratio)" for i in range(n)]
    body = [[r["robot"], str(int(r["rate_hz"]))]
            + [f"{num(v, 3)} / {num(m, 3)} ({v / m:.3f}){'*' if i + 1 in r['unexcited'] else ''}"
               for i, (v, m) in enumerate(zip(r["val_rms"], r["nom_rms"]))] + [""] * (n - len(r["val_rms"]))
            for r in rows]
    return grid_table(head, body)


def table(rows) -> str:
    """The study's table: one row per arm and rate, then the totals of the monitoring logs."""
    from armguard.console import grid_table, num

    def ms(x):
        return "-" if x is None else num(x, 3)

    head = ["arm", "Hz", "identify exit", "unexcited", "held-out / nominal RMS: excited (max)", "others (max)",
            "whole-log fit / nominal (max)", "segments (gaps)", "faults", "false alarms: edges / scored",
            "per min", "contacts detected", "delay median / p90, ms"]
    out = []
    for r in rows:
        lab = r["labelled"]
        out.append([r["robot"], str(int(r["rate_hz"])), str(r["identify_exit"]),
                    ",".join(map(str, r["unexcited"])) or "-",
                    ms(r["excited_ratio_max"]), ms(r["other_ratio_max"]),
                    ms(max(r["full_val_over_nom"])) + ("" if r["identify_full_exit"] == 0 else " (exit 3)"),
                    f"{r['segments']} ({r['gaps']})", "0" if r["fault"] is None else r["fault"]["kind"],
                    f"{r['false_alarms']} / {lab['false_alarms']}", num(lab["false_alarms_per_min"], 3),
                    f"{lab['detected']} / {lab['collisions']}",
                    f"{ms(lab['delay_ms']['median'])} / {ms(lab['delay_ms']['p90'])}"])
    minutes = sum(r["labelled"]["quiet_minutes"] for r in rows)
    fa = sum(r["labelled"]["false_alarms"] for r in rows)
    det, col = sum(r["labelled"]["detected"] for r in rows), sum(r["labelled"]["collisions"] for r in rows)
    faults = sum(r["fault"] is not None for r in rows)
    total = (f"{len(rows)} monitoring logs: {faults} faults, {fa} scored false alarms in {minutes:.2f} min of label 0 "
             f"({fa / minutes if minutes else 0.0:.3g} per min), {det} of {col} contacts detected")
    return grid_table(head, out) + "\n" + total


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("--rates", default="100,1000")
    p.add_argument("--seconds", type=float, default=40.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="also write the rows here")
    p.add_argument("--from-json", help="print the table of rows written before by --json (no runs)")
    p.add_argument("--redo-variants", action="store_true",
                   help="with --from-json: replay the variants again on the logs in the rows' work folders")
    a = p.parse_args(argv)
    if a.from_json:
        rows = json.loads(Path(a.from_json).read_text())
        if a.redo_variants:
            from armguard.runtime.model import load_model

            for r in rows:
                wd = Path(r["workdir"])
                r["variants"] = ablations(wd / "monitor.npz", load_model(r["robot"]), wd / "params_full.json"
                                          if r["identify_full_exit"] == 0 else None,
                                          0.4 * r.get("seconds", round(r["minutes"] * 60.0)))
            Path(a.from_json).write_text(json.dumps(rows, indent=1) + "\n")
        print(table(rows) + "\n\n" + variants_table(rows) + "\n\n" + joints_table(rows))
        return 0
    rows = []
    for robot in a.robots.split(","):
        for rate in a.rates.split(","):
            rows.append(study(robot, float(rate), a.seconds, a.seed))
            print(table(rows[-1:]), file=sys.stderr, flush=True)
    print(table(rows) + "\n\n" + variants_table(rows) + "\n\n" + joints_table(rows))
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
