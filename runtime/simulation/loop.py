"""The closed loop: PyBullet plant <-> controller + detector, one fused compiled call per control step.

Per step k (period dt): measure (q, qd) -> controller (tau_a, tau_d; eq. 3/16, 15) -> residual
(eps = tau_a - tau_d, or the momentum observer's r) -> threshold rule -> reaction -> plant.step(tau_a).
Anti-masking (`detector.antimasking`): adaptation is frozen while any residual is above the suspicion
band k_suspect sigma (and for freeze_hold_ms after), and for good after a detection.
The reaction ('stop') replaces the desired trajectory by a hold at the measured position.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from armguard.runtime.scenarios.build import build_controller, build_detector, build_plant, trajectory_for
from armguard.runtime.control.detectors import reversal_band

ARM_AFTER_S = 0.2   # s


@dataclass
class RunResult:
    scenario: str
    robot: str
    controller: str
    detector: str
    dt: float
    t: np.ndarray
    log: dict                      # arrays (N, ...) : q, qd, q_des, tau_a, tau_d, r, adapt, contact
    detected: bool
    t_detect: float | None
    t_contact: float | None        # first ground-truth contact / force onset
    a_hat: np.ndarray              # final estimate
    a_true: np.ndarray             # base parameters read back from PyBullet at the end
    a_log_t: np.ndarray            # times of a_hat samples
    a_log: np.ndarray              # (M, p_b)
    obstacles: dict = field(default_factory=dict)
    wall_s: float = 0.0
    step_us: dict = field(default_factory=dict)

    @property
    def delay_ms(self) -> float | None:
        if not self.detected or self.t_contact is None:
            return None
        return (self.t_detect - self.t_contact) * 1e3


def simulate(sc, model=None, calibration=None, controller=None, detector=None, a0=None, gui=False,
             progress=False, a_log_every: float = 0.05, stop_on_detect=None, record=True, snapshots=(),
             record_momentum=False, momentum_gain=None):
    """Run scenario `sc` and return a RunResult. controller/detector override the scenario's kinds.

    log["r"] is the residual the detector uses, log["eps"] always tau_a - tau_d; with record_momentum (or
    the momentum detector) log["r_mom"] is De Luca's observer residual on the same run.
    """
    from armguard.runtime.model import load_model
    from armguard.sim.readback import true_base_params

    model = model or load_model(sc.robot)
    spec = model.spec
    n, dt, N = model.n, sc.control_dt, sc.steps
    traj = trajectory_for(sc, spec, model=model)
    ctrl = build_controller(sc, model, traj, kind=controller, calibration=calibration, a0=a0)
    det_kind = detector or sc.detector.get("kind", "residual")
    rule, observer = build_detector(sc, model, kind=det_kind, calibration=calibration)
    # De Luca's observer runs on the identified model (the estimate at the start of the run) unless
    # detector.momentum_model = "live": fed the adapting a_hat, it would be masked like eps (measured).
    a_mom = None if sc.detector.get("momentum_model", "identified") == "live" else ctrl.a_hat.copy()
    if observer is None and record_momentum:
        from armguard.runtime.control.detectors import MomentumObserver

        gain = momentum_gain if momentum_gain is not None else sc.detector.get("observer_gain", 50.0)
        mom_only = MomentumObserver(model, gain, dt)
    else:
        mom_only = None
    plant = build_plant(sc, spec, gui=gui)
    plant.reset(traj.q[0], traj.qd[0])
    d = sc.detector
    antimask = bool(d.get("antimasking", False))
    hold_steps = int(round(d.get("freeze_hold_ms", 200.0) * 1e-3 / dt))
    # the detector is armed after the start transient (sensor start-up, finite-difference velocity);
    # calibration skips the same window (experiments.calibration_runs, skip = ARM_AFTER_S)
    arm_step = int(round(d.get("arm_after_s", ARM_AFTER_S) / dt))
    band_v = d.get("reversal_velocity", 0.05) if d.get("reversal_band", False) else None
    held = _held_mask(traj.qd, 1e-3, int(round(0.25 / dt))) if band_v is not None else None
    # lagged reference (anti-masking): r = tau_a - Y(q_d, qd_d, qdd_d) a_ref, where a_ref follows a_hat
    # with time constant reference_lag_s and stops while the residual is suspicious or after detection,
    # so torque the update law absorbs into a_hat (a slow push) stays visible in r.
    lag = d.get("reference_lag_s")
    a_ref = ctrl.a_hat.copy() if lag else None
    id_fn = model.functions["inverse_dynamics"]
    fc_idx = np.array([model.base_param_names.index(f"Fc{i + 1}") for i in range(n)])
    has_cmd = hasattr(ctrl, "tau_cmd")
    # noise model of eps: the finite-difference velocity noise enters as (K_D + Lambda H^(q)) qd_noise, so
    # with detector.inertia_scaling the thresholds scale by that gain relative to its calibration mean
    # (an unknown payload raises H^ and the residual's spread with it)
    gain_every = 20
    kd_l = ctrl._b[7].copy() if ctrl.kind == "adaptive" else np.zeros(n)
    lam_l = ctrl._b[6].copy() if ctrl.kind == "adaptive" else np.zeros(n)
    ng_cal = None
    if d.get("inertia_scaling") and calibration is not None and calibration.noise_gain is not None:
        ng_cal = np.asarray(calibration.noise_gain, float)
    gain_log = np.zeros((N, n)) if record else None
    ng = kd_l + lam_l
    scale = None
    reaction = sc.reaction.get("kind", "stop") if det_kind != "none" else "none"
    react_delay = int(round(sc.reaction.get("delay_ms", 0.0) * 1e-3 / dt))
    tau_max = spec.limits()["tau_max"]
    keys = ["q", "qd", "q_des", "tau_a", "tau_d", "r", "eps"] + (["r_mom"] if (observer or mom_only) else [])
    L = {k: np.zeros((N, n)) for k in keys} if record else {}
    adapt_log = np.zeros(N, dtype=bool)
    alarm_log = np.zeros(N, dtype=bool)     # the rule's condition at each step (not latched)
    a_every = max(1, int(round(a_log_every / dt)))
    a_t, a_log = [], []
    q_des, qd_des, qdd_des = traj.q, traj.qd, traj.qdd
    hold = None
    freeze_until = -1
    t_detect = None
    adapt = True
    snaps = {min(max(int(round(ts / dt)) - 1, 0), N - 1): path for ts, path in snapshots}
    bar = _progress(N, progress)
    t0 = time.perf_counter()
    for k in range(N):
        qm, qdm = plant.measure()
        if hold is None:
            qdes, qddes, qdddes = q_des[k], qd_des[k], qdd_des[k]
        else:
            qdes, qddes, qdddes = hold, np.zeros(n), np.zeros(n)
        tau_a, tau_d, s = ctrl.step(qm, qdm, qdes, qddes, qdddes, adapt)
        r_mom = None
        if observer is not None:
            r = r_mom = observer.update(qm, qdm, tau_a, ctrl.a_hat if a_mom is None else a_mom)
        else:
            r = ctrl.eps if a_ref is None else tau_a - id_fn(qdes, qddes, qdddes, a_ref)
            if mom_only is not None:
                r_mom = mom_only.update(qm, qdm, tau_a, ctrl.a_hat if a_mom is None else a_mom)
        if k % gain_every == 0 and ctrl.kind == "adaptive" and (record or ng_cal is not None):
            ng = kd_l + lam_l * np.diag(model.H(qm, ctrl.a_hat))
            if ng_cal is not None:
                scale = ng / ng_cal
        if record and gain_log is not None:
            gain_log[k] = ng
        if det_kind != "none" and k >= arm_step:
            was = rule.detected
            band = None
            if band_v is not None:
                band = reversal_band(ctrl.a_hat[fc_idx], qddes, band_v, held[k] if hold is None else True)
            rule.update(r, band, scale)
            alarm_log[k] = rule.count.max() >= rule.persistence
            if rule.detected and not was:
                t_detect = (k + 1) * dt
                if stop_on_detect:
                    N = k + 1
            if antimask and rule.suspicious:
                freeze_until = k + hold_steps
        if a_ref is not None and not (rule.suspicious or rule.detected):
            a_ref += (dt / lag) * (ctrl.a_hat - a_ref)
        frozen_after_detect = rule.detected and (antimask or reaction != "none")
        adapt = not (frozen_after_detect or (antimask and k <= freeze_until))
        if t_detect is not None and hold is None and reaction == "stop" and k >= round(t_detect / dt) - 1 + react_delay:
            hold = qm.copy()
        if t_detect is not None and reaction == "float" and k >= round(t_detect / dt) - 1 + react_delay:
            cmd = np.clip(model.G(qm, ctrl.a_hat), -tau_max, tau_max)
        elif has_cmd:
            cmd = ctrl.tau_cmd                      # clipped to +-tau_max in the compiled step
        else:
            cmd = np.clip(tau_a, -tau_max, tau_max)
        plant.step(cmd)
        if record:
            q, qd = plant.state()
            L["q"][k], L["qd"][k], L["q_des"][k] = q, qd, qdes
            L["tau_a"][k], L["tau_d"][k], L["r"][k], L["eps"][k] = cmd, tau_d, r, ctrl.eps
            if r_mom is not None:
                L["r_mom"][k] = r_mom
            adapt_log[k] = adapt
        if k in snaps:
            plant.render(snaps[k])
        if k % a_every == 0:
            a_t.append(k * dt)
            a_log.append(ctrl.a_hat.copy())
        if bar is not None and k % 500 == 0:
            bar.update(500)
        if stop_on_detect and t_detect is not None and k + 1 >= N:
            break
    wall = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    steps_done = min(N, sc.steps)
    log = {k: v[:steps_done] for k, v in L.items()}
    log["adapt"] = adapt_log[:steps_done]
    log["alarm"] = alarm_log[:steps_done]
    if gain_log is not None:
        log["noise_gain"] = gain_log[:steps_done]
    truth = plant.log
    log["contact_force"] = np.asarray(truth.link_force)[:steps_done] if record else None
    log["tau_ext"] = np.asarray(truth.tau_ext)[:steps_done] if record else None
    obstacles = {ob.name: ob.outcome() for ob in plant.obstacles if hasattr(ob, "outcome")}
    a_true = true_base_params(plant, model)
    res = RunResult(scenario=sc.name, robot=model.name, controller=ctrl.kind, detector=det_kind, dt=dt,
                    t=(np.arange(steps_done) + 1) * dt, log=log, detected=t_detect is not None,
                    t_detect=t_detect, t_contact=truth.first_contact_time(), a_hat=ctrl.a_hat.copy(),
                    a_true=a_true, a_log_t=np.array(a_t), a_log=np.array(a_log), obstacles=obstacles,
                    wall_s=wall, step_us={"total": wall / max(steps_done, 1) * 1e6})
    plant.close()
    return res


def _held_mask(qd_des, v_still, half_window):
    """(N, n) bool: joint i is held still, i.e. |qd_d,i| < v_still everywhere within +-half_window steps.

    Computed from the known desired trajectory; the reversal band is off there (nothing slips)."""
    fast = (np.abs(qd_des) >= v_still).astype(np.int64)
    c = np.vstack([np.zeros((1, fast.shape[1]), np.int64), np.cumsum(fast, axis=0)])
    N = fast.shape[0]
    lo = np.clip(np.arange(N) - half_window, 0, N)
    hi = np.clip(np.arange(N) + half_window + 1, 0, N)
    return (c[hi] - c[lo]) == 0


def _progress(total, enabled):
    if not enabled:
        return None
    import sys

    try:
        from tqdm import tqdm
    except ImportError:
        return None
    if not sys.stderr.isatty():
        return None
    return tqdm(total=total, unit="step", unit_scale=True, leave=False)
