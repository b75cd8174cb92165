"""The paper's figures re-made with matplotlib (imported lazily; Agg backend, files only).

fig_histograms   eps per joint with the fitted normal              (paper Fig. 4 adaptive / Fig. 6 PD)
fig_torques      tau_a against tau_d over time                      (Fig. 5)
fig_collision    |eps - mu| with the k sigma band and the detection (Fig. 7)
fig_params       a_hat against the true base parameters over time
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path):
    from armguard.fileio import atomic_write

    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png"))
    _plt().close(fig)
    return Path(path)


def fig_histograms(eps, path, title="eps = tau_a - tau_d"):
    plt = _plt()
    n = eps.shape[1]
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 2.8))
    for i, ax in enumerate(np.atleast_1d(axes)):
        e = eps[:, i]
        mu, sd = e.mean(), e.std(ddof=1)
        ax.hist(e, bins=60, density=True, color="0.7")
        x = np.linspace(mu - 5 * sd, mu + 5 * sd, 200)
        ax.plot(x, np.exp(-0.5 * ((x - mu) / sd) ** 2) / (sd * np.sqrt(2 * np.pi)), "k-")
        ax.set_title(f"joint {i + 1}: mu={mu:.3g}, sigma={sd:.3g} N m", fontsize=8)
        ax.set_xlabel("N m")
    fig.suptitle(title, fontsize=9)
    return _save(fig, path)


def fig_torques(t, tau_a, tau_d, path):
    plt = _plt()
    n = tau_a.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.8 * n), sharex=True)
    for i, ax in enumerate(np.atleast_1d(axes)):
        ax.plot(t, tau_a[:, i], lw=0.6, label="tau_a (commanded)")
        ax.plot(t, tau_d[:, i], lw=0.8, label="tau_d (reference)")
        ax.set_ylabel(f"joint {i + 1}, N m", fontsize=8)
    np.atleast_1d(axes)[0].legend(fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel("t, s")
    return _save(fig, path)


def fig_collision(t, r, mu, thr, path, t_detect=None, t_contact=None, force=None):
    plt = _plt()
    n = r.shape[1]
    rows = n + (1 if force is not None else 0)
    fig, axes = plt.subplots(rows, 1, figsize=(7, 1.8 * rows), sharex=True)
    axes = np.atleast_1d(axes)
    for i in range(n):
        ax = axes[i]
        ax.plot(t, r[:, i] - mu[i], lw=0.6)
        ax.axhspan(-thr[i], thr[i], color="0.85")
        ax.set_ylabel(f"eps{i + 1} - mu, N m", fontsize=8)
    if force is not None:
        axes[-1].plot(t, force, "k", lw=0.8)
        axes[-1].set_ylabel("contact force, N", fontsize=8)
    for ax in axes:
        if t_contact is not None:
            ax.axvline(t_contact, color="tab:orange", lw=0.8, ls="--")
        if t_detect is not None:
            ax.axvline(t_detect, color="tab:red", lw=0.8)
    axes[-1].set_xlabel("t, s  (dashed: contact, solid: detection)")
    return _save(fig, path)


def fig_params(t, a_log, a_true, names, path):
    plt = _plt()
    p = len(names)
    cols = 6
    rows = int(np.ceil(p / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(2.2 * cols, 1.6 * rows), sharex=True)
    for j, ax in enumerate(axes.ravel()):
        if j >= p:
            ax.axis("off")
            continue
        ax.plot(t, a_log[:, j], lw=0.8)
        ax.axhline(a_true[j], color="k", ls="--", lw=0.7)
        ax.set_title(names[j], fontsize=7)
        ax.tick_params(labelsize=6)
    fig.suptitle("a_hat (line) against the true base parameters read back from PyBullet (dashed)", fontsize=8)
    return _save(fig, path)
