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
             "payload_watch_kg": 3.0, "payload_watch_radius": 0.1, "payload_watch_friction": 0.5}
# rule fields a file may lack (written from the uncertainty terms on): absent, the Monitor's options decide (off)
TERM_KEYS = ("viscous_margin", "coulomb_margin", "payload_kg", "payload_radius", "adapt_margin", "adapt_window_s",
             "payload_watch_kg", "payload_watch_radius", "payload_watch_friction")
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
    """mu, sigma (n,) and the rule from collision-free segments [(r (N, n), b (N, n) or None), ...] sampled
    every dt s (r: the detector's residual as the rule sees it, prefilter included; b: the friction band of
    `structure`). With the band in the structure and try_without_band, the rule without it is fitted too and
    the one with the lower mean threshold sum_i mean_t (k_i sigma_i + b_i(t)) / sigma_i is kept (the band buys
    a lower k at reversals, but on a slow motion it is open most of the time). Returns {"mu", "sigma", "rule",
    "samples", "seconds"}."""
    st = dict(STRUCTURE if structure is None else structure)
    out = _fit_rule(segments, dt, rate_per_h, st, model, boot, floor_k, origin)
    if not (st["reversal_band"] and try_without_band):
        return out
    alt = _fit_rule([(r, None) for r, _ in segments], dt, rate_per_h, {**st, **NO_BAND}, model, boot, floor_k,
                    origin)
    sig = out["sigma"]
    band = np.mean(np.vstack([np.zeros_like(np.asarray(r)) if b is None else np.asarray(b) for r, b in segments]),
                   axis=0) / sig
    cost_on = float(np.sum(np.asarray(out["rule"]["k"]) + band))
    cost_off = float(np.sum(alt["rule"]["k"]))
    best = alt if cost_off < cost_on else out
    best["rule"]["origin"] += (f"; friction bands {'off' if best is alt else 'on'}: mean threshold "
                               f"{min(cost_on, cost_off):.3g} against {max(cost_on, cost_off):.3g} sigma summed "
                               f"over joints {'with' if best is alt else 'without'} them")
    return best


def _fit_rule(segments, dt, rate_per_h, st, model, boot, floor_k, origin) -> dict:
    rs = [np.asarray(r, float) for r, _ in segments]
    allr = np.vstack(rs)
    n = allr.shape[1]
    mu, sigma = allr.mean(axis=0), np.maximum(allr.std(axis=0, ddof=1), 1e-9)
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
        if key not in rule and key not in TERM_KEYS:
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


def contact_holds(t, r, threshold, mu, sigma, k, k_contact, persistence_s, armed_from=None) -> np.ndarray:
    """(N, n) bool: the contact level holds, from a record of the residual r (N, n), the collision threshold the
    monitor applied (N, n, N m about mu) and the stamps t (N,): |r - mu| > threshold - (k - k_contact) sigma
    for persistence_s (the monitor's own comparison, `Monitor._contact`, without the noise scale)."""
    r, thr = np.asarray(r, float), np.asarray(threshold, float)
    over = np.abs(r - np.asarray(mu, float)) > thr - (np.asarray(k, float) - np.asarray(k_contact, float)) * sigma
    if armed_from is not None:
        over &= (np.asarray(t, float) >= armed_from - 1e-9)[:, None]
    dts = np.diff(np.asarray(t, float), prepend=np.nan)
    held = np.zeros(over.shape[1])
    out = np.zeros(over.shape, bool)
    for i in range(len(over)):
        held = (held + (dts[i] if np.isfinite(dts[i]) else 0.0)) * over[i]
        out[i] = held >= persistence_s * (1 - 1e-6) - 1e-12
    return out


def contact_summary(t, holds) -> dict:
    """Episodes (rising edges of any joint holding), their start stamps and the joints (1-based)."""
    any_ = np.asarray(holds, bool).any(axis=1)
    rise = np.flatnonzero(any_ & ~np.r_[False, any_[:-1]])
    return {"latched": False, "episodes": int(len(rise)), "t_s": [round(float(t[i]), 4) for i in rise[:50]],
            "joints": (np.flatnonzero(np.asarray(holds, bool).any(axis=0)) + 1).tolist()}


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


class ContactLevel:
    """The monitor's contact level after each step of its ThresholdRule `rule`: |r - mu| > the rule's last
    threshold - (k - k_contact) sigma s (the same band and scale s as the collision level) for persistence_s;
    `update` returns whether it holds now (never latched) and writes the joints that hold into `joints`."""

    def __init__(self, rule, k_contact, persistence_s: float, dt0: float):
        n = len(rule.mu)
        kc = np.broadcast_to(np.asarray(k_contact, float), (n,))
        self.rule, self.persistence_s, self.dt0 = rule, persistence_s, dt0
        self.dk = np.maximum(rule.k - kc, 0.0) * rule.sigma        # N m
        self.held, self.thr = np.zeros(n), np.zeros(n)
        self.reset()

    def reset(self) -> None:
        self.held[:] = 0.0
        self._t = None

    def update(self, t, scale, joints) -> bool:
        dt = self.dt0 if self._t is None else t - self._t
        self._t = t
        np.subtract(self.rule.last_threshold, self.dk if scale is None else self.dk * scale, out=self.thr)
        h = self.held
        h += dt
        h *= self.rule.deviation > self.thr
        on = h >= self.persistence_s * (1 - 1e-6)
        joints[:] = on
        return bool(on.any())


def calibration_from_segments(segs: dict, detector, model, a_hat, dt, rate, noise_gain=None, starts=None,
                              **fields):
    """The Calibration (format 2) of `detector` with sections for the other keys of segs {det: [(r, b), ...]};
    with starts {det: [(r, b), ...]} (the runs from their first sample) each rule gets its arming criterion
    (arming_choice.choose_arming)."""
    from armguard.runtime.control.arming_choice import choose_arming
    from armguard.runtime.control.calibration import Calibration

    out = {d: choose_rule(s, dt, rate) for d, s in segs.items()}
    for d, v in out.items():
        if starts and starts.get(d):
            v["rule"]["arming"] = choose_arming(starts[d], dt, v["mu"], v["sigma"], v["rule"])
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
        rows = [[str(i + 1), num(m, 3), num(sg, 3), num(kc, 3), num(k, 3), num(k * sg, 3)]
                for i, (m, sg, kc, k) in enumerate(zip(c.mu, c.sigma, ru["k_contact"], ru["k"]))]
        out.append(f"{det}: expected {num(ru['expected_false_alarms_per_h'], 3)} false alarms per hour "
                   f"(aim {num(ru['false_alarm_rate_per_h'], 3)}), {ru['tail']['blocks']} blocks of "
                   f"{ru['tail']['block_s']:g} s, {ru['tail']['model']} tail\n"
                   + grid_table(["joint", "mu, N m", "sigma, N m", "k contact", "k collision",
                                 "collision, N m + band"], rows))
    return "\n".join(out)
