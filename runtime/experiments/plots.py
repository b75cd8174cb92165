"""The paper's figures re-made with matplotlib (imported lazily; Agg backend, files only).

fig_histograms   eps per joint with the fitted normal, as a probability density   (paper Fig. 4 adaptive / Fig. 6 PD)
fig_torques      tau_a against tau_d over time, contact and detection marked   (Fig. 5)
fig_collision    eps - mu against the threshold the monitor applied at each step, contact / detection / stop
                 marked, and the contact force read back from PyBullet          (Fig. 7)
fig_params       the estimate's convergence: ||a_hat - a|| / ||a|| and each base parameter's error over time

Long runs are thinned for drawing (at most MAX_POINTS per curve, keeping each bin's extremes so peaks stay);
the data files keep every sample.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

MAX_POINTS = 4000          # per curve (min/max pairs of bins): a 20 s run at 1 kHz draws 4000, not 20000 points
MARKS = {"contact": dict(color="tab:orange", ls="--", lw=1.0), "detection": dict(color="tab:red", ls="-", lw=1.0),
         "stop": dict(color="tab:purple", ls=":", lw=1.2)}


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


def thin(t, y, max_points: int = MAX_POINTS):
    """(t, y) with y (N,) or (N, m) reduced to about max_points rows: per bin the samples at the min and the
    max of the first column (in time order), so a peak or a threshold crossing is never dropped."""
    t, y = np.asarray(t), np.asarray(y)
    N = len(t)
    if N <= max_points:
        return t, y
    b = max_points // 2
    edges = np.linspace(0, N, b + 1).astype(int)
    y1 = y if y.ndim == 1 else y[:, 0]
    idx = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        if hi <= lo:
            continue
        seg = y1[lo:hi]
        if np.all(np.isnan(seg)):
            idx += [lo]
            continue
        i, j = lo + int(np.nanargmin(seg)), lo + int(np.nanargmax(seg))
        idx += sorted({i, j})
    idx = np.asarray(idx)
    return t[idx], y[idx]


def _marks(ax, t_contact=None, t_detect=None, t_stop=None, label=False):
    for name, tm in (("contact", t_contact), ("detection", t_detect), ("stop", t_stop)):
        if tm is not None:
            ax.axvline(tm, label=f"{name} ({tm:.3f} s)" if label else None, **MARKS[name])


def fig_histograms(eps, path, title="eps = tau_a - tau_d"):
    """eps (N, n) N m: per joint a density histogram with the fitted normal N(mu, sigma^2)."""
    plt = _plt()
    n = eps.shape[1]
    fig, axes = plt.subplots(1, n, figsize=(3.0 * n + 0.4, 3.0), squeeze=False, layout="constrained")
    for i, ax in enumerate(axes[0]):
        e = eps[:, i]
        mu, sd = e.mean(), e.std(ddof=1)
        ax.hist(e, bins=60, density=True, color="0.7", label="eps samples")
        x = np.linspace(mu - 5 * sd, mu + 5 * sd, 200)
        ax.plot(x, np.exp(-0.5 * ((x - mu) / sd) ** 2) / (sd * np.sqrt(2 * np.pi)), "k-", label="normal fit")
        ax.set_title(f"joint {i + 1}\nmu = {mu:.3g} N m, sigma = {sd:.3g} N m", fontsize=8)
        ax.set_xlabel(f"eps{i + 1}, N m", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0, 0].set_ylabel("probability density, 1/(N m)", fontsize=8)
    axes[0, 0].legend(fontsize=6, loc="upper left")
    fig.suptitle(title, fontsize=9)
    return _save(fig, path)


def fig_torques(t, tau_a, tau_d, path, t_contact=None, t_detect=None, t_stop=None,
                title="commanded torque tau_a against the reference tau_d (paper Fig. 5)"):
    """tau_a, tau_d (N, n) N m against t (N,) s, one panel per joint; contact / detection / stop marked."""
    plt = _plt()
    n = tau_a.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.7 * n + 0.7), sharex=True, squeeze=False, layout="constrained")
    for i, ax in enumerate(axes[:, 0]):
        ax.plot(*thin(t, tau_a[:, i]), lw=0.6, label="tau_a (commanded)")
        ax.plot(*thin(t, tau_d[:, i]), lw=0.8, label="tau_d (reference: desired trajectory, a_hat)")
        _marks(ax, t_contact, t_detect, t_stop, label=i == 0)
        ax.set_ylabel(f"joint {i + 1}, N m", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0, 0].legend(fontsize=6, ncol=2, loc="upper left")
    axes[-1, 0].set_xlabel("t, s")
    fig.suptitle(title, fontsize=9)
    return _save(fig, path)


def fig_collision(t, r, mu, thr, path, t_detect=None, t_contact=None, force=None, t_stop=None, title=None,
                  band_label=None):
    """eps - mu (N, n) N m against +-threshold: thr (N, n) is the threshold the monitor applied at each step
    (drawn as it is); thr (n,) a constant k sigma (labelled so: the run did not record its threshold).
    force (N,) N: the total contact force read back from PyBullet (scoring only)."""
    plt = _plt()
    n = r.shape[1]
    thr = np.asarray(thr, float)
    applied = thr.ndim == 2
    rows = n + (1 if force is not None else 0)
    fig, axes = plt.subplots(rows, 1, figsize=(7, 1.6 * rows + 0.8), sharex=True, squeeze=False,
                             layout="constrained")
    axes = axes[:, 0]
    for i in range(n):
        ax = axes[i]
        ax.plot(*thin(t, r[:, i] - mu[i]), lw=0.6, color="C0", label="eps - mu")
        if applied:
            tt, th = thin(t, thr[:, i])
            ax.fill_between(tt, -th, th, color="0.85", step="post", label="+-threshold applied (k sigma s + band)")
        else:
            ax.axhspan(-thr[i], thr[i], color="0.85",
                       label=band_label or "+-k sigma (constant: the run kept no threshold)")
        _marks(ax, t_contact, t_detect, t_stop, label=i == 0)
        ax.set_ylabel(f"eps{i + 1} - mu{i + 1}, N m", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=6, ncol=2, loc="upper left")
    if force is not None:
        axes[-1].plot(*thin(t, force), "k", lw=0.8)
        _marks(axes[-1], t_contact, t_detect, t_stop)
        axes[-1].set_ylabel("contact force, N", fontsize=8)
        axes[-1].tick_params(labelsize=7)
    axes[-1].set_xlabel("t, s")
    fig.suptitle(title or "residual against the threshold (paper Fig. 7)", fontsize=9)
    return _save(fig, path)


def fig_params(t, a_log, a_true, names, path, title=None):
    """Convergence of the estimate a_hat(t) (M, p_b) to the plant's base parameters a (p_b,) read back from
    PyBullet: top ||a_hat - a|| / ||a||; bottom each parameter's |a_hat_j - a_j| / ||a|| (the five largest at the
    end named). Both dimensionless, log scale."""
    plt = _plt()
    a_log, a_true = np.asarray(a_log, float), np.asarray(a_true, float)
    scale = float(np.linalg.norm(a_true)) or 1.0
    err = np.linalg.norm(a_log - a_true, axis=1) / scale
    each = np.abs(a_log - a_true) / scale
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(7, 5.2), sharex=True, layout="constrained")
    ax0.semilogy(t, np.maximum(err, 1e-6), "k", lw=1.0)
    ax0.set_ylabel("||a_hat - a|| / ||a||", fontsize=8)
    ax0.set_title(f"relative error: {err[0]:.3g} at t = {t[0]:.2f} s, {err[-1]:.3g} at t = {t[-1]:.1f} s",
                  fontsize=8)
    worst = set(np.argsort(each[-1])[-5:])
    for j in range(each.shape[1]):
        if j in worst:
            ax1.semilogy(t, np.maximum(each[:, j], 1e-6), lw=1.0, label=names[j])
        else:
            ax1.semilogy(t, np.maximum(each[:, j], 1e-6), lw=0.5, color="0.75")
    ax1.set_ylabel("|a_hat_j - a_j| / ||a||", fontsize=8)
    ax1.set_xlabel("t, s")
    ax1.legend(fontsize=6, ncol=5, loc="lower left", title="largest at the end (grey: the other parameters)",
               title_fontsize=6)
    for ax in (ax0, ax1):
        ax.grid(alpha=0.3, which="both")
        ax.tick_params(labelsize=7)
    fig.suptitle(title or f"parameter convergence ({len(names)} base parameters; a read back from PyBullet)",
                 fontsize=9)
    return _save(fig, path)
