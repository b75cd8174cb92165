"""The monitor over a recorded log (`armguard replay`): the same Monitor object the sim loop and a real arm use.

Thresholds come from a thresholds file, or from the log's first `calibrate_until` seconds (a first pass of
the monitor with the rule off; mu, sigma of the residual after the arming window). Injected contacts
(`inject.py`) are added to the logged torques. Scoring:
  false_alarms   alarm episodes (rising edges of the rule's condition) that start after the calibration
                 window and outside every injection window (+ grace_s)
  injections     per injection: detected (an episode starts within [start, start + duration + grace_s];
                 one already up at the start does not count), delay_ms from the injection's start
  residual_sigma_Nm  per joint, after the calibration window, outside injections
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from armguard.runtime.control.calibration import calibrate
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.logs import fastreplay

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


def run_monitor(log, model, options: MonitorOptions, calibration=None, a_hat=None, tau=None, held=None,
                fast=True):
    """Feed every sample of `log` to one Monitor; returns (residual, threshold, active, monitor, wall_s).
    tau: torques to use instead of log.tau (injections); held: (N, n) bool for the reversal band.
    fast: take the C fast path where the options allow it (`fastreplay`; the same numbers bit for bit)."""
    mon = Monitor(model, calibration, options, a_hat=a_hat)
    N, n = len(log.t), model.n
    R, T, A = np.zeros((N, n)), np.zeros((N, n)), np.zeros(N, bool)
    tau = log.tau if tau is None else tau
    t, q, qd = log.t, log.q, log.qd
    des = log.has_desired
    ref = log.tau_ref if (options.detector in ("residual", "none") and options.reference_lag_s is None) else None
    upd = mon.update
    t0 = time.perf_counter()
    # the momentum observer's model terms in one C loop (the same numbers as sample by sample)
    terms = mon.momentum_terms_batch(q, qd)
    P, B = (None, None) if terms is None else terms
    start, ok = 0, N
    if fast and P is not None and held is None and fastreplay.eligible(mon):
        r0, t0_, a0, start = fastreplay.run_fast(mon, t, q, qd, tau, P, B, log.q_des if des else None,
                                                 log.qd_des if des else None)
        R[:start], T[:start], A[:start] = r0, t0_, a0
        if mon.status.fault is not None:
            return R[:start], T[:start], A[:start], mon, time.perf_counter() - t0
        ok = start       # the next sample runs the full check
    elif options.check_faults:
        # the stateless checks and the consistency integral, vectorised over the log (the samples before
        # the first failure skip them in update(); that sample runs the full check and faults as it would
        # streaming)
        ok = mon.batch_ok(t, q, qd, tau, log.q_des if des else None, log.qd_des if des else None)
    for k in range(start, N):
        mt = None if P is None else (P[k], B[k])
        if des:
            st = upd(t[k], q[k], qd[k], tau[k], log.q_des[k], log.qd_des[k], log.qdd_des[k],
                     None if ref is None else ref[k], None if held is None else held[k], k < ok, mt)
        else:
            st = upd(t[k], q[k], qd[k], tau[k], prechecked=k < ok, momentum_terms=mt)
        if st.fault is not None:
            R, T, A = R[:k], T[:k], A[:k]
            break
        R[k] = st.residual
        T[k] = st.threshold
        A[k] = st.active
    return R, T, A, mon, time.perf_counter() - t0


def episodes(t, active):
    """Start stamps of the episodes (rising edges) of an (N,) bool series."""
    a = np.asarray(active, bool)
    rise = np.flatnonzero(a & ~np.r_[False, a[:-1]])
    return t[rise]


def replay(log, model, options: MonitorOptions, a_hat=None, calibration=None, calibrate_until=None,
           injections=(), held=None, calibrated_rule=True, rate_per_h=None) -> ReplayResult:
    """Run the monitor over `log`; see the module docstring. Either `calibration` or `calibrate_until` (s
    from the log's start) gives the thresholds: with calibrated_rule, the window decides the rule as
    `armguard calibrate --log` does (logs.calibrate: k and the contact level at rate_per_h, prefilter, bands);
    without, mu and sigma only, and options.k applies."""
    from armguard.runtime.logs.inject import inject

    tau, tau_ext = (log.tau, None) if not injections else inject(log, model.spec, injections)
    t_cal_end = log.t[0]
    fallback = None
    if calibration is None:
        if calibrate_until is None:
            raise ValueError("replay needs a calibration or calibrate_until")
        t_cal_end = log.t[0] + calibrate_until
        cal_log = log.select(log.t < t_cal_end)
        if calibrated_rule:
            from armguard.runtime.logs.calibrate import calibrate_log

            try:
                calibration = calibrate_log(cal_log, model, options.detector, (), a_hat, rate_per_h,
                                            source=f"replay {log.path} t < {t_cal_end:.3f} s",
                                            params_source="the replay's parameters")
            except ValueError as e:     # too short for a tail fit: mu and sigma only, options.k applies
                fallback = str(e)
    if calibration is None:
        free = replace(options, detector=options.detector if options.detector != "none" else "residual")
        R0, _, _, mon0, _ = run_monitor(cal_log, model, replace(free, k=1.0), None, a_hat, held=held)
        keep = cal_log.t[:len(R0)] >= cal_log.t[0] + options.arm_after_s
        if keep.sum() < 10:
            raise ValueError(f"calibration window too short: {int(keep.sum())} samples after arming")
        calibration = calibrate(R0[keep], model.name, options.detector, mon0.a_hat, model.base_param_names,
                                skip_s=options.arm_after_s, scenario=f"replay {log.path} t < {t_cal_end:.3f} s")
    R, T, A, mon, wall = run_monitor(log, model, options, calibration, a_hat, tau=tau, held=held)
    st = mon.status
    t = log.t[:len(R)]
    res = ReplayResult(t=t, residual=R, threshold=T, active=A, mu=np.asarray(calibration.mu), fault=st.fault,
                       t_detect=st.t_detect, calibration=calibration, tau_ext=tau_ext, wall_s=wall)
    res.summary = score(res, log, injections, t_cal_end, mon.opt)
    res.summary["rule"] = ("calibrated" if calibration.rule is not None else
                           f"mu, sigma only, k given ({fallback})" if fallback else "mu, sigma only, k given")
    return res


def score(res, log, injections, t_cal_end, options) -> dict:
    t, A = res.t, res.active
    starts = episodes(t, A)
    in_inj = np.zeros(len(t), bool)
    for inj in injections:
        in_inj |= (t >= inj.start) & (t < inj.start + inj.duration + GRACE_S)
    def inside(ts):
        return any(inj.start <= ts < inj.start + inj.duration + GRACE_S for inj in injections)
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
    hours = max(float(quiet.sum()) * float(np.median(dts)), 1e-9) / 3600.0
    return {"samples": int(len(log.t)), "duration_s": float(log.t[-1] - log.t[0]),
            "median_step_ms": float(np.median(dts) * 1e3), "max_step_ms": float(dts.max() * 1e3),
            "detector": options.detector, "calibrated_until_s": float(t_cal_end - log.t[0]),
            "false_alarms": len(fa), "false_alarm_times_s": fa[:50],
            "false_alarms_per_hour": len(fa) / hours,
            "injections": inj_out,
            "residual_sigma_Nm": None if sig is None else sig.tolist(),
            "mu_Nm": res.mu.tolist(), "sigma_cal_Nm": list(res.calibration.sigma),
            "k": np.broadcast_to(np.asarray(options.k, float), (res.residual.shape[1],)).tolist(),
            "fault": res.fault, "qd_estimated": bool(log.qd_estimated), "wall_s": res.wall_s,
            "us_per_sample": res.wall_s / max(len(t), 1) * 1e6, "levels": _levels(res, options)}


def _levels(res, o) -> dict:
    """The collision level (latched, the rule's episodes above) and the contact level's episodes."""
    from armguard.runtime.control.thresholds import contact_holds, contact_summary

    n = res.residual.shape[1]
    k = np.broadcast_to(np.asarray(o.k, float), (n,))
    lv = {"collision": {"k": k.tolist(), "latched": True, "t_s": res.t_detect}}
    if o.k_contact is not None and len(res.t):
        kc = np.broadcast_to(np.asarray(o.k_contact, float), (n,))
        holds = contact_holds(res.t, res.residual, res.threshold, res.mu, np.asarray(res.calibration.sigma), k, kc,
                              o.persistence_s, armed_from=res.t[0] + o.arm_after_s)
        lv["contact"] = {"k": kc.tolist(), **contact_summary(res.t, holds)}
    return lv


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
