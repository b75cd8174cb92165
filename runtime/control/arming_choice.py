"""Calibration chooses the arming criterion from its own start transients (the quiet criterion of arming.py).

On each collision-free calibration run, from its first sample on (the transient the arming protects against),
with the rule calibration chose (mu, sigma, band b, k, persistence P samples):

    y_i(t)  = min over the persistence window of z_i = (|r_i - mu_i| - b_i) / sigma_i
    over(t) = any_i y_i(t) > k_i                       (the armed rule would fire)
    s_j     = the last t < START_S of run j with over(t) (0: none): the end of its transient
    g_j     = the longest stretch without over(t) between two stamps with it, before s_j

    quiet_s    = max(QUIET_FLOOR_S, QUIET_MARGIN x max_j g_j)
    max_s      = max(MAX_FLOOR_S, MAX_FACTOR x max_j (s_j + quiet_s))        the blind time's bound
    k_unarmed  = max(UNARMED_FACTOR x k_i, UNARMED_MARGIN x max_j max_{t <= s_j + quiet_s} y_i(t))
    min_s      = prefilter_s + persistence_s  (the prefilter's and the persistence window's first fill)

so that on every calibration run the rule arms after its transient (quiet_s longer than any gap inside it), and
before arming the rule fires at k_unarmed, UNARMED_FACTOR x the armed level at least (never blind). A start whose
transient outlasts max_s arms then anyway. Units: s, sigma.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control import tailfit as TF

START_S = 5.0            # s of each calibration run searched for its start transient
QUIET_FLOOR_S = 0.1      # s, the shortest quiet window
QUIET_MARGIN = 2.0       # x the longest quiet stretch seen inside a calibration transient
MAX_FLOOR_S = 1.0        # s, the unarmed time's bound is at least this
MAX_FACTOR = 3.0         # x the latest arming seen in calibration
UNARMED_FACTOR = 2.0     # the unarmed level is at least this x the collision level k
UNARMED_MARGIN = 1.5     # ... and this x the largest excursion of a calibration transient


def choose_arming(starts, dt: float, mu, sigma, rule: dict) -> dict:
    """The quiet criterion {"kind": "quiet", "min_s", "quiet_s", "max_s", "k_unarmed", "calibration", "origin"}
    from calibration runs' starts [(r (N, n), b (N, n) or None), ...] (from the first sample, every dt s) and the
    rule's k, persistence_s, prefilter_s (thresholds.choose_rule)."""
    mu, sigma = np.asarray(mu, float), np.asarray(sigma, float)
    k = np.asarray(rule["k"], float)
    P = max(int(round(rule["persistence_s"] / dt)), 1)
    min_s = float((rule.get("prefilter_s") or 0.0) + rule["persistence_s"])
    settle, gaps, ypk = [], [], []
    N0 = int(round(START_S / dt))
    for r, b in starts:
        b = b if rule.get("reversal_band", True) else None     # the band only when the rule kept it
        r = np.asarray(r, float)[:N0]
        z = (np.abs(r - mu) - (0.0 if b is None else np.asarray(b, float)[:N0])) / sigma
        y = TF.persistent_excursion(z, P)                  # y[j]: the window ending at sample j + P - 1
        t = (np.arange(len(y)) + P - 1) * dt
        run = t >= min_s - 1e-9
        y, t = y[run], t[run]
        over = (y > k).any(axis=1)
        idx = np.flatnonzero(over)
        s = float(t[idx[-1]]) if len(idx) else 0.0
        g = float(np.max(np.diff(t[idx])) - dt) if len(idx) > 1 else 0.0
        settle.append(s)
        gaps.append(max(g, 0.0))
        ypk.append((t, y))
    quiet_s = max(QUIET_FLOOR_S, QUIET_MARGIN * max(gaps, default=0.0))
    t_arm = [s + quiet_s for s in settle]
    max_s = max(MAX_FLOOR_S, MAX_FACTOR * max(t_arm, default=0.0))
    peak = np.zeros(len(k))
    for (t, y), ta in zip(ypk, t_arm):
        sel = t <= ta + 1e-9
        if sel.any():
            peak = np.maximum(peak, y[sel].max(axis=0))
    k_un = np.maximum(UNARMED_FACTOR * k, UNARMED_MARGIN * peak)
    r3 = lambda x: round(float(x), 4)     # noqa: E731
    return {"kind": "quiet", "min_s": r3(min_s), "quiet_s": r3(quiet_s), "max_s": r3(max_s),
            "k_unarmed": [float(x) for x in k_un],
            "calibration": {"runs": len(settle), "transient_end_s": [r3(s) for s in settle],
                            "longest_gap_s": r3(max(gaps, default=0.0)), "armed_at_s": [r3(x) for x in t_arm],
                            "transient_peak_sigma": [r3(x) for x in peak]},
            "origin": f"quiet criterion from the first {START_S:g} s of {len(settle)} calibration runs "
                      "(runtime/control/arming_choice.py)"}


ARMING_FIELDS = ("kind", "min_s", "quiet_s", "max_s", "k_unarmed", "calibration", "origin")


def check_arming(path, where: str, arming, k) -> None:
    """A rule's `arming` object from a thresholds file (CalibrationError naming `where`.field)."""
    from armguard import validate as V
    from armguard.errors import InputError
    from armguard.runtime.control.calibration import CalibrationError

    if not isinstance(arming, dict):
        raise CalibrationError(path, where, "must be an object {kind, min_s, quiet_s, max_s, k_unarmed, ...}")
    for key in arming:
        if key not in ARMING_FIELDS:
            raise CalibrationError(path, f"{where}.{key}", "unknown field")
    if arming.get("kind") != "quiet":
        raise CalibrationError(path, f"{where}.kind", f"unknown arming criterion {arming.get('kind')!r} "
                                                       "(this armguard knows 'quiet')")
    for key in ("min_s", "quiet_s", "max_s", "k_unarmed"):
        if key not in arming:
            raise CalibrationError(path, f"{where}.{key}", "missing")
    try:
        for key in ("min_s", "quiet_s", "max_s"):
            V.number(path, f"{where}.{key}", arming[key], 0.0, unit="s")
        ku = arming["k_unarmed"]
        if not isinstance(ku, list) or len(ku) != len(k):
            raise CalibrationError(path, f"{where}.k_unarmed", f"must be a list of {len(k)} numbers (one per joint)")
        for x in ku:
            V.number(path, f"{where}.k_unarmed", x, 0.0, lo_open=True)
    except InputError as e:
        if isinstance(e, CalibrationError):
            raise
        raise CalibrationError(e.path, e.field, e.problem) from None
    if arming["max_s"] < arming["min_s"]:
        raise CalibrationError(path, f"{where}.max_s", "must not be below min_s")
    if any(a < b * (1 - 1e-12) for a, b in zip(arming["k_unarmed"], k)):
        raise CalibrationError(path, f"{where}.k_unarmed", "must not be below k (the armed collision level)")


def monitor_arming(arming) -> dict | None:
    """The MonitorOptions.arming of a rule's `arming` object (None: none, the fixed delay arm_after_s)."""
    if not arming:
        return None
    return {k: (list(arming[k]) if k == "k_unarmed" else float(arming[k]))
            for k in ("min_s", "quiet_s", "max_s", "k_unarmed")}
