"""`armguard demo` / `make demo`: the paper's cup experiment on arm3, without and with detection, on 10 plants.

The demo's own plant (sim.perturb.DEFAULT_PLANT_SEED) gives the figures and the paper's tables; the other
plant seeds run the same pipeline in worker processes at the same time (runtime/experiments/cup_seeds.py).
Everything is written into a staging folder beside --out that replaces it in one step at the end
(armguard.fileio.staged_dir, as `armguard run`): an interrupted or killed demo leaves the previous complete
folder (or none), never new files beside old ones, and never an empty folder.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from armguard.console import LOG, vector
from armguard.fileio import write_json

DEFAULT_IDENTIFY_S = 20.0     # s of identification per plant (0.3-0.5 % parameter error, measured on 10 seeds)


def default_jobs() -> int:
    return max(1, min(2, os.cpu_count() or 1))


def contact_speed(spec, q, t, tc, half_window: int = 5) -> float | None:
    """Speed (m/s) at contact time tc of the forearm point that touches the cup (from q (N, n) rad)."""
    from armguard.sim.cup_placement import TOUCH_S
    from armguard.sim.kinematics import forward_kinematics

    if tc is None:
        return None
    k = int(np.clip(np.searchsorted(t, tc), half_window, len(t) - half_window - 1))

    def point(qi):
        fr = forward_kinematics(spec, qi)
        return fr[-2][:3, 3] + TOUCH_S * (fr[-1][:3, 3] - fr[-2][:3, 3])

    i, j = k - half_window, k + half_window
    return float(np.linalg.norm(point(q[j]) - point(q[i])) / (t[j] - t[i]))


def check_demo_out(out) -> Path:
    """--out of the demo: a new folder, an empty one, or a previous demo's or run's (holds summary.json)."""
    from armguard.validate import check_out_dir

    return check_out_dir(out, "--out", marker="summary.json")


def demo(out: Path = Path("runs/demo"), identify_s: float = DEFAULT_IDENTIFY_S, n_seeds: int = 10,
         jobs: int | None = None) -> int:
    from armguard.fileio import lock_out_dir
    from armguard.runtime.experiments.cup_seeds import DEMO_SEEDS, seed_table, spread, sweep, trial_row
    from armguard.runtime.experiments.runs import cup_experiment
    from armguard.runtime.model import load_model
    from armguard.sim.perturb import DEFAULT_PLANT_SEED

    t0 = time.perf_counter()
    out = check_demo_out(out)
    jobs = default_jobs() if jobs is None else max(1, int(jobs))
    seeds = [DEFAULT_PLANT_SEED] + [s for s in (list(DEMO_SEEDS) + list(range(11, 11 + n_seeds)))
                                    if s != DEFAULT_PLANT_SEED][:max(0, n_seeds - 1)]
    model = load_model("arm3")
    LOG.info(f"armguard demo: arm3 on {len(seeds)} plant{'s' if len(seeds) > 1 else ''} (the nominal spec "
             f"perturbed, seeds {', '.join(map(str, seeds))}); on each: identify {identify_s:g} s (Slotine-Li "
             f"adaptive, from the nominal model), calibrate on the cup-free task, then the cup without and with "
             f"detection" + (f" (the other plants in {jobs} worker process{'es' if jobs > 1 else ''})"
                             if len(seeds) > 1 else "") + " ...")
    from armguard.fileio import staged_dir

    lock = lock_out_dir(out, "demo")
    try:
        with staged_dir(out, lock=lock) as tmp:
            def main_run():
                return cup_experiment("arm3", identify_s=identify_s, model=model, snapshot_dir=tmp,
                                      plant_seed=DEFAULT_PLANT_SEED)

            # the other plants in `jobs` workers while this process runs the demo's own (figures, tables)
            rows, (summary, runs, cal) = sweep(seeds[1:], identify_s, jobs=jobs, also=main_run)
            rows = [trial_row(summary)] + rows
            sp = spread(rows)
            wi = runs["with"]
            summary["approach_speed_mps"] = contact_speed(model.spec, wi.log["q"], wi.t, wi.t_contact)
            summary["plant_seeds"] = {"rows": rows, "spread": sp}
            _figures(tmp, summary, runs, cal, model, identify_s)
            summary["wall_s"] = time.perf_counter() - t0
            write_json(tmp / "summary.json", summary)
            cal.save(tmp / "thresholds.json")
    finally:
        lock.release()
    LOG.info("")
    LOG.info(main_table(summary, cal))
    LOG.info("")
    LOG.info(seed_table(rows, sp))
    LOG.info(f"wrote {out}/summary.json, thresholds.json, snapshots and figures ({summary['wall_s']:.1f} s)")
    return 0


def main_table(summary: dict, cal) -> str:
    """The demo plant's table: without / with detection, peak force, crushed / spared, delay."""
    a, b = summary["without_detection"], summary["with_detection"]
    k = np.array([4.0, 3.0, 3.0])
    thr = np.array(cal.sigma) * k
    dl = f"{b['delay_ms']:.0f} ms" if b["delay_ms"] is not None else "-"
    sp = summary.get("approach_speed_mps")
    lines = [f"the demo's plant (seed {summary['plant_seed']}):",
             f"{'':24s}{'cup':>10s}{'peak force':>13s}{'detected':>10s}{'delay':>10s}",
             f"{'without detection':24s}{'CRUSHED' if a['cup_crushed'] else 'spared':>10s}"
             f"{a['peak_contact_force_N']:>11.1f} N{'-':>10s}{'-':>10s}",
             f"{'with detection (stop)':24s}{'CRUSHED' if b['cup_crushed'] else 'spared':>10s}"
             f"{b['peak_contact_force_N']:>11.1f} N{str(b['detected']):>10s}{dl:>10s}",
             f"crush force {summary['crush_force_N']:.0f} N; forearm speed at contact "
             f"{'-' if sp is None else f'{sp:.2f}'} m/s; thresholds {vector(thr, 3)} N m (k = 4, 3, 3 sigma); "
             f"parameter error after identification {summary['identification']['relative_error_final']:.1%}"]
    t = summary.get("residual_table")
    if t:
        lines.append("residual mean / sigma per joint, N m (paper Tables I-II):")
        for ctrl in ("adaptive", "pdff"):
            lines.append(f"  {ctrl:9s} mu = {np.round(t[ctrl]['mean_Nm'], 4).tolist()}  sigma = "
                         f"{np.round(t[ctrl]['sigma_Nm'], 4).tolist()}")
    return "\n".join(lines)


def _figures(out: Path, summary, runs, cal, model, identify_s) -> None:
    from armguard.runtime.experiments import plots as P
    from armguard.runtime.scenarios.scenario import load_scenario

    wi, wo = runs["with"], runs["without"]
    thr = np.array(cal.sigma) * np.array([4.0, 3.0, 3.0])
    P.fig_histograms(wi.log["eps"][wi.t < (wi.t_contact or wi.t[-1])], out / "fig4_eps_hist_adaptive.png",
                     "eps before contact, adaptive (paper Fig. 4)")
    delay = float(load_scenario("cup").reaction.delay_ms) * 1e-3
    t_stop = None if wi.t_detect is None else wi.t_detect + delay
    P.fig_torques(wi.t, wi.log["tau_a"], wi.log["tau_d"], out / "fig5_tau_a_vs_tau_d.png", wi.t_contact,
                  wi.t_detect, t_stop, title="cup, with detection: tau_a against tau_d (paper Fig. 5)")
    te = runs["table_eps"]
    if te:
        P.fig_histograms(te["adaptive"], out / "table1_eps_hist_adaptive.png",
                         "eps, adaptive, +30 % friction and 1 kg payload (Table I analogue)")
        P.fig_histograms(te["pdff"], out / "fig6_eps_hist_pdff.png",
                         "eps, PD + feed-forward with constant parameters (paper Fig. 6 / Table II)")
    for tag, r in (("with", wi), ("without", wo)):
        applied = r.log.get("threshold")       # without detection the rule is off: the constant k sigma is drawn
        P.fig_collision(r.t, r.log["r"], np.array(cal.mu), thr if applied is None or tag == "without" else applied,
                        out / f"fig7_collision_{tag}_detection.png",
                        r.t_detect if tag == "with" else None, r.t_contact, r.log["contact_force"].sum(axis=1),
                        t_stop if tag == "with" else None,
                        title=f"cup {tag} detection: eps - mu against the threshold (paper Fig. 7)",
                        band_label="+-k sigma (the rule is off in this run)" if tag == "without" else None)
    ident = runs["identify"]
    P.fig_params(ident.a_log_t, ident.a_log, ident.a_true, model.base_param_names, out / "params_convergence.png",
                 f"identification ({identify_s:.0f} s, adaptive from the nominal model): parameter convergence")
