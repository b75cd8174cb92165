"""When the monitor's rule arms: after a delay and, optionally, once the adaptive estimate has settled.

`Arming.ready(t, elapsed, a_hat)` is called every sample until it returns True; then the rule stays armed (the
caller latches it: an estimate that moves later, e.g. one absorbing a contact, must not disarm the rule).

- `after_s`: never before this many seconds after the first sample;
- `settle_rate` (1/s, None = off): also wait until ||a_hat(t) - a_hat(t - w)|| / ||a_hat(t)|| / w <= settle_rate,
  w = `window_s`, from snapshots every w/10, judged from `after_s` on (composite adaptation's filters hold the
  estimate still for their first second of warm-up, which would read as "settled");
- `max_s`: armed then even if the estimate has not settled.

The criterion is observable (the estimate only), the same kind as identification's drift criterion
(runtime/experiments/identify.py). Measured on the changed plant of scripts/changed_plant.py: the Panda's estimate
moves 10.8 %/s at 2 s, 0.95 %/s at 5 s and 0.1 %/s at 10 s; on the unchanged plant at most 0.25 %/s from the start.
"""

from __future__ import annotations

import numpy as np

TOL = 1e-9


class Arming:
    def __init__(self, after_s: float, settle_rate: float | None = None, window_s: float = 1.0,
                 max_s: float = 15.0):
        self.after_s, self.settle_rate, self.window_s, self.max_s = after_s, settle_rate, window_s, max_s
        self.reset()

    def reset(self) -> None:
        self._settled = self.settle_rate is None
        self._snap, self._snap_t = [], []
        self.t_armed = None           # stamp at which the rule was armed, s
        self.by = None                # "delay", "settled" or "timeout"

    def ready(self, t: float, elapsed: float, a_hat: np.ndarray) -> bool:
        """Arm at stamp t (s), `elapsed` s after the first sample, with the estimate a_hat (p_b,)?"""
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
            self.t_armed = t
            self.by = "delay" if self.settle_rate is None else "settled" if self._settled else "timeout"
            return True
        return False
