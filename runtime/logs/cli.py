"""`armguard replay LOG` and `armguard identify LOG`: the monitor and identification on recorded logs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from armguard.console import LOG, fixed, grid_table, kv_table, num
from armguard.errors import InputError

DEFAULT_DETECTOR = "momentum"   # chosen by measurement on a realistic Panda log (README "Logs"): see there


def _options(args, model, log):
    from armguard.runtime.control.monitor import MonitorOptions
    from armguard.runtime.scenarios.build import paper_k

    det = args.detector
    if det == "residual" and not log.has_desired:
        raise InputError(log.path, "qdes1", "the paper's residual needs the desired trajectory "
                         "(qdes*, qddes*, qdddes*)")
    k = paper_k(model.n) if args.k is None else float(args.k)
    pre = getattr(args, "prefilter_ms", 0.0) or 0.0
    if not (np.isfinite(pre) and 0.0 <= pre <= 1000.0):
        raise InputError(log.path, "--prefilter-ms", f"must be a number of ms in [0, 1000], got {pre}")
    return MonitorOptions(detector=det, k=k, persistence_s=args.persistence_ms * 1e-3,
                          observer_gain=args.observer_gain, dt0=float(np.median(np.diff(log.t))),
                          arm_after_s=args.arm_after, prefilter_s=pre * 1e-3 or None)


def replay_table(s: dict, out) -> str:
    """The result of `armguard replay` (from its summary dict) as aligned tables."""
    wall, dur = s.get("wall_s"), s["duration_s"]
    head = kv_table([
        ("log", f"{s['samples']} samples, {fixed(dur, 2)} s", f"(median step {num(s['median_step_ms'], 3)} ms)"),
        ("detector", s["detector"], ""),
        ("calibrated on", f"first {fixed(s['calibrated_until_s'], 2)} s" if s.get("calibrated_until_s") else
         "thresholds file", ""),
        ("false alarms", str(s["false_alarms"]), f"({num(s['false_alarms_per_hour'], 3)} per hour of quiet log)"),
        ("time per sample", fixed(s["us_per_sample"], 1), "us" + (f"  ({num(dur / wall, 3)}x real time)"
                                                                  if wall else "")),
        ("written to", str(out), "")], f"replay of {s['log']} on {s['robot']}")
    n = len(s["mu_Nm"])
    sig = s.get("residual_sigma_Nm") or [None] * n
    rows = [[str(i + 1), num(s["mu_Nm"][i], 3), num(s["sigma_cal_Nm"][i], 3), num(s["k"][i], 3), num(sig[i], 3)]
            for i in range(n)]
    text = head + "\n" + grid_table(["joint", "mu, N m", "sigma (cal.), N m", "k", "sigma (quiet log), N m"], rows)
    inj = s["injections"]
    if inj:
        rows = [[str(j + 1), str(i.get("link")), num(i.get("force_N"), 3), fixed(i.get("start"), 3),
                 "yes" if i["detected"] else "no", fixed(i["delay_ms"], 1)] for j, i in enumerate(inj)]
        text += "\n" + grid_table(["injection", "link", "force, N", "start, s", "detected", "delay, ms"], rows)
    return text


def identify_table(r: dict, model, log, out) -> str:
    """The result of `armguard identify`: fit figures, then validation RMS per joint against the nominal spec."""
    head = kv_table([
        ("base parameters", str(model.p_b), ""),
        ("fit / validation", f"{r['samples_fit']} / {r['samples_validation']}", "samples"),
        ("condition number", num(r["condition_number"], 3), ""),
        ("low-pass cutoff", num(r["cutoff_hz"], 3), "Hz (zero-phase)"),
        ("written to", str(out), "")], f"identified {model.name} from {log}")
    rows = [[str(i + 1), num(v, 3), num(nm, 3)]
            for i, (v, nm) in enumerate(zip(r["validation_rms_Nm"], r["nominal_rms_Nm"]))]
    return head + "\n" + grid_table(["joint", "validation RMS, N m", "nominal spec RMS, N m"], rows)


def _cmd_replay(args) -> int:
    from armguard.runtime.bench.run import write_json
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.logs.identify import load_params
    from armguard.runtime.logs.inject import parse_injection
    from armguard.runtime.logs.io import read_log
    from armguard.runtime.logs.replay import plot, replay
    from armguard.runtime.model import load_model

    model = load_model(args.robot)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(out, "--out", "exists and is not a folder")
    log = read_log(args.log, n=model.n)
    injections = [parse_injection(s, model.n) for s in (args.inject or [])]
    params = load_params(args.params, model) if args.params else None
    if args.detector is None:       # the thresholds file's own detector, else the measured default
        args.detector = (load_calibration(args.thresholds, model).detector if args.thresholds else DEFAULT_DETECTOR)
    cal = load_calibration(args.thresholds, model, detector=args.detector, params=params) if args.thresholds else None
    a_hat = params if params is not None else (
        np.array(cal.a_hat) if cal is not None and cal.a_hat is not None else None)
    until = args.calibrate_until
    if cal is None and until is None:
        until = 0.2 * (log.t[-1] - log.t[0])
    if until is not None and not 0 < until < log.t[-1] - log.t[0]:
        raise InputError(args.log, "--calibrate-until", f"must be within the log's {log.t[-1] - log.t[0]:.2f} s")
    opts = _options(args, model, log)
    try:
        res = replay(log, model, opts, a_hat=a_hat, calibration=cal, calibrate_until=None if cal else until,
                     injections=injections, calibrated_rule=args.k is None)
    except ValueError as e:
        raise InputError(args.log, "--calibrate-until", str(e)) from None
    s = {"log": str(args.log), "robot": model.name, "params": args.params, **res.summary}
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "summary.json", s)
    if not args.no_plots:
        plot(res, injections, out / "residuals.png", f"{Path(args.log).name}: {opts.detector} residual vs threshold")
    LOG.info(replay_table(s, out))
    if s["fault"] is not None:
        LOG.warning(f"fault in the log: {s['fault']}")
        return 4
    return 0


def _cmd_identify(args) -> int:
    from armguard.fileio import atomic_write_text
    from armguard.runtime.logs.identify import identify_log
    from armguard.runtime.logs.io import read_log
    from armguard.runtime.model import load_model

    model = load_model(args.robot)
    log = read_log(args.log, n=model.n)
    if not np.all(np.isfinite(log.q)) or not np.all(np.isfinite(log.tau)):
        raise InputError(args.log, "q/tau", "non-finite samples; cut them out before identification")
    r = identify_log(log, model, cutoff_hz=args.cutoff, holdout=args.holdout)
    atomic_write_text(Path(args.out), json.dumps(r, indent=1) + "\n")
    LOG.info(identify_table(r, model, args.log, args.out))
    return 0


def add_log_commands(sub) -> None:
    p = sub.add_parser("replay", help="run the collision monitor over a recorded log (CSV/NPZ)")
    p.add_argument("log", help="CSV with header t,q1..qn,qd1..qn,tau1..taun (+qdes*,qddes*,qdddes*) or NPZ")
    p.add_argument("--robot", required=True, help="shipped robot or spec path")
    p.add_argument("--out", required=True, help="output folder (summary.json, residuals.png)")
    p.add_argument("--params", help="base parameters JSON from `armguard identify` (default: nominal spec)")
    p.add_argument("--detector", choices=["momentum", "residual", "id"], default=None,
                   help=f"residual to monitor (default: the thresholds file's, else {DEFAULT_DETECTOR}, the best on "
                        "logs by measurement)")
    p.add_argument("--calibrate-until", type=float, help="thresholds from the log's first S seconds, the rule "
                   "chosen as `armguard calibrate --log` does unless --k (default: the first 20 %% unless "
                   "--thresholds)")
    p.add_argument("--thresholds", help="thresholds JSON (armguard calibrate)")
    p.add_argument("--inject", action="append", metavar="link=L,force=N,start=S,duration=D,direction=x|y|z",
                   help="add the joint torques of a contact force at link L's frame origin (repeatable)")
    p.add_argument("--k", type=float, help="threshold in sigmas, all joints (default 4, 3, 3, ...)")
    p.add_argument("--persistence-ms", type=float, default=5.0)
    p.add_argument("--prefilter-ms", type=float, default=0.0,
                   help="causal moving average of the residual before the rule, ms (0: off). With finite-"
                        "difference velocities 8 ms lowers sigma several-fold; the slow model error then weighs "
                        "more against the fixed k (use a k calibrated on quiet data)")
    p.add_argument("--observer-gain", type=float, default=50.0, help="momentum observer K_O, 1/s")
    p.add_argument("--arm-after", type=float, default=0.2, help="s before the rule is armed")
    p.add_argument("--no-plots", action="store_true")
    p.set_defaults(func=_cmd_replay)
    p = sub.add_parser("identify", help="least-squares base parameters from a log")
    p.add_argument("log")
    p.add_argument("--robot", required=True)
    p.add_argument("--out", required=True, help="JSON to write (usable as --params)")
    p.add_argument("--cutoff", type=float, default=20.0, help="zero-phase low-pass cutoff, Hz")
    p.add_argument("--holdout", type=float, default=0.25, help="validation fraction (the log's end)")
    p.set_defaults(func=_cmd_identify)
