"""When the monitor's rule arms: after a delay, optionally once the adaptive estimate has settled, or (the
calibrated default) once the residual itself has been quiet at the collision level for a window.

`Arming.ready(t, elapsed, a_hat)` is called every sample until it returns True; from then on the rule runs (the
caller latches it: an estimate that moves later, e.g. one absorbing a contact, must not disarm the rule).

- `after_s`: never before this many seconds after the first sample;
- `settle_rate` (1/s, None = off): also wait until ||a_hat(t) - a_hat(t - w)|| / ||a_hat(t)|| / w <= settle_rate,
  w = `window_s`, from snapshots every w/10, judged from `after_s` on (composite adaptation's filters hold the
  estimate still for their first second of warm-up, which would read as "settled");
- `max_s`: armed then even if the estimate has not settled.

The quiet criterion (`quiet`, a dict {"min_s", "quiet_s", "max_s", "k_unarmed"} that calibration chooses from
its own start transients, runtime/control/arming_choice.py): from min_s on the rule runs at the higher collision
level k_unarmed (n,) (latched like the armed rule: the unarmed time is never blind), and the monitor reports
after each step whether the collision comparison at the armed level k held on any joint for the persistence
time (`observe(t, elapsed, over)`). The rule is armed at level k at the first sample at which it has not held
for quiet_s, or at max_s whatever the residual does (the unarmed time is at most max_s - min_s):

    t_arm = min( first t >= min_s + quiet_s with no k-level persistence on any joint in [t - quiet_s, t],  max_s )

Measured on the changed plant of scripts/changed_plant.py (settle_rate): the Panda's estimate moves 10.8 %/s at
2 s, 0.95 %/s at 5 s and 0.1 %/s at 10 s; on the unchanged plant at most 0.25 %/s from the start.
"""

from __future__ import annotations

import numpy as np

TOL = 1e-9
QUIET_KEYS = ("min_s", "quiet_s", "max_s", "k_unarmed")


class Arming:
    def __init__(self, after_s: float, settle_rate: float | None = None, window_s: float = 1.0,
                 max_s: float = 15.0, quiet: dict | None = None):
        self.after_s, self.settle_rate, self.window_s, self.max_s = after_s, settle_rate, window_s, max_s
        self.quiet = None if quiet is None else {k: quiet[k] for k in QUIET_KEYS}
        if self.quiet is not None:
            self.after_s = float(self.quiet["min_s"])
        self.reset()

    def reset(self) -> None:
        self._settled = self.settle_rate is None
        self._snap, self._snap_t = [], []
        self.t_armed = None           # stamp at which the rule was armed (at level k), s
        self.t_running = None         # stamp from which the rule runs (quiet: at k_unarmed until t_armed), s
        self.by = None                # "delay", "settled", "timeout", "quiet" or "quiet-timeout"
        self._t_over = None           # quiet: last stamp at which the k-level condition held (None: never)

    def ready(self, t: float, elapsed: float, a_hat: np.ndarray) -> bool:
        """Does the rule run at stamp t (s), `elapsed` s after the first sample, with the estimate a_hat (p_b,)?
        (quiet: from min_s on, at k_unarmed until `observe` arms it.)"""
        if self.quiet is not None:
            if elapsed < self.after_s - TOL:
                return False
            if self.t_running is None:
                self.t_running = t
            return True
        if not self._settled:
            w = self.window_s
            if not self._snap_t or t - self._snap_t[-1] >= 0.1 * w - TOL:
                self._snap.append(np.array(a_hat, float))
                self._snap_t.append(t)
                while len(self._snap_t) > 1 and t - self._snap_t[1] >= w - TOL:
                    del self._snap[0], self._snap_t[0]
                span = t - self._snap_t[0]
                if span >= w - TOL and elapsed >= self.after_s - TOL:
                    ref = float(np.linalg.norm(a_hat))
                    rate = float(np.linalg.norm(a_hat - self._snap[0])) / max(ref, 1e-12) / span
                    self._settled = rate <= self.settle_rate
        if elapsed < self.after_s - TOL:
            return False
        if self._settled or elapsed >= self.max_s - TOL:
            self.t_armed = self.t_running = t
            self.by = "delay" if self.settle_rate is None else "settled" if self._settled else "timeout"
            return True
        return False

    def observe(self, t: float, elapsed: float, over: bool) -> bool:
        """Quiet criterion, after the rule's step at stamp t: `over` = the collision comparison at level k held
        for the persistence time on some joint. True: armed at level k now."""
        q = self.quiet
        if over:
            self._t_over = t
        start = self.t_running if self._t_over is None else self._t_over
        if t - start >= q["quiet_s"] - TOL and not over:
            self.by = "quiet"
        elif elapsed >= q["max_s"] - TOL:
            self.by = "quiet-timeout"
        else:
            return False
        self.t_armed = t
        return True


def arming_time(t, over, quiet: dict) -> tuple[float, str]:
    """Offline: the stamp at which the quiet criterion arms on a record, and why ("quiet" / "quiet-timeout").
    t (N,) stamps from the first sample, s; over (N,) bool: the k-level condition held at that sample."""
    t = np.asarray(t, float)
    over = np.asarray(over, bool)
    el = t - t[0]
    run = el >= quiet["min_s"] - TOL
    if not run.any():
        return float("inf"), "quiet-timeout"
    i0 = int(np.argmax(run))
    last = np.where(over, t, -np.inf)
    last = np.maximum.accumulate(last)
    start = np.where(np.isfinite(last), last, t[i0])
    ok = run & ~over & (t - start >= quiet["quiet_s"] - TOL)
    tm = el >= quiet["max_s"] - TOL
    iq = int(np.argmax(ok)) if ok.any() else len(t)
    it = int(np.argmax(tm)) if tm.any() else len(t)
    if iq == len(t) and it == len(t):
        return float("inf"), "quiet-timeout"
    return (float(t[iq]), "quiet") if iq <= it and iq < len(t) else (float(t[it]), "quiet-timeout")
