"""`armguard replay LOG` and `armguard identify LOG`: the monitor and identification on recorded logs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from armguard.console import LOG, fixed, grid_table, kv_table, num
from armguard.errors import InputError
from armguard.runtime.control.options import DetectorOptions, MonitorOptions
from armguard.runtime.logs.bags import add_bag_arguments, bag_options

MIN_PERSIST_STEPS = 1.5        # median steps: two consecutive samples (the rule adds each sample's dt)
# the Monitor's own default, chosen by measurement on a realistic Panda log (README "Logs"): see there
DEFAULT_DETECTOR = MonitorOptions().detector
DEFAULTS = DetectorOptions()   # the rule's defaults (persistence, K_O, arming), as a scenario's [detector] has them


def persistence_s(requested_s: float, dt: float) -> float:
    """The rule's persistence on a log of median step dt (s): the requested time, but at least MIN_PERSIST_STEPS
    median steps, so that two consecutive samples over the threshold are needed (one sample is no evidence that
    a condition persists). 1 kHz logs keep the 5 ms default; a 100 Hz log gets 15 ms (measured on arm3, 100 Hz:
    3 false alarms and 3 of 6 contacts scored at 5 ms, 0 and 6 of 6 at 15 ms; docs/logs.md)."""
    return max(float(requested_s), MIN_PERSIST_STEPS * dt)


def reversal_band(choice: str, log) -> bool:
    """The friction band at velocity reversals (`Monitor` reversal_band): 'auto' turns it on when the log has a
    desired trajectory (it follows qd_des; measured on the log study's Puma 560 at 100 Hz: 44 false alarms
    without it, 6 with it, at the waypoints' reversals)."""
    if choice == "auto":
        return log.q_des is not None
    return choice == "on"


def _options(args, model, log):
    from armguard.runtime.control.options import paper_k

    det = args.detector
    if det == "residual" and not log.has_desired:
        raise InputError(log.path, "q_des1", "the paper's residual needs the desired trajectory "
                         "(q_des*, optionally qd_des*, qdd_des*)")
    k = paper_k(model.n) if args.k is None else float(args.k)
    pre = getattr(args, "prefilter_ms", 0.0) or 0.0
    if not (np.isfinite(pre) and 0.0 <= pre <= 1000.0):
        raise InputError(log.path, "--prefilter-ms", f"must be a number of ms in [0, 1000], got {pre}")
    dt = float(np.median(np.diff(log.t)))
    return MonitorOptions(detector=det, k=k, persistence_s=persistence_s(args.persistence_ms * 1e-3, dt),
                          observer_gain=args.observer_gain, dt0=dt,
                          arm_after_s=args.arm_after, prefilter_s=pre * 1e-3 or None,
                          reversal_band=reversal_band(getattr(args, "reversal_band", "off"), log))


def replay_table(s: dict, out) -> str:
    """The result of `armguard replay` (from its summary dict) as aligned tables."""
    wall, dur = s.get("wall_s"), s["duration_s"]
    head = kv_table([
        ("log", f"{s['samples']} samples, {fixed(dur, 2)} s", f"(median step {num(s['median_step_ms'], 3)} ms)"),
        ("detector", s["detector"], ""),
        ("segments", f"{s['segments']} ({s['gaps']} gaps > {num(s['gap_rule_ms'], 3)} ms, "
         f"{fixed(s['gaps_total_s'], 2)} s in all)", "monitor restarted and re-armed after each gap"),
        ("calibrated on", f"first {fixed(s['calibrated_until_s'], 2)} s of the log: {fixed(s['calibration_used_s'], 2)}"
         f" s used ({s['calibration_samples']} samples)" if s.get("calibration_used_s") is not None else
         "thresholds file", "after each segment's arming, outside labels" if s.get("calibration_used_s") else ""),
        ("false alarms", str(s["false_alarms"]), f"({num(s['false_alarms_per_hour'], 3)} per hour of quiet log)"),
        ("time per sample", fixed(s["us_per_sample"], 1), "us" + (f"  ({num(dur / wall, 3)}x real time)"
                                                                  if wall else "")),
        ("written to", str(out), "")], f"replay of {s['log']} on {s['robot']}")
    n = len(s["mu_Nm"])
    sig = s.get("residual_sigma_Nm") or [None] * n
    rows = [[str(i + 1), num(s["mu_Nm"][i], 3), num(s["sigma_cal_Nm"][i], 3), num(s["k"][i], 3), num(sig[i], 3)]
            for i in range(n)]
    text = head + "\n" + grid_table(["joint", "mu, N m", "sigma (cal.), N m", "k", "sigma (quiet log), N m"], rows)
    lab = s.get("labelled")
    if lab:
        d = lab["delay_ms"]
        text += "\n" + kv_table([
            ("collisions", f"{lab['detected']} of {lab['collisions']} detected", f"(column {lab['column']!r})"),
            ("delay", f"median {fixed(d['median'], 1)} ms, p90 {fixed(d['p90'], 1)} ms", "from the label's onset"),
            ("false alarms", str(lab["false_alarms"]), f"({num(lab['false_alarms_per_min'], 3)} per min of label 0)")],
            "against the log's labels")
    inj = s["injections"]
    if inj:
        rows = [[str(j + 1), str(i.get("link")), num(i.get("force_N"), 3), fixed(i.get("start"), 3),
                 "yes" if i["detected"] else "no", fixed(i["delay_ms"], 1)] for j, i in enumerate(inj)]
        text += "\n" + grid_table(["injection", "link", "force, N", "start, s", "detected", "delay, ms"], rows)
    return text


def identify_table(r: dict, model, log, out) -> str:
    """The result of `armguard identify`: fit figures, the excitation, then held-out RMS per joint against the
    nominal spec."""
    ex = r["excitation"]
    sv = ex["singular_values"]
    head = kv_table([
        ("base parameters", str(model.p_b), f"({sum(p['excited'] for p in ex['params'])} excited: posterior std "
                                           "< 0.5 prior std)"),
        ("fit / held out", f"{r['samples_fit']} / {r['samples_validation']}",
         f"rows (split at {fixed(r['t_split_s'], 2)} s)"),
        ("segments", f"{r['segments_used']} used, {r['segments_skipped']} too short", "(gaps end a segment)"),
        ("whitened regressor", f"singular values {num(max(sv), 3)} .. {num(min(sv), 3)}",
         f"({ex['directions_excited']} of {len(sv)} directions > 1: data outweigh the prior)"),
        ("prior", f"std {r['prior']['rel']} x parameter scale", "(kept at the nominal spec where not excited)"),
        ("low-pass cutoff", num(r["cutoff_hz"], 3), "Hz (zero-phase)"),
        ("written to", str(out), "")], f"identified {model.name} from {log}")
    rows = [[str(i + 1), "yes" if j["excited"] else "NO", ", ".join(j["excited_params"][:4]) or "-",
             num(v, 3), num(nm, 3)]
            for i, (j, v, nm) in enumerate(zip(ex["joints"], r["validation_rms_Nm"], r["nominal_rms_Nm"]))]
    return head + "\n" + grid_table(["joint", "excited", "excited params", "held-out RMS, N m",
                                     "nominal spec RMS, N m"], rows)


def _cmd_replay(args) -> int:
    from armguard.fileio import write_json
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.logs.identify import load_params
    from armguard.runtime.logs.inject import parse_injection
    from armguard.runtime.logs.io import read_log
    from armguard.runtime.logs.replay import plot, replay, write_samples
    from armguard.runtime.model import load_model

    model = load_model(args.robot)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(out, "--out", "exists and is not a folder")
    log = read_log(args.log, n=model.n, **bag_options(args, model))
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
                     injections=injections, labels=args.labels, calibrated_rule=args.k is None)
    except ValueError as e:
        raise InputError(args.log, "--calibrate-until", str(e)) from None
    s = {"log": str(args.log), "robot": model.name, "params": args.params, **res.summary}
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "summary.json", s)
    write_samples(res, out / "samples.npz")
    if not args.no_plots:
        plot(res, injections, out / "residuals.png", f"{Path(args.log).name}: {opts.detector} residual vs threshold")
    LOG.info(replay_table(s, out))
    if s["fault"] is not None:
        LOG.warning(f"fault in the log: {s['fault']}")
        return 4
    return 0


def _cmd_identify(args) -> int:
    from armguard.fileio import atomic_write_text
    from armguard.runtime.logs.identify import WORSE_TOL, identify_log
    from armguard.runtime.logs.io import read_log
    from armguard.runtime.model import load_model

    model = load_model(args.robot)
    log = read_log(args.log, n=model.n, **bag_options(args, model))
    r = identify_log(log, model, cutoff_hz=args.cutoff, holdout=args.holdout, consistent=args.consistent)
    atomic_write_text(Path(args.out), json.dumps(r, indent=1) + "\n")
    LOG.info(identify_table(r, model, args.log, args.out))
    for w in r["warnings"]:
        LOG.warning(f"warning: {w}")
    if r["verdict"] != "ok":
        un = r["excitation"]["unexcited_joints"]
        LOG.error(f"the fit predicts the held-out part worse than the nominal spec (by > {WORSE_TOL:.0%}) on joint(s) "
                  f"{', '.join(map(str, r['worse_joints']))}; joints the fitted part does not excite: "
                  f"{', '.join(map(str, un)) if un else 'none'}. Use the nominal spec, or a log that moves them.")
        return 3
    return 0


def add_log_commands(sub) -> None:
    p = sub.add_parser("replay", help="run the collision monitor over a recorded log (CSV/NPZ/rosbag2)")
    p.add_argument("log", help="CSV, header t,q1..qn,qd1..qn,tau1..taun (+q_des*, qd_des*, qdd_des*, labels), NPZ, "
                   "a rosbag2 folder or an .mcap file")
    p.add_argument("--robot", required=True, help="shipped robot or spec path")
    p.add_argument("--out", required=True, help="output folder (summary.json, samples.npz, residuals.png)")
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
    p.add_argument("--persistence-ms", type=float, default=DEFAULTS.persistence_ms,
                   help="ms the condition must hold (at least 1.5 median steps: two consecutive samples)")
    p.add_argument("--prefilter-ms", type=float, default=DEFAULTS.prefilter_ms,
                   help="causal moving average of the residual before the rule, ms (0: off). With finite-"
                        "difference velocities 8 ms lowers sigma several-fold; the slow model error then weighs "
                        "more against the fixed k (use a k calibrated on quiet data)")
    p.add_argument("--observer-gain", type=float, default=DEFAULTS.observer_gain, help="momentum observer K_O, 1/s")
    p.add_argument("--reversal-band", choices=["auto", "on", "off"], default="auto",
                   help="friction band at velocity reversals (auto: on when the log has a desired trajectory)")
    p.add_argument("--arm-after", type=float, default=DEFAULTS.arm_after_s, help="s before the rule is armed")
    p.add_argument("--labels", metavar="COLUMN", help="score against the log's 0/1 collision column "
                   "(summary.json 'labelled'; rule in docs/logs.md)")
    p.add_argument("--no-plots", action="store_true")
    add_bag_arguments(p)
    p.set_defaults(func=_cmd_replay)
    p = sub.add_parser("identify", help="base parameters from a log (with the nominal spec as prior); exit 3 "
                                          "when the held-out fit is worse than the nominal spec")
    p.add_argument("log")
    p.add_argument("--robot", required=True)
    p.add_argument("--out", required=True, help="JSON to write (usable as --params)")
    p.add_argument("--cutoff", type=float, default=20.0, help="zero-phase low-pass cutoff, Hz (below Nyquist)")
    p.add_argument("--holdout", type=float, default=0.25, help="held-out fraction in (0, 1) (the log's end)")
    p.add_argument("--consistent", action="store_true",
                   help="keep H(q) >= 0.5 H_nom(q) at the fitted poses (inertia floor)")
    add_bag_arguments(p)
    p.set_defaults(func=_cmd_identify)
