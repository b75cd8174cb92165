"""Plots of the detection benchmark: roc.png, delays.png, detection_vs_force.png, param_error.png.

matplotlib is imported inside plots() (Agg backend); files are written atomically (temp + rename).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from armguard.runtime.bench.results import DETS, _atomic, _sel

COLORS = {"adaptive": "tab:blue", "adaptive+": "tab:green", "pdff": "tab:orange", "momentum": "tab:red",
          "adaptive+cusum": "tab:cyan", "momentum+cusum": "tab:pink", "adaptive+mahal": "tab:purple",
          "momentum+mahal": "tab:brown"}
FORCE_DETS = ("adaptive", "adaptive+", "momentum", "adaptive+cusum", "momentum+cusum", "momentum+mahal")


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
        ax.set_yscale("log")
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
    """detection_vs_force.png: per robot and link, binned detection rate (95 % Clopper-Pearson bars), the
    logistic fit at 100 ms pulses, and the physical floor (dashed) per detector."""
    from matplotlib.ticker import NullFormatter

    from armguard.runtime.bench.scoring import logistic_curve

    links = max((len(v) for f in results["force"].values() for v in f.values()), default=1)
    fig, axs = plt.subplots(len(robots), links, figsize=(3.2 * links, 3.2 * len(robots)), squeeze=False)
    for ax in axs.flat:
        ax.axis("off")
    ff = np.geomspace(3.0, 200.0, 80)
    for i, rb in enumerate(robots):
        for det, tab in results["force"].get(rb, {}).items():
            if det not in FORCE_DETS:
                continue
            for j, (link, v) in enumerate(sorted(tab.items(), key=lambda kv: int(kv[0]))):
                c, col, ax = v["curve"], COLORS.get(det), axs[i][j]
                e = np.asarray(c["edges"], float)
                mid = np.sqrt(np.maximum(e[:-1], 1.0) * np.minimum(e[1:], 2 * e[-2]))
                rate = np.array([np.nan if x is None else x for x in c["rate"]], float)
                lo = np.array([np.nan if x is None else x[0] for x in c.get("ci", [None] * len(rate))], float)
                hi = np.array([np.nan if x is None else x[1] for x in c.get("ci", [None] * len(rate))], float)
                ax.axis("on")
                ax.errorbar(mid, rate, yerr=[np.nan_to_num(rate - lo), np.nan_to_num(hi - rate)], fmt="o", ms=3,
                            color=col, alpha=0.7, capsize=2, label=det)
                if v["f90"].get("coef"):
                    ax.plot(ff, logistic_curve(v["f90"]["coef"], ff, 0.1), "-", color=col)
                if v.get("floor_N"):
                    ax.axvline(v["floor_N"], color=col, ls="--", lw=0.8)
                ax.set(title=f"{rb} link {link}", xscale="log", ylim=(-0.05, 1.05), xlabel="peak force, N")
                ax.xaxis.set_minor_formatter(NullFormatter())
                ax.grid(alpha=0.3)
        axs[i][0].set_ylabel("detection probability")
        axs[i][0].legend(fontsize=6)
    fig.tight_layout()
    _save(fig, Path(out_dir) / "detection_vs_force.png")
    plt.close(fig)
