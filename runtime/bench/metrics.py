"""Detection-benchmark metrics: pure numpy functions of residual streams and ground truth.

Conventions: a residual stream r is (N, n) N m sampled at the control period dt s; step k ends at
t = (k + 1) dt (as `RunResult.t`). mu, sigma, k are (n,) (or broadcastable); thresholds thr = k sigma.
The offline rule reproduces `detectors.ThresholdRule`: an alarm at step k when |r_i - mu_i| > k_i sigma_i
has held for `persistence` consecutive steps (k included) on any joint i.

ISO/TS 15066:2016, Annex A, Table A.2 (maximum permissible quasi-static force per body region, N) and
A.3.2 (transient contact: up to 2x the quasi-static value; not for skull/forehead or face). Values as
given in the standard's Table A.2 (text: https://studylib.net/doc/27627297/iso-ts-15066-2016-en- ).
Effective spring constants of the same regions are in `armguard.sim.world.ISO_TS_15066_K`.
"""

from __future__ import annotations

import math

import numpy as np

# region: (quasi-static N, transient N); transient = 2 x quasi-static (Annex A.3.2)
ISO_TS_15066_FORCE = {
    "back": (210.0, 420.0), "chest": (140.0, 280.0), "belly": (110.0, 220.0), "pelvis": (210.0, 420.0),
    "upper_arm": (150.0, 300.0), "lower_arm": (160.0, 320.0), "hand": (140.0, 280.0),
    "thigh": (220.0, 440.0), "lower_leg": (130.0, 260.0),
}


# --- the threshold rule, offline -------------------------------------------------------------------

def run_lengths(over: np.ndarray) -> np.ndarray:
    """(N, n) bool -> (N, n) int: consecutive True count ending at each step (0 where False)."""
    over = np.asarray(over, bool)
    if over.ndim == 1:
        over = over[:, None]
    idx = np.arange(len(over))[:, None]
    last_false = np.maximum.accumulate(np.where(over, -1, idx), axis=0)
    return np.where(over, idx - last_false, 0)


def deviation(r, mu, sigma) -> np.ndarray:
    """(N, n) |r - mu| / sigma: the residual in units of its calibrated deviation."""
    return np.abs(np.asarray(r, float) - np.asarray(mu, float)) / np.asarray(sigma, float)


def alarm_steps(dev, k, persistence: int, arm: int = 0) -> np.ndarray:
    """(N,) bool: the rule's persistence condition holds at step k (on any joint); the rule is armed at
    step `arm` (counting starts there, as in runtime.loop). dev from deviation() or excess()."""
    over = np.asarray(dev) > np.asarray(k, float)
    over[:arm] = False
    return (run_lengths(over) >= max(int(persistence), 1)).any(axis=1)


def first_alarm(dev, k, persistence: int, start: int = 0, arm: int = 0) -> int | None:
    """Index of the first step >= start where the rule (armed at step arm) fires (None if never)."""
    a = alarm_steps(dev, k, persistence, arm)[start:]
    hit = np.flatnonzero(a)
    return int(hit[0]) + start if hit.size else None


def alarm_events(alarm: np.ndarray, refractory: int) -> np.ndarray:
    """Indices of separate alarms in an (N,) bool alarm series: rising edges, an edge within
    `refractory` steps of the previous counted alarm merged into it (one stop, one restart)."""
    a = np.asarray(alarm, bool)
    edges = np.flatnonzero(a & ~np.concatenate(([False], a[:-1])))
    out, last = [], None
    for e in edges:
        if last is None or e - last >= refractory:
            out.append(int(e))
            last = e
    return np.array(out, dtype=int)


def sweep(dev, ks, persistences, start: int = 0, stop: int | None = None, refractory: int | None = None,
          arm: int = 0):
    """Apply the rule (armed at step arm) for every (k, P) of a grid (k uniform over joints).

    Returns (first, count): first (K, P) int, the first alarm step in [start, stop) (-1 if none);
    count (K, P) int, separate alarms in [start, stop) (alarm_events with `refractory`, or 0 if None).
    """
    stop = len(dev) if stop is None else stop
    first = np.full((len(ks), len(persistences)), -1, dtype=int)
    count = np.zeros_like(first)
    for i, k in enumerate(ks):
        over = np.asarray(dev) > k
        over[:arm] = False
        rl = run_lengths(over).max(axis=1)
        for j, p in enumerate(persistences):
            a = rl[:stop] >= max(int(p), 1)
            a[:start] = False
            hit = np.flatnonzero(a)
            first[i, j] = hit[0] if hit.size else -1
            if refractory is not None:
                count[i, j] = len(alarm_events(a, refractory))
    return first, count


# --- per-run quantities ----------------------------------------------------------------------------

def delay_ms(t_detect: float | None, t_contact: float | None) -> float | None:
    """Detection delay from true contact onset, ms (None if either is missing)."""
    if t_detect is None or t_contact is None:
        return None
    return (t_detect - t_contact) * 1e3


def strength(tau_ext, thr) -> float:
    """max_i max_t |tau_ext_i(t)| / thr_i(t): how many thresholds the true external torque reaches.
    tau_ext (N, n) N m; thr (n,) or (N, n) N m."""
    tau = np.abs(np.asarray(tau_ext, float))
    return float((tau / np.asarray(thr, float)).max()) if len(tau) else 0.0


def oracle_delay_ms(tau_ext, thr, P: int, dt: float) -> float | None:
    """The delay (ms from the window's first sample) of an oracle that sees the true external joint torque
    tau_ext (N, n) N m with no model error and no filter lag, against the same thresholds thr (n,) N m and
    persistence P samples: the first k at which some joint has had |tau_ext_i| > thr_i for P samples, as
    (k + 1) dt. The floor of any joint-torque detector's delay at that threshold (a half-sine pulse of width
    w that peaks at s thresholds crosses one at (w / pi) asin(1 / s)); None when it never holds."""
    over = (np.abs(np.asarray(tau_ext, float)) > np.asarray(thr, float)).T        # (n, N)
    if not over.any():
        return None
    P = max(int(P), 1)
    c = np.zeros(over.shape[0], int)
    for k in range(over.shape[1]):
        c = (c + 1) * over[:, k]
        if (c >= P).any():
            return (k + 1) * dt * 1e3
    return None


def time_over(dev, k, mask, dt: float) -> tuple[float, float]:
    """(seconds, fraction) of the steps in mask (N,) bool during which any joint is over k sigma."""
    mask = np.asarray(mask, bool)
    if not mask.any():
        return 0.0, 0.0
    over = (np.asarray(dev)[mask] > np.asarray(k, float)).any(axis=1)
    return float(over.sum() * dt), float(over.mean())


def residual_stats(r, mask=None) -> tuple[list, list]:
    """Per-joint mean and standard deviation (ddof=1) of r (N, n) over mask (N,) bool, N m."""
    r = np.asarray(r, float)
    if mask is not None:
        r = r[np.asarray(mask, bool)]
    if len(r) < 2:
        return [math.nan] * r.shape[1], [math.nan] * r.shape[1]
    return r.mean(axis=0).tolist(), r.std(axis=0, ddof=1).tolist()


def param_error(a_log, a_true) -> np.ndarray:
    """(M,) relative parameter error ||a_hat(t) - a|| / ||a|| of an estimate log (M, p_b)."""
    a_log = np.atleast_2d(np.asarray(a_log, float))
    a_true = np.asarray(a_true, float)
    return np.linalg.norm(a_log - a_true, axis=1) / np.linalg.norm(a_true)


def convergence_time(t, err, level: float = 0.1) -> float | None:
    """First time after which err stays <= level (None if it ends above). t, err (M,)."""
    t, err = np.asarray(t, float), np.asarray(err, float)
    if not len(err) or not np.isfinite(err[-1]) or err[-1] > level:
        return None
    above = np.flatnonzero(~(err <= level))
    return float(t[0]) if not above.size else float(t[above[-1] + 1])


def stopping_distance(points, k0: int) -> float:
    """Largest distance (m) a point travels from where it was at step k0; points (N, 3)."""
    pts = np.asarray(points, float)
    if k0 is None or k0 >= len(pts):
        return math.nan
    return float(np.linalg.norm(pts[k0:] - pts[k0], axis=1).max())


def iso_check(peak_N: float, final_N: float, region: str) -> dict:
    """Peak (transient) and held (quasi-static) contact force against the ISO/TS 15066 limits."""
    qs, tr = ISO_TS_15066_FORCE[region]
    return {"region": region, "transient_limit_N": tr, "quasi_static_limit_N": qs,
            "peak_over_transient": peak_N / tr, "held_over_quasi_static": final_N / qs,
            "ok": bool(peak_N <= tr and final_N <= qs)}


# --- aggregates ------------------------------------------------------------------------------------

def percentiles(x, qs=(50, 95)) -> dict:
    """{'n', 'median', 'p95', 'mean', 'max'} of the finite values of x (None where empty)."""
    v = np.asarray([e for e in x if e is not None and math.isfinite(e)], float)
    if not v.size:
        return {"n": 0, "median": None, "p95": None, "mean": None, "max": None}
    p = np.percentile(v, qs)
    return {"n": int(v.size), "median": float(p[0]), "p95": float(p[1]), "mean": float(v.mean()),
            "max": float(v.max())}


def rate_per_hour(alarms: int, seconds: float) -> float | None:
    """False alarms per hour of exposure."""
    return None if seconds <= 0 else alarms * 3600.0 / seconds


def roc(first_delay, fa_counts, exposure_s: float) -> dict:
    """ROC over a (K, P) grid.

    first_delay: list over contact runs of (K, P) arrays (np.nan where not detected);
    fa_counts: list over free runs of (K, P) alarm counts. Returns arrays (K, P) as lists:
    detection_rate, fa_per_hour, median_delay_ms.
    """
    import warnings

    D = np.asarray(first_delay, float)
    F = np.asarray(fa_counts, float)
    det = np.isfinite(D)
    rate = det.mean(axis=0) if len(D) else np.full(F.shape[1:], np.nan)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        med = np.nanmedian(np.where(det, D, np.nan), axis=0) if len(D) else np.full(F.shape[1:], np.nan)
    fa = F.sum(axis=0) * 3600.0 / exposure_s if len(F) and exposure_s > 0 else np.full(rate.shape, np.nan)
    return {"detection_rate": rate.tolist(), "fa_per_hour": fa.tolist(), "median_delay_ms": med.tolist()}


def detection_curve(peaks, detected, edges) -> dict:
    """Detection probability per force-peak bin [edges[i], edges[i+1]): {'edges', 'n', 'rate'}."""
    peaks, detected = np.asarray(peaks, float), np.asarray(detected, bool)
    n, rate = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (peaks >= lo) & (peaks < hi)
        n.append(int(m.sum()))
        rate.append(float(detected[m].mean()) if m.any() else None)
    return {"edges": [float(e) for e in edges], "n": n, "rate": rate}


def min_detectable_force(peaks, detected, level: float = 0.9, window: int = 10) -> float | None:
    """Smallest force F (one of the peaks) from which on every run of `window` consecutive runs in peak
    order is detected at a rate >= level (a local rate, so strong runs do not hide misses just above F).
    With fewer than `window` runs, the window is all of them. None if the strongest window falls short."""
    peaks, detected = np.asarray(peaks, float), np.asarray(detected, bool)
    if not len(peaks):
        return None
    order = np.argsort(peaks, kind="stable")
    p, d = peaks[order], detected[order].astype(float)
    w = min(window, len(p))
    local = np.convolve(d, np.ones(w) / w, mode="valid")          # rate of runs i .. i + w - 1
    ok = local >= level - 1e-12
    if not ok[-1]:
        return None
    bad = np.flatnonzero(~ok)
    return float(p[0 if not bad.size else bad[-1] + 1])


def operating_point(roc_d: dict, ks, persistences, fa_max: float = 0.0, persistence=None):
    """The most sensitive grid point (smallest k, then best detection) whose false alarms per hour
    are <= fa_max, optionally at one persistence. Returns (k, P, detection_rate, fa_per_hour, delay)."""
    rate = np.asarray(roc_d["detection_rate"], float)
    fa = np.asarray(roc_d["fa_per_hour"], float)
    med = np.asarray(roc_d["median_delay_ms"], float)
    best = None
    for j, p in enumerate(persistences):
        if persistence is not None and p != persistence:
            continue
        for i, k in enumerate(ks):
            if fa[i, j] <= fa_max:
                cand = (float(rate[i, j]), -float(k), i, j)
                if best is None or cand > best:
                    best = cand
                break
    if best is None:
        return None
    _, _, i, j = best
    return {"k": float(ks[i]), "persistence_steps": int(persistences[j]), "detection_rate": float(rate[i, j]),
            "fa_per_hour": float(fa[i, j]), "median_delay_ms": None if not np.isfinite(med[i, j]) else float(med[i, j])}


# --- tables over benchmark records (dicts written by bench_detection) ------------------------------

def _vals(recs, key):
    return [r[key] for r in recs if r.get(key) is not None]


def summarize(recs: list[dict]) -> dict:
    """One aggregate row over the records of one (robot, detector, scenario)."""
    contact = [r for r in recs if r.get("contact")]
    free = [r for r in recs if r["scenario"] in ("free", "payload_step") and not r.get("excluded")]
    det = [r for r in contact if r.get("detected")]
    strong = [r for r in contact if r.get("strong")]          # one definition for all detectors (evaluate.py)
    row = {"runs": len(recs), "contact_runs": len(contact), "detected": len(det),
           "detection_rate": len(det) / len(contact) if contact else None,
           "missed": len(contact) - len(det), "premature": sum(bool(r.get("premature")) for r in recs),
           "diverged": sum(bool(r.get("diverged")) for r in recs),
           "strong_runs": len(strong),
           "strong_detection_rate": (sum(bool(r["detected"]) for r in strong) / len(strong)) if strong else None,
           "delay_ms": percentiles(_vals(det, "delay_ms"))}
    if free:
        expo = sum(r["exposure_s"] for r in free)
        alarms = sum(r["alarms"] for r in free)
        row.update({"free_runs": len(free), "free_hours": expo / 3600.0, "false_alarms": alarms,
                    "fa_per_hour": rate_per_hour(alarms, expo),
                    "runs_with_alarm": sum(r["alarms"] > 0 for r in free)})
    over = _vals(contact, "over_fraction")
    if over:
        row["over_fraction_mean"] = float(np.mean(over))
        row["force_at_detect_N"] = percentiles(_vals(det, "force_at_detect_N"))
    closed = [r["closed"] for r in recs if r.get("closed")]
    if closed:
        peaks = [c["peak_force_N"] for c in closed]
        row["peak_force_N"] = percentiles(peaks)
        row["held_force_N"] = percentiles([c["held_force_N"] for c in closed])
        row["stop_distance_m"] = percentiles([c.get("stop_distance_m") for c in closed])
        iso = [c["iso"]["ok"] for c in closed if c.get("iso")]
        if iso:
            row["iso_ok"] = f"{sum(iso)}/{len(iso)}"
        cups = [c["cup_crushed"] for c in closed if c.get("cup_crushed") is not None]
        if cups:
            row["cup_crushed"] = f"{sum(cups)}/{len(cups)}"
    means = [r["residual_mean"] for r in recs if r.get("residual_mean")]
    sds = [r["residual_sigma"] for r in recs if r.get("residual_sigma")]
    if means:
        row["residual_mean_Nm"] = np.nanmean(np.asarray(means, float), axis=0).tolist()
        row["residual_sigma_Nm"] = np.sqrt(np.nanmean(np.asarray(sds, float) ** 2, axis=0)).tolist()
    pe = [r["param"] for r in recs if r.get("param")]
    if pe:
        row["param_error_final"] = percentiles([p["final"] for p in pe])
        row["param_error_initial"] = percentiles([p["initial"] for p in pe])
        conv = [p["t_conv_s"] for p in pe]
        row["converged"] = f"{sum(c is not None for c in conv)}/{len(conv)}"
        row["t_conv_s"] = percentiles(conv)
    row["us_per_step"] = percentiles([r["timing"]["us_per_step"] for r in recs if r.get("timing")])
    return row


def aggregate(records: list[dict]) -> list[dict]:
    """Aggregate rows per (robot, detector, scenario), in a stable order."""
    groups: dict = {}
    for r in records:
        if r.get("excluded"):
            continue
        groups.setdefault((r["robot"], r["detector"], r["scenario"]), []).append(r)
    return [{"robot": k[0], "detector": k[1], "scenario": k[2], **summarize(v)} for k, v in sorted(groups.items())]


def force_table(records: list[dict], edges, level: float = 0.9) -> dict:
    """Per link: detection-probability curve and minimum detectable force (impact records)."""
    out = {}
    links = sorted({r["truth"]["link"] for r in records})
    for link in links:
        rs = [r for r in records if r["truth"]["link"] == link]
        peaks = [r["truth"]["peak_N"] for r in rs]
        det = [bool(r["detected"]) for r in rs]
        out[str(link)] = {"curve": detection_curve(peaks, det, edges),
                          "min_detectable_N": min_detectable_force(peaks, det, level=level),
                          "runs": len(rs)}
    return out
