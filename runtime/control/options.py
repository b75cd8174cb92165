"""The Monitor's options (`monitor.Monitor`), one dataclass, and their reading from a scenario's [detector]
table; see monitor.py's docstring for what each option does. Units: s, rad, rad/s, N m."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PAPER_K = (4.0, 3.0)   # paper sec. IV-B: 4 sigma on joint 1, 3 sigma on the others


def paper_k(n: int) -> np.ndarray:
    """The paper's threshold multiples (n,): 4 sigma on joint 1, 3 sigma on the others."""
    return np.array([PAPER_K[0]] + [PAPER_K[1]] * (n - 1))


@dataclass
class MonitorOptions:
    """Options of a Monitor; vectors are (n,) or scalars broadcast over the joints."""

    detector: str = "momentum"            # residual | momentum | id | none
    k: object = 3.0                       # threshold multiples of sigma (paper: 4, 3, 3): the collision level
    k_contact: object = None              # the contact level (<= k; None: off), reported while it holds
    persistence_s: float = 5e-3           # s the condition must hold
    arm_after_s: float = 0.2              # s after the first sample before the rule is armed
    arm_settle_rate: float | None = None  # 1/s: also wait until the estimate has settled, i.e. the relative
                                          # change of a_hat over arm_settle_window_s, per s, is at most this
                                          # (the same kind of observable criterion as identification's drift)
    arm_settle_window_s: float = 1.0      # s
    arm_settle_max_s: float = 15.0        # s after the first sample: armed then even if not settled
    k_suspect: float | None = None        # suspicion band (anti-masking, lagged reference)
    suspect_s: float | None = None        # s the suspicion band must hold (default persistence_s)
    antimasking: bool = False             # status.freeze while suspicious (+ freeze_hold_s) and after detection
    freeze_hold_s: float = 0.2
    reversal_band: bool = False
    reversal_velocity: float = 0.05       # rad/s, v_w of the band
    stick_band: float = 2.0               # x Fc^: static-friction term of the band (joint measured stuck)
    stick_velocity: float = 0.5           # rad/s, |qd_d| width of that term
    stick_width: float = 0.3              # rad/s, |qd| (measured) width of that term
    friction_margin: float = 0.3          # x Fc^ added to the band everywhere (friction drift after calibration)
    viscous_margin: float = 0.0           # x |Fv^ qd| added to the thresholds (viscous drift; uncertainty.py)
    coulomb_margin: float = 0.0           # x |Fc^| added to the thresholds (Coulomb drift beyond friction_margin)
    payload_kg: float = 0.0               # kg: the torque bound of a payload this heavy at the tool, added ...
    payload_radius: float = 0.1           # m: ... with its centre of mass anywhere within this of the flange
    adapt_margin: float = 0.0             # x |Y (a^(t) - a^(t - adapt_window_s))|: the estimate in motion
    adapt_window_s: float = 1.0           # s
    held_window_s: float = 0.5            # causal "held still" window when the caller gives no `held`
    reference_lag_s: float | None = None  # lagged reference a_ref (residual detector)
    inertia_scaling: bool = False         # needs kd, lam and calibration.noise_gain
    kd: object = None                     # controller K_D (n,), N m s/rad (noise model)
    lam: object = None                    # controller Lambda (n,), 1/s (noise model)
    gain_every: int = 20                  # samples between noise-gain updates (H^ costs a call)
    track_noise_gain: bool = False        # compute the noise gain even without scaling (for logs)
    noise_adapt_s: float | None = None    # s, time constant of the online noise estimate (None: off): the
                                          # thresholds scale by clip(sigma_online / sigma, 1, noise_max_scale)
    noise_max_scale: float = 2.0          # it never lowers a threshold, and raises one at most this far
    noise_gate: float = 2.5               # it learns from samples within this many (current) sigma on every
                                          # joint, and freezes while suspicious or after a detection
    observer_gain: object = 50.0          # K_O, 1/s
    observer_model: str = "identified"    # identified: the estimate at construction; live: the live estimate
    also_momentum: bool = False           # run the momentum observer alongside (status.r_mom)
    id_bandwidth: float = 60.0            # rad/s, state-variable filter of the "id" residual
    prefilter_s: float | None = None      # s: causal moving average of the residual (and of r_mom alongside)
                                          # over round(prefilter_s / dt0) samples before the rule (None: off)
    dt0: float = 1e-3                     # s, the step assumed before the first sample
    check_faults: bool = True
    q_margin: float = 0.1                 # rad beyond the position limits
    qd_factor: float = 1.5                # x qd_max
    tracking_max: float | None = None     # rad, |q - q_d| bound (off by default: PD+FF under a 1 kg payload
                                          # the model lacks tracks 0.5 rad off, measured)
    stuck_s: float = 0.03                 # s of a bit-identical reading ...
    stuck_travel: float = 0.05            # rad ... while the desired position moved this far (stiction holds
                                          # a joint still for tens of ms at reversals, far less far)
    stuck_torque: float = 2.0             # x Fc^: ... and |tau - G^(q)| beyond this static friction, or ...
    stuck_hold_s: float = 0.15            # s: ... all that but the torque held this long (faultcheck.py)
    consistency_max: float = 0.03         # rad, |q - (q_anchor + integral of qd dt)|
    consistency_window_s: float = 0.2     # s between re-anchors of that integral

    @classmethod
    def from_detector_table(cls, d: dict, dt: float, kind: str, n: int, **over) -> "MonitorOptions":
        """Options from a scenario's [detector] table, with the loop's step-count rounding at period dt."""
        pers = max(1, int(round(d.get("persistence_ms", 5.0) * 1e-3 / dt)))
        lag = d.get("reference_lag_s")
        suspect = d.get("k_suspect", 2.0) if (d.get("antimasking") or lag) else None
        sp = max(int(round(d.get("suspect_ms", d.get("persistence_ms", 5.0)) * 1e-3 / dt)), 1)
        k = d.get("k")
        opts = cls(detector=kind, k=paper_k(n) if k is None else k, persistence_s=pers * dt,
                   arm_after_s=int(round(d.get("arm_after_s", 0.2) / dt)) * dt, k_suspect=suspect,
                   arm_settle_rate=d.get("arm_settle_rate"),
                   arm_settle_max_s=d.get("arm_settle_max_s", 15.0),
                   suspect_s=sp * dt, antimasking=bool(d.get("antimasking", False)),
                   freeze_hold_s=int(round(d.get("freeze_hold_ms", 200.0) * 1e-3 / dt)) * dt,
                   reversal_band=bool(d.get("reversal_band", False)),
                   reversal_velocity=d.get("reversal_velocity", 0.05), reference_lag_s=lag,
                   stick_band=d.get("stick_band", 2.0), stick_velocity=d.get("stick_velocity", 0.5),
                   stick_width=d.get("stick_width", 0.3), friction_margin=d.get("friction_margin", 0.3),
                   inertia_scaling=bool(d.get("inertia_scaling", False)),
                   noise_adapt_s=d.get("noise_adapt_s"), noise_max_scale=d.get("noise_max_scale", 2.0),
                   observer_gain=d.get("observer_gain", 50.0),
                   observer_model=d.get("momentum_model", "identified"), dt0=dt,
                   prefilter_s=(None if not d.get("prefilter_ms") else d["prefilter_ms"] * 1e-3))
        for key, val in over.items():
            setattr(opts, key, val)
        return opts


def prefilter_samples(o: MonitorOptions) -> int:
    """The prefilter's length in samples, round(prefilter_s / dt0) (1: off)."""
    return 1 if not o.prefilter_s else max(int(round(o.prefilter_s / o.dt0)), 1)
