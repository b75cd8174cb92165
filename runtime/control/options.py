"""The options of a run, one frozen dataclass per scenario table, each field default the one default of that
option (the scenario loader, the builders, the Monitor and the CLIs read it from here):

- `DetectorOptions`: the [detector] table (scenario units: ms, s, rad/s); `monitor_options` turns it into the
  Monitor's `MonitorOptions` (s), whose shared fields default to the same values.
- `ControllerOptions`: the [controller] table (`scenarios.build.build_controller`).
- `ReactionOptions`: the [reaction] table (`simulation.reaction.Reaction`).

A default of None means "derived" (from the model, the trajectory or another field; each field's doc says how).
See monitor.py's docstring for what each detector option does. Units: s, ms, rad, rad/s, N m.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from armguard.runtime.control.tables import LIST_NUM, NUM, option

PAPER_K = (4.0, 3.0)   # paper sec. IV-B: 4 sigma on joint 1, 3 sigma on the others


def paper_k(n: int) -> np.ndarray:
    """The paper's threshold multiples (n,): 4 sigma on joint 1, 3 sigma on the others."""
    return np.array([PAPER_K[0]] + [PAPER_K[1]] * (n - 1))


@dataclass(frozen=True)
class DetectorOptions:
    """A scenario's [detector] table; vectors are tuples (n,) or scalars broadcast over the joints."""

    kind: str = option("residual", str, "", "the residual: eps = tau_a - tau_d, De Luca's momentum observer, or "
                       "none (rule off, faults still checked)", ("residual", "momentum", "none"))
    k: object = option(None, LIST_NUM, "sigma", "collision threshold multiples, scalar or per joint; derived: "
                       "the paper's 4 on joint 1, 3 on the others")
    persistence_ms: float = option(5.0, NUM, "ms", "the condition must hold this long (rounded to control steps, "
                                   ">= 1)")
    prefilter_ms: float | None = option(None, NUM, "ms", "causal moving average of the residual over "
                                        "round(prefilter_ms / control_dt) samples before the rule; unset or 0: off")
    inertia_scaling: bool = option(False, bool, "", "scale sigma by (K_D + Lambda H^_ii(q)) / its calibration mean "
                                   "(needs a thresholds file with noise_gain)")
    noise_adapt_s: float | None = option(None, NUM, "s", "time constant of an online noise estimate that may raise "
                                         "the thresholds (never lower them); unset: off")
    noise_max_scale: float = option(2.0, NUM, "x", "with noise_adapt_s: the largest threshold scale")
    reversal_band: bool = option(False, bool, "", "add the friction band 2 Fc^ exp(-(qd_d / reversal_velocity)^2) "
                                 "+ the stick term + friction_margin Fc^ to the threshold")
    reversal_velocity: float = option(0.05, NUM, "rad/s", "v_w of the reversal band")
    stick_band: float = option(2.0, NUM, "x Fc^", "static-friction term of the band (joint measured near still)")
    stick_velocity: float = option(0.5, NUM, "rad/s", "|qd_d| width of the stick term")
    stick_width: float = option(0.3, NUM, "rad/s", "|qd| (measured) width of the stick term")
    friction_margin: float = option(0.3, NUM, "x Fc^", "added to every joint's band (friction drift after "
                                    "calibration)")
    antimasking: bool = option(False, bool, "", "freeze adaptation while suspicious (and freeze_hold_ms after) "
                               "and after a detection")
    k_suspect: float = option(2.0, NUM, "sigma", "suspicion level (used with antimasking or reference_lag_s)")
    suspect_ms: float | None = option(None, NUM, "ms", "the suspicion must hold this long; derived: "
                                      "persistence_ms")
    freeze_hold_ms: float = option(200.0, NUM, "ms", "adaptation stays frozen this long after a suspicion")
    reference_lag_s: float | None = option(None, NUM, "s", "residual against a lagged copy of a_hat "
                                           "(experimental anti-masking); unset: off")
    observer_gain: object = option(50.0, LIST_NUM, "1/s", "momentum observer gain K_O, scalar or per joint")
    momentum_model: str = option("identified", str, "", "the observer's estimate: the one at construction or the "
                                 "live one", ("identified", "live"))
    arm_after_s: float = option(0.2, NUM, "s", "the rule is armed this long after the first sample")
    arm_settle_rate: float | None = option(None, NUM, "1/s", "also wait until the relative change of a_hat over "
                                           "1 s, per s, is at most this; unset: off")
    arm_settle_max_s: float = option(15.0, NUM, "s", "with arm_settle_rate: armed at the latest this long after "
                                     "the first sample")

    def monitor_options(self, dt: float, n: int, kind: str | None = None, **over) -> "MonitorOptions":
        """The Monitor's options at control period dt (s) for n joints, times rounded to whole steps; `kind`
        overrides the detector, `over` sets further MonitorOptions fields (gains of the noise model, ...)."""
        steps = lambda ms: int(round(ms * 1e-3 / dt))          # noqa: E731
        pers = max(1, steps(self.persistence_ms))
        lag = self.reference_lag_s
        o = MonitorOptions(
            detector=kind or self.kind, k=paper_k(n) if self.k is None else self.k, persistence_s=pers * dt,
            arm_after_s=int(round(self.arm_after_s / dt)) * dt,
            k_suspect=self.k_suspect if (self.antimasking or lag) else None,
            suspect_s=max(steps(self.persistence_ms if self.suspect_ms is None else self.suspect_ms), 1) * dt,
            arm_settle_rate=self.arm_settle_rate, arm_settle_max_s=self.arm_settle_max_s,
            antimasking=self.antimasking, freeze_hold_s=steps(self.freeze_hold_ms) * dt,
            reversal_band=self.reversal_band, reversal_velocity=self.reversal_velocity, reference_lag_s=lag,
            stick_band=self.stick_band, stick_velocity=self.stick_velocity, stick_width=self.stick_width,
            friction_margin=self.friction_margin, inertia_scaling=self.inertia_scaling,
            noise_adapt_s=self.noise_adapt_s, noise_max_scale=self.noise_max_scale,
            observer_gain=self.observer_gain, observer_model=self.momentum_model, dt0=dt,
            prefilter_s=self.prefilter_ms * 1e-3 if self.prefilter_ms else None)
        return dataclasses.replace(o, **over) if over else o

    def observer_gain_vector(self, n: int) -> np.ndarray:
        """(n,) K_O, 1/s."""
        return np.broadcast_to(np.asarray(self.observer_gain, float), (n,)).copy()


_D = DetectorOptions()     # the shared defaults of MonitorOptions below


@dataclass
class MonitorOptions:
    """Options of a Monitor (s); vectors are (n,) or scalars broadcast over the joints. The fields a [detector]
    table also sets default to `DetectorOptions`'s values (in s); the others are the Monitor's own. A direct
    Monitor (logs, ROS 2, a user's loop) defaults to the momentum detector and k = 3 on every joint."""

    detector: str = "momentum"                       # residual | momentum | id | none
    k: object = 3.0                                  # threshold multiples of sigma: the collision level
    k_contact: object = None                         # the contact level (<= k; None: off), reported while it holds
    persistence_s: float = _D.persistence_ms * 1e-3  # s the condition must hold
    arm_after_s: float = _D.arm_after_s              # s after the first sample before the rule is armed
    # 1/s: also wait until the estimate has settled, i.e. the relative change of a_hat over arm_settle_window_s,
    # per s, is at most this (the same kind of observable criterion as identification's drift)
    arm_settle_rate: float | None = _D.arm_settle_rate
    arm_settle_window_s: float = 1.0                 # s
    arm_settle_max_s: float = _D.arm_settle_max_s    # s after the first sample: armed then even if not settled
    arming: dict | None = None                       # the calibrated quiet criterion {min_s, quiet_s, max_s,
                                                     # k_unarmed} (arming.py; replaces arm_after_s / arm_settle_rate)
    k_suspect: float | None = None                   # suspicion band (anti-masking, lagged reference; None: off)
    suspect_s: float | None = None                   # s the suspicion band must hold (default persistence_s)
    antimasking: bool = _D.antimasking               # status.freeze while suspicious (+ freeze_hold_s), after detection
    freeze_hold_s: float = _D.freeze_hold_ms * 1e-3  # s
    reversal_band: bool = _D.reversal_band
    reversal_velocity: float = _D.reversal_velocity  # rad/s, v_w of the band
    stick_band: float = _D.stick_band                # x Fc^: static-friction term of the band (joint measured stuck)
    stick_velocity: float = _D.stick_velocity        # rad/s, |qd_d| width of that term
    stick_width: float = _D.stick_width              # rad/s, |qd| (measured) width of that term
    friction_margin: float = _D.friction_margin      # x Fc^ added to the band everywhere (friction drift)
    # sigma's slow class (a log calibration's choice, thresholds.slow_ratio; None: off): sigma_i is scaled by
    # 1 + (slow_scale_i - 1) w_i, w_i the held exp(-(qd_i / slow_velocity)^2) of the measured qd (detectors.SlowClass)
    slow_scale: object = None                        # (n,) >= 1: sigma where joint i is still / sigma moving
    slow_velocity: float = 0.05                      # rad/s
    slow_hold_s: float = 0.05                        # s, the slow weight's hold after the joint moves
    # threshold terms of a plant that changes after calibration (uncertainty.py), all off in a bare Monitor:
    viscous_margin: float = 0.0                      # x |Fv^ qd| (viscous drift)
    coulomb_margin: float = 0.0                      # x |Fc^| (Coulomb drift beyond friction_margin)
    payload_kg: float = 0.0                          # kg: the torque bound of a payload this heavy at the tool, ...
    payload_radius: float = 0.1                      # m: ... its centre of mass anywhere within this of the flange
    adapt_margin: float = 0.0                        # x |Y (a^(t) - a^(t - adapt_window_s))|: the estimate moving
    adapt_window_s: float = 1.0                      # s
    # the payload watch (payload_watch.py; off in a bare Monitor): a detection that a load of at most this many kg
    # within payload_watch_radius of the flange explains is reported as a payload change, not latched
    payload_watch_kg: float = 0.0
    payload_watch_radius: float = 0.1                # m
    payload_watch_friction: float = 0.0              # the friction drift it also allows: each Fv^, Fc^ by this share
    held_window_s: float = 0.5                       # causal "held still" window when the caller gives no `held`
    reference_lag_s: float | None = _D.reference_lag_s   # lagged reference a_ref (residual detector)
    inertia_scaling: bool = _D.inertia_scaling       # needs kd, lam and calibration.noise_gain
    kd: object = None                                # controller K_D (n,), N m s/rad (noise model)
    lam: object = None                               # controller Lambda (n,), 1/s (noise model)
    gain_every: int = 20                             # samples between noise-gain updates (H^ costs a call)
    track_noise_gain: bool = False                   # compute the noise gain even without scaling (for logs)
    # s, time constant of the online noise estimate (None: off): the thresholds scale by
    # clip(sigma_online / sigma, 1, noise_max_scale); it never lowers a threshold, raises one at most that far
    noise_adapt_s: float | None = _D.noise_adapt_s
    noise_max_scale: float = _D.noise_max_scale
    noise_gate: float = 2.5                          # it learns from samples within this many (current) sigma on
                                                     # every joint, and freezes while suspicious or after a detection
    observer_gain: object = _D.observer_gain         # K_O, 1/s
    observer_model: str = _D.momentum_model          # identified: the estimate at construction; live: the live one
    also_momentum: bool = False                      # run the momentum observer alongside (status.r_mom)
    id_bandwidth: float = 60.0                       # rad/s, state-variable filter of the "id" residual
    # s: causal moving average of the residual (and of r_mom alongside) over round(prefilter_s / dt0) samples
    # before the rule (None: off)
    prefilter_s: float | None = _D.prefilter_ms * 1e-3 if _D.prefilter_ms else None
    dt0: float = 1e-3                                # s, the step assumed before the first sample
    check_faults: bool = True
    q_margin: float = 0.1                            # rad beyond the position limits
    qd_factor: float = 1.5                           # x qd_max
    tracking_max: float | None = None                # rad, |q - q_d| bound (off by default: PD+FF under a 1 kg
                                                     # payload the model lacks tracks 0.5 rad off, measured)
    stuck_s: float = 0.03                            # s of a bit-identical reading ...
    stuck_travel: float = 0.05                       # rad ... while the desired position moved this far (stiction
                                                     # holds a joint still for tens of ms at reversals, far less far)
    stuck_torque: float = 2.0                        # x Fc^: ... and |tau - G^(q)| beyond this static friction, or
    stuck_hold_s: float = 0.15                       # s: ... all that but the torque held this long (faultcheck.py)
    consistency_max: float = 0.03                    # rad, |q - (q_anchor + integral of qd dt)|
    consistency_window_s: float = 0.2                # s between re-anchors of that integral


def prefilter_samples(o: MonitorOptions) -> int:
    """The prefilter's length in samples, round(prefilter_s / dt0) (1: off)."""
    return 1 if not o.prefilter_s else max(int(round(o.prefilter_s / o.dt0)), 1)


@dataclass(frozen=True)
class ControllerOptions:
    """A scenario's [controller] table (`scenarios.build.build_controller`); gains scalar or per joint."""

    kind: str = option("adaptive", str, "", "Slotine-Li adaptive (eq. 3-4) or PD + feed-forward (eq. 18-19)",
                       ("adaptive", "pdff"))
    lam: object = option(None, LIST_NUM, "1/s", "Lambda; derived: `controllers.default_gains` of the nominal model")
    kd: object = option(None, LIST_NUM, "N m s/rad", "K_D; derived: kd_scale x max diag H_nominal along the path, "
                        "capped at 0.2 min diag H / control_dt")
    kd_scale: float = option(10.0, NUM, "", "the factor of the derived K_D")
    kp: object = option(None, LIST_NUM, "1/s^2", "pdff's K_P; derived: `controllers.default_gains`")
    gamma: float | None = option(None, NUM, "", "adaptation gain Gamma^-1 scale; derived: "
                                 "`controllers.default_gains`")
    gamma_mode: str = option("uniform", str, "", "how Gamma^-1 is normalised (`controllers.normalized_gamma_inv`)",
                             ("matrix", "uniform", "column"))
    gamma_reg: float = option(3e-3, NUM, "", "regularisation of the normalised Gamma^-1")
    initial: str = option("nominal", str, "", "a_hat(0): the nominal spec's base parameters, those off by "
                          "+-initial_error (nominal_offset), the calibration file's a_hat (calibrated), or a .json "
                          "file's a_hat / bare list; never the plant's (offset, true: old names)")
    initial_error: float = option(0.5, NUM, "(relative)", "nominal_offset: a_hat(0) = a_nom (1 +- initial_error), "
                                  "random signs seeded by the scenario's seed")
    bounds: bool = option(True, bool, "", "keep the friction estimates >= 0 (projection)")
    torque_limit: bool | None = option(None, bool, "", "accepted but not read (the command is always clipped to "
                                       "the spec's tau_max)")
    composite: object = option("ls", (str, bool), "", "composite adaptation: ls (least-squares gain), gradient, "
                               "none or false (off); `runtime/control/composite.py`")
    prediction_bandwidth: float = option(10.0, NUM, "rad/s", "the torque-prediction filter's bandwidth")
    prediction_delay: int | None = option(None, int, "steps", "the prediction's measurement delay; derived: "
                                          "[plant.sensors] delay_steps")
    prior_frac: float | None = option(None, NUM, "", "ls prior width as a fraction of the nominal values; derived: "
                                      "0.5 from the nominal start, 0.02 from a known estimate")
    viscous_prior: bool | None = option(None, bool, "", "ls: sigma(Fv_i) >= prior_frac Fc_nom,i / RMS desired "
                                        "speed_i; derived: true from the nominal start, false from a known estimate")
    noise_frac: float = option(0.02, NUM, "", "ls: torque noise as a fraction of the RMS torque")
    track_weight: float = option(0.0, NUM, "", "ls: weight of the tracking error in the gain")
    forgetting: float | None = option(None, NUM, "1/s", "ls forgetting; derived: 0 from the nominal start "
                                      "(identification settles), 0.1 from a known estimate (~10 s memory)")
    prediction_gamma: float = option(0.3, NUM, "", "gradient: the prediction gain")
    prediction_reg: float = option(1e-3, NUM, "", "gradient: regularisation of the prediction gain")
    adapt: bool = option(True, bool, "", "false: a_hat frozen (held-out checks)")
    inertia_floor: float = option(0.5, NUM, "x H_nom", "a_hat is projected so that H^(q) >= rho H_nom(q) at each "
                                  "composite sample (`control.consistency`); 0: off")

    @property
    def initial_kind(self) -> str:
        """`initial` with the old names mapped: true -> nominal, offset -> nominal_offset."""
        return {"true": "nominal", "offset": "nominal_offset"}.get(self.initial, self.initial)

    @property
    def start_known(self) -> bool:
        """a_hat(0) is an estimate (a calibration or a file), not the nominal spec's values."""
        return self.initial_kind not in ("nominal", "nominal_offset")


REACTION_KINDS = ("stop", "brake", "float", "reflex", "none")


@dataclass(frozen=True)
class ReactionOptions:
    """A scenario's [reaction] table (`simulation.reaction.Reaction`)."""

    kind: str = option("stop", str, "", "what the arm does after a detection: hold the measured position, brake "
                       "(velocity motors to zero), float (gravity compensation), reflex (gravity + K_R r), none",
                       REACTION_KINDS)
    delay_ms: float = option(0.0, NUM, "ms", "the reaction starts this long after the detection step")
    gain: object = option(1.0, LIST_NUM, "", "K_R of the reflex, >= 0, scalar or per joint")
    damping: object = option(0.0, LIST_NUM, "N m s/rad", "joint damping D of float and reflex (tau - D qd), >= 0, "
                             "scalar or per joint")


TABLES = {"controller": ControllerOptions, "detector": DetectorOptions, "reaction": ReactionOptions}


def docs_tables() -> str:
    """The markdown tables of docs/scenarios.md: every field of each option table, its default, unit, meaning."""
    from armguard.runtime.control.tables import markdown

    return "\n\n".join(f"### [{name}]\n\n{markdown(cls, name)}" for name, cls in TABLES.items())


if __name__ == "__main__":
    print(docs_tables())
