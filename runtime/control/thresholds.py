"""The rule calibration decides, from collision-free residuals: per joint k (collision level, latched) and
k_contact (contact level, reported while it holds), at a stated false-alarm rate, with the persistence,
prefilter, friction bands and arming the monitor then applies as they are (`apply_rule`).

    z_i(t) = (|r_i(t) - mu_i| - b_i(t)) / sigma_i      b: the friction band (detectors.reversal_band), N m
    y_i(t) = min of z_i over the persistence window     (the rule fires when y_i > k_i)
    k_i    = the tail model's level a block maximum of y_i exceeds with probability rate_i * block_s / 3600,
             rate_i = rate / n  (false alarms per hour, any joint; `tailfit.exceedance_level`)

floored at FLOOR_K (a residual whose tail the fit under-reads still needs k sigma of margin). Blocks are BLOCK_S
of one segment; segments shorter than a block (a log cut at its gaps) are joined into whole blocks, each
excursion computed within its own segment. The contact level uses CONTACT_FACTOR x the rate (then clipped to
[CONTACT_FLOOR_K, k]). The structural choices (persistence, prefilter, bands, arming) are the ones measured in the
detection benchmark (runtime/bench/settings.py, studies/prefilter_study.py, studies/changed_plant.py); the file
records them with where they came from.
Units: s, N m, 1/h.
"""

from __future__ import annotations

import math

import numpy as np

from armguard.runtime.control import tailfit as TF

DEFAULT_RATE_PER_H = 0.1       # false alarms per hour the default calibration aims at
CONTACT_FACTOR = 100.0         # the contact level's rate: this many times the collision level's
BLOCK_S = 1.0                  # s, block length of the block maxima
TAIL_MODEL = "upper"           # tailfit model of the default calibration (studies/tail_models.py)
BOOT, BOOT_LEVEL = 200, 0.9    # bootstrap resamples and the upper quantile kept (the fit's uncertainty)
FLOOR_K = 3.0                  # k never below this (sigma)
CONTACT_FLOOR_K = 2.0

# the structural part of the rule: the benchmark's settings (persistence 5 ms, 8 ms prefilter, friction bands)
STRUCTURE = {"persistence_s": 5e-3, "prefilter_s": 8e-3, "reversal_band": True, "reversal_velocity": 0.05,
             "stick_band": 2.0, "stick_velocity": 0.5, "stick_width": 0.3, "friction_margin": 0.3,
             "arm_after_s": 0.2, "arm_settle_rate": None, "observer_gain": 50.0, "id_bandwidth": 120.0,
             "inertia_scaling": False,
             # the terms that follow the model's uncertainty on a plant that changes (uncertainty.py; measured in
             # studies/changed_plant_long.py, docs/calibration.md): friction and payload drift after calibration
             "viscous_margin": 0.5, "coulomb_margin": 0.0, "payload_kg": 0.0, "payload_radius": 0.1,
             "adapt_margin": 0.0, "adapt_window_s": 1.0,
             # the payload watch (payload_watch.py): half the weight equivalent of the 60 N design contact, and a
             # friction drift of up to half of each coefficient
             "payload_watch_kg": 3.0, "payload_watch_radius": 0.1, "payload_watch_friction": 0.5,
             # sigma's slow class (slow_ratio): chosen where the calibration data carry the measured velocity (logs)
             "slow_scale": None, "slow_velocity": 0.05, "slow_hold_s": 0.05}
# rule fields a file may lack (written from the uncertainty terms on): absent, the Monitor's options decide (off)
TERM_KEYS = ("viscous_margin", "coulomb_margin", "payload_kg", "payload_radius", "adapt_margin", "adapt_window_s",
             "payload_watch_kg", "payload_watch_radius", "payload_watch_friction")
SLOW_KEYS = ("slow_scale", "slow_velocity", "slow_hold_s")     # rule fields a file may lack (absent: no slow class)
SLOW_MIN_S = 0.25              # s of data each class of a joint needs before its sigma is its own
TERMS_OFF = {"viscous_margin": 0.0, "coulomb_margin": 0.0, "payload_kg": 0.0, "adapt_margin": 0.0,
             "payload_watch_kg": 0.0}
OPTION_KEYS = tuple(STRUCTURE) + ("k", "k_contact")
RULE_KEYS = OPTION_KEYS + ("false_alarm_rate_per_h", "expected_false_alarms_per_h", "contact_rate_per_h",
                           "tail", "origin")
ARMING_KEY = "arming"          # the calibrated arming criterion (arming_choice.py); a rule without one: arm_after_s


def band_options(structure: dict) -> dict:
    """The keyword arguments of detectors.reversal_band for a rule's structure (v_w, stick, ...)."""
    s = structure
    return dict(v_w=s["reversal_velocity"], stick=s["stick_band"], v_stick=s["stick_velocity"],
                w_stick=s["stick_width"], margin=s["friction_margin"])


NO_BAND = {"reversal_band": False}


def choose_rule(segments, dt: float, rate_per_h: float = DEFAULT_RATE_PER_H, structure: dict | None = None,
                model: str = TAIL_MODEL, boot: int = BOOT, floor_k=FLOOR_K, origin: str = "",
                try_without_band: bool = True) -> dict:
    """mu, sigma (n,) and the rule from collision-free segments [(r (N, n), b (N, n) or None[, w (N, n)]), ...]
    sampled every dt s (r: the detector's residual as the rule sees it, prefilter included; b: the friction band
    of `structure`; w: the slow weight of the measured velocity, detectors.SlowClass.weights, where the data
    carry it). The
    candidates are the rule with the band and without it (with the band in the structure and try_without_band),
    each also with sigma's slow class (`slow_ratio`, when every segment has w); the one with the lowest mean
    threshold sum_i mean_t (k_i sigma_i s_i(t) + b_i(t)) / sigma0_i is kept (sigma0: the plain sigma; the band
    buys a lower k at reversals, but on a slow motion it is open most of the time). Returns {"mu", "sigma",
    "rule", "samples", "seconds"}."""
    st = dict(STRUCTURE if structure is None else structure)
    segs = [(seg[0], seg[1], seg[2] if len(seg) > 2 else None) for seg in segments]
    bands = [True, False] if st["reversal_band"] and try_without_band else [st["reversal_band"]]
    rho = None
    if segs and all(w is not None for _, _, w in segs):
        mu = np.vstack([np.asarray(r, float) for r, _, _ in segs]).mean(axis=0)
        rho = slow_ratio(segs, mu, dt)
        rho = rho if np.any(rho > 1.0) else None
    cands = []
    for band in bands:
        own = band == st["reversal_band"]          # the structure's own choice sees b as given; the other none
        stb = st if own else {**st, **NO_BAND}
        sg = [(r, b if own else None) for r, b, _ in segs]
        cands.append((band, None, _fit_rule(sg, dt, rate_per_h, {**stb, "slow_scale": None}, model, boot, floor_k,
                                            origin)))
        if rho is not None:
            tr = [slow_transform(r, b, w, mu, rho) for (r, b), (_, _, w) in zip(sg, segs)]
            fit = _fit_rule(tr, dt, rate_per_h, {**stb, "slow_scale": rho.tolist()}, model, boot, floor_k, origin,
                            mu=mu)
            cands.append((band, [1.0 + (rho - 1.0) * np.asarray(w, float) for _, _, w in segs], fit))
    sig0 = cands[0][2]["sigma"]
    bmean = np.mean(np.vstack([np.zeros_like(np.asarray(r)) if b is None else np.asarray(b) for r, b, _ in segs]),
                    axis=0) / sig0
    costs = []
    for band, scales, fit in cands:
        k = np.asarray(fit["rule"]["k"])
        if scales is not None:
            k = k * (fit["sigma"] / sig0) * np.vstack(scales).mean(axis=0)
        costs.append(float(np.sum(k + bmean)) if band else float(np.sum(k)))
    i = int(np.argmin(costs))                   # the first of equal costs: the band, then without the slow class
    best = cands[i][2]
    if len(bands) > 1:
        other = [c for j, c in enumerate(costs) if cands[j][0] != cands[i][0]]
        best["rule"]["origin"] += (f"; friction bands {'on' if cands[i][0] else 'off'}: mean threshold "
                                   f"{costs[i]:.3g} against {min(other):.3g} sigma summed over joints "
                                   f"{'without' if cands[i][0] else 'with'} them")
    if rho is not None:
        other = [c for j, c in enumerate(costs) if (cands[j][1] is None) != (cands[i][1] is None)]
        best["rule"]["origin"] += (f"; sigma's slow class (|qd| < {st['slow_velocity']:g} rad/s: "
                                   f"{', '.join(f'{x:.3g}' for x in rho)} x) {'on' if cands[i][1] else 'off'}: mean "
                                   f"threshold {costs[i]:.3g} against {min(other):.3g} "
                                   f"{'without' if cands[i][1] else 'with'} it")
    return best


def slow_ratio(segments, mu, dt: float, v_weight: float = math.exp(-1.0)) -> np.ndarray:
    """(n,) sigma_slow,i / sigma_moving,i, at least 1: the RMS of r - mu over the samples where joint i is slow
    (w_i > exp(-1): |qd_i| < slow_velocity now, or shortly before) against the others; 1 where either class has
    less than SLOW_MIN_S of data. segments: [(r, b, w), ...] as choose_rule's."""
    r = np.vstack([np.asarray(x, float) for x, _, _ in segments]) - mu
    slow = np.vstack([np.asarray(w, float) for _, _, w in segments]) > v_weight
    need = max(int(round(SLOW_MIN_S / dt)), 2)
    out = np.ones(r.shape[1])
    for i in range(r.shape[1]):
        s, m = slow[:, i], ~slow[:, i]
        if s.sum() >= need and m.sum() >= need:
            out[i] = max(1.0, float(np.sqrt(np.mean(r[s, i] ** 2) / max(np.mean(r[m, i] ** 2), 1e-300))))
    return out


def slow_transform(r, b, w, mu, rho):
    """(r', b') with (|r' - mu| - b') / sigma = (|r - mu| - b) / (sigma s), s = 1 + (rho - 1) w: the segment as the
    plain rule would see it under the slow class (the tail fit and the arming choice then run unchanged)."""
    s = 1.0 + (np.asarray(rho, float) - 1.0) * np.asarray(w, float)
    return mu + (np.asarray(r, float) - mu) / s, None if b is None else np.asarray(b, float) / s


def _fit_rule(segments, dt, rate_per_h, st, model, boot, floor_k, origin, mu=None) -> dict:
    rs = [np.asarray(r, float) for r, _ in segments]
    allr = np.vstack(rs)
    n = allr.shape[1]
    if mu is None:
        mu, sigma = allr.mean(axis=0), np.maximum(allr.std(axis=0, ddof=1), 1e-9)
    else:       # the slow class's segments (slow_transform) about the raw mean they were scaled about
        sigma = np.maximum(np.sqrt(np.sum((allr - mu) ** 2, axis=0) / max(len(allr) - 1, 1)), 1e-9)
    P = max(int(round(st["persistence_s"] / dt)), 1)
    block = max(int(round(BLOCK_S / dt)), 1)
    maxima, short, ymax = [], [], np.full(n, -np.inf)
    for r, b in segments:
        z = (np.abs(np.asarray(r, float) - mu) - (0.0 if b is None else np.asarray(b, float))) / sigma
        y = TF.persistent_excursion(z, P)
        if len(y):
            ymax = np.maximum(ymax, y.max(axis=0))
        # a segment's incomplete last block is dropped (its maximum is over fewer samples); a segment shorter than a
        # block (a log cut at its gaps) is joined with the other short ones into whole blocks instead of being lost
        if len(y) < block:
            short.append(y)
        else:
            maxima.append(TF.block_maxima(y, block))
    if short:
        maxima.append(TF.block_maxima(np.vstack(short), block))
    M = np.vstack(maxima) if maxima else np.zeros((0, n))
    if len(M) < 4:
        raise ValueError(f"{len(M)} blocks of {BLOCK_S:g} s of collision-free data: calibration needs at least 4")
    floor = np.broadcast_to(np.asarray(floor_k, float), (n,))
    p = rate_per_h / n * BLOCK_S / 3600.0
    pc = min(CONTACT_FACTOR * rate_per_h / n * BLOCK_S / 3600.0, 0.5)
    k, kc, tail, expect = np.zeros(n), np.zeros(n), [], 0.0
    for i in range(n):
        k[i] = max(floor[i], TF.exceedance_level(M[:, i], p, model, boot, BOOT_LEVEL, seed=i))
        kc[i] = min(k[i], max(CONTACT_FLOOR_K, TF.exceedance_level(M[:, i], pc, model, boot, BOOT_LEVEL, seed=i)))
        fit = (TF.gev_fit(M[:, i]) if model == "gev" else TF.upper_fit(M[:, i]) + (TF.UPPER_Q,) if model == "upper"
               else TF.gumbel_fit(M[:, i]) + (0.0,))
        expect += TF.exceedance_rate(M[:, i], k[i], BLOCK_S, model)
        tail.append({"loc": fit[0], "scale": fit[1], "shape": fit[2], "largest_excursion": float(ymax[i])})
    rule = {**st, "k": k.tolist(), "k_contact": kc.tolist(), "false_alarm_rate_per_h": float(rate_per_h),
            "expected_false_alarms_per_h": float(expect), "contact_rate_per_h": float(CONTACT_FACTOR * rate_per_h),
            "tail": {"model": model, "block_s": BLOCK_S, "blocks": int(len(M)), "bootstrap": int(boot),
                     "bootstrap_level": BOOT_LEVEL, "floor_k": floor.tolist(), "per_joint": tail},
            "origin": origin or "k, k_contact: tail fit of the persistent excursion's block maxima "
                                "(runtime/control/thresholds.py); structure: the detection benchmark's settings"}
    return {"mu": mu, "sigma": sigma, "rule": rule, "samples": int(len(allr)), "seconds": float(len(allr) * dt)}


def check_payload_kg(kg, path="<command line>", field="--payload") -> float | None:
    """A payload allowance in [0, 1000] kg (None: as calibrated); InputError naming the field otherwise."""
    from armguard import validate as V

    return None if kg is None else V.number(path, field, kg, 0.0, 1e3, unit="kg")


def with_payload(cal, payload_kg: float | None, watch_kg: float | None = None):
    """The Calibration `cal` with its rules' payload allowance (payload_kg, kg at the tool; uncertainty.py) and the
    payload watch's bound (payload_watch_kg, kg; 0: off; payload_watch.py) set (None: as calibrated). Neither is
    part of the tail fit, so this is the file calibration would have written with them."""
    from dataclasses import replace

    fields = {k: float(v) for k, v in (("payload_kg", payload_kg), ("payload_watch_kg", watch_kg)) if v is not None}
    if not fields or cal.rule is None:
        return cal
    secs = {d: {**v, "rule": {**v["rule"], **fields}} for d, v in (cal.sections or {}).items()}
    return replace(cal, rule={**cal.rule, **fields}, sections=secs or cal.sections)


def apply_rule(options, rule: dict):
    """A copy of MonitorOptions `options` with the rule's settings (k, k_contact, persistence, prefilter,
    bands, arming, observer gain, id bandwidth, inertia scaling)."""
    from dataclasses import replace

    kw = {k: rule[k] for k in OPTION_KEYS if k in rule}
    kw["k"] = list(rule["k"])
    kw["k_contact"] = list(rule["k_contact"])
    from armguard.runtime.control.arming_choice import monitor_arming

    kw["arming"] = monitor_arming(rule.get("arming"))      # None: a rule without one arms after arm_after_s
    return replace(options, **kw)


def check_rule(path, where: str, rule, n: int) -> None:
    """A rule object from a thresholds file (CalibrationError naming `where`.field)."""
    from armguard import validate as V
    from armguard.errors import InputError
    from armguard.runtime.control.calibration import CalibrationError

    if not isinstance(rule, dict):
        raise CalibrationError(path, where, "must be an object")
    for key in rule:
        if key not in RULE_KEYS and key != ARMING_KEY:
            raise CalibrationError(path, f"{where}.{key}", "unknown field")
    for key in OPTION_KEYS:
        if key not in rule and key not in TERM_KEYS + SLOW_KEYS:
            raise CalibrationError(path, f"{where}.{key}", "missing")
    try:
        for key in ("k", "k_contact"):
            v = rule[key]
            if not isinstance(v, list) or len(v) != n:
                raise CalibrationError(path, f"{where}.{key}", f"must be a list of {n} numbers (one per joint)")
            for x in v:
                V.number(path, f"{where}.{key}", x, 0.0, lo_open=True)
        if any(c > k * (1 + 1e-12) for c, k in zip(rule["k_contact"], rule["k"])):
            raise CalibrationError(path, f"{where}.k_contact", "must not exceed k (the collision level)")
        V.number(path, f"{where}.persistence_s", rule["persistence_s"], 0.0, lo_open=True, unit="s")
        for key in ("prefilter_s", "arm_settle_rate"):
            if rule[key] is not None:
                V.number(path, f"{where}.{key}", rule[key], 0.0, unit="s" if key == "prefilter_s" else "1/s")
        for key in ("reversal_velocity", "stick_velocity", "stick_width", "observer_gain", "id_bandwidth"):
            V.number(path, f"{where}.{key}", rule[key], 0.0, lo_open=True)
        for key in ("stick_band", "friction_margin", "arm_after_s"):
            V.number(path, f"{where}.{key}", rule[key], 0.0)
        for key in ("viscous_margin", "coulomb_margin", "payload_kg", "payload_radius", "adapt_margin",
                    "payload_watch_kg", "payload_watch_radius", "payload_watch_friction"):
            if key in rule:
                V.number(path, f"{where}.{key}", rule[key], 0.0, unit={"payload_kg": "kg", "payload_radius": "m",
                                                                      "payload_watch_kg": "kg",
                                                                      "payload_watch_radius": "m"}.get(key, ""))
        if "adapt_window_s" in rule:
            V.number(path, f"{where}.adapt_window_s", rule["adapt_window_s"], 0.0, lo_open=True, unit="s")
        if rule.get("slow_scale") is not None:
            v = rule["slow_scale"]
            if not isinstance(v, list) or len(v) != n:
                raise CalibrationError(path, f"{where}.slow_scale", f"must be null or a list of {n} numbers (one "
                                                                   "per joint)")
            for x in v:
                V.number(path, f"{where}.slow_scale", x, 1.0, 1e3)
        for key, unit in (("slow_velocity", "rad/s"), ("slow_hold_s", "s")):
            if key in rule:
                V.number(path, f"{where}.{key}", rule[key], 0.0, lo_open=True, unit=unit)
        for key in ("reversal_band", "inertia_scaling"):
            if not isinstance(rule[key], bool):
                raise CalibrationError(path, f"{where}.{key}", "must be true or false")
        if rule.get("arming") is not None:
            from armguard.runtime.control.arming_choice import check_arming

            check_arming(path, f"{where}.arming", rule["arming"], rule["k"])
    except CalibrationError:
        raise
    except InputError as e:
        raise CalibrationError(e.path, e.field, e.problem) from None


def calibrated_options(model, cal, o, a_hat):
    """The options a calibration implies: its detector must be the options' (or 'none'), a format-2 file's
    a_hat the one given; a rule in the file decides the rule's settings (thresholds.apply_rule)."""
    from armguard.runtime.control.calibration import CalibrationError, same_params

    if o.detector == "none":
        return o
    where = getattr(cal, "_path", None) or getattr(cal, "scenario", "") or "<calibration>"
    if cal.rule is None and getattr(cal, "_path", None) is None:
        return o            # an in-memory mu/sigma calibration (format 1, e.g. a test's or the benchmark's)
    if o.detector not in cal.detectors:
        raise CalibrationError(where, "detector", f"the calibration is for the {', '.join(cal.detectors)} detector, "
                                                  f"the monitor runs {o.detector}")
    if o.detector != cal.detector:
        cal = cal.for_detector(o.detector)
    if cal.robot != model.name or len(cal.mu) != model.n:
        raise CalibrationError(where, "robot", f"the calibration is for {cal.robot!r} (n={len(cal.mu)}), "
                                               f"not {model.name!r} (n={model.n})")
    if cal.rule is None:
        return o
    if a_hat is not None and cal.a_hat is not None and not same_params(cal.a_hat, a_hat, 1e-3):
        raise CalibrationError(where, "a_hat", "the monitor's parameters are not those the thresholds were "
                               "calibrated with (start from the file's a_hat, or calibrate on these)")
    return apply_rule(o, cal.rule)


def calibration_from_segments(segs: dict, detector, model, a_hat, dt, rate, noise_gain=None, starts=None,
                              **fields):
    """The Calibration (format 2) of `detector` with sections for the other keys of segs {det: [(r, b[, w]), ...]}
    (choose_rule); with starts {det: [(r, b[, w]), ...]} (the runs from their first sample) each rule gets its
    arming criterion (arming_choice.choose_arming)."""
    from armguard.runtime.control.arming_choice import choose_arming
    from armguard.runtime.control.calibration import Calibration

    out = {d: choose_rule(s, dt, rate) for d, s in segs.items()}
    for d, v in out.items():
        if starts and starts.get(d):
            rho = v["rule"].get("slow_scale")       # the starts as the rule sees them (slow_transform)
            st = [(x[0], x[1]) if rho is None else slow_transform(x[0], x[1], x[2], v["mu"], rho) for x in starts[d]]
            v["rule"]["arming"] = choose_arming(st, dt, v["mu"], v["sigma"], v["rule"])
    main = out[detector]
    secs = {d: {"mu": v["mu"].tolist(), "sigma": v["sigma"].tolist(), "rule": v["rule"]}
            for d, v in out.items() if d != detector} or None
    data = {"seconds": main["seconds"], "segments": len(segs[detector]), "source": fields.pop("source", ""),
            "samples": main["samples"]}
    return Calibration(robot=model.name, detector=detector, mu=tuple(main["mu"].tolist()),
                       sigma=tuple(main["sigma"].tolist()), a_hat=tuple(np.asarray(a_hat, float).tolist()),
                       base_param_names=tuple(model.base_param_names), samples=main["samples"],
                       skip_s=main["rule"]["arm_after_s"], format=2, spec_sha256=getattr(model.spec, "sha256", ""),
                       rule=main["rule"], data=data, sections=secs,
                       noise_gain=None if noise_gain is None else tuple(np.asarray(noise_gain, float).tolist()),
                       **fields)


def levels_table(cal) -> str:
    """Per detector of a thresholds file: mu, sigma and the two levels per joint, and the expected rate."""
    from armguard.console import grid_table, num

    out = []
    for det in cal.detectors:
        c = cal.for_detector(det)
        if c.rule is None:
            rows = [[str(i + 1), num(m, 3), num(sg, 3)] for i, (m, sg) in enumerate(zip(c.mu, c.sigma))]
            out.append(grid_table(["joint", "mu, N m", "sigma, N m"], rows))
            continue
        ru = c.rule
        slow = ru.get("slow_scale")
        rows = [[str(i + 1), num(m, 3), num(sg, 3), num(kc, 3), num(k, 3), num(k * sg, 3)]
                + ([] if slow is None else [num(slow[i], 3)])
                for i, (m, sg, kc, k) in enumerate(zip(c.mu, c.sigma, ru["k_contact"], ru["k"]))]
        out.append(f"{det}: expected {num(ru['expected_false_alarms_per_h'], 3)} false alarms per hour "
                   f"(aim {num(ru['false_alarm_rate_per_h'], 3)}), {ru['tail']['blocks']} blocks of "
                   f"{ru['tail']['block_s']:g} s, {ru['tail']['model']} tail\n"
                   + grid_table(["joint", "mu, N m", "sigma, N m", "k contact", "k collision",
                                 "collision, N m + band"] + ([] if slow is None else ["sigma x where still"]),
                                rows))
    return "\n".join(out)
