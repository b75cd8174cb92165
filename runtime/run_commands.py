"""Run-time subcommands of `armguard`: run, params, demo (calibrate: runtime/calibrate_command.py).

`run` checks --out before simulating (a folder of its own, writable, not another tool's folder) and takes a
lock on it (`.<out>.lock` beside it: a second run into the same folder is refused, exit 2). The results are
written into a staging folder that replaces --out in one step at the end (armguard.fileio.staged_dir), so a
killed or failed run leaves the previous run's complete folder, never a mix of two runs.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from armguard.console import LOG, fixed, grid_table, kv_table, num, progress_enabled
from armguard.errors import InputError
from armguard.fileio import atomic_write, write_json
from armguard.runtime.calibrate_command import add_calibrate_command, plant_arg


def _save_npz(path: Path, **arrays):
    """Uncompressed: deflating a run's float logs saves a third of the size and cost most of a short run's
    output time (20 s arm3: 0.20 s per file against 0.01 s, 5.2 against 8.1 MB; measured)."""
    atomic_write(path, lambda tmp: np.savez(tmp, **arrays), suffix=".npz")


def run_summary(res, model, calibration=None) -> dict:
    eps = res.log.get("r")
    rel = float(np.linalg.norm(res.a_hat - res.a_true) / np.linalg.norm(res.a_true))
    out = {"scenario": res.scenario, "robot": res.robot, "controller": res.controller, "detector": res.detector,
           "duration_s": float(res.t[-1]) if len(res.t) else 0.0, "detected": res.detected,
           "t_detect_s": res.t_detect, "t_contact_s": res.t_contact, "delay_ms": res.delay_ms,
           "obstacles": res.obstacles, "param_relative_error": rel, "wall_s": res.wall_s,
           "us_per_step": res.step_us.get("total"),
           "base_param_names": model.base_param_names, "a_hat": res.a_hat.tolist(),
           "a_true_readback": res.a_true.tolist(), "fault": getattr(res, "fault", None),
           "armed": getattr(res, "armed", None)}
    out.update(alarm_report(res))
    if eps is not None and len(eps):
        out["residual_mean_Nm"] = eps.mean(axis=0).tolist()
        out["residual_sigma_Nm"] = eps.std(axis=0, ddof=1).tolist()
    if res.log.get("contact_force") is not None and len(res.log["contact_force"]):
        out["peak_contact_force_N"] = float(np.asarray(res.log["contact_force"]).max())
    if calibration is not None and res.detector != "none":
        out["levels"] = levels_summary(res, calibration.for_detector(res.detector))
    return out


def alarm_report(res) -> dict:
    """summary.json's alarm fields: false_alarm (the rule fired at or before the first contact, or with none),
    alarm_joints (1-based, the joints over their threshold when it fired) and reaction {kind, delay_ms, t_s}."""
    fa = bool(getattr(res, "false_alarm", False))
    joints = getattr(res, "alarm_joints", None)
    return {"false_alarm": fa, "alarm_joints": None if not res.detected else joints,
            "reaction": getattr(res, "reaction", None), "load_changes": getattr(res, "load_changes", None) or []}


def _loads_row(changes) -> str | None:
    """The payload watch's followed load changes: "2: 1.00 kg at 60.010 s, ..." (None: none)."""
    if not changes:
        return None
    shown = ", ".join(f"{c['mass_kg']:+.2f} kg at {c['t_start_s']:.3f} s" for c in changes[:3])
    return f"{len(changes)}: {shown}" + (", ..." if len(changes) > 3 else "")


def _joints(js) -> str:
    if not js:
        return ""
    return f" on joint{'s' if len(js) > 1 else ''} " + ", ".join(str(j) for j in js)


def _detected_row(s: dict) -> str:
    if not s["detected"]:
        return "no"
    at = f"{s['t_detect_s']:.3f} s{_joints(s.get('alarm_joints'))}"
    if s.get("false_alarm"):
        return f"FALSE ALARM at {at} ({'before the first contact' if s['t_contact_s'] is not None else 'no contact'})"
    return f"yes at {at}"


def _reaction_row(s: dict):
    r = s.get("reaction")
    if not r or not s["detected"]:
        return None
    if r["kind"] == "none":
        return "none (the run went on tracking)"
    if r.get("t_s") is None:
        return f"{r['kind']}: not engaged" + (" (a fault braked the arm first)" if s.get("fault") else "")
    return f"{r['kind']} at {r['t_s']:.3f} s" + (f" ({fixed(r['delay_ms'], 0)} ms after the alarm)"
                                                 if r.get("delay_ms") else "")


def levels_summary(res, cal) -> dict:
    """The two levels of a run: the collision level (latched; detected, t_detect) and the contact level's
    episodes (recomputed from the logged residual and threshold: contact_level.contact_holds)."""
    from armguard.runtime.control.contact_level import contact_holds, contact_summary

    o = res.monitor_options
    k = np.broadcast_to(np.asarray(o.k, float), (len(cal.mu),))
    lv = {"collision": {"k": k.tolist(), "latched": True, "detected": res.detected, "t_s": res.t_detect}}
    if o.k_contact is None or res.log.get("threshold") is None:
        return lv
    kc = np.broadcast_to(np.asarray(o.k_contact, float), k.shape)
    thr = np.nan_to_num(np.asarray(res.log["threshold"], float), nan=np.inf)
    armed = (res.armed or {}).get("t_s")
    holds = contact_holds(res.t, res.log["r"], thr, cal.mu, np.asarray(cal.sigma), k, kc, o.persistence_s,
                          armed_from=np.inf if armed is None else armed + res.dt)
    lv["contact"] = {"k": kc.tolist(), **contact_summary(res.t, holds)}
    return lv


def run_table(s: dict, out) -> str:
    """The result of `armguard run` as an aligned table (from its summary.json dict)."""
    wall = s.get("wall_s")
    rt = s["duration_s"] / wall if wall else None
    rows = [("simulated", fixed(s["duration_s"], 2), "s"),
            ("wall time (loop)", fixed(wall, 2), "s" + (f"  ({num(rt, 3)}x real time)" if rt else "")),
            ("time per step", fixed(s.get("us_per_step"), 1), "us"),
            ("contact", fixed(s["t_contact_s"], 3) if s["t_contact_s"] is not None else "none", "s"
             if s["t_contact_s"] is not None else ""),
            ("detected", _detected_row(s), ""),
            ("delay after contact", fixed(s["delay_ms"], 1) if s["delay_ms"] is not None else None, "ms"),
            ("reaction", _reaction_row(s), ""),
            ("load changes followed", _loads_row(s.get("load_changes")), ""),
            ("peak contact force", fixed(s.get("peak_contact_force_N"), 2) if "peak_contact_force_N" in s else None,
             "N"),
            ("parameter error", fixed(100 * s["param_relative_error"], 2), "% (||a_hat - a|| / ||a||, a read back "
                                                                          "from PyBullet)")]
    if s.get("residual_sigma_Nm") is not None:
        rows.append(("residual sigma", "[" + ", ".join(num(x, 3) for x in s["residual_sigma_Nm"]) + "]",
                     "N m per joint"))
    for name, o in (s.get("obstacles") or {}).items():
        state = "CRUSHED" if o.get("crushed") else "spared" if "crushed" in o else ""
        peak = f"peak {num(o['peak_force'], 3)} N" if o.get("peak_force") is not None else ""
        rows.append((f"obstacle {name}", ", ".join(x for x in (state, peak) if x) or "-", ""))
    if s.get("fault"):
        f = s["fault"]
        rows.append(("fault", f"{f['kind']} on joint {f['joint']} at {f['t_s']:.3f} s", ""))
    rows.append(("written to", str(out), ""))
    title = f"{s['scenario']} on {s['robot']}: {s['controller']} controller, {s['detector']} detector"
    return kv_table(rows, title)


RUN_MARKER = "summary.json"


def check_run_out(out) -> Path:
    """--out of a run: a new folder, an empty one, or a previous run's (holds summary.json). InputError if not."""
    from armguard.validate import check_out_dir

    return check_out_dir(out, "--out", marker=RUN_MARKER)


def lock_run_out(out: Path):
    """The DirLock on --out, acquired (InputError, exit 2, when another live run holds it)."""
    from armguard.fileio import lock_out_dir

    return lock_out_dir(out, "run")


def write_run(res, model, out: Path, csv=False, calibration=None, plots=False, lock=True, t_stop=None):
    """Write a run's folder whole: staged beside `out`, then swapped in (lock: True, or a held DirLock).
    plots: also the figures (t_stop, s: the stop reaction's start, marked on them)."""
    from armguard.fileio import Locked, staged_dir

    out = Path(out)
    try:
        with staged_dir(out, lock=lock) as tmp:
            return _write_run_files(res, model, tmp, csv, calibration, plots, t_stop)
    except Locked as e:
        raise InputError(out, "--out", f"another run (pid {e.pid}) is writing this folder") from None


def _write_run_files(res, model, out: Path, csv=False, calibration=None, plots=False, t_stop=None):
    summary = run_summary(res, model, calibration)
    write_json(out / "summary.json", summary)
    arrays = {k: v for k, v in res.log.items() if v is not None}
    _save_npz(out / "log.npz", t=res.t, a_log_t=res.a_log_t, a_log=res.a_log, a_true=res.a_true, **arrays)
    if "t_meas" in res.log:   # the monitor's inputs in the robot-log format (armguard replay / identify)
        from armguard.runtime.logs.io import run_log, write_log

        write_log(out / "armlog.npz", run_log(res), compress=False)
        if csv:
            write_log(out / "armlog.csv", run_log(res))
    if csv:
        cols = ["t"] + [f"{k}{i + 1}" for k in ("q", "qd", "q_des", "tau_a", "tau_d", "r") for i in range(model.n)]
        data = np.column_stack([res.t] + [res.log[k] for k in ("q", "qd", "q_des", "tau_a", "tau_d", "r")])
        atomic_write(out / "log.csv",
                     lambda tmp: np.savetxt(tmp, data, delimiter=",", header=",".join(cols), comments=""))
    if plots:
        from armguard.runtime.experiments import plots as P

        if "r" in res.log and len(res.log["r"]):
            force = (np.asarray(res.log["contact_force"]).sum(axis=1) if res.log.get("contact_force") is not None
                     else None)
            P.fig_histograms(res.log["r"], out / "eps_hist.png", f"{res.detector} residual, {res.scenario}")
            P.fig_torques(res.t, res.log["tau_a"], res.log["tau_d"], out / "tau_a_vs_tau_d.png", res.t_contact,
                          res.t_detect, t_stop, title=f"tau_a against tau_d, {res.scenario} on {res.robot}")
            thr = res.log.get("threshold")
            mu = np.zeros(model.n) if calibration is None else np.asarray(calibration.mu)
            if thr is None and calibration is not None:     # the loop kept no threshold: the constant k sigma
                k = np.broadcast_to(np.asarray(getattr(res.monitor_options, "k", 3.0), float), (model.n,))
                thr = np.asarray(calibration.sigma) * k
            if thr is not None:
                P.fig_collision(res.t, res.log["r"], mu, thr, out / "collision.png", res.t_detect, res.t_contact,
                                force, t_stop, title=f"{res.detector} residual against the threshold, {res.scenario}")
        if len(res.a_log):
            P.fig_params(res.a_log_t, res.a_log, res.a_true, model.base_param_names, out / "params.png")
    return summary


def stop_time(sc, res):
    """When the stop reaction began (s): detection plus the scenario's reaction delay; None without a stop."""
    if res.t_detect is None or res.detector == "none" or sc.reaction.kind != "stop":
        return None
    return res.t_detect + float(sc.reaction.delay_ms) * 1e-3


def _cmd_run(args) -> int:
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.model import load_model
    from armguard.runtime.scenarios.scenario import load_scenario
    from armguard.runtime.simulation.loop import simulate

    sc = load_scenario(args.scenario, robot_override=args.robot)
    out = check_run_out(args.out or f"runs/{sc.name}")
    model = load_model(sc.robot)
    plant = plant_arg(args, model)
    if plant:
        sc = sc.replace(plant={"spec": str(plant)})
    det = args.detector or sc.detector.kind
    ctl = args.controller or sc.controller.kind
    cal = load_calibration(args.thresholds, model, detector=det, controller=ctl) if args.thresholds else None
    if cal is not None and cal.rule is not None and cal.a_hat is not None and det != "none":
        _check_start(sc, model, cal, args.thresholds)
    if sc.controller.initial == "calibrated" and (cal is None or cal.a_hat is None):
        raise InputError(args.thresholds or sc.path, "controller.initial" if cal is None else "a_hat",
                         "'calibrated' starts from a thresholds file's a_hat: pass --thresholds with one")
    lock = lock_run_out(out)
    try:
        res = simulate(sc, model=model, calibration=cal, controller=args.controller, detector=args.detector,
                       gui=args.gui, progress=sc.duration > 3.0 and progress_enabled())
        if args.plots:
            LOG.info(f"{sc.name}: simulated {res.t[-1] if len(res.t) else 0.0:.2f} s in {res.wall_s:.2f} s; "
                     "writing the figures ...")
        s = write_run(res, model, out, csv=args.csv, calibration=cal, plots=args.plots, lock=lock,
                      t_stop=stop_time(sc, res))
    finally:
        lock.release()
    LOG.info(run_table(s, out))
    if s.get("false_alarm"):
        LOG.warning(f"false alarm at {res.t_detect:.3f} s{_joints(s.get('alarm_joints'))}, "
                    + ("before the first contact" if res.t_contact is not None else "with no contact in the run")
                    + (f"; reaction {s['reaction']['kind']}" if s.get("reaction") else ""))
    if res.fault is not None:
        LOG.warning(f"fault: {res.fault['kind']} on joint {res.fault['joint']} at {res.fault['t_s']:.3f} s; braked")
        return 4
    return 0


def _check_start(sc, model, cal, path) -> None:
    """A calibrated rule describes the residual of the file's a_hat: the run must start from it."""
    from armguard.runtime.control.calibration import same_params
    from armguard.runtime.scenarios.build import initial_estimate

    try:
        a0 = initial_estimate(sc.controller, model, sc.seed, cal)
    except ValueError:
        return
    if not same_params(cal.a_hat, a0, 1e-3):
        raise InputError(path, "a_hat", f"the run starts from other parameters (controller.initial = "
                                        f"{sc.controller.initial!r}) than the thresholds were "
                                        "calibrated with: use initial = \"calibrated\"")


def _cmd_params(args) -> int:
    run = Path(args.run_dir)
    try:
        s = json.loads((run / "summary.json").read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise InputError(run / "summary.json", "<file>", f"cannot read a run summary ({e})") from None
    rows = []
    for nm, a, t in zip(s["base_param_names"], s["a_hat"], s["a_true_readback"]):
        err = f"{100 * abs(a - t) / abs(t):.2f}" if abs(t) > 1e-9 else f"{abs(a - t):.1e} abs"
        rows.append([nm, f"{a:+.5f}", f"{t:+.5f}", err])
    LOG.info(grid_table(["param", "a_hat", "true (PyBullet)", "error, %"], rows))
    LOG.info(f"  ||a_hat - a|| / ||a|| = {100 * s['param_relative_error']:.3f} %")
    return 0


def _cmd_demo(args) -> int:
    from armguard.runtime.experiments.demo import demo

    return demo(Path(args.out), identify_s=args.identify, n_seeds=args.seeds, jobs=args.jobs)


def add_run_commands(sub) -> None:
    from armguard.validate import arg_count, arg_seconds

    p = sub.add_parser("run", help="simulate a scenario (writes summary.json, log.npz, armlog.npz; figures "
                                   "with --plots)")
    p.add_argument("robot", nargs="?", default=None, help="shipped robot or spec path (default: the scenario's)")
    p.add_argument("--scenario", required=True, help="shipped scenario name or TOML path")
    p.add_argument("--controller", choices=["adaptive", "pdff"])
    p.add_argument("--detector", choices=["residual", "momentum", "id", "none"])
    p.add_argument("--thresholds", help="calibration JSON from `armguard calibrate` (its rule is used as it is)")
    p.add_argument("--out", help="output folder (default runs/<scenario>)")
    p.add_argument("--csv", action="store_true", help="also write log.csv")
    p.add_argument("--plots", action="store_true", help="also write the figures (eps_hist.png, tau_a_vs_tau_d.png, "
                   "params.png, collision.png with --thresholds; matplotlib: most of a short run's wall time)")
    p.add_argument("--gui", action="store_true", help="open the PyBullet GUI (needs a display)")
    p.add_argument("--plant", help="plant spec TOML (same kinematics as the robot); default: the nominal spec "
                                   "perturbed (sim/perturb.py)")
    p.set_defaults(func=_cmd_run)
    add_calibrate_command(sub)
    p = sub.add_parser("params", help="a_hat against the true base parameters of a run")
    p.add_argument("run_dir")
    p.set_defaults(func=_cmd_params)
    p = sub.add_parser("demo", help="the paper-cup experiment on arm3, without and with detection, on 10 plants")
    p.add_argument("--out", default="runs/demo")
    p.add_argument("--identify", type=arg_seconds, default=20.0, help="identification time per plant, s (default 20)")
    p.add_argument("--seeds", type=arg_count, default=10, help="plants (perturbation seeds 1..N, 1 = the default "
                                                        "plant), default 10")
    p.add_argument("--jobs", type=arg_count, help="worker processes for the other plants (default 2, at most the "
                                                  "cores)")
    p.set_defaults(func=_cmd_demo)
    from armguard.runtime.logs.commands import add_log_commands

    add_log_commands(sub)
