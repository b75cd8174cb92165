"""Contact force after each reaction: clamp and impact on arm3 and panda, and the cup against speed.

`python -m armguard.runtime.experiments.reactions [--quick]` (`make reactions`) writes bench/reactions.json,
bench/cup_speed.json and bench/reactions.png.

Setup (the honest defaults): every run starts from the nominal model (never the plant's parameters) against the
default perturbed plant (sim/perturb.py) with the default sensors (2^18 counts/rev, 0.5 quanta noise, finite-
difference velocity, one-step delay). A joint-space quintic move (waypoints q_start -> q_end in T s, MOVES)
brings a point of one link onto a box that the link's capsule just touches at a chosen fraction of the path;
the path goes on well past it, so without a reaction the arm keeps pushing (a clamp).
Thresholds: RUNS_CAL collision-free runs of the same move (no box; seeds of their own), chained from the nominal
estimate (the adaptation carries over); mu, sigma pooled; k_i = max(paper k_i, 1.4 x the largest 5 ms-persistent
|eps_i - mu_i| / sigma_i), the detection benchmark's rule (runtime.bench.calibstats.pool_stats). The evaluation run
starts from the estimate at the end of calibration, detector 'residual' (eps = tau_a - tau_d, the paper's),
5 ms persistence, both residuals through the monitor's PREFILTER_MS moving average (calibration included);
the reflex's momentum residual is the observer the monitor runs alongside (K_O = 50 1/s).

  clamp   the box is fixed (a hand against a rigid surface: SoftObject, ISO/TS 15066 hand 75 N/mm), slow move
  impact  the box is free-standing (FreeObject: hand, 0.6 kg effective mass, 75 N/mm, gravity cancelled, free to
          recoil), the fastest move within the joint speed limits
Force = the ground truth's contact force on the arm (sum over links, N, per 1 ms control step). peak_N = its
maximum (peak_after_detect_N: from the detection on); release_ms: contact onset to the first step without
contact force after the detection; held_N = its mean over the last HELD_S = 0.2 s of the contact window
[t_contact, end of the run]
(the move ends HOLD_S = 0.5 s before the run). Limits: ISO/TS 15066 hand, 140 N quasi-static (held), 280 N
transient (peak). A monitor fault (velocity or position limit) brakes the arm and ends the run 0.5 s later
(loop.py): such rows say so in `fault`.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from armguard.fileio import write_json
from armguard.runtime.bench import calibstats as CS

REACTIONS = ("none", "stop", "brake", "float", "reflex")
DAMPED = ("float+D", "reflex+D")     # the same laws with joint damping D = the controller's K_D (nominal gains)
ISO_HAND = {"quasi_static_N": 140.0, "transient_N": 280.0}
HELD_S = 0.2                     # s: held force = mean over the last HELD_S of the contact window
RUNS_CAL = 3
PERSISTENCE_MS = 5.0
PREFILTER_MS = 8.0               # ms, the monitor's prefilter on every residual (0: off; MonitorOptions.prefilter_s),
                                 # as in cup.toml and the detection benchmark
START_S = 0.4                    # s at rest before the move
HALF = 0.04                      # m, half extent of the box
HOLD_S = 0.5                     # s at q_end after the move
# robot -> (q_start, q_end, link, s along the link's capsule axis, path fraction at contact, T clamp s, T impact s).
# The path goes on well past the contact (the Slotine-Li servo is soft: K_D Lambda = 39 N m/rad on arm3's
# elbow, 79 on panda's joint 4, so the quasi-static push is K_D Lambda x overtravel / lever; a 4 cm overtravel
# gave 18 N). Impact T: the fastest move within qd_max.
MOVES = {
    "arm3": ((0.0, -0.4, -0.65), (0.0, -0.4, -2.3), 3, 0.4, 0.315, 4.0, 1.6),
    "panda": ((0.0, -0.785, 0.0, -1.8, 0.0, 1.571, 0.785), (0.0, -0.785, 0.0, -3.0, 0.0, 1.571, 0.785), 4, 0.8,
              0.333, 4.0, 1.6),
}


def _unit(v):
    v = np.asarray(v, float)
    return v / max(float(np.linalg.norm(v)), 1e-12)


def quintic_time(frac) -> float:
    """tau in [0, 1] at which the quintic 10 tau^3 - 15 tau^4 + 6 tau^5 reaches frac (bisection)."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if 10 * mid**3 - 15 * mid**4 + 6 * mid**5 < frac else (lo, mid)
    return 0.5 * (lo + hi)


def placement(spec, q_start, q_end, link, s, frac, half=HALF, radius=0.04):
    """Where the box goes so that `link`'s capsule meets it at q_touch = q_start + frac (q_end - q_start).

    The axis point c = a + s (b - a) of the link (a, b: the joint origins it spans) moves with velocity v along
    the path; the box (axis-aligned, half extent `half`) faces the world axis e nearest to v, centred on c across
    e, as close along e as the capsule (radius about the sampled axis) allows: it just touches at q_touch.
    Returns (center (3,), local (3,) the capsule's surface point radius e from c in DH frame `link`, q_touch (n,)).
    """
    from armguard.sim.kinematics import forward_kinematics, joint_axes

    q0, q1 = np.asarray(q_start, float), np.asarray(q_end, float)

    def axis_point(lam):
        q = q0 + lam * (q1 - q0)
        fr = forward_kinematics(spec, q)
        o, _ = joint_axes(spec, fr)
        b = o[link] if link < spec.n else fr[spec.n][:3, 3]
        return o[link - 1] + s * (b - o[link - 1]), o[link - 1], b, fr[link]

    c, a, b, T = axis_point(frac)
    v = axis_point(frac + 1e-4)[0] - axis_point(frac - 1e-4)[0]
    j = int(np.argmax(np.abs(v)))
    e = np.zeros(3)
    e[j] = math.copysign(1.0, v[j])
    pts = a + np.linspace(0.0, 1.0, 401)[:, None] * (b - a)
    lo, hi = 0.0, radius + half + float(np.linalg.norm(b - a))       # offset of the centre from c along e, m
    for _ in range(50):                                              # the capsule's axis stays radius away
        mid = 0.5 * (lo + hi)
        d = np.linalg.norm(np.maximum(np.abs(pts - (c + e * mid)) - half, 0.0), axis=1).min()
        lo, hi = (mid, hi) if d < radius else (lo, mid)
    center = c + e * hi
    p = c + radius * e
    local = T[:3, :3].T @ (p - T[:3, 3])
    return center, local, q0 + frac * (q1 - q0)


def move_scenario(robot, T, obstacles=(), seed=0):
    """The move of MOVES[robot] in T s after START_S at rest, then HOLD_S at q_end."""
    from armguard.runtime.scenarios.scenario import Scenario

    q0, q1 = MOVES[robot][:2]
    return Scenario(name=f"reaction_{robot}", robot=robot, duration=round(START_S + T + HOLD_S, 3), control_dt=1e-3,
                    seed=seed, trajectory={"kind": "waypoints", "points": [list(q0), list(q1)], "segment_time": T,
                                           "start_delay": START_S},
                    controller={"kind": "adaptive"}, detector={"kind": "residual", "persistence_ms": PERSISTENCE_MS},
                    reaction={"kind": "none"}, plant={}, obstacles=tuple(obstacles))


def calibrate_move(sc, model, runs=RUNS_CAL, detector="residual", prefilter_ms=None):
    """(Calibration, a_hat, k (n,)) from collision-free runs of sc (obstacles removed), chained from nominal.
    detector: 'residual' (eps) or 'momentum' (the observer run alongside, K_O from sc's detector table), both
    through the monitor's prefilter of prefilter_ms (default PREFILTER_MS; 0: off) as the evaluation run sees them."""
    from armguard.runtime.control.calibration import Calibration
    from armguard.runtime.scenarios.build import nominal_base_params, paper_k
    from armguard.runtime.simulation.loop import simulate

    pre = PREFILTER_MS if prefilter_ms is None else prefilter_ms
    free = sc.replace(obstacles=(), events=(), detector={"prefilter_ms": pre})
    a = nominal_base_params(model)
    parts = []
    p = int(round(PERSISTENCE_MS * 1e-3 / sc.control_dt))
    for i in range(runs):
        r = simulate(free.replace(seed=100 + i), model=model, a0=a, detector="none",
                     record_momentum=detector == "momentum")
        parts.append(CS.calib_stats(r.log["r_mom" if detector == "momentum" else "r"], 0.0, r.t > 0.2, p))
        a = r.a_hat
    st = CS.pool_stats(parts, paper_k(model.n), 1.4)
    cal = Calibration(robot=model.name, detector=detector, mu=tuple(st["mu"]), sigma=tuple(st["sigma"]),
                      a_hat=tuple(a), base_param_names=tuple(model.base_param_names), samples=st["samples"],
                      skip_s=0.2, scenario=sc.name)
    return cal, a, np.asarray(st["k"])


def controller_kd(sc, model) -> list:
    """The controller's K_D (n,) N m s/rad for scenario sc (from the nominal model: controller_for)."""
    from armguard.runtime.scenarios.build import controller_for, trajectory_for

    ctrl = controller_for(sc, model, trajectory_for(sc, model.spec, model=model))
    return [round(float(x), 4) for x in np.broadcast_to(ctrl.kd, (model.n,))]


def force_figures(res, window=None, held=HELD_S) -> dict:
    """peak_N, held_N, contact onset and link of one RunResult (see the module docstring); window (s) from the
    onset, default: to the end of the run."""
    f = np.asarray(res.log["contact_force"]).sum(axis=1)
    tc = res.t_contact
    out = {"t_contact_s": tc, "peak_N": float(f.max()) if len(f) else 0.0}
    if tc is None:
        return {**out, "held_N": 0.0, "window_s": None}
    t = res.t
    window = float(t[-1]) - tc if window is None else window
    end = int(np.searchsorted(t, tc + window + 1e-9, side="right"))       # steps with stamps <= the window end
    n_held = max(int(round(held / (t[1] - t[0]))), 1)
    out["held_N"] = float(f[max(end - n_held, 0):end].mean()) if end > 0 else None
    out["window_s"] = [round(tc, 4), round(min(tc + window, float(t[-1])), 4)]
    out["window_complete"] = bool(t[-1] >= tc + window - 1e-9)
    td = getattr(res, "t_detect", None)
    if td is not None and td > tc:
        after = t >= td
        out["peak_after_detect_N"] = float(f[after].max()) if after.any() else None
        free = np.flatnonzero(after & (f <= 0.0))
        out["release_ms"] = round(float(t[free[0]] - tc) * 1e3, 1) if free.size else None
    k = int(np.searchsorted(t, tc))
    out["link_in_contact"] = [int(i + 1) for i in np.flatnonzero(res.log["contact_force"][min(k + 2, len(f) - 1)] > 0)]
    return out


def point_speed(spec, link, local, q, t, tc, half_window=5):
    """Speed (m/s) of a point fixed in DH frame `link` at time tc, from the true joint positions q (N, n)."""
    from armguard.runtime.bench.cases import point_path

    if tc is None:
        return None
    k = int(np.clip(np.searchsorted(t, tc), half_window, len(t) - half_window - 1))
    pp = point_path(spec, link, local, q[[k - half_window, k + half_window]])
    return float(np.linalg.norm(pp[1] - pp[0]) / (t[k + half_window] - t[k - half_window]))


def _row(robot, reaction, case, res, figs, speed, how):
    fa = res.detected and res.t_contact is not None and res.t_detect <= res.t_contact
    peak, held = figs["peak_N"], figs["held_N"]
    return {"robot": robot, "reaction": reaction, "case": case, "peak_N": round(peak, 2),
            "held_N": None if held is None else round(held, 2),
            "delay_ms": None if (not res.detected or fa) else round(res.delay_ms, 1), "detected": res.detected,
            "false_alarm": bool(fa), "fault": res.fault,
            "approach_speed_mps": None if speed is None else round(speed, 3),
            "iso_hand_ok": bool(peak <= ISO_HAND["transient_N"] and (held or 0.0) <= ISO_HAND["quasi_static_N"]),
            "peak_after_detect_N": None if figs.get("peak_after_detect_N") is None
            else round(figs["peak_after_detect_N"], 2), "release_ms": figs.get("release_ms"),
            "t_contact_s": figs["t_contact_s"], "link_in_contact": figs.get("link_in_contact"),
            "window_complete": figs.get("window_complete"), "how": how}


def reaction_rows(robot, quick=False, log=print, seeds=(0,)) -> tuple[list, dict]:
    """The rows of bench/reactions.json for one robot (one per case, reaction and evaluation seed: the sensor
    noise of the run), and the force traces of the first seed for the figure."""
    from armguard.runtime.model import load_model
    from armguard.runtime.simulation.loop import simulate

    model = load_model(robot)
    q0, q1, link, s, frac, t_clamp, t_impact = MOVES[robot]
    center, local, _ = placement(model.spec, q0, q1, link, s, frac)
    rows, traces = [], {}
    kd = controller_kd(move_scenario(robot, t_clamp), model)
    for case, T in (("clamp", t_clamp), ("impact", t_impact)):
        kind = "soft" if case == "clamp" else "free"
        ob = {"kind": kind, "region": "hand", "center": [float(x) for x in center], "half_extents": [HALF] * 3}
        sc = move_scenario(robot, T, obstacles=(ob,))
        t0 = time.perf_counter()
        cal, a_cal, k = calibrate_move(sc, model, runs=1 if quick else RUNS_CAL)
        det = {"kind": "residual", "k": [float(x) for x in k], "persistence_ms": PERSISTENCE_MS,
               "prefilter_ms": PREFILTER_MS}
        log(f"{robot} {case}: calibrated k = {np.round(k, 2).tolist()} sigma = {np.round(cal.sigma, 3).tolist()} "
            f"({time.perf_counter() - t0:.1f} s)")
        target = "fixed ISO hand box (75 N/mm)" if case == "clamp" else "free ISO hand box (75 N/mm, 0.6 kg)"
        how = (f"{robot}, nominal start -> {1 if quick else RUNS_CAL} calibration runs -> eval from their estimate; "
               f"perturbed plant, default sensors; quintic move in {T} s onto a {target} on link {link}; residual "
               f"detector, k = {np.round(k, 2).tolist()}, 5 ms; force = ground-truth contact force")
        for rk, seed in ((rk, seed) for rk in REACTIONS + DAMPED for seed in seeds):
            table = {"kind": rk.split("+")[0], **({"damping": kd} if rk.endswith("+D") else {})}
            res = simulate(dataclasses.replace(sc, detector=det, reaction=table, seed=seed), model=model,
                           calibration=cal, a0=np.array(a_cal))
            figs = force_figures(res)
            speed = point_speed(model.spec, link, local, res.log["q"], res.t, res.t_contact)
            rows.append(_row(robot, rk, case, res, figs, speed, how + (f"; damping D = K_D = {kd}" if
                                                                       rk.endswith("+D") else "")))
            rows[-1]["seed"] = seed
            if seed == seeds[0]:
                traces[(robot, case, rk)] = (res.t - (res.t_contact or 0.0), res.log["contact_force"].sum(axis=1),
                                             res.delay_ms)
            r = rows[-1]
            held = r["held_N"] if r["held_N"] is not None else "-"
            log(f"  {rk:8s} seed {seed} peak {r['peak_N']:7.1f} N  held {held:>7} N  "
                f"delay {r['delay_ms']} ms  after detection {r['peak_after_detect_N']} N  released "
                f"{r['release_ms']} ms  speed {r['approach_speed_mps']} m/s  fault {r['fault']}")
    return rows, traces


def figure(traces, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = sorted({(rb, c) for rb, c, _ in traces})
    fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 3.6), squeeze=False)
    for ax, (rb, c) in zip(axes[0], keys):
        for rk in REACTIONS + DAMPED:
            if (rb, c, rk) in traces:
                t, f, d = traces[(rb, c, rk)]
                ax.plot(t * 1e3, f, label=f"{rk}" + (f" ({d:.0f} ms)" if d is not None else ""), lw=1.2,
                        ls="--" if rk.endswith("+D") else "-")
        ax.axhline(ISO_HAND["transient_N"], color="r", ls="--", lw=0.8)
        ax.axhline(ISO_HAND["quasi_static_N"], color="r", ls=":", lw=0.8)
        ax.set_xlim(-50, None)
        ax.set_title(f"{rb} {c}")
        ax.set_xlabel("ms after contact")
        ax.set_ylabel("contact force, N")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="1 calibration run, 3 cup speeds")
    ap.add_argument("--robots", default="arm3,panda")
    ap.add_argument("--out", default="bench")
    ap.add_argument("--seeds", type=int, default=3, help="evaluation seeds (sensor noise) per reaction row")
    ap.add_argument("--only", choices=("all", "reactions", "cup", "why"), default="all")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if a.only in ("all", "reactions"):
        t0 = time.perf_counter()
        rows, traces = [], {}
        for robot in a.robots.split(","):
            r, tr = reaction_rows(robot, a.quick, seeds=tuple(range(1 if a.quick else a.seeds)))
            rows += r
            traces.update(tr)
        write_json(out / "reactions.json", {"rows": rows, "iso_ts_15066_hand": ISO_HAND, "doc": __doc__,
                                            "wall_s": round(time.perf_counter() - t0, 1)})
        figure(traces, out / "reactions.png")
        print(f"wrote {out}/reactions.json, reactions.png")
    from armguard.runtime.experiments.cup_speed import CUP_Q_END, cup_boundary, cup_rows, cup_why

    if a.only in ("all", "cup"):
        Ts = (5.0, 2.5, 1.6) if a.quick else (8.0, 6.0, 5.0, 4.0, 3.0, 2.5, 2.0, 1.6)
        t1 = time.perf_counter()
        cr = []
        for det in ("residual", "momentum"):
            cr += cup_rows(Ts, quick=a.quick, detector=det)
        write_json(out / "cup_speed.json", {
            "rows": cr,
            "boundary": [cup_boundary(cr, rk, det) for det in ("residual", "momentum") for rk in REACTIONS
                         if rk != "none"],
            "how": "scenarios/cup.toml (arm3: default cup, plant, sensors) from the nominal estimate, the forearm "
                   f"moved to q = {list(CUP_Q_END)} (past the cup) in segment_time s (varied); calibrated as "
                   "bench/reactions.json (collision-free runs of the same path), for the paper's residual and for "
                   "the momentum observer (K_O = 50 1/s) as the detector; speed of the forearm point above "
                   "the cup at the true contact onset, from the true joint state",
            "wall_s": round(time.perf_counter() - t1, 1)})
        print(f"wrote {out}/cup_speed.json")
    if a.only in ("all", "why"):
        import json

        path = out / "cup_speed.json"
        data = json.loads(path.read_text())
        data["why_crushed"] = [cup_why(T) for T in ((2.5,) if a.quick else (5.0, 2.5))]
        write_json(path, data)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
