"""From a Scenario to the objects of a run: trajectory, plant, controller, detector (builders only).

Nominal model and plant are kept apart. `model` (the compiled robot spec) is the *nominal* model: the
trajectory, the gains, Gamma^-1, the initial estimate and the detector are computed from it, from the
desired trajectory and (later) from measurements only. The plant (`plant_spec`) is the nominal spec
perturbed (sim.perturb, seeded by `[plant] seed`, default sim.perturb.DEFAULT_PLANT_SEED), or a spec of
its own (`[plant] spec = "FILE.toml"`), or the nominal spec itself (`[plant] perturb = false`). Nothing
here but build_plant reads the plant.
"""

from __future__ import annotations

import numpy as np

from armguard.runtime.control.consistency import InertiaFloor
from armguard.runtime.control.controllers import (
    AdaptiveController,
    PDFFController,
    default_gains,
    friction_bounds,
    normalized_gamma_inv,
    trajectory_kd,
)
from armguard.runtime.control.detectors import MomentumObserver, ThresholdRule
from armguard.runtime.control.options import PAPER_K, ControllerOptions, DetectorOptions, paper_k  # noqa: F401
from armguard.runtime.scenarios.trajectory import exciting, waypoints


def _vec(v, n, default):
    """(n,) float: v (scalar or (n,)), or `default` when v is None."""
    return np.broadcast_to(np.asarray(default if v is None else v, float), (n,)).copy()


def trajectory_for(sc, spec, model=None, t=None, quick_check=False):
    """The scenario's desired trajectory on the control grid t (default: the whole run)."""
    tr = sc.trajectory
    if t is None:
        t = np.arange(sc.steps + 1) * sc.control_dt
        if quick_check:
            t = t[::5]
    kind = tr["kind"]
    if kind == "fourier":
        return exciting(spec, t, period=tr.get("period", 10.0), harmonics=tr.get("harmonics", 5),
                        amplitude=tr.get("amplitude", 0.6), center=tr.get("center"), seed=sc.seed,
                        candidates=tr.get("candidates", 8), model=model,
                        torque_margin=tr.get("torque_margin") if model is not None else None)
    if kind == "cup_path":
        from armguard.sim.world import default_cup_placement

        pl = default_cup_placement(spec)
        pts = [pl.q_start, pl.q_end]
        return waypoints(t, pts, tr.get("segment_time", 2.0), tr.get("dwell", 0.0), repeat=False,
                         start_delay=tr.get("start_delay", 0.5))
    return waypoints(t, tr["points"], tr.get("segment_time", 2.0), tr.get("dwell", 0.0),
                     repeat=(kind == "repeat"), start_delay=tr.get("start_delay", 0.0))


def nominal_base_params(model) -> np.ndarray:
    """(p_b,) base parameters of the nominal spec (the model's own values; never the plant's)."""
    return np.array(model.nominal_base_params, float)


def plant_spec(sc, spec):
    """The plant's RobotSpec for scenario `sc` on nominal `spec` (see the module docstring).

    A plant spec of its own must have the nominal kinematics, else InputError (exit 2)."""
    from armguard.derive.spec import load_spec
    from armguard.sim.perturb import DEFAULT_PLANT_SEED, check_same_kinematics, perturbed_spec

    pl = sc.plant
    if pl.get("spec"):
        ps = load_spec(pl["spec"])
        check_same_kinematics(spec, ps, where="plant.spec")
        return ps
    if not pl.get("perturb", True):
        return spec
    return perturbed_spec(spec, seed=pl.get("seed", DEFAULT_PLANT_SEED))


DEFAULT_SENSORS = {"counts_per_rev": 2**18, "q_noise_quanta": 0.5, "velocity": "fd", "delay_steps": 1}


def sensor_model(sc):
    """The scenario's SensorModel. Defaults (realistic): 2^18 counts/rev, position noise 0.5 quanta (std,
    before quantisation), finite-difference velocity, one-step delay. counts_per_rev = 0: no quantisation;
    q_noise (rad) overrides q_noise_quanta."""
    import math

    from armguard.sim.sensors import SensorModel

    se = sc.plant.get("sensors", {})
    counts = se.get("counts_per_rev", DEFAULT_SENSORS["counts_per_rev"])
    counts = counts or None
    if "q_noise" in se:
        qn = se["q_noise"]
    else:
        qn = se.get("q_noise_quanta", DEFAULT_SENSORS["q_noise_quanta"]) * (2 * math.pi / counts if counts else 0.0)
    return SensorModel(counts_per_rev=counts, q_noise=qn, qd_noise=se.get("qd_noise", 0.0),
                       velocity=se.get("velocity", DEFAULT_SENSORS["velocity"]),
                       delay_steps=se.get("delay_steps", DEFAULT_SENSORS["delay_steps"]), seed=sc.seed)


def build_plant(sc, spec, gui=False):
    from armguard.sim.events import ForceEvent
    from armguard.sim.friction import Friction
    from armguard.sim.plant import Plant
    from armguard.sim.urdf import Payload
    from armguard.sim.world import FreeObject, PaperCup, RigidWall, SoftObject, default_cup_placement

    pl = sc.plant
    nominal, spec = spec, plant_spec(sc, spec)
    if pl.get("friction", True):
        st = pl.get("stribeck", 0.0)
        friction = Friction.from_spec(spec, scale_v=np.asarray(pl.get("friction_scale_v", 1.0)),
                                      scale_c=np.asarray(pl.get("friction_scale_c", 1.0)),
                                      stribeck=st if st else None)
    else:
        friction = "none"
    sensors = sensor_model(sc)
    payload = None
    if "payload" in pl:
        py = pl["payload"]
        payload = Payload(mass=py["mass"], com=tuple(py.get("com", (0.0, 0.0, 0.0))),
                          inertia=tuple(py.get("inertia", (1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0))),
                          attach_time=py.get("attach_time", 0.0))
    plant = Plant(spec, control_dt=sc.control_dt, physics_substeps=pl.get("substeps", 1), friction=friction,
                  sensors=sensors, payload=payload, gui=gui)
    for i, ev in enumerate(sc.events, 1):
        plant.add(ForceEvent(link=ev["link"], magnitude=ev["magnitude"],
                             direction=tuple(ev.get("direction", (1.0, 0.0, 0.0))),
                             point=tuple(ev.get("point", (0.0, 0.0, 0.0))), start=ev["start"],
                             duration=ev.get("duration", 0.1), shape=ev["shape"], hold=ev.get("hold", 0.0),
                             name=f"event{i}"))
    for i, ob in enumerate(sc.obstacles, 1):
        kind = ob["kind"]
        kw = {k: ob[k] for k in ("crush_force", "stiffness", "collapse") if k in ob}
        if kind == "cup":
            if "position" in ob:
                thing = PaperCup(position=tuple(ob["position"]), stand_top=ob["stand_top"], name=f"cup{i}", **kw)
            else:       # world geometry from the kinematics, which the plant shares with the nominal spec
                thing = default_cup_placement(nominal).cup(name=f"cup{i}", **kw)
        elif kind == "wall":
            thing = RigidWall(center=tuple(ob["center"]), half_extents=tuple(ob["half_extents"]), name=f"wall{i}")
        elif kind == "free":
            thing = FreeObject.body_region(ob.get("region", "hand"), ob["center"],
                                           tuple(ob.get("half_extents", (0.05,) * 3)), name=f"free{i}",
                                           mass=ob.get("mass"))
            if "stiffness" in ob:
                thing.stiffness = float(ob["stiffness"])
        elif "region" in ob:
            thing = SoftObject.body_region(ob["region"], ob["center"], tuple(ob.get("half_extents", (0.05,) * 3)),
                                           name=f"soft{i}")
        else:
            thing = SoftObject(center=tuple(ob["center"]), half_extents=tuple(ob["half_extents"]),
                               stiffness=ob.get("stiffness", 25e3), name=f"soft{i}")
        plant.add(thing)
    return plant


def initial_estimate(opts: ControllerOptions, model, seed: int = 0, calibration=None) -> np.ndarray:
    """a_hat(0) (p_b,) from the nominal model or a file, never from the plant.

    opts.initial: 'nominal' (default) = the nominal spec's base parameters; 'calibrated' = the converged
    estimate of the calibration file; a path to a calibration JSON (its a_hat) or to a JSON list of p_b
    numbers. 'nominal_offset' multiplies the nominal values by 1 +- initial_error (random signs, seeded by
    `seed`): a worse start, still without the truth. No scenario can start from the plant's parameters.
    """
    kind = opts.initial_kind
    if kind == "calibrated":
        if calibration is None or calibration.a_hat is None:
            raise ValueError("controller.initial = 'calibrated' needs a calibration file with a_hat")
        return np.array(calibration.a_hat, float)
    a = nominal_base_params(model)
    if kind == "nominal":
        return a
    if kind == "nominal_offset":
        signs = np.random.default_rng([seed, 7]).choice([-1.0, 1.0], size=a.shape)
        return a * (1.0 + opts.initial_error * signs)
    return initial_from_file(kind, model, where="controller.initial")


def initial_from_file(path, model, where="controller.initial") -> np.ndarray:
    """a_hat(0) from a JSON file: a calibration/identification file with "a_hat", or a bare list (p_b,)."""
    import json
    from pathlib import Path

    from armguard.errors import InputError

    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except OSError as e:
        raise InputError(p, where, f"cannot read the initial estimate: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(p, where, f"not valid JSON: {e}") from None
    if isinstance(data, dict):
        data = data.get("a_hat")
    if not isinstance(data, list) or len(data) != model.p_b or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x) for x in data):
        raise InputError(p, where, f"needs a_hat: a list of {model.p_b} finite base parameters of {model.name}")
    return np.array(data, float)


def controller_setup(ctrl) -> dict:
    """What the method was given, as used: a0 (p_b,), kd, lam (n,), gamma_inv (p_b,) or (p_b, p_b)."""
    b = ctrl.inputs
    gi = ctrl.gamma_matrix if getattr(ctrl, "gamma_matrix", None) is not None else b.gamma_inv
    out = {"a0": ctrl.a0.tolist(), "kd": b.kd.tolist(), "lam": b.lam.tolist(), "gamma_inv": np.asarray(gi).tolist()}
    if getattr(ctrl, "ls", None) is not None:
        out["composite"] = {"kind": "ls", "P0_diag": np.diag(ctrl.ls.P0).tolist(),
                            "sigma_e_Nm": ctrl.ls.sigma_e.tolist(), "forgetting_per_s": ctrl.ls.beta,
                            "bandwidth_rad_s": ctrl.prediction.f}
    return out


def setup_of(sc, model) -> dict:
    """The setup of scenario `sc` (trajectory, gains, Gamma, a0) without building the plant."""
    traj = trajectory_for(sc, model.spec, model=model)
    return {**controller_setup(controller_for(sc, model, traj)), "trajectory_q": traj.q[::500].tolist()}


def sensor_delay(sc) -> int:
    """The scenario's sensor delay in control steps ([plant.sensors] delay_steps)."""
    return sc.plant.get("sensors", {}).get("delay_steps", DEFAULT_SENSORS["delay_steps"])


def controller_for(sc, model, traj, kind=None, calibration=None, a0=None):
    """The controller of scenario `sc`: `build_controller` on its [controller] options, period, seed and
    sensor delay."""
    return build_controller(sc.controller, model, traj, sc.control_dt, seed=sc.seed, delay_steps=sensor_delay(sc),
                            kind=kind, calibration=calibration, a0=a0)


def build_controller(c: ControllerOptions, model, traj, dt: float, seed: int = 0,
                     delay_steps: int = DEFAULT_SENSORS["delay_steps"], kind=None,
                     calibration=None, a0=None):
    """The controller of options `c` on the nominal model and desired trajectory `traj` at period dt (s).

    seed: the nominal_offset signs; delay_steps: the sensor delay (the prediction's default); kind overrides
    c.kind; a0 (p_b,) overrides the initial estimate (then the composite law starts as from a known estimate)."""
    kind = kind or c.kind
    g = default_gains(model)
    n = model.n
    lam, kp = _vec(c.lam, n, g["lam"]), _vec(c.kp, n, g["kp"])
    kd = _vec(c.kd, n, trajectory_kd(model, traj, c.kd_scale, dt=dt) if c.kd is None else None)
    known = c.start_known or a0 is not None
    if a0 is None:
        a0 = initial_estimate(c, model, seed, calibration)
    if kind == "pdff":
        return PDFFController(model, a0, kp, 2.0 * np.sqrt(kp), dt)
    gi = normalized_gamma_inv(model, traj, g["gamma"] if c.gamma is None else c.gamma, mode=c.gamma_mode, kd=kd,
                              reg=c.gamma_reg)
    bounds = friction_bounds(model) if c.bounds else None
    pred, gp, ls = None, None, None
    if c.composite not in (False, "none"):
        from armguard.runtime.control.composite import CompositeLS, FilteredPrediction, prediction_gain

        pred = FilteredPrediction(model, dt, bandwidth=c.prediction_bandwidth,
                                  delay_steps=delay_steps if c.prediction_delay is None else c.prediction_delay)
        if c.composite == "gradient":
            gp = prediction_gain(model, traj, c.prediction_gamma, reg=c.prediction_reg)
        else:
            # identification settles (no forgetting); a task run from an identified estimate keeps tracking a
            # plant that changes (payload, friction): ~10 s memory
            ls = CompositeLS(model, traj, a0, pred.dt, kd=kd,
                             prior_frac=(0.02 if known else 0.5) if c.prior_frac is None else c.prior_frac,
                             noise_frac=c.noise_frac, track_weight=c.track_weight,
                             viscous_prior=(not known) if c.viscous_prior is None else c.viscous_prior,
                             forgetting=(0.1 if known else 0.0) if c.forgetting is None else c.forgetting)
            gi = np.ones(model.p_b)
    floor = InertiaFloor(model, float(c.inertia_floor)) if c.inertia_floor and pred is not None else None
    ctrl = AdaptiveController(model, a0, lam, kd, gi, dt, bounds=bounds, tau_max=model.spec.limits()["tau_max"],
                              prediction=pred, gamma_p=gp, ls=ls, adapt_enabled=c.adapt, inertia_floor=floor)
    ctrl.a0 = np.array(a0, float)
    return ctrl


def build_detector(d: DetectorOptions, model, dt: float, kind=None, calibration=None):
    """(rule, observer or None) of options `d` at period dt (s). Without calibration, sigma = 1 and mu = 0
    (thresholds in N m)."""
    kind = kind or d.kind
    n = model.n
    mu, sigma = (np.zeros(n), np.ones(n)) if calibration is None else (calibration.mu, calibration.sigma)
    o = d.monitor_options(dt, n, kind)
    rule = ThresholdRule(mu, sigma, _vec(o.k, n, None), int(round(o.persistence_s / dt)), k_suspect=o.k_suspect,
                         suspect_persistence=int(round(o.suspect_s / dt)))
    obs = MomentumObserver(model, d.observer_gain_vector(n), dt) if kind == "momentum" else None
    return rule, obs
