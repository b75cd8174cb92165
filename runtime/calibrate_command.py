"""`armguard calibrate`: identify the arm from the nominal model, then let collision-free data choose the rule
(runtime/control/thresholds.py), or calibrate on a recorded free log (runtime/logs/calibrate.py). The file is
written by Calibration.save (temp file + rename) and replaces an existing file only if it is a thresholds file.
"""

from __future__ import annotations

import numpy as np

from armguard.console import LOG, fixed, kv_table, num, progress_enabled
from armguard.errors import InputError
from armguard.runtime.control.thresholds import STRUCTURE, check_payload_kg, with_payload

LATER_CHANGES = ("payload", "friction_scale_v", "friction_scale_c", "stribeck")


def calibration_view(sc, plant=None):
    """The scenario as calibration may see it: the plant as it is now (no later payload, no friction change)."""
    import dataclasses

    pl = {k: v for k, v in sc.plant.items() if k not in LATER_CHANGES}
    if plant:
        pl["spec"] = str(plant)
    return dataclasses.replace(sc, plant=pl)


def plant_arg(args, model):
    """--plant, checked to have the robot's kinematics (None without it)."""
    if not getattr(args, "plant", None):
        return None
    from armguard.derive.spec import load_spec
    from armguard.sim.perturb import check_same_kinematics

    check_same_kinematics(model.spec, load_spec(args.plant), where="--plant")
    return args.plant


MIN_CALIBRATION_S = 5.0     # s of calibration data asked for up front (the tail fit needs >= 4 blocks of 1 s)


def _cmd_calibrate(args) -> int:
    import dataclasses

    from armguard.runtime.experiments.adaptive_identification import identification_scenario, identify_robot, plant_of
    from armguard.runtime.experiments.runs import calibrate_rule
    from armguard.runtime.model import load_model
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.validate import check_out_file, is_thresholds_file

    # written by Calibration.save (temp file + rename); an existing file only if it is a thresholds file
    out = check_out_file(args.out, "--out", replaces=is_thresholds_file, what="an armguard thresholds file")
    rate = _rate_arg(args)
    payload = _payload_arg(args)
    watch = check_payload_kg(getattr(args, "payload_watch", None), field="--payload-watch")
    robot = args.robot_opt or args.robot
    if robot is None:
        raise InputError("<command line>", "robot", "name the robot (positional or --robot)")
    if args.log:
        from armguard.runtime.logs.calibrate import cmd_calibrate_log

        return cmd_calibrate_log(args, load_model(robot), out, rate)
    model = load_model(robot)
    plant = plant_arg(args, model)
    sc = load_scenario(args.scenario, robot_override=model.name) if args.scenario else None
    if sc is None and args.repeats * (args.calibrate_s - 1.0) < MIN_CALIBRATION_S:
        raise InputError("<command line>", "--calibrate-s", f"{args.repeats} run(s) of {args.calibrate_s:g} s give "
                         f"less than {MIN_CALIBRATION_S:g} s of collision-free data after the arming transients; "
                         "the tail fit needs at least 4 blocks of 1 s (raise --calibrate-s or --repeats)")
    LOG.info(f"calibrate {model.name}: identification on {args.identify:g} s of exciting motion, then "
             f"{args.repeats} collision-free calibration runs ...")
    named = plant_of(sc) if sc is not None else {}            # the plant the scenario names (spec, seed)
    res, ident, setup = identify_robot(model, duration=args.identify, plant_spec=plant, progress=progress_enabled(),
                                       plant=named)
    if not ident["converged"]:
        LOG.error(f"identification of {model.name} did not converge after {args.identify:g} s: "
                  + "; ".join(ident["reasons"]) + f". No thresholds written to {args.out}.")
        return 3
    if sc is None:
        sc = identification_scenario(model.name, duration=args.calibrate_s, seed=100, plant_spec=plant, plant=named)
    sc = calibration_view(sc, plant)
    main, dets = _detectors_arg(args.detector)
    try:
        cal = calibrate_rule(sc, model, ident["a_hat"], detector=main, detectors=dets, repeats=args.repeats,
                             rate_per_h=rate, source=f"{args.repeats} collision-free runs of '{sc.name}' (simulated)",
                             params_source=f"identified on {args.identify:g} s of the identify motion")
    except ValueError as e:                    # too little collision-free data for the tail fit
        raise InputError(args.scenario or "<command line>", "--scenario" if args.scenario else "--calibrate-s",
                         f"{e} (make the calibration runs longer)") from None
    cal = dataclasses.replace(cal, setup=setup, identification={k: v for k, v in ident.items() if k != "a_hat"},
                              controller="adaptive")
    cal = with_payload(cal, payload, watch)
    cal.save(out)
    LOG.info(calibrate_table(model, sc.name, args.identify, ident, cal, args.out))
    return 0


def _rate_arg(args) -> float:
    r = args.false_alarm_rate
    if not (np.isfinite(r) and 0.0 < r <= 3600.0):
        raise InputError("<command line>", "--false-alarm-rate", f"must be a rate per hour in (0, 3600], got {r}")
    return float(r)


def _payload_arg(args) -> float | None:
    return check_payload_kg(getattr(args, "payload", None))


def _detectors_arg(det: str):
    """(the file's detector, the detectors it holds) for --detector D or all."""
    if det == "all":
        return "residual", ("residual", "momentum", "id")
    return det, (det,)


def calibrate_table(model, scenario, identify_s, ident, cal, out) -> str:
    """The result of `armguard calibrate`: identification figures, then mu / sigma per joint."""
    head = kv_table([
        ("identification", fixed(identify_s, 0), "s of exciting motion (Slotine-Li adaptive)"),
        ("held-out residual", fixed(100 * ident["heldout_prediction_residual"], 2), "%"),
        ("drift", num(ident["drift_rate_per_s"], 2), "1/s"),
        ("plant", ident.get("plant"), ""),
        ("error vs plant", fixed(100 * ident["relative_error_vs_plant"], 2), "% (report only: the method never "
                                                                               "sees the plant)"),
        ("calibrated on", f"'{scenario}'", f"({cal.samples} samples)"),
        ("written to", str(out), "")], f"calibrated {model.name}")
    from armguard.runtime.control.thresholds import levels_table

    return head + "\n" + levels_table(cal)


def add_calibrate_command(sub) -> None:
    from armguard.validate import arg_count, arg_run_seconds, arg_seconds

    p = sub.add_parser("calibrate", help="identify, then calibrate the rule on collision-free runs or a free log "
                                         "(exit 3 if identification does not converge)")
    p.add_argument("robot", nargs="?", help="shipped robot or spec path")
    p.add_argument("--robot", dest="robot_opt", help="the same, as an option (with --log)")
    p.add_argument("--log", help="calibrate on this collision-free log of the arm (CSV/NPZ; no simulation)")
    p.add_argument("--params", help="with --log: base parameters JSON (armguard identify; default: nominal spec)")
    p.add_argument("--false-alarm-rate", type=float, default=0.1, metavar="PER_HOUR",
                   help="false alarms per hour the thresholds aim at (default 0.1)")
    p.add_argument("--scenario", help="task to calibrate on (default: exciting motion of the robot)")
    p.add_argument("--plant", help="plant spec TOML (same kinematics as the robot)")
    p.add_argument("--calibrate-s", type=arg_run_seconds, default=20.0, help="length of each calibration run "
                                                                            "without --scenario, s (default 20)")
    p.add_argument("--out", required=True, help="thresholds JSON to write (an existing file is replaced only if it "
                                                "is a thresholds file)")
    p.add_argument("--detector", choices=["residual", "momentum", "id", "all"], default="all",
                   help="detector(s) to calibrate (default all: the file holds residual, momentum and id)")
    p.add_argument("--identify", type=arg_seconds, default=60.0, help="identification time, s (default 60)")
    p.add_argument("--repeats", type=arg_count, default=6, help="calibration runs (default 6)")
    p.add_argument("--payload", type=float, default=None, metavar="KG",
                   help="payload allowance: the thresholds tolerate the torque of a payload this heavy at the tool "
                        f"(default {STRUCTURE['payload_kg']:g} kg; 0: off; docs/calibration.md)")
    p.add_argument("--payload-watch", type=float, default=None, metavar="KG",
                   help="the payload watch's bound: a detection that a load this heavy at the tool explains is "
                        f"followed as a load change (default {STRUCTURE['payload_watch_kg']:g} kg; 0: off; "
                        "docs/calibration.md)")
    p.set_defaults(func=_cmd_calibrate)
