"""The detection benchmark's settings: the detectors it scores, the shared threshold rule (persistence, prefilter,
reversal band, arming, calibration margin), the ROC grid, the adaptive+ and observer options, the force bins.

Read by the jobs (runtime.bench.jobs), the per-run records (runtime.bench.evaluate) and re-exported by
runtime.bench.detection, whose results record them (results.settings). Units in the comments.
"""

from __future__ import annotations

from armguard.runtime.bench.seqdet import SEQ

DETECTORS = ("adaptive", "adaptive+", "pdff", "momentum")     # simulated (each its own run or log)
# the monitor's inverse-dynamics residual ("id": tau_f - Y(q, qd_f, qdd_f) a^, state-variable filter of
# ID_BANDWIDTH) re-run on the adaptive run's logged measurements with its fixed estimate, as the momentum
# observer is: open-loop cases only. 120 rad/s from scripts/observer_gain.py's sweep (30-240 rad/s) on arm3's
# impact cases 0-11 and free runs 0-11, which are also cases of this suite.
OFFLINE = ("id",)
ID_BANDWIDTH = 120.0                                          # rad/s
ALL_DETECTORS = DETECTORS + OFFLINE + tuple(SEQ)              # + sequential tests on logged residuals
KS = (2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 7.0, 8.0)   # ROC grid: k (uniform over joints)
PS = (1, 3, 5, 10, 20)                                  # ROC grid: persistence, control steps (ms at 1 kHz)
PERSISTENCE_MS = 5.0                                    # the shared rule's persistence
# every detector's residual passes the monitor's prefilter (a causal moving average over PREFILTER_MS,
# MonitorOptions.prefilter_s) before its rule, calibration and isolation: in the loop (the detector table) and
# offline (the id residual). Measured on 6 calibration + 10 impact + 4 free cases per arm
# (scripts/prefilter_study.py): the Panda's calibrated thresholds fell 3-10x on joints 1-4 at 8 ms, its strong
# impacts detected 13/18 -> 18/18.
PREFILTER_MS = 8.0
ARM_S, GRACE_S, REFRACTORY_S = 0.2, 0.1, 1.0            # s: arming, window after a contact's end, re-arm
REV_V = 0.05                                            # rad/s, reversal band width (detectors.reversal_band)
MARGIN = 1.4                                            # calibrated k = MARGIN x largest persistent deviation
ADAPTIVE_PLUS = {"antimasking": True, "k_suspect": 2.0, "freeze_hold_ms": 500.0}
OBSERVER_GAIN = 50.0                                    # 1/s, momentum observer K_O
A_LOG_S = 0.01                                          # s, a_hat log period (Fc^ for the offline band)
FORCE_EDGES = (0, 5, 10, 20, 30, 50, 75, 110, 160, 240, 400, 1e9)  # N, detection-vs-force bins
