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

from armguard.runtime.control.consistency import DEFAULT_FLOOR, InertiaFloor
from armguard.runtime.control.controllers import (
    AdaptiveController,
    PDFFController,
    default_gains,
    friction_bounds,
    normalized_gamma_inv,
    trajectory_kd,
)
from armguard.runtime.control.detectors import MomentumObserver, ThresholdRule
from armguard.runtime.control.options import PAPER_K, paper_k  # noqa: F401  (re-exported)
from armguard.runtime.scenarios.trajectory import exciting, waypoints


def _vec(v, n, default):
    if v is None:
        return np.broadcast_to(np.asarray(default, float), (n,)).copy()
    return np.broadcast_to(np.asarray(v, float), (n,)).copy()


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


def initial_estimate(sc, model, calibration=None) -> np.ndarray:
    """a_hat(0) (p_b,) from the nominal model or a file, never from the plant.

    controller.initial: 'nominal' (default) = the nominal spec's base parameters; 'calibrated' = the
    converged estimate of the calibration file; a path to a calibration JSON (its a_hat) or to a JSON list
    of p_b numbers. 'nominal_offset' multiplies the nominal values by 1 +- initial_error (random signs,
    seeded): a worse start, still without the truth. No scenario can start from the plant's parameters.
    """
    kind = {"true": "nominal", "offset": "nominal_offset"}.get(sc.controller.get("initial", "nominal"),
                                                              sc.controller.get("initial", "nominal"))
    if kind == "calibrated":
        if calibration is None or calibration.a_hat is None:
            raise ValueError("controller.initial = 'calibrated' needs a calibration file with a_hat")
        return np.array(calibration.a_hat, float)
    a = nominal_base_params(model)
    if kind == "nominal":
        return a
    if kind == "nominal_offset":
        e = sc.controller.get("initial_error", 0.5)
        signs = np.random.default_rng([sc.seed, 7]).choice([-1.0, 1.0], size=a.shape)
        return a * (1.0 + e * signs)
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


# diagnostics hook: the controllers built most recently (the held-out check reads their prediction stats)
LAST_CONTROLLERS: list = []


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
    ctrl = build_controller(sc, model, traj)
    LAST_CONTROLLERS.clear()
    return {**controller_setup(ctrl), "trajectory_q": traj.q[::500].tolist()}


def build_controller(sc, model, traj, kind=None, calibration=None, a0=None):
    kind = kind or sc.controller.get("kind", "adaptive")
    g = default_gains(model)
    c = sc.controller
    n = model.n
    lam, kp = _vec(c.get("lam"), n, g["lam"]), _vec(c.get("kp"), n, g["kp"])
    kd = _vec(c.get("kd"), n, trajectory_kd(model, traj, c.get("kd_scale", 10.0), dt=sc.control_dt))
    a0_given = a0 is not None
    if a0 is None:
        a0 = initial_estimate(sc, model, calibration)
    if kind == "pdff":
        return PDFFController(model, a0, kp, 2.0 * np.sqrt(kp), sc.control_dt)
    gi = normalized_gamma_inv(model, traj, c.get("gamma", g["gamma"]), mode=c.get("gamma_mode", "uniform"), kd=kd,
                              reg=c.get("gamma_reg", 3e-3))
    bounds = friction_bounds(model) if c.get("bounds", True) else None
    pred, gp, ls = None, None, None
    mode = c.get("composite", "ls")
    if mode not in (False, "none"):
        from armguard.runtime.control.composite import CompositeLS, FilteredPrediction, prediction_gain

        delay = sc.plant.get("sensors", {}).get("delay_steps", DEFAULT_SENSORS["delay_steps"])
        pred = FilteredPrediction(model, sc.control_dt, bandwidth=c.get("prediction_bandwidth", 10.0),
                                  delay_steps=c.get("prediction_delay", delay))
        if mode == "gradient":
            gp = prediction_gain(model, traj, c.get("prediction_gamma", 0.3), reg=c.get("prediction_reg", 1e-3))
        else:
            start_known = c.get("initial", "nominal") not in ("nominal", "nominal_offset", "true", "offset")
            ls = CompositeLS(model, traj, a0, pred.dt, kd=kd,
                             prior_frac=c.get("prior_frac", 0.02 if start_known or a0_given else 0.5),
                             noise_frac=c.get("noise_frac", 0.02), track_weight=c.get("track_weight", 0.0),
                             viscous_prior=c.get("viscous_prior", not (start_known or a0_given)),
                             # identification settles (no forgetting); a task run from an identified estimate
                             # keeps tracking a plant that changes (payload, friction): ~10 s memory
                             forgetting=c.get("forgetting", 0.1 if start_known or a0_given else 0.0))
            gi = np.ones(model.p_b)
    floor = c.get("inertia_floor", DEFAULT_FLOOR)          # 0 or false: off (consistency.InertiaFloor)
    floor = InertiaFloor(model, float(floor)) if floor and pred is not None else None
    ctrl = AdaptiveController(model, a0, lam, kd, gi, sc.control_dt, bounds=bounds,
                              tau_max=model.spec.limits()["tau_max"], prediction=pred, gamma_p=gp, ls=ls,
                              adapt_enabled=c.get("adapt", True), inertia_floor=floor)
    ctrl.a0 = np.array(a0, float)
    LAST_CONTROLLERS[:] = [ctrl]
    return ctrl


def build_detector(sc, model, kind=None, calibration=None):
    """(rule, observer or None). Without calibration, sigma = 1 and mu = 0 (thresholds in N m)."""
    kind = kind or sc.detector.get("kind", "residual")
    d = sc.detector
    n = model.n
    mu, sigma = (np.zeros(n), np.ones(n)) if calibration is None else (calibration.mu, calibration.sigma)
    k = _vec(d.get("k"), n, paper_k(n))
    pers = max(1, int(round(d.get("persistence_ms", 5.0) * 1e-3 / sc.control_dt)))
    suspect = d.get("k_suspect", 2.0) if (d.get("antimasking") or d.get("reference_lag_s")) else None
    sp = int(round(d.get("suspect_ms", d.get("persistence_ms", 5.0)) * 1e-3 / sc.control_dt))
    rule = ThresholdRule(mu, sigma, k, pers, k_suspect=suspect, suspect_persistence=sp)
    obs = MomentumObserver(model, _vec(d.get("observer_gain"), n, 50.0), sc.control_dt) if kind == "momentum" else None
    return rule, obs
