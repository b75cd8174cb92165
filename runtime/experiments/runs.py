"""The paper's experiments, re-made in simulation: identification, calibration, Tables I-II, paper cup.

Order as in the paper (sec. IV): the adaptive controller first identifies the parameters on an exciting
trajectory (eq. 6-9); the residual's mu, sigma are then calibrated in collision-free runs of the task
(Table I, Fig. 4); PD+FF uses the identified parameters as constants (eq. 18-19, Table II); finally the
task is run against the cup without and with detection (Fig. 8-9).
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.calibration import Calibration, calibrate
from armguard.runtime.control.thresholds import calibration_from_segments
from armguard.runtime.model import load_model
from armguard.runtime.scenarios.scenario import load_scenario
from armguard.runtime.simulation.loop import simulate


def identify(robot="arm3", duration=60.0, seed=0, model=None, progress=False, plant_seed=None):
    """Adaptive identification on the 'identify' scenario (from the nominal model, against the default
    perturbed plant -- or the one of `plant_seed` --, realistic sensors); returns the RunResult (a_hat, a_log,
    a_true read back)."""
    sc = load_scenario("identify", robot_override=robot).replace(duration=duration, seed=seed)
    if plant_seed is not None:
        sc = sc.replace(plant={"seed": int(plant_seed)})
    return simulate(sc, model=model, progress=progress, record=False)


def calibration_runs(sc, model, a_hat, detector="residual", controller="adaptive", repeats=3, skip=0.2,
                     seed0=100, return_gain=False):
    """Collision-free runs of scenario `sc` (obstacles and events removed) from a_hat.

    Returns (residual samples (N, n), final a_hat) and, with return_gain, the mean noise gain
    K_D + Lambda diag H^(q) (n,) over the samples (None for PD+FF).
    """
    free = sc.replace(obstacles=(), events=())
    chunks, gains, a = [], [], np.array(a_hat, float)
    for k in range(repeats):
        # no detector in the loop (an uncalibrated one could fire and stop the arm); the momentum
        # observer, when that is what is calibrated, runs alongside on the same identified model
        r = simulate(free.replace(seed=seed0 + k), model=model, a0=a, detector="none", controller=controller,
                     record_momentum=(detector == "momentum"))
        keep = r.t > skip
        if "noise_gain" in r.log:
            gains.append(r.log["noise_gain"][keep])
        chunks.append(r.log["r_mom" if detector == "momentum" else "r"][keep])
        if controller == "adaptive":
            a = r.a_hat
    gain = np.vstack(gains).mean(axis=0) if gains else None
    return (np.vstack(chunks), a, gain) if return_gain else (np.vstack(chunks), a)


def _band(run, model, qd_des, structure) -> np.ndarray:
    """(N, n) N m the friction band of a run (detectors.reversal_band with the rule's structure), from its Fc^ log
    (zero-order hold), the desired and the measured velocity; zeros when the structure has no band."""
    from armguard.runtime.control.detectors import reversal_band
    from armguard.runtime.control.thresholds import band_options

    N = len(run.t)
    if not structure["reversal_band"]:
        return np.zeros((N, model.n))
    fc_idx = [model.base_param_names.index(f"Fc{i + 1}") for i in range(model.n)]
    step = max(int(round((run.a_log_t[1] - run.a_log_t[0]) / run.dt)), 1) if len(run.a_log_t) > 1 else 1
    k = np.minimum(np.arange(N) // step, len(run.a_log) - 1)
    qd_meas = run.log.get("qd_meas")
    return reversal_band(run.a_log[k][:, fc_idx], np.asarray(qd_des)[:N],
                         qd_meas=None if qd_meas is None else np.asarray(qd_meas)[:N], **band_options(structure))


def calibration_segments(sc, model, a_hat, detectors=("residual", "momentum", "id"), repeats=3, skip=0.2,
                         seed0=100, structure=None, starts=None):
    """Collision-free runs of `sc` (obstacles, events removed; adaptive from a_hat, which each run hands on) with
    the rule's prefilter: {detector: [(r (N, n), band (N, n)), ...]} after `skip` s, the final a_hat, the mean
    noise gain (n,) and the step (s). The residual and the observer's come from the loop (the monitor with its
    rule off), `id`'s from the logged measurements on the run's starting estimate (bench.residuals). starts: a
    dict filled with {detector: [(r, band), ...]} of the runs' first START_S s from their first sample (the
    transients the arming criterion is chosen from, control.arming_choice)."""
    from armguard.runtime.bench.residuals import logged_residual
    from armguard.runtime.control.arming_choice import START_S
    from armguard.runtime.control.thresholds import STRUCTURE
    from armguard.runtime.scenarios.build import trajectory_for

    st = dict(STRUCTURE if structure is None else structure)
    det = {"kind": "none", "prefilter_ms": (st["prefilter_s"] or 0.0) * 1e3, "observer_gain": st["observer_gain"]}
    free = sc.replace(obstacles=(), events=(), detector=det)
    segs = {d: [] for d in detectors}
    gains, a = [], np.array(a_hat, float)
    for k in range(repeats):
        run_sc = free.replace(seed=seed0 + k)
        r = simulate(run_sc, model=model, a0=a, detector="none", record_momentum=True,
                     momentum_gain=st["observer_gain"], a_log_every=0.01)
        keep = r.t > skip
        full = _band(r, model, trajectory_for(run_sc, model.spec, model=model).qd, st)
        band = full[keep]
        head = r.t < r.t[0] + START_S
        if "noise_gain" in r.log:
            gains.append(r.log["noise_gain"][keep])
        for d in detectors:
            if d == "id":
                x = logged_residual(r, model, a, detector="id", id_bandwidth=st["id_bandwidth"],
                                    prefilter_s=st["prefilter_s"])
            else:
                x = r.log["r_mom" if d == "momentum" else "r"]
            segs[d].append((x[keep], band))
            if starts is not None:
                starts.setdefault(d, []).append((np.asarray(x)[head], full[head]))
        a = r.a_hat
    gain = np.vstack(gains).mean(axis=0) if gains else None
    return segs, a, gain, sc.control_dt


def calibrate_rule(sc, model, a_hat, detector="residual", repeats=3, rate_per_h=None, detectors=None,
                   **fields) -> Calibration:
    """A format-2 Calibration of `detector` (with sections for `detectors`, default all three) from
    calibration_segments: mu, sigma and the rule (thresholds.choose_rule) at rate_per_h false alarms per hour."""
    from armguard.runtime.control.thresholds import DEFAULT_RATE_PER_H

    rate = DEFAULT_RATE_PER_H if rate_per_h is None else rate_per_h
    dets = tuple(dict.fromkeys((detector,) + tuple(detectors or ("residual", "momentum", "id"))))
    starts = {}
    segs, a_end, gain, dt = calibration_segments(sc, model, a_hat, dets, repeats, starts=starts)
    return calibration_from_segments(segs, detector, model, a_end, dt, rate, gain, starts=starts, scenario=sc.name,
                                     controller="adaptive", **fields)


def calibrate_scenario(sc, model, a_hat, detector="residual", controller="adaptive", repeats=3) -> Calibration:
    r, a_end, gain = calibration_runs(sc, model, a_hat, detector=detector, controller=controller,
                                      repeats=repeats, return_gain=True)
    return calibrate(r, model.name, detector, a_end if controller == "adaptive" else a_hat,
                     model.base_param_names, skip_s=0.2, scenario=sc.name, noise_gain=gain)


TABLE_CHANGE = {"friction_scale_v": 1.3, "friction_scale_c": 1.3,
                "payload": {"mass": 1.0, "com": [-0.05, 0.0, 0.0], "attach_time": 0.0}}


def residual_table(sc, model, a_hat, duration=40.0, measure_after=24.0, change=TABLE_CHANGE, seed=5,
                   samples=None) -> dict:
    """Tables I-II analogue: per-joint mean and sigma of eps, adaptive vs PD+FF with constant a_hat.

    Both start from the identified a_hat and repeat a periodic motion of all joints (a Fourier trajectory,
    period 8 s, 40 % of the range; seed differs from identification) on a plant whose friction and payload
    differ from identification time (`change`: 30 % more friction, 1 kg at the tip), the paper's
    explanation of Table II's bias. Statistics over t > measure_after (after 3 periods).
    """
    task = sc.replace(obstacles=(), events=(), duration=duration, seed=seed, plant=dict(change),
                      trajectory={"kind": "fourier", "period": 8.0, "amplitude": 0.4, "candidates": 1})
    out = {"plant_change": change, "measured_after_s": measure_after, "task": "fourier, period 8 s, 40 %"}
    for ctrl in ("adaptive", "pdff"):
        r = simulate(task, model=model, a0=np.array(a_hat, float), detector="none", controller=ctrl)
        e = r.log["eps"][r.t > measure_after]
        if samples is not None:
            samples[ctrl] = e
        mu, sd = e.mean(axis=0), e.std(axis=0, ddof=1)
        out[ctrl] = {"mean_Nm": mu.tolist(), "sigma_Nm": sd.tolist(),
                     "abs_mean_over_sigma": (np.abs(mu) / sd).tolist(), "samples": int(len(e))}
    return out


def cup_experiment(robot="arm3", identify_s=60.0, progress=False, model=None, seed=0, snapshot_dir=None,
                   plant_seed=None, table=True):
    """The demo: identify, calibrate on the cup task without the cup, then run with the cup twice.

    plant_seed: the plant (the nominal spec perturbed, sim/perturb.py; None: the default seed), the same for
    identification, calibration and the cup runs. table: also the Tables I-II analogue (80 s of simulation).
    Returns (summary dict, {'without': RunResult, 'with': RunResult, 'identify': RunResult}, calibration).
    """
    model = model or load_model(robot)
    ident = identify(robot, duration=identify_s, seed=seed, model=model, progress=progress, plant_seed=plant_seed)
    sc = load_scenario("cup", robot_override=robot)
    if plant_seed is not None:
        sc = sc.replace(plant={"seed": int(plant_seed)})
    cal = calibrate_scenario(sc, model, ident.a_hat)
    eps_samples = {}
    runs = {"identify": ident, "table_eps": eps_samples}
    def snaps(tag):
        if snapshot_dir is None:
            return ()
        return ((1.5, f"{snapshot_dir}/{tag}_before_contact.png"), (sc.duration, f"{snapshot_dir}/{tag}_after.png"))

    runs["without"] = simulate(sc, model=model, calibration=cal, detector="none", snapshots=snaps("without"))
    runs["with"] = simulate(sc, model=model, calibration=cal, detector="residual", snapshots=snaps("with"))
    wo, wi = runs["without"].obstacles.get("cup1", {}), runs["with"].obstacles.get("cup1", {})
    err = np.linalg.norm(ident.a_hat - ident.a_true) / np.linalg.norm(ident.a_true)
    summary = {
        "robot": robot,
        "plant_seed": plant_seed,
        "without_detection": {"cup_crushed": bool(wo.get("crushed")), "peak_contact_force_N": wo.get("peak_force"),
                              "cup_displacement_m": wo.get("displacement"), "t_contact_s": runs["without"].t_contact},
        "with_detection": {"cup_crushed": bool(wi.get("crushed")), "detected": runs["with"].detected,
                           "delay_ms": runs["with"].delay_ms, "peak_contact_force_N": wi.get("peak_force"),
                           "cup_displacement_m": wi.get("displacement"),
                           "t_contact_s": runs["with"].t_contact, "t_detect_s": runs["with"].t_detect},
        "crush_force_N": wo.get("crush_force"),
        "thresholds_Nm": (np.array(cal.sigma) * np.array(sc.detector.k)).tolist(),
        "calibration": {"mu_Nm": list(cal.mu), "sigma_Nm": list(cal.sigma), "samples": cal.samples},
        "identification": {"duration_s": identify_s, "relative_error_final": float(err)},
    }
    if table:
        summary["residual_table"] = residual_table(sc, model, np.array(cal.a_hat), samples=eps_samples)
    return summary, runs, cal


def payload_experiment(model, a_hat, mass=1.5, attach=8.0, duration=30.0, settle=10.0, seed=7,
                       detector=None) -> dict:
    """The paper's claim 'the method works even if the robot carries an unknown object' (sec. V).

    Calibrate on the free task (Fourier, period 8 s, 40 %, encoder quantization), then run it with an
    unknown payload attached to the last link at t = attach. Reports the residual (eq. 10-11) deviation
    right after the attach, and whether the threshold rule fires after re-convergence (t > attach + settle).
    """
    sc = load_scenario("cup", robot_override=model.name).replace(
        obstacles=(), events=(), duration=duration, seed=seed,
        trajectory={"kind": "fourier", "period": 8.0, "amplitude": 0.4, "candidates": 1},
        detector=detector or {})
    cal = calibrate_scenario(sc, model, a_hat, repeats=1)
    run = sc.replace(plant={"payload": {"mass": mass, "com": [-0.05, 0.0, 0.0], "attach_time": attach}})
    r = simulate(run.replace(reaction={"kind": "none"}), model=model, a0=np.array(cal.a_hat), calibration=cal,
                 detector="residual")
    z = (r.log["r"] - np.array(cal.mu)) / np.array(cal.sigma)
    alarm = r.log["alarm"]
    after = r.t > attach + settle
    return {"mass_kg": mass, "attach_s": attach, "settle_s": settle,
            "max_abs_z_first_second_after_attach": np.abs(z[(r.t > attach) & (r.t < attach + 1)]).max(axis=0).tolist(),
            "alarm_before_attach": bool(alarm[r.t < attach].any()),
            "alarm_after_reconvergence": bool(alarm[after].any()),
            "alarm_episodes_after": int((np.diff(alarm[after].astype(int)) == 1).sum() + int(alarm[after][:1].any())),
            "alarm_times_after_s": r.t[after][np.flatnonzero(np.diff(np.r_[0, alarm[after].astype(int)]) == 1)]
            .round(3).tolist()[:20],
            "alarm_at_attach": bool(alarm[(r.t >= attach) & (r.t < attach + settle)].any()),
            "mean_over_sigma_after": (np.abs(z[after].mean(axis=0))).tolist()}
