"""Sequential detectors of the benchmark (runtime.control.sequential on logged residuals).

`<residual>+<test>`: the residual of a simulated detector's run (adaptive: eps of the adaptive run;
momentum: De Luca's observer recorded on the same run) with a sequential test in place of k sigma +
persistence. They are applied offline to the open-loop runs (reaction none, so the run does not depend on
the detector).
  cusum  two-sided CUSUM per joint on the AR(AR_ORDER)-whitened residual, design shift SHIFT sigma
  mahal  joint-combined Mahalanobis GLR (windows up to MAX_WINDOW steps) on the same whitened residual
Design: the threshold for an ARL of ARL_HOURS of the whole detector (sequential.Cusum/MahalanobisGlr.design),
raised, like the k sigma rule's k, to MARGIN x the largest statistic on the collision-free calibration runs
(the residual is not white Gaussian: slow model error, stick-slip at reversals). The statistic is reported
normalised by that threshold (alarm at 1); HS scales it for the delay-against-false-alarm curves.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control import sequential as S

SEQ = {"adaptive+cusum": ("adaptive", "cusum"), "momentum+cusum": ("momentum", "cusum"),
       "adaptive+mahal": ("adaptive", "mahal"), "momentum+mahal": ("momentum", "mahal")}
AR_ORDER = 1
SHIFT = 2.0                 # design shift, whitened sigma (CUSUM reference nu = SHIFT / 2)
MAX_WINDOW = 100            # steps, Mahalanobis GLR windows
ARL_HOURS = 100.0           # h, designed mean time between false alarms on white noise
HS = (0.5, 0.7, 0.85, 1.0, 1.2, 1.5, 2.0, 3.0)   # threshold scales for the curves


def design(runs, test: str, dt: float, margin: float) -> dict:
    """Calibration of one sequential detector from collision-free residual streams (list of (N, n) arrays
    after the arming time): whitener, design threshold, the calibration maximum and the threshold used."""
    w = S.fit_whitener(runs, AR_ORDER)
    arl = S.arl_steps(1.0 / ARL_HOURS, dt)
    if test == "cusum":
        h0 = S.Cusum.design(w, arl, SHIFT).h
        mx = np.max([S.cusum_stat(w.apply(r)[AR_ORDER:], SHIFT / 2).max(axis=0) for r in runs], axis=0)
    else:
        h0 = np.array([S.MahalanobisGlr.design(w, arl, MAX_WINDOW).h])
        mx = np.array([max(S.mahalanobis_stat(w.apply(r)[AR_ORDER:], w.L_inv, MAX_WINDOW).max() for r in runs)])
    h = np.maximum(h0, margin * mx)
    return {"test": test, "whitener": w.to_dict(), "h_design": h0.tolist(), "cal_max": mx.tolist(), "h": h.tolist(),
            "arl_hours": ARL_HOURS, "shift": SHIFT, "ar_order": AR_ORDER, "max_window": MAX_WINDOW, "margin": margin}


class Source:
    """Alarm events of a sequential detector on one logged residual r (N, n): events(scale) with the
    statistic (re)started at `arm` and `refractory` steps after each alarm; stat() the normalised statistic
    from `arm` without restarts (for plots and masking)."""

    def __init__(self, cal: dict, r, arm: int, refractory: int):
        self.cal = cal
        self.w = S.Whitener.from_dict(cal["whitener"])
        self.z = self.w.apply(np.asarray(r, float))
        self.h = np.asarray(cal["h"], float)
        self.arm, self.refr = arm, refractory
        self.N = len(self.z)

    def _stat(self, a, b):
        z = self.z[a:b]
        if self.cal["test"] == "cusum":
            return (S.cusum_stat(z, SHIFT / 2) / self.h).max(axis=1)
        return S.mahalanobis_stat(z, self.w.L_inv, MAX_WINDOW) / self.h[0]

    def events(self, scale: float = 1.0, stop=None) -> list:
        return S.alarm_events(self._stat, self.N, scale, arm=self.arm, refractory=self.refr, stop=stop)

    def stat(self) -> np.ndarray:
        out = np.zeros(self.N)
        out[self.arm:] = self._stat(self.arm, self.N)
        return out
