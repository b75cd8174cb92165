"""The monitor over a recorded log (`armguard replay`): the same Monitor object the sim loop and a real arm use.

Segments: a gap in the stamps (`signals.segments`: a step > max(3 median steps, 10 ms)) is a segment
boundary, not a fault: the monitor restarts there (`Monitor.restart`: observer, filters, persistence, fault
checks' history) and its rule re-arms arm_after_s after the segment's first sample.
Thresholds come from a thresholds file, or from the log's first `calibrate_until` seconds (a first pass of
the monitor with the rule off; mu, sigma of the residual of the samples at least arm_after_s into their
segment, outside labelled collisions; `calibration_used_s` is the time those samples cover). Injected contacts
(`inject.py`) are added to the logged torques. Scoring:
  false_alarms   alarm episodes (rising edges of the rule's condition) that start after the calibration
                 window and outside every injection window and labelled collision (+ GRACE_S)
  injections     per injection: detected (an episode starts within [start, start + duration + grace_s];
                 one already up at the start does not count), delay_ms from the injection's start
  residual_sigma_Nm  per joint, after the calibration window, outside injections
  labelled       with `labels` (a 0/1 column): collisions, detected, false alarms, delays by the rule of
                 `scoring` (1 s refractory episodes, 0.1 s matching)
Per-sample output: `write_samples` (samples.npz: residual, threshold, active, alarm starts, segment, label).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from armguard.runtime.control.calibration import calibrate
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.logs import replay_kernel
from armguard.runtime.logs.scoring import alarm_episodes, label_intervals, label_mask, rising, score_labels
from armguard.runtime.logs.signals import GAP_FACTOR, gap_limit, segment_ids, segments, slow_weights

GRACE_S = 0.2


@dataclass
class ReplayResult:
    t: np.ndarray
    residual: np.ndarray          # (N, n) N m
    threshold: np.ndarray         # (N, n) N m about mu
    active: np.ndarray            # (N,) bool, the rule's condition
    mu: np.ndarray
    fault: dict | None
    t_detect: float | None        # the monitor's latched detection (first episode)
    calibration: object = None
    tau_ext: np.ndarray | None = None
    wall_s: float = 0.0
    summary: dict = field(default_factory=dict)
    label: np.ndarray | None = None


def run_monitor(log, model, options: MonitorOptions, calibration=None, a_hat=None, tau=None, held=None,
                fast=True, segment_factor: float = GAP_FACTOR):
    """Feed every sample of `log` to one Monitor, restarting it at every gap (`signals.segments`); returns
    (residual, threshold, active, monitor, wall_s), cut at a fault. tau: torques to use instead of log.tau
    (injections); held: (N, n) bool for the reversal band. fast: take the C fast path where the options allow
    it (`replay_kernel`; the same numbers bit for bit)."""
    mon = Monitor(model, calibration, options, a_hat=a_hat)
    N, n = len(log.t), model.n
    R, T, A = np.zeros((N, n)), np.zeros((N, n)), np.zeros(N, bool)
    tau = log.tau if tau is None else tau
    t0 = time.perf_counter()
    # the momentum observer's model terms in one C loop (the same numbers as sample by sample)
    terms = mon.momentum_terms_batch(log.q, log.qd)
    for j, (a, b) in enumerate(segments(log.t, segment_factor)):
        if j:
            mon.restart()
        sl = slice(a, b)
        m = _run_segment(mon, log, sl, tau[sl], None if held is None else held[sl],
                         None if terms is None else (terms[0][sl], terms[1][sl]), fast, R[sl], T[sl], A[sl])
        if mon.status.fault is not None:
            return R[:a + m], T[:a + m], A[:a + m], mon, time.perf_counter() - t0
    return R, T, A, mon, time.perf_counter() - t0


def _run_segment(mon, log, sl, tau, held, terms, fast, R, T, A) -> int:
    """One segment's samples into mon (R, T, A: the segment's rows, written in place); returns the samples
    completed (fewer than the segment's on a fault)."""
    options = mon.opt
    t, q, qd = log.t[sl], log.q[sl], log.qd[sl]
    N = len(t)
    des = log.has_desired
    q_des, qd_des, qdd_des = (log.q_des[sl], log.qd_des[sl], log.qdd_des[sl]) if des else (None, None, None)
    ref = (log.tau_ref[sl] if log.tau_ref is not None and options.detector in ("residual", "none")
           and options.reference_lag_s is None else None)
    upd = mon.update
    P, B = (None, None) if terms is None else terms
    start, ok = 0, N
    if fast and P is not None and held is None and replay_kernel.eligible(mon):
        r0, t0_, a0, start = replay_kernel.run_fast(mon, t, q, qd, tau, P, B, q_des, qd_des)
        R[:start], T[:start], A[:start] = r0, t0_, a0
        if mon.status.fault is not None:
            return start
        ok = start       # the next sample runs the full check
    elif options.check_faults:
        # the stateless checks and the consistency integral, vectorised over the segment (the samples before
        # the first failure skip them in update(); that sample runs the full check and faults as it would
        # streaming)
        ok = mon.batch_ok(t, q, qd, tau, q_des, qd_des)
    for k in range(start, N):
        mt = None if P is None else (P[k], B[k])
        if des:
            st = upd(t[k], q[k], qd[k], tau[k], q_des[k], qd_des[k], qdd_des[k],
                     None if ref is None else ref[k], None if held is None else held[k], k < ok, mt)
        else:
            st = upd(t[k], q[k], qd[k], tau[k], prechecked=k < ok, momentum_terms=mt)
        if st.fault is not None:
            return k
        R[k] = st.residual
        T[k] = st.threshold
        A[k] = st.active
    return N


def episodes(t, active):
    """Start stamps of the episodes (rising edges) of an (N,) bool series."""
    return rising(t, active)


def _label(log, labels):
    """The (N,) 0/1 label array of `labels` (a column name of log.extra, or an array), or None."""
    if labels is None:
        return None
    if isinstance(labels, str):
        from armguard.errors import InputError

        if labels not in log.extra:
            have = ", ".join(sorted(log.extra)) or "none"
            raise InputError(log.path, labels, f"no such column for --labels (extra columns: {have})")
        lab = np.asarray(log.extra[labels], float)
        if not np.all(np.isin(lab, (0.0, 1.0))):
            raise InputError(log.path, labels, "a label column must hold only 0 and 1")
        return lab
    return np.asarray(labels, float)


def calibration_samples(log, options, t_cal_end, label=None, segment_factor=GAP_FACTOR):
    """(N,) bool: the samples a log calibration uses: before t_cal_end, at least arm_after_s after their
    segment's first sample (the monitor restarts and re-arms there), outside labelled collisions (+0.2 s)."""
    t = log.t
    ids = segment_ids(t, segment_factor)
    first = t[np.r_[0, np.flatnonzero(np.diff(ids)) + 1]][ids]
    keep = (t < t_cal_end) & (t - first >= options.arm_after_s - 1e-9)
    if label is not None:
        keep &= ~label_mask(t, label)
    return keep


def covered_s(t, mask, segment_factor=GAP_FACTOR) -> float:
    """The time (s) the masked samples cover: each sample's step to the next, steps across a gap left out."""
    t = np.asarray(t, float)
    step = np.diff(t, append=t[-1])
    step[step > gap_limit(t, segment_factor)] = 0.0
    return float(step[mask].sum())


def replay(log, model, options: MonitorOptions, a_hat=None, calibration=None, calibrate_until=None,
           injections=(), held=None, labels=None, calibrated_rule=True, rate_per_h=None) -> ReplayResult:
    """Run the monitor over `log`; see the module docstring. Either `calibration` or `calibrate_until` (s
    from the log's start) gives the thresholds: with calibrated_rule, the window decides the rule as
    `armguard calibrate --log` does (logs.calibrate: k and the contact level at rate_per_h, prefilter, bands);
    without, mu and sigma only, and options.k applies. labels: a 0/1 column name of log.extra (or an (N,)
    array): summary["labelled"] scores the alarms against it (`scoring`); labelled samples are left out of the
    calibration window."""
    from armguard.runtime.logs.inject import inject

    label = _label(log, labels)
    tau, tau_ext = (log.tau, None) if not injections else inject(log, model.spec, injections)
    t_cal_end = log.t[0]
    cal_used = None
    fallback = None
    if calibration is None:
        if calibrate_until is None:
            raise ValueError("replay needs a calibration or calibrate_until")
        t_cal_end = log.t[0] + calibrate_until
        in_cal = log.t < t_cal_end
        cal_log = log.select(in_cal)
        if calibrated_rule:
            from armguard.runtime.logs.calibrate import calibrate_log

            quiet_log = cal_log if label is None else log.select(in_cal & (np.asarray(label[:len(log.t)]) < 0.5))
            try:
                calibration = calibrate_log(quiet_log, model, options.detector, (), a_hat, rate_per_h,
                                            source=f"replay {log.path} t < {t_cal_end:.3f} s",
                                            params_source="the replay's parameters")
                cal_used = float((calibration.data or {}).get("seconds", np.nan))
            except ValueError as e:     # too short for a tail fit: mu and sigma only, options.k applies
                fallback = str(e)
    if calibration is None:
        free = replace(options, detector=options.detector if options.detector != "none" else "residual")
        R0, _, _, mon0, _ = run_monitor(cal_log, model, replace(free, k=1.0), None, a_hat, held=held)
        keep = calibration_samples(log, options, t_cal_end, label)[in_cal][:len(R0)]
        if keep.sum() < 10:
            raise ValueError(f"calibration window too short: {int(keep.sum())} samples at least "
                             f"{options.arm_after_s} s into their segment")
        cal_used = covered_s(cal_log.t[:len(R0)], keep)
        calibration = calibrate(R0[keep], model.name, options.detector, mon0.a_hat, model.base_param_names,
                                skip_s=options.arm_after_s, scenario=f"replay {log.path} t < {t_cal_end:.3f} s "
                                f"({cal_used:.3f} s used)")
    R, T, A, mon, wall = run_monitor(log, model, options, calibration, a_hat, tau=tau, held=held)
    st = mon.status
    t = log.t[:len(R)]
    res = ReplayResult(t=t, residual=R, threshold=T, active=A, mu=np.asarray(calibration.mu), fault=st.fault,
                       t_detect=st.t_detect, calibration=calibration, tau_ext=tau_ext, wall_s=wall)
    windows = [] if label is None else label_intervals(t, label[:len(t)])
    res.summary = score(res, log, injections, t_cal_end, mon.opt, windows)
    res.summary["calibration_used_s"] = cal_used
    res.summary["calibration_samples"] = int(calibration.samples)
    res.summary["rule"] = ("calibrated" if calibration.rule is not None else
                           f"mu, sigma only, k given ({fallback})" if fallback else "mu, sigma only, k given")
    if label is not None:
        res.summary["labelled"] = {"column": labels if isinstance(labels, str) else None,
                                   **score_labels(t, A, label[:len(t)], t_cal_end)}
    res.label = label
    return res


def score(res, log, injections, t_cal_end, options, windows=()) -> dict:
    """The summary's figures; windows: labelled collisions [(onset, offset)] s, left out like injections."""
    t, A = res.t, res.active
    starts = episodes(t, A)
    spans = [(inj.start, inj.start + inj.duration) for inj in injections] + [(a, b) for a, b in windows]
    in_inj = np.zeros(len(t), bool)
    for a, b in spans:
        in_inj |= (t >= a) & (t < b + GRACE_S)

    def inside(ts):
        return any(a <= ts < b + GRACE_S for a, b in spans)
    fa = [float(s) for s in starts if s >= t_cal_end and not inside(s)]
    inj_out = []
    for inj in injections:
        hit = [s for s in starts if inj.start <= s < inj.start + inj.duration + GRACE_S]
        up_at_start = bool(A[(t < inj.start)][-1:].any()) if (t < inj.start).any() else False
        det = bool(hit) and not (up_at_start and hit[0] <= t[t >= inj.start][0])
        inj_out.append({**inj.as_dict(), "detected": det,
                        "delay_ms": (hit[0] - inj.start) * 1e3 if det else None})
    quiet = (t >= t_cal_end) & ~in_inj
    sig = res.residual[quiet].std(axis=0, ddof=1) if quiet.sum() > 2 else None
    dts = np.diff(log.t)
    hours = max(covered_s(t, quiet), 1e-9) / 3600.0
    segs = segments(log.t)
    lim = gap_limit(log.t)
    gaps = dts[dts > lim]
    return {"samples": int(len(log.t)), "duration_s": float(log.t[-1] - log.t[0]),
            "median_step_ms": float(np.median(dts) * 1e3), "max_step_ms": float(dts.max() * 1e3),
            "segments": len(segs), "gaps": int(len(gaps)), "gap_rule_ms": lim * 1e3,
            "gaps_total_s": float(gaps.sum()), "dropped_rows_est": int(np.sum(np.rint(dts[dts <= lim] /
                                                                               np.median(dts)) - 1)),
            "detector": options.detector, "calibrated_until_s": float(t_cal_end - log.t[0]),
            "false_alarms": len(fa), "false_alarm_times_s": fa,
            "false_alarms_per_hour": len(fa) / hours,
            "alarm_episodes_s": alarm_episodes(t, A).tolist(),
            "injections": inj_out,
            "residual_sigma_Nm": None if sig is None else sig.tolist(),
            "mu_Nm": res.mu.tolist(), "sigma_cal_Nm": list(res.calibration.sigma),
            "k": np.broadcast_to(np.asarray(options.k, float), (res.residual.shape[1],)).tolist(),
            "fault": res.fault, "qd_estimated": bool(log.qd_estimated),
            "derived_desired": list(log.derived), "wall_s": res.wall_s,
            "us_per_sample": res.wall_s / max(len(t), 1) * 1e6, "levels": _levels(res, options, log)}


def _levels(res, o, log) -> dict:
    """The collision level (latched, the rule's episodes above) and the contact level's episodes."""
    from armguard.runtime.control.contact_level import contact_holds, contact_summary

    n = res.residual.shape[1]
    k = np.broadcast_to(np.asarray(o.k, float), (n,))
    lv = {"collision": {"k": k.tolist(), "latched": True, "t_s": res.t_detect}}
    if o.k_contact is not None and len(res.t):
        kc = np.broadcast_to(np.asarray(o.k_contact, float), (n,))
        scale = None
        if o.slow_scale is not None:            # the slow class's scale, as the monitor had it (its segments)
            scale = 1.0 + (np.asarray(o.slow_scale, float) - 1.0) * slow_weights(log, len(res.t), o.slow_velocity,
                                                                                  o.slow_hold_s)
        holds = contact_holds(res.t, res.residual, res.threshold, res.mu, np.asarray(res.calibration.sigma), k, kc,
                              o.persistence_s, armed_from=res.t[0] + (o.arming["min_s"] if o.arming else o.arm_after_s),
                              scale=scale)
        lv["contact"] = {"k": kc.tolist(), **contact_summary(res.t, holds)}
    return lv


def write_samples(res, path):
    """Per-sample output beside summary.json, staged (NPZ): t (N,) s, segment (N,), residual and threshold
    (N, n) N m (the threshold about mu), mu (n,), active (N,) the rule's condition, alarm_start (N,) the
    first sample of each alarm episode (`scoring.alarm_episodes`), label (N,) when scored, tau_ext (N, n)
    the injected torques when injected."""
    from armguard.fileio import atomic_write

    t = res.t
    start = np.isin(t, alarm_episodes(t, res.active))
    cols = {"t": t, "segment": segment_ids(t) if len(t) else np.zeros(0, int), "residual": res.residual,
            "threshold": res.threshold, "mu": res.mu, "active": res.active, "alarm_start": start}
    if getattr(res, "label", None) is not None:
        cols["label"] = res.label[:len(t)]
    if res.tau_ext is not None:
        cols["tau_ext"] = res.tau_ext[:len(t)]
    return atomic_write(path, lambda tmp: np.savez_compressed(tmp, **cols), suffix=".npz")


def plot(res, injections, path, title=""):
    """Residual - mu against +-threshold per joint, injections shaded, alarm episodes marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from armguard.fileio import atomic_write

    n = res.residual.shape[1]
    fig, axs = plt.subplots(n, 1, figsize=(10, 1.6 * n + 0.6), sharex=True, squeeze=False)
    starts = episodes(res.t, res.active)
    for i, ax in enumerate(axs[:, 0]):
        ax.plot(res.t, res.residual[:, i] - res.mu[i], lw=0.5, color="C0")
        ax.plot(res.t, res.threshold[:, i], lw=0.7, color="C3")
        ax.plot(res.t, -res.threshold[:, i], lw=0.7, color="C3")
        for inj in injections:
            ax.axvspan(inj.start, inj.start + inj.duration, color="C2", alpha=0.25)
        for s in starts:
            ax.axvline(s, color="k", lw=0.6, ls=":")
        ax.set_ylabel(f"r{i + 1} - mu, N m", fontsize=7)
        ax.tick_params(labelsize=7)
    axs[-1, 0].set_xlabel("t, s")
    axs[0, 0].set_title(title or "residual vs threshold (green: injections; dotted: alarm episodes)", fontsize=8)
    fig.tight_layout()
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110), suffix=".png")
    plt.close(fig)
