"""The closed loop: PyBullet plant <-> controller -> monitor -> reaction -> plant, and a recorder.

Per step k (period dt, stamp t_k = k dt): measure (q, qd) -> controller (tau_a, tau_d; eq. 3/16, 15) ->
`Monitor.update` (the same streaming object a real arm or a replayed log uses: residual, threshold rule,
reversal band, noise-model scaling, anti-masking, lagged reference, fault checks) -> reaction (stop: hold at
the measured position; brake: velocity motors to zero; float: gravity compensation; reflex: gravity + K_R r
with the momentum residual; on a fault: brake; simulation/reaction.py) -> plant.step(tau). The monitor's
status.freeze (anti-masking) and a detection with a reaction freeze adaptation from the next step.
The calm steps (quiet plant, controller between filtered samples, monitor armed and quiet, no reaction) run in
`simulation.calm_steps`, one C call each around the PyBullet calls; the run is the same bit for bit.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.scenarios.build import build_controller, build_plant, trajectory_for
from armguard.runtime.simulation.calm_steps import CalmSteps
from armguard.runtime.simulation.reaction import BRAKE_S, Reaction
from armguard.runtime.simulation.recorder import Recorder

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
    fault: dict | None = None      # {kind, joint (1-based), t_s} when the monitor declared a fault (then braked)
    armed: dict | None = None      # {t_s, by}: when the monitor armed its rule, and why (delay, settled, timeout)
    a_monitor: np.ndarray | None = None   # the estimate the monitor's observer used (identified model)
    monitor_options: MonitorOptions | None = None
    fast_steps: int = 0            # steps run by the fast loop (simulation.calm_steps), of len(t)
    alarm_joints: list | None = None   # joints (1-based) over their threshold when the rule fired
    reaction: dict | None = None   # {kind, delay_ms, t_s}: the reaction to the alarm (t_s: when it engaged;
                                   # None: not engaged, e.g. a fault braked the arm first)

    @property
    def false_alarm(self) -> bool:
        """The rule fired at or before the first contact (or with none at all): a detection stamped at or
        before the onset cannot have seen it."""
        return self.detected and (self.t_contact is None or self.t_detect <= self.t_contact + 1e-9)

    @property
    def delay_ms(self) -> float | None:
        """Detection delay after the first contact, ms (> 0); None without a detection of a contact (no
        alarm, no contact, or a false alarm)."""
        if not self.detected or self.t_contact is None or self.false_alarm:
            return None
        return (self.t_detect - self.t_contact) * 1e3


def monitor_for(sc, model, ctrl, det_kind, calibration=None, record=True, record_momentum=False,
                momentum_gain=None) -> Monitor:
    """The Monitor of a simulated run: options from the scenario's [detector] table, the controller's live
    estimate, its gains for the noise model."""
    d = sc.detector
    adaptive = ctrl.kind == "adaptive"
    gain = d.get("observer_gain", 50.0)
    if det_kind != "momentum" and momentum_gain is not None:
        gain = momentum_gain
    opts = MonitorOptions.from_detector_table(
        d, sc.control_dt, det_kind, model.n, observer_gain=gain, also_momentum=record_momentum,
        kd=ctrl.kd if adaptive else None, lam=ctrl.lam if adaptive else None, track_noise_gain=record)
    if not adaptive:
        # PD+FF with constant parameters under an unmodelled payload sticks at reversals while the desired
        # position moves on (measured: 1.4 rad tracking error in 40 s; frozen readings tripped the stuck check
        # at 30 ms / 0.02 rad, and even at 0.1 s / 0.25 rad in the Table II run after a 60 s identification):
        # the stuck-encoder check is off there (NaN, limits and the q-vs-qd consistency check stay on)
        opts.stuck_travel = math.inf
    return Monitor(model, calibration, opts, a_hat=ctrl.a_hat)


def simulate(sc, model=None, calibration=None, controller=None, detector=None, a0=None, gui=False,
             progress=False, a_log_every: float = 0.05, stop_on_detect=None, record=True, snapshots=(),
             record_momentum=False, momentum_gain=None, fast_loop=True):
    """Run scenario `sc` and return a RunResult. controller/detector override the scenario's kinds.

    log["r"] is the residual the detector uses, log["eps"] always tau_a - tau_d; with record_momentum (or
    the momentum detector) log["r_mom"] is De Luca's observer residual on the same run. On a fault the arm
    brakes for BRAKE_S and the run ends there (res.fault). fast_loop: run the calm steps in one C call each
    (simulation.calm_steps; the same run bit for bit); False: every step through the general sequence.
    """
    from armguard.runtime.model import load_model
    from armguard.sim.readback import true_base_params

    model = model or load_model(sc.robot)
    spec = model.spec
    n, dt, N = model.n, sc.control_dt, sc.steps
    traj = trajectory_for(sc, spec, model=model)
    ctrl = build_controller(sc, model, traj, kind=controller, calibration=calibration, a0=a0)
    det_kind = detector or sc.detector.get("kind", "residual")
    react = Reaction.from_scenario(sc, n, spec.limits()["tau_max"], det_kind)
    record_momentum = record_momentum or (react.needs_momentum and det_kind != "momentum")
    mon = monitor_for(sc, model, ctrl, det_kind, calibration, record, record_momentum, momentum_gain)
    plant = build_plant(sc, spec, gui=gui)
    plant.use_kernels(model.lib)       # the sensors' and the friction's per-step numerics in C (bit-identical)
    _add_faults(plant, sc)
    plant.reset(traj.q[0], traj.qd[0])
    opt = mon.opt
    held = held_mask(traj.t, traj.qd, 1e-3, 0.25) if opt.reversal_band else None
    # the controller's own tau_d is the residual's reference (bit-identical eps); the lagged one is the monitor's
    pass_ref = mon.a_ref is None
    tau_max = spec.limits()["tau_max"]
    rec = Recorder(N, n, record, momentum=det_kind == "momentum" or record_momentum, noise_gain=True)
    adaptive = ctrl.kind == "adaptive"
    has_cmd = hasattr(ctrl, "tau_cmd")
    a_every = max(1, int(round(a_log_every / dt)))
    snaps = {min(max(int(round(ts / dt)) - 1, 0), N - 1): path for ts, path in snapshots}
    bar = _progress(N, progress)
    t_detect, fault, adapt, k_end, alarm_joints = None, None, True, None, None
    zeros = np.zeros(n)
    fast = CalmSteps.bind(model, plant, ctrl, mon, react, traj, held, rec, a_every, pass_ref) if fast_loop else None
    snap_ks = sorted(snaps)
    k = 0
    t0 = time.perf_counter()
    while k < N:
        st = None
        if fast is not None and adapt:          # calm steps in one C call each (simulation.calm_steps)
            k0 = k
            k, st = fast.run(k, min([N] + [j for j in snap_ks if j >= k]))
            if bar is not None and k > k0:      # the 500-step ticks of the steps it took
                bar.update(500 * ((k - 1) // 500 - (k0 - 1) // 500))
            if k >= N:
                break
        t = k * dt
        qm, qdm = plant.measure()
        qdes, qddes, qdddes = react.desired(k, traj.q, traj.qd, traj.qdd)
        if st is None:
            tau_a, tau_d, _ = ctrl.step(qm, qdm, qdes, qddes, qdddes, adapt)
            hk = None if held is None else (held[k] if react.hold is None else True)
            tau_m = react.monitor_torque(tau_a)     # tau_a, or the torque float/reflex applied (reaction.py)
            st = mon.update(t, qm, qdm, tau_m, qdes, qddes, qdddes, tau_ref=tau_d if pass_ref else None, held=hk)
        else:                                   # the fast loop ran step k's controller and monitor
            tau_a, tau_d, tau_m = ctrl.tau_a, ctrl.tau_d, ctrl.tau_a
        if st.fault is not None:
            fault = st.fault
            react.fault(k)
            k_end = min(sc.steps, k + int(round(BRAKE_S / dt)))
            break
        rec.alarm[k] = st.active
        if st.detected_now:
            t_detect = (k + 1) * dt
            alarm_joints = (np.flatnonzero(st.joints) + 1).tolist()
            react.detected(k)
            if stop_on_detect:
                N = k + 1
        adapt = not (st.freeze or (st.alarm and react.kind != "none"))
        react.after_monitor(k, qm, st, qdm)
        cmd = react.command(k, qm, model, ctrl.a_hat)
        reacted = cmd is not None
        if cmd is None:
            cmd = ctrl.tau_cmd if has_cmd else np.clip(tau_a, -tau_max, tau_max)  # tau_cmd: clipped in C
        react.apply(k, plant, cmd, reacted)     # plant.step(cmd), or plant.brake() once 'brake' reacts
        ng = st.noise_gain if adaptive else zeros
        rec.step(k, t, qm, qdm, tau_m, qdes, qddes, qdddes, plant, cmd, tau_d, st.residual, ctrl.eps, st.r_mom, ng,
                 thr=st.threshold)
        rec.adapt[k] = adapt
        if k in snaps:
            plant.render(snaps[k])
        if k % a_every == 0:
            rec.estimate(k * dt, ctrl.a_hat)
        if bar is not None and k % 500 == 0:
            bar.update(500)
        if stop_on_detect and t_detect is not None and k + 1 >= N:
            break
        k += 1
    steps_done = min(N, sc.steps)
    if fault is not None:
        for kb in range(k, k_end):
            plant.brake()
            rec.braking(kb, plant)
        steps_done = k_end
    wall = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    log = rec.arrays(steps_done)
    truth = plant.log
    log["contact_force"] = np.asarray(truth.link_force)[:steps_done] if record else None
    log["tau_ext"] = np.asarray(truth.tau_ext)[:steps_done] if record else None
    obstacles = {ob.name: ob.outcome() for ob in plant.obstacles if hasattr(ob, "outcome")}
    a_true = true_base_params(plant, model)
    res = RunResult(scenario=sc.name, robot=model.name, controller=ctrl.kind, detector=det_kind, dt=dt,
                    t=(np.arange(steps_done) + 1) * dt, log=log, detected=t_detect is not None,
                    t_detect=t_detect, t_contact=truth.first_contact_time(), a_hat=ctrl.a_hat.copy(),
                    a_true=a_true, a_log_t=np.array(rec.a_t), a_log=np.array(rec.a_log), obstacles=obstacles,
                    wall_s=wall, step_us={"total": wall / max(steps_done, 1) * 1e6}, fault=fault,
                    a_monitor=mon.observer_estimate, monitor_options=opt,
                    armed={"t_s": mon.t_armed, "by": mon.armed_by},
                    fast_steps=0 if fast is None else fast.calm_steps, alarm_joints=alarm_joints,
                    reaction=_reaction_record(react, dt, steps_done))
    plant.close()
    return res


def _reaction_record(react, dt, steps_done) -> dict:
    """{kind, delay_ms, t_s}: the scenario's reaction and the stamp (s) at which it engaged (None: it did not,
    no alarm or a fault first). On a fault the arm brakes whatever the kind (reaction.py)."""
    t_s = None
    if react.k_detect is not None and react.kind != "none":
        k = react.k_detect + react.delay_steps
        if k < steps_done and (react.k_fault is None or k <= react.k_fault):
            t_s = (k + 1) * dt
    return {"kind": react.kind, "delay_ms": react.delay_steps * dt * 1e3, "t_s": t_s}


def _add_faults(plant, sc) -> None:
    """The scenario's [[fault]] entries (sensor faults) into the plant's sensors."""
    from armguard.sim.sensors import SensorFault

    for f in getattr(sc, "faults", ()):
        plant.sensors.add_fault(SensorFault(kind=f["kind"], joint=int(f["joint"]), start=float(f["start"]),
                                            duration=float(f.get("duration", 0.0)),
                                            magnitude=float(f.get("magnitude", 0.0))))


def held_mask(t, qd_des, v_still, half_window_s):
    """(N, n) bool: joint i is held still, i.e. |qd_d,i| < v_still everywhere within +-half_window_s of t_k.

    Computed from the known desired trajectory (stamps t (N,) s, any spacing); the reversal band is off there."""
    t = np.asarray(t, float)
    fast = (np.abs(qd_des) >= v_still).astype(np.int64)
    c = np.vstack([np.zeros((1, fast.shape[1]), np.int64), np.cumsum(fast, axis=0)])
    lo = np.searchsorted(t, t - half_window_s - 1e-9, side="left")
    hi = np.searchsorted(t, t + half_window_s + 1e-9, side="right")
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
