"""`armguard replay LOG` and `armguard identify LOG`: the monitor and identification on recorded logs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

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
    return MonitorOptions(detector=det, k=k, persistence_s=args.persistence_ms * 1e-3,
                          observer_gain=args.observer_gain, dt0=float(np.median(np.diff(log.t))),
                          arm_after_s=args.arm_after)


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
    cal = load_calibration(args.thresholds, model) if args.thresholds else None
    a_hat = load_params(args.params, model) if args.params else (
        np.array(cal.a_hat) if cal is not None and cal.a_hat is not None else None)
    until = args.calibrate_until
    if cal is None and until is None:
        until = 0.2 * (log.t[-1] - log.t[0])
    if until is not None and not 0 < until < log.t[-1] - log.t[0]:
        raise InputError(args.log, "--calibrate-until", f"must be within the log's {log.t[-1] - log.t[0]:.2f} s")
    opts = _options(args, model, log)
    try:
        res = replay(log, model, opts, a_hat=a_hat, calibration=cal, calibrate_until=None if cal else until,
                     injections=injections)
    except ValueError as e:
        raise InputError(args.log, "--calibrate-until", str(e)) from None
    s = {"log": str(args.log), "robot": model.name, "params": args.params, **res.summary}
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "summary.json", s)
    if not args.no_plots:
        plot(res, injections, out / "residuals.png", f"{Path(args.log).name}: {opts.detector} residual vs threshold")
    det = sum(i["detected"] for i in s["injections"])
    print(f"replay {args.log} ({s['samples']} samples, {s['duration_s']:.1f} s) with {opts.detector}: "
          f"{s['false_alarms']} false alarms, {det}/{len(injections)} injections detected, "
          f"{s['us_per_sample']:.1f} us/sample -> {out}")
    if s["fault"] is not None:
        print(f"armguard: fault in the log: {s['fault']}")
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
    v, nom = np.array(r["validation_rms_Nm"]), np.array(r["nominal_rms_Nm"])
    print(f"identified {model.p_b} base parameters of {model.name} from {args.log}: validation RMS "
          f"{np.round(v, 3).tolist()} N m (nominal spec {np.round(nom, 3).tolist()}), cond {r['condition_number']:.3g}"
          f" -> {args.out}")
    return 0


def add_log_commands(sub) -> None:
    p = sub.add_parser("replay", help="run the collision monitor over a recorded log (CSV/NPZ)")
    p.add_argument("log", help="CSV with header t,q1..qn,qd1..qn,tau1..taun (+qdes*,qddes*,qdddes*) or NPZ")
    p.add_argument("--robot", required=True, help="shipped robot or spec path")
    p.add_argument("--out", required=True, help="output folder (summary.json, residuals.png)")
    p.add_argument("--params", help="base parameters JSON from `armguard identify` (default: nominal spec)")
    p.add_argument("--detector", choices=["momentum", "residual", "id"], default=DEFAULT_DETECTOR,
                   help=f"residual to monitor (default {DEFAULT_DETECTOR}, the best on logs by measurement)")
    p.add_argument("--calibrate-until", type=float, help="thresholds from the log's first S seconds "
                   "(default: the first 20 %% unless --thresholds)")
    p.add_argument("--thresholds", help="thresholds JSON (armguard calibrate)")
    p.add_argument("--inject", action="append", metavar="link=L,force=N,start=S,duration=D,direction=x|y|z",
                   help="add the joint torques of a contact force at link L's frame origin (repeatable)")
    p.add_argument("--k", type=float, help="threshold in sigmas, all joints (default 4, 3, 3, ...)")
    p.add_argument("--persistence-ms", type=float, default=5.0)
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
