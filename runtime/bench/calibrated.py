"""The detection benchmark on the calibrated defaults: what `armguard calibrate` chooses from a (robot, condition)'s
collision-free runs (`calibrated_entry`: thresholds.choose_rule and arming_choice.choose_arming), the records the
calibration jobs hand it (`segment`), and the rule's quiet arming applied offline to a recorded residual
(`offline_arming`: the monitor's control.arming on a record). Units: s, N m, sigma.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.bench import metrics as M

ARM_S = 0.2  # s: where the tail fit's data start (settings.ARM_S, calibration_segments' skip), the former arming


def segment(run, r, band) -> dict:
    """What `armguard calibrate`'s rule choice sees of one collision-free run (calibration_segments): the residual
    and its friction band after ARM_S (the tail fit) and over the first START_S s (the arming choice), float32."""
    from armguard.runtime.control.arming_choice import START_S

    keep, head = run.t > ARM_S, run.t < run.t[0] + START_S
    f = lambda x: np.asarray(x, np.float32)     # noqa: E731
    return {"fit": (f(r[keep]), f(band[keep])), "start": (f(r[head]), f(band[head]))}


def calibrated_entry(segs: list[dict], dt: float) -> dict:
    """mu, sigma, k and the rule (`rule`: k, k_contact, band on/off, arming) that `armguard calibrate` chooses from
    these collision-free runs: thresholds.choose_rule on their residuals after ARM_S (the tail fit at the default
    0.1 false alarms per hour, floor 3, with and without the friction band) and arming_choice.choose_arming on
    their first START_S s. segs: the runs' `segment` records."""
    from armguard.runtime.control import thresholds as TH
    from armguard.runtime.control.arming_choice import choose_arming

    fit = [(np.asarray(s["fit"][0], float), np.asarray(s["fit"][1], float)) for s in segs]
    out = TH.choose_rule(fit, dt, TH.DEFAULT_RATE_PER_H)
    starts = [(np.asarray(s["start"][0], float), np.asarray(s["start"][1], float)) for s in segs]
    # without the uncertainty terms (uncertainty.py): the offline scorer has no model of them, and the benchmark
    # judges the calibrated k and arming on a plant that does not change after calibration
    rule = {**out["rule"], **TH.TERMS_OFF}
    rule["arming"] = choose_arming(starts, dt, out["mu"], out["sigma"], rule)
    return {"mu": out["mu"].tolist(), "sigma": out["sigma"].tolist(), "k": list(rule["k"]), "samples": out["samples"],
            "k_rule": "calibrate", "rule": rule}


def on_sigma(entry, sigma):
    """adaptive+'s rule with its levels (k, k_contact, k_unarmed) expressed on another sigma (adaptive's)."""
    rule = entry.get("rule")
    if not rule:
        return None
    f = np.asarray(entry["sigma"]) / np.asarray(sigma)
    out = {**rule, "k": (np.asarray(rule["k"]) * f).tolist(), "k_contact": (np.asarray(rule["k_contact"]) * f).tolist()}
    if rule.get("arming"):
        out["arming"] = {**rule["arming"], "k_unarmed": (np.asarray(rule["arming"]["k_unarmed"]) * f).tolist()}
    return out


def offline_arming(t, z, k, P: int, arming) -> tuple[np.ndarray, int, float, str]:
    """The monitor's quiet arming (control.arming) applied to a record: (z with its unarmed samples scaled by
    k / k_unarmed, so that z > k there means z > k_unarmed; the first sample the rule runs at; the stamp it arms
    at; why). z (N, n) the excess (|r - mu| - band) / sigma, k (n,), P samples of persistence."""
    from armguard.runtime.control.arming import arming_time

    k = np.asarray(k, float)
    over = M.run_lengths(z > k).max(axis=1) >= P
    t = np.asarray(t, float)
    t_arm, by = arming_time(t, over, arming)
    zz = np.array(z, float)
    pre = t < t_arm - 1e-9
    zz[pre] *= k / np.asarray(arming["k_unarmed"], float)
    first = int(np.argmax(t - t[0] >= arming["min_s"] - 1e-9))
    return zz, first, t_arm, by
