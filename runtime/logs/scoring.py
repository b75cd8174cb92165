"""Scoring a replay against a log's own 0/1 collision labels (`armguard replay LOG --labels COLUMN`).

Rule (times in s on the log's clock; only alarms starting after the calibration window are scored):
  collision      a maximal run of samples with label 1: onset = its first stamp, offset = its last stamp
  alarm episode  the rule's condition (status.active) rising after at least REFRACTORY_S without it: the
                 rising edges within REFRACTORY_S of the previous active sample belong to the same episode
  detected       a collision is detected when an alarm episode starts within [onset, offset + MATCH_S]
                 (an episode already running at the onset does not count)
  delay_ms       from the collision's onset to the first such episode start, ms
  false alarm    an episode that starts while the label is 0 and is not within MATCH_S of any collision
                 (neither in [onset - MATCH_S, onset) nor in (offset, offset + MATCH_S])
  false_alarms_per_min   false alarms per minute of scored label-0 time (sum of the sampled steps)
numpy only.
"""

from __future__ import annotations

import numpy as np

REFRACTORY_S = 1.0
MATCH_S = 0.1


def rising(t, active) -> np.ndarray:
    """Stamps of the rising edges of an (N,) bool series."""
    a = np.asarray(active, bool)
    return np.asarray(t)[np.flatnonzero(a & ~np.r_[False, a[:-1]])]


def alarm_episodes(t, active, refractory_s: float = REFRACTORY_S) -> np.ndarray:
    """Start stamps (s) of the alarm episodes: a rising edge more than refractory_s after the previous
    active sample starts one."""
    t, a = np.asarray(t, float), np.asarray(active, bool)
    idx = np.flatnonzero(a)
    if len(idx) == 0:
        return np.zeros(0)
    ta = t[idx]
    new = np.r_[True, np.diff(ta) > refractory_s]
    return ta[new]


def label_intervals(t, label) -> list[tuple[float, float]]:
    """[(onset, offset), ...] s of the runs of label > 0.5."""
    lab = np.asarray(label, float) > 0.5
    d = np.diff(np.r_[0, lab.astype(int), 0])
    on, off = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    t = np.asarray(t, float)
    return [(float(t[a]), float(t[b])) for a, b in zip(on, off)]


def score_labels(t, active, label, t_from: float = -np.inf) -> dict:
    """The `labelled` block of summary.json (see the module docstring). t (N,) s, active (N,) bool, label (N,)
    0/1 at the same samples; alarms and collisions starting before t_from are not scored."""
    t, label = np.asarray(t, float), np.asarray(label, float)
    lab = label > 0.5
    starts = alarm_episodes(t, active)
    starts = starts[starts >= t_from]
    cols = [c for c in label_intervals(t, label) if c[0] >= t_from]
    delays, detected = [], 0
    for on, off in cols:
        hit = starts[(starts >= on) & (starts <= off + MATCH_S)]
        if len(hit):
            detected += 1
            delays.append((hit[0] - on) * 1e3)
    fa = []
    for s in starts:
        k = int(np.searchsorted(t, s))
        near = any(on - MATCH_S <= s <= off + MATCH_S for on, off in cols)
        if not lab[k] and not near:
            fa.append(float(s))
    dt = np.diff(t, append=t[-1])
    quiet_min = float(dt[(~lab) & (t >= t_from)].sum()) / 60.0
    d = np.asarray(delays)
    return {"collisions": len(cols), "detected": detected, "false_alarms": len(fa),
            "false_alarms_per_min": len(fa) / quiet_min if quiet_min > 0 else 0.0,
            "delay_ms": {"median": float(np.median(d)) if len(d) else None,
                         "p90": float(np.percentile(d, 90)) if len(d) else None},
            "false_alarm_times_s": fa, "scored_from_s": float(max(t_from, t[0])),
            "quiet_minutes": quiet_min, "rule": {"match_s": MATCH_S, "refractory_s": REFRACTORY_S}}


def label_mask(t, label, after_s: float = 0.2) -> np.ndarray:
    """(N,) bool: samples within a labelled collision or up to after_s after its offset (left out of a
    calibration: the observer's residual decays over ~1/K_O after a contact)."""
    t = np.asarray(t, float)
    m = np.zeros(len(t), bool)
    for on, off in label_intervals(t, label):
        m |= (t >= on) & (t <= off + after_s)
    return m
