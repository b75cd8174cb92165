"""The monitored residual of a replay split by joint speed: where a joint is slow (stiction) against moving.

    python studies/residual_by_speed.py LOG REPLAY_DIR --robot ROBOT [--v-slow 0.05]

LOG is the log `armguard replay` ran on, REPLAY_DIR its --out folder (samples.npz). For each joint, over the
samples outside labelled collisions (label 0, when the replay had --labels) with a finite residual, the
residual's RMS about the calibration mean mu and its 99.9th percentile |r - mu|, on the samples where the
logged |qd_i| < v_slow rad/s and on the others, and the median threshold (k sigma) the rule used; then per
labelled collision (a run of label 1) the peak over its samples of max_i |r_i - mu_i| / threshold_i (> 1: over
the threshold on some joint) and that joint. Units: N m.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def split(log, samples, v_slow=0.05) -> dict:
    """{fraction_slow, rms_slow, rms_moving, p999_slow, p999_moving, threshold_median} per joint (lists)."""
    t, res, mu = samples["t"], samples["residual"], samples["mu"]
    n = res.shape[1]
    lab = samples["label"] if "label" in samples.files else np.zeros(len(t))
    ok = (lab == 0) & np.all(np.isfinite(res), axis=1)
    qd = np.column_stack([np.interp(t, log.t, log.qd[:, i]) for i in range(n)])
    slow = np.abs(qd) < v_slow
    out = {k: [] for k in ("fraction_slow", "rms_slow", "rms_moving", "p999_slow", "p999_moving")}
    for i in range(n):
        d = np.abs(res[:, i] - mu[i])
        for name, cls in (("slow", ok & slow[:, i]), ("moving", ok & ~slow[:, i])):
            out[f"rms_{name}"].append(float(np.sqrt(np.mean(d[cls] ** 2))) if cls.any() else float("nan"))
            out[f"p999_{name}"].append(float(np.quantile(d[cls], 0.999)) if cls.any() else float("nan"))
        out["fraction_slow"].append(float(np.mean(slow[ok, i])))
    out["threshold_median"] = np.median(samples["threshold"][ok], axis=0).tolist()
    return out


def contacts(samples) -> list:
    """[(start s, peak ratio, joint 1-based)] per labelled collision: max over its samples and joints of
    |r - mu| / threshold."""
    if "label" not in samples.files:
        return []
    t, lab = samples["t"], samples["label"]
    ratio = np.abs(samples["residual"] - samples["mu"]) / samples["threshold"]
    ratio = np.where(np.isfinite(ratio), ratio, 0.0)
    edges = np.flatnonzero(np.diff(np.r_[0, (lab > 0).astype(int), 0]))
    out = []
    for a, b in zip(edges[::2], edges[1::2]):
        k, j = np.unravel_index(np.argmax(ratio[a:b]), ratio[a:b].shape)
        out.append((float(t[a]), float(ratio[a + k, j]), int(j) + 1))
    return out


def main(argv=None) -> int:
    from armguard.console import grid_table, num
    from armguard.runtime.logs.io import read_log
    from armguard.runtime.model import load_model

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("log")
    p.add_argument("replay_dir")
    p.add_argument("--robot", required=True)
    p.add_argument("--v-slow", type=float, default=0.05)
    a = p.parse_args(argv)
    model = load_model(a.robot)
    log = read_log(a.log, n=model.n)
    with np.load(Path(a.replay_dir) / "samples.npz") as s:
        r = split(log, s, a.v_slow)
        c = contacts(s)
    rows = [[str(i + 1), f"{r['fraction_slow'][i]:.2f}", num(r["rms_slow"][i], 3), num(r["rms_moving"][i], 3),
             num(r["p999_slow"][i], 3), num(r["p999_moving"][i], 3), num(r["threshold_median"][i], 3)]
            for i in range(model.n)]
    print(grid_table(["joint", "slow fraction", "RMS slow", "RMS moving", "p99.9 slow", "p99.9 moving",
                      "threshold (median)"], rows))
    if c:
        print(grid_table(["collision at, s", "peak |r - mu| / threshold", "joint"],
                         [[f"{t0:.2f}", f"{x:.2f}", str(j)] for t0, x, j in c]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
