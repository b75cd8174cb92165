"""Plots of the detection benchmark: roc.png, delays.png, detection_vs_force.png, param_error.png.

matplotlib is imported inside plots() (Agg backend); files are written atomically (temp + rename).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from armguard.runtime.bench.results import DETS, HEAD, _atomic, _sel

COLORS = {"adaptive": "tab:blue", "adaptive+": "tab:green", "pdff": "tab:orange", "momentum": "tab:red",
          "adaptive+cusum": "tab:cyan", "momentum+cusum": "tab:pink", "adaptive+mahal": "tab:purple",
          "momentum+mahal": "tab:brown", "id": "tab:olive"}
FORCE_DETS = ("adaptive", "adaptive+", "momentum", "id", "adaptive+cusum", "momentum+cusum", "momentum+mahal")


def _save(fig, path):
    _atomic(Path(path), lambda tmp: fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png"))


def plots(out_dir, results) -> None:
    """roc.png, delays.png, detection_vs_force.png, param_error.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    robots = sorted(results["headline"])
    cfg = results["config"]
    fig, axs = plt.subplots(1, len(robots), figsize=(6 * len(robots), 4.5), squeeze=False)
    for ax, rb in zip(axs[0], robots):
        for det, d in results["roc"].get(rb, {}).items():
            fa, rate = np.asarray(d["fa_per_hour"], float), np.asarray(d["detection_rate"], float)
            for j, p in enumerate(d.get("grid", {}).get("persistence_steps", cfg["persistence_steps"])):
                p = 5 if fa.shape[1] == 1 else p
                ax.plot(fa[:, j], rate[:, j], "-o" if p == 5 else ":", ms=3, color=COLORS[det],
                        alpha=1.0 if p == 5 else 0.35, label=det if p == 5 else None)
        ax.set_xscale("symlog", linthresh=1.0)
        ax.set(xlabel="false alarms per hour (free motion)", ylabel="impact detection rate",
               title=f"{rb}: ROC (rule: k = {cfg['ks'][0]}..{cfg['ks'][-1]}, solid P = 5 ms; sequential: h scale)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    _save(fig, Path(out_dir) / "roc.png")
    plt.close(fig)
    _delay_vs_fa(plt, out_dir, results, robots)
    recs = results["records"]
    fig, axs = plt.subplots(1, len(robots), figsize=(6 * len(robots), 4), squeeze=False)
    for ax, rb in zip(axs[0], robots):
        data = [[r["delay_ms"] for r in _sel(recs, rb, d, ("impact", "orthogonal")) if r.get("delay_ms") is not None]
                for d in DETS]
        ax.boxplot([x or [np.nan] for x in data], whis=(5, 95))
        ax.set_xticks(range(1, len(DETS) + 1), list(DETS))
        ax.set(ylabel="detection delay, ms", title=f"{rb}: delay from contact onset (impacts), 5-95 %")
        if any(v > 0 for x in data for v in x):          # a suite without detected impacts (free runs only)
            ax.set_yscale("log")                         # has nothing to put on a log axis
        ax.grid(alpha=0.3)
    _save(fig, Path(out_dir) / "delays.png")
    plt.close(fig)

    _force_plot(plt, out_dir, results, robots)
    fig, ax = plt.subplots(figsize=(6, 4))
    for rb, ident in results["identification"].items():
        ax.semilogy(ident["t"], np.maximum(ident["error"], 1e-4), label=f"{rb}: {ident['method']}")
    ax.set(xlabel="t, s", ylabel="||a^ - a|| / ||a||", title="identification: parameter error over time")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    _save(fig, Path(out_dir) / "param_error.png")
    plt.close(fig)




def _delay_vs_fa(plt, out_dir, results, robots) -> None:
    """delay_vs_fa.png: per robot, median delay of the strong impacts and their detection rate against false
    alarms per hour, one curve per detector over its grid (rule: k at P = 5 ms; sequential: threshold scale)."""
    fig, axs = plt.subplots(2, len(robots), figsize=(6 * len(robots), 8), squeeze=False)
    for i, rb in enumerate(robots):
        for det, d in results["roc"].get(rb, {}).items():
            c = d.get("curve") or []
            fa = np.array([x["fa_per_hour"] for x in c], float)
            dl = np.array([np.nan if x["strong_median_delay_ms"] is None else x["strong_median_delay_ms"] for x in c])
            sr = np.array([x["strong_rate"] for x in c], float)
            o = np.argsort(fa, kind="stable")
            axs[0][i].plot(fa[o], dl[o], "-o", ms=3, color=COLORS.get(det), label=det)
            axs[1][i].plot(fa[o], sr[o], "-o", ms=3, color=COLORS.get(det), label=det)
        for ax in axs[:, i]:
            ax.set_xscale("symlog", linthresh=1.0)
            ax.grid(alpha=0.3)
        axs[0][i].set(ylabel="strong impacts: median delay, ms", title=f"{rb}: delay against false alarms")
        axs[1][i].set(xlabel="false alarms per hour (free motion)", ylabel="strong impacts detected")
        axs[0][i].axhline(10.0, color="k", lw=0.8, ls="--")
        axs[0][i].legend(fontsize=7)
    fig.tight_layout()
    _save(fig, Path(out_dir) / "delay_vs_fa.png")
    plt.close(fig)


def _force_plot(plt, out_dir, results, robots) -> None:
    """detection_vs_force.png, readable at page width (8 in): top, per robot, the detection rate of the impact
    pulses against their peak force, pooled over the links (binned, 95 % Clopper-Pearson bars); bottom, per
    link, F90 = the force detected with 90 % probability at 100 ms pulses (logistic fit, scoring.f90), a
    triangle at the top where the tested forces never reach 90 %."""
    from matplotlib.ticker import NullFormatter

    from armguard.runtime.bench.scoring import binned_rates

    recs = results.get("records") or []
    edges = np.array([0.0, 10.0, 20.0, 40.0, 80.0, 160.0, 400.0, 1e9])
    fig, axs = plt.subplots(2, len(robots), figsize=(8, 6.2), squeeze=False, layout="constrained")
    for i, rb in enumerate(robots):
        ax = axs[0][i]
        dets = [d for d in FORCE_DETS if d in results["force"].get(rb, {})]
        for k, det in enumerate(dets):
            imp = [r for r in _sel(recs, rb, det, "impact", HEAD) if r.get("truth", {}).get("peak_N") is not None]
            if not imp:
                continue
            c = binned_rates([r["truth"]["peak_N"] for r in imp], [bool(r["detected"]) for r in imp], edges)
            mid = np.sqrt(np.maximum(edges[:-1], 5.0) * np.minimum(edges[1:], 2 * edges[-2]))
            mid = mid * (1.0 + 0.04 * (k - (len(dets) - 1) / 2))          # side by side, not on top of each other
            rate = np.array([np.nan if x is None else x for x in c["rate"]], float)
            lo = np.array([np.nan if x is None else x[0] for x in c["ci"]], float)
            hi = np.array([np.nan if x is None else x[1] for x in c["ci"]], float)
            ax.errorbar(mid, rate, yerr=[np.nan_to_num(rate - lo), np.nan_to_num(hi - rate)], fmt="-o", ms=3,
                        lw=0.8, color=COLORS.get(det), capsize=2, label=det)
        n_imp = len(_sel(recs, rb, "adaptive", "impact", HEAD))
        ax.set(title=f"{rb}: impacts on every link ({n_imp} per detector)",
               xscale="log", ylim=(-0.05, 1.05), xlabel="peak contact force, N", ylabel="detected (share of pulses)")
        ax.title.set_fontsize(8)
        ax.set_xticks([5, 10, 20, 50, 100, 200], ["5", "10", "20", "50", "100", "200"])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper left")
        ax = axs[1][i]
        tab = results["force"].get(rb, {})
        links = sorted({int(lk) for d in tab.values() for lk in d})
        top = 1000.0
        for k, det in enumerate(dets):
            x = np.array(links, float) + 0.12 * (k - (len(dets) - 1) / 2)
            f9 = [tab[det].get(str(lk), {}).get("f90", {}) for lk in links]
            y = np.array([np.nan if v.get("F90_N") is None else v["F90_N"] for v in f9], float)
            low = np.array([v.get("F90_N") is None and str(v.get("note", "")).startswith("all detected")
                            for v in f9])
            high = np.isnan(y) & ~low
            ax.plot(x[~np.isnan(y)], y[~np.isnan(y)], "o", ms=4, color=COLORS.get(det), label=det)
            ax.plot(x[high], np.full(high.sum(), top), "^", ms=4, color=COLORS.get(det), alpha=0.6)
            ax.plot(x[low], np.full(low.sum(), 4.0), "v", ms=4, color=COLORS.get(det), alpha=0.6)
        ax.set(yscale="log", ylim=(3.0, top * 1.5), xlabel="link (contact on)", ylabel="F90, N",
               title=f"{rb}: F90 per link (up: never 90 %; down: all detected)")
        ax.title.set_fontsize(8)
        ax.set_xticks(links)
        ax.grid(alpha=0.3, which="both")
    _save(fig, Path(out_dir) / "detection_vs_force.png")
    plt.close(fig)


def force_figure(out_dir) -> Path:
    """Redraw detection_vs_force.png of out_dir from its results.json (force tables recomputed from the stored
    records with the current code; results.json and report.md are left as they are)."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from armguard.runtime.bench.results import force_tables

    out_dir = Path(out_dir)
    res = json.loads((out_dir / "results.json").read_text())
    robots = sorted({r["robot"] for r in res["records"]})
    res["force"] = force_tables(res["records"], robots)
    _force_plot(plt, out_dir, res, robots)
    return out_dir / "detection_vs_force.png"
