"""Calibration from a recorded collision-free log: `armguard calibrate --log FREE.csv --robot R [--params P]`
and `armguard replay --calibrate-until S`. The same rule choice as the simulated calibration
(`thresholds.choose_rule`): the Monitor runs over the log with the rule's prefilter and band and a vanishing k,
which gives the residual r (N, n) the rule sees and the band b (N, n) = threshold - k sigma; the log is cut
into segments at sample gaps (> GAP_FACTOR x the median step), so no persistence window spans a gap.
Units: s, N m.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

GAP_FACTOR = 5.0
K_TINY = 1e-12


def log_segments(log, model, detector, a_hat=None, structure=None, held=None, starts=None):
    """[(r, b, w), ...] of one detector over a log (logs.io.RobotLog), cut at gaps; and the step dt (s). w: the
    slow class's weight of the logged velocity, per segment as the monitor computes it (detectors.SlowClass,
    thresholds.choose_rule). starts: a list filled with each segment's first START_S s from its first sample (the
    arming choice's transients)."""
    from armguard.runtime.control.arming_choice import START_S
    from armguard.runtime.control.monitor import MonitorOptions
    from armguard.runtime.control.thresholds import STRUCTURE, TERMS_OFF, apply_rule
    from armguard.runtime.logs.replay import run_monitor
    from armguard.runtime.logs.signals import slow_weights

    st = dict(STRUCTURE if structure is None else structure)
    dt = float(np.median(np.diff(log.t)))
    n = model.n
    # the band b: the friction band alone, from the start (the uncertainty terms widen the rule for a plant that
    # changes after calibration; the fit sees the residual of the plant it calibrates on)
    rule = {**st, "k": [K_TINY] * n, "k_contact": [K_TINY] * n, "arm_after_s": 0.0, **TERMS_OFF}
    opts = apply_rule(MonitorOptions(detector=detector, dt0=dt, check_faults=False), rule)
    R, T, _, _, _ = run_monitor(log, model, opts, None, a_hat, held=held)
    t = log.t[:len(R)]
    keep = t >= t[0] + st["arm_after_s"]
    W = slow_weights(log, len(t), st["slow_velocity"], st["slow_hold_s"])
    cut = np.flatnonzero(np.diff(t) > GAP_FACTOR * dt) + 1
    segs = []
    for part in np.split(np.arange(len(t)), cut):
        if starts is not None and len(part) > 1:
            head = part[t[part] < t[part[0]] + START_S]
            starts.append((R[head], np.maximum(T[head] - K_TINY, 0.0), W[head]))
        part = part[keep[part]]
        if len(part) > 1:
            segs.append((R[part], np.maximum(T[part] - K_TINY, 0.0), W[part]))
    return segs, dt


def calibrate_log(log, model, detector="momentum", detectors=None, a_hat=None, rate_per_h=None, source="",
                  params_source=""):
    """A format-2 Calibration from a collision-free log (sections for `detectors`; `residual` needs the
    log's desired trajectory and is skipped without it)."""
    from armguard.runtime.control.thresholds import DEFAULT_RATE_PER_H, calibration_from_segments

    dets = [d for d in dict.fromkeys((detector,) + tuple(detectors or ())) if d != "residual" or log.has_desired]
    if detector not in dets:
        raise ValueError("the residual detector needs the log's desired trajectory (qdes*, qddes*, qdddes*)")
    a = model.nominal_base_params.copy() if a_hat is None else np.asarray(a_hat, float)
    segs, dt, starts = {}, None, {}
    for d in dets:
        segs[d], dt = log_segments(log, model, d, a, starts=starts.setdefault(d, []))
    if sum(len(s[0]) for s in segs[detector]) * dt < 4.0:
        raise ValueError("less than 4 s of collision-free log after the arming window")
    rate = DEFAULT_RATE_PER_H if rate_per_h is None else rate_per_h
    cal = calibration_from_segments(segs, detector, model, a, dt, rate, source=source, params_source=params_source,
                                    scenario=source, starts=starts)
    return replace(cal, skip_s=float(cal.rule["arm_after_s"]))


def cmd_calibrate_log(args, model, out, rate) -> int:
    """`armguard calibrate --log FREE --robot R [--params P] [--detector D] --out thr.json`."""
    from armguard.console import LOG
    from armguard.errors import InputError
    from armguard.runtime.control.thresholds import levels_table
    from armguard.runtime.logs.identify import load_params
    from armguard.runtime.logs.io import read_log

    log = read_log(args.log, n=model.n)
    a_hat = load_params(args.params, model) if args.params else None
    det = args.detector
    main, dets = ("momentum", ("momentum", "id", "residual")) if det == "all" else (det, (det,))
    try:
        cal = calibrate_log(log, model, main, dets, a_hat, rate, source=f"collision-free log {args.log}",
                            params_source=(f"--params {args.params}" if args.params else "the nominal spec"))
    except ValueError as e:
        raise InputError(args.log, "--log", str(e)) from None
    from armguard.runtime.control.thresholds import check_payload_kg, with_payload

    cal = with_payload(cal, check_payload_kg(getattr(args, "payload", None)),
                       check_payload_kg(getattr(args, "payload_watch", None), field="--payload-watch"))
    cal.save(out)
    LOG.info(f"calibrated {model.name} on {cal.data['seconds']:.1f} s of {args.log} "
             f"({cal.data['segments']} segments); written to {out}\n" + levels_table(cal))
    return 0
