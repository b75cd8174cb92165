"""The closed loop: PyBullet plant <-> controller -> monitor -> reaction -> plant, and a recorder.

`simulate` builds a `ClosedLoop` from the scenario's options and runs its step k (period dt, stamp t_k = k dt):
sense (q, qd; the desired state, or the reaction's hold) -> control (tau_a, tau_d; eq. 3/16, 15) -> monitor
(`Monitor.update`, the same streaming object a real arm or a replayed log uses: residual, threshold rule,
reversal band, noise-model scaling, anti-masking, lagged reference, fault checks) -> respond (one call,
`Reaction.respond`: stop holds the measured position; brake drives the velocity motors to zero; float:
gravity compensation; reflex: gravity + K_R r with the momentum residual; on a fault: brake; then the plant
step) -> record. The monitor's status.freeze (anti-masking) and a detection with a reaction freeze adaptation
from the next step.
The calm steps (quiet plant, controller between filtered samples, monitor armed and quiet, no reaction) run in
`simulation.calm_steps`, one C call each around the PyBullet calls; the run is the same bit for bit.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.scenarios.build import build_plant, controller_for, controller_setup, trajectory_for
from armguard.runtime.simulation.calm_steps import CalmSteps
from armguard.runtime.simulation.reaction import BRAKE_S, Reaction
from armguard.runtime.simulation.recorder import Recorder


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
    setup: dict | None = None      # what the adaptive controller was given (scenarios.build.controller_setup)
    pred_stats: tuple | None = None   # the controller's (sum |e|^2, sum |tau_f|^2, samples) of its prediction
    load_changes: list | None = None  # the payload watch's followed load changes: {t_start_s, t_end_s, mass_kg}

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
    """The Monitor of a simulated run: options from the scenario's [detector] options, the controller's live
    estimate, its gains for the noise model."""
    adaptive = ctrl.kind == "adaptive"
    over = {"also_momentum": record_momentum, "kd": ctrl.kd if adaptive else None,
            "lam": ctrl.lam if adaptive else None, "track_noise_gain": record}
    if det_kind != "momentum" and momentum_gain is not None:
        over["observer_gain"] = momentum_gain
    if not adaptive:
        # PD+FF with constant parameters under an unmodelled payload sticks at reversals while the desired
        # position moves on (measured: 1.4 rad tracking error in 40 s; frozen readings tripped the stuck check
        # at 30 ms / 0.02 rad, and even at 0.1 s / 0.25 rad in the Table II run after a 60 s identification):
        # the stuck-encoder check is off there (NaN, limits and the q-vs-qd consistency check stay on)
        over["stuck_travel"] = math.inf
    opts = sc.detector.monitor_options(sc.control_dt, model.n, det_kind, **over)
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
    run = ClosedLoop(sc, model, calibration, controller, detector, a0, gui, record, record_momentum, momentum_gain,
                     a_log_every, snapshots, stop_on_detect, fast_loop)
    try:
        run.run(progress)
        return run.result()
    finally:
        run.plant.close()


class ClosedLoop:
    """The objects of one simulated run and its step: sense -> control -> monitor -> react (and step the plant)
    -> record. `run` repeats it (the calm steps through `simulation.calm_steps`), `result` collects the run."""

    def __init__(self, sc, model, calibration, controller, detector, a0, gui, record, record_momentum,
                 momentum_gain, a_log_every, snapshots, stop_on_detect, fast_loop):
        from armguard.runtime.model import load_model

        self.sc, self.model = sc, model or load_model(sc.robot)
        model, spec = self.model, self.model.spec
        n, self.dt, self.N = model.n, sc.control_dt, sc.steps
        self.traj = traj = trajectory_for(sc, spec, model=model)
        self.ctrl = ctrl = controller_for(sc, model, traj, kind=controller, calibration=calibration, a0=a0)
        self.det_kind = detector or sc.detector.kind
        self.react = react = Reaction.from_options(sc.reaction, self.dt, n, spec.limits()["tau_max"], self.det_kind,
                                                   where=sc.path or sc.name)
        record_momentum = record_momentum or (react.needs_momentum and self.det_kind != "momentum")
        self.mon = mon = monitor_for(sc, model, ctrl, self.det_kind, calibration, record, record_momentum,
                                     momentum_gain)
        self.plant = plant = build_plant(sc, spec, gui=gui)
        plant.use_kernels(model.lib)   # the sensors' and the friction's per-step numerics in C (bit-identical)
        _add_faults(plant, sc)
        plant.reset(traj.q[0], traj.qd[0])
        self.held = held_mask(traj.t, traj.qd, 1e-3, 0.25) if mon.opt.reversal_band else None
        # the controller's own tau_d is the residual's reference (bit-identical eps); the lagged one is the monitor's
        self.pass_ref = mon.a_ref is None
        self.tau_max = spec.limits()["tau_max"]
        self.rec = Recorder(self.N, n, record, momentum=self.det_kind == "momentum" or record_momentum,
                            noise_gain=True)
        self.zeros = np.zeros(n)
        self.a_every = max(1, int(round(a_log_every / self.dt)))
        self.snaps = {min(max(int(round(ts / self.dt)) - 1, 0), self.N - 1): path for ts, path in snapshots}
        self.stop_on_detect = stop_on_detect
        self.fast = (CalmSteps.bind(model, plant, ctrl, mon, react, traj, self.held, self.rec, self.a_every,
                                   self.pass_ref) if fast_loop else None)
        self.t_detect = self.fault = self.k_end = self.alarm_joints = None
        self.adapt, self.bar, self.wall, self.steps_done = True, None, 0.0, 0

    def run(self, progress=False) -> None:
        """Steps 0..N-1 (fewer on a fault or with stop_on_detect), then the braking after a fault.

        Step k: sense (q, qd; the desired state, or the reaction's hold) -> control (`ctrl.step`) -> monitor
        (`Monitor.update`) -> respond (`Reaction.respond`: it steps the plant; a fault ends the steps) -> record.
        The objects and their methods are bound to locals once: a general step costs its calls and nothing
        around them (bench loop, row closed_loop_general)."""
        self.bar = bar = _progress(self.N, progress)
        snap_ks, snaps = sorted(self.snaps), self.snaps
        plant, react, ctrl, mon, rec, model, fast = self.plant, self.react, self.ctrl, self.mon, self.rec, \
            self.model, self.fast
        measure, desired, control, update, respond = plant.measure, react.desired, ctrl.step, mon.update, \
            react.respond
        monitor_torque, record, alarm, adapt_log = react.monitor_torque, rec.record, rec.alarm, rec.adapt
        tq, tqd, tqdd, held, pass_ref, dt, a_every = self.traj.q, self.traj.qd, self.traj.qdd, self.held, \
            self.pass_ref, self.dt, self.a_every
        a_hat = ctrl.a_hat                          # the controller's live estimate (updated in place)
        tau_cmd = getattr(ctrl, "tau_cmd", None)    # the adaptive step's clipped command (a fixed buffer)
        reacts = react.kind != "none"
        adaptive = ctrl.kind == "adaptive"
        adapt = self.adapt
        k, t0 = 0, time.perf_counter()
        while k < self.N:
            st = None
            if fast is not None and adapt:      # calm steps in one C call each (simulation.calm_steps)
                k, st = self._fast(k, min([self.N] + [j for j in snap_ks if j >= k]))
                if k >= self.N:
                    break
            qm, qdm = measure()                                                 # sense
            des = desired(k, tq, tqd, tqdd)
            if st is None:
                tau_a, tau_d, _ = control(qm, qdm, *des, adapt)                 # control
                tau_m = monitor_torque(tau_a)                                   # monitor
                hk = None if held is None else (held[k] if react.hold is None else True)
                st = update(k * dt, qm, qdm, tau_m, *des, tau_ref=tau_d if pass_ref else None, held=hk)
            else:                               # the fast loop ran step k's controller and monitor
                tau_a, tau_d, tau_m = ctrl.tau_a, ctrl.tau_d, ctrl.tau_a
            cmd = respond(k, st, qm, qdm, model, a_hat, plant,                  # respond: it steps the plant
                          tau_cmd if tau_cmd is not None else np.clip(tau_a, -self.tau_max, self.tau_max))
            if cmd is None:                     # a fault: brake for BRAKE_S
                self.fault = st.fault
                self.k_end = min(self.sc.steps, k + int(round(BRAKE_S / dt)))
                break
            alarm[k] = st.active
            if st.detected_now:
                self._detected(k, st)
            adapt = not (st.freeze or (st.alarm and reacts))
            if adaptive and st.estimate is not None:
                a_hat[:] = st.estimate              # the payload watch's estimate with the load (frozen)
            if record:                                                          # record
                rec.step(k, k * dt, qm, qdm, tau_m, *des, plant, cmd, tau_d, st.residual, ctrl.eps, st.r_mom,
                         st.noise_gain if adaptive else self.zeros, thr=st.threshold)
            adapt_log[k] = adapt
            if k in snaps:
                plant.render(snaps[k])
            if k % a_every == 0:
                rec.estimate(k * dt, a_hat)
            if bar is not None and k % 500 == 0:
                bar.update(500)
            if self.stop_on_detect and self.t_detect is not None and k + 1 >= self.N:
                break
            k += 1
        self.adapt = adapt
        self.steps_done = min(self.N, self.sc.steps)
        if self.fault is not None:
            for kb in range(k, self.k_end):
                plant.brake()
                rec.braking(kb, plant)
            self.steps_done = self.k_end
        self.wall = time.perf_counter() - t0
        if bar is not None:
            bar.close()

    def _fast(self, k, ke):
        k0 = k
        k, st = self.fast.run(k, ke)
        if self.bar is not None and k > k0:      # the 500-step ticks of the steps it took
            self.bar.update(500 * ((k - 1) // 500 - (k0 - 1) // 500))
        return k, st

    def _detected(self, k, st) -> None:
        """The detection at step k: its stamp (the end of the step), the joints over their threshold, and the
        end of the run with stop_on_detect."""
        self.t_detect = (k + 1) * self.dt
        self.alarm_joints = (np.flatnonzero(st.joints) + 1).tolist()
        if self.stop_on_detect:
            self.N = k + 1

    def result(self) -> RunResult:
        from armguard.sim.readback import true_base_params

        steps, dt, ctrl, mon, record = self.steps_done, self.dt, self.ctrl, self.mon, self.rec.record
        log = self.rec.arrays(steps)
        truth = self.plant.log
        log["contact_force"] = np.asarray(truth.link_force)[:steps] if record else None
        log["tau_ext"] = np.asarray(truth.tau_ext)[:steps] if record else None
        obstacles = {ob.name: ob.outcome() for ob in self.plant.obstacles if hasattr(ob, "outcome")}
        return RunResult(
            scenario=self.sc.name, robot=self.model.name, controller=ctrl.kind, detector=self.det_kind, dt=dt,
            t=(np.arange(steps) + 1) * dt, log=log, detected=self.t_detect is not None, t_detect=self.t_detect,
            t_contact=truth.first_contact_time(), a_hat=ctrl.a_hat.copy(),
            a_true=true_base_params(self.plant, self.model), a_log_t=np.array(self.rec.a_t),
            a_log=np.array(self.rec.a_log), obstacles=obstacles, wall_s=self.wall,
            step_us={"total": self.wall / max(steps, 1) * 1e6}, fault=self.fault, a_monitor=mon.observer_estimate,
            monitor_options=mon.opt, armed={"t_s": mon.t_armed, "by": mon.armed_by},
            fast_steps=0 if self.fast is None else self.fast.calm_steps, alarm_joints=self.alarm_joints,
            reaction=_reaction_record(self.react, dt, steps),
            setup=controller_setup(ctrl) if ctrl.kind == "adaptive" else None,
            pred_stats=tuple(float(x) for x in ctrl.pred_stats) if hasattr(ctrl, "pred_stats") else None,
            load_changes=mon.load_changes)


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
