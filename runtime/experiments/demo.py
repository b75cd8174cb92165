"""`armguard demo` / `make demo`: the paper's cup experiment on arm3, without and with detection."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from armguard.console import LOG, progress_enabled, vector
from armguard.fileio import write_json


def demo(out: Path = Path("runs/demo"), identify_s: float = 60.0) -> int:
    from armguard.runtime.experiments import plots as P
    from armguard.runtime.experiments.runs import cup_experiment
    from armguard.runtime.model import load_model

    t0 = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    model = load_model("arm3")
    LOG.info(f"armguard demo: arm3, identify {identify_s:.0f} s (Slotine-Li adaptive), calibrate, then the cup "
          "experiment twice ...")
    summary, runs, cal = cup_experiment("arm3", identify_s=identify_s, model=model, snapshot_dir=out,
                                        progress=progress_enabled())
    summary["wall_s"] = time.perf_counter() - t0
    write_json(out / "summary.json", summary)
    cal.save(out / "thresholds.json")
    wi, wo = runs["with"], runs["without"]
    k = np.array([4.0, 3.0, 3.0])
    thr = np.array(cal.sigma) * k
    P.fig_histograms(wi.log["eps"][wi.t < (wi.t_contact or wi.t[-1])], out / "fig4_eps_hist_adaptive.png",
                     "eps before contact, adaptive (paper Fig. 4)")
    from armguard.runtime.scenarios.scenario import load_scenario

    delay = float(load_scenario("cup").reaction.get("delay_ms", 0.0)) * 1e-3
    t_stop = None if wi.t_detect is None else wi.t_detect + delay
    P.fig_torques(wi.t, wi.log["tau_a"], wi.log["tau_d"], out / "fig5_tau_a_vs_tau_d.png", wi.t_contact,
                  wi.t_detect, t_stop, title="cup, with detection: tau_a against tau_d (paper Fig. 5)")
    te = runs["table_eps"]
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
    a, b = summary["without_detection"], summary["with_detection"]
    LOG.info("")
    LOG.info(f"{'':24s}{'cup':>10s}{'peak force':>13s}{'detected':>10s}{'delay':>10s}")
    LOG.info(f"{'without detection':24s}{'CRUSHED' if a['cup_crushed'] else 'spared':>10s}"
          f"{a['peak_contact_force_N']:>11.1f} N{'-':>10s}{'-':>10s}")
    dl = f"{b['delay_ms']:.0f} ms" if b["delay_ms"] is not None else "-"
    LOG.info(f"{'with detection (stop)':24s}{'CRUSHED' if b['cup_crushed'] else 'spared':>10s}"
          f"{b['peak_contact_force_N']:>11.1f} N{str(b['detected']):>10s}{dl:>10s}")
    LOG.info(f"crush force {summary['crush_force_N']:.0f} N; thresholds {vector(thr, 3)} N m "
          f"(k = 4, 3, 3 sigma); parameter error after identification "
          f"{summary['identification']['relative_error_final']:.1%}")
    t = summary["residual_table"]
    LOG.info("residual mean / sigma per joint, N m (paper Tables I-II):")
    for ctrl in ("adaptive", "pdff"):
        LOG.info(f"  {ctrl:9s} mu = {np.round(t[ctrl]['mean_Nm'], 4).tolist()}  sigma = "
              f"{np.round(t[ctrl]['sigma_Nm'], 4).tolist()}")
    LOG.info(f"wrote {out}/summary.json, snapshots and figures ({summary['wall_s']:.1f} s)")
    return 0
