"""Which tail model extrapolates: calibrate k on a short collision-free window, count on much longer held-out runs.

For each arm: identification (60 s, the `identify` scenario), then collision-free runs of the identification
motion (other seeds) with the rule's prefilter and band (experiments.runs.calibration_segments): CAL_RUNS x
RUN_S seconds to calibrate on, HELD_RUNS x RUN_S seconds held out (other seeds). For each tail model and each
rate (per hour, any joint) it prints the blocks (1 s) of the held-out data in which some joint's persistent
excursion exceeded its k: expected = rate x held-out hours, observed = the count. Also the default target
(0.1/h) and the former benchmark rule (k = max(3, 1.4 x the largest persistent excursion)).

    nice -n 5 .venv/bin/python studies/tail_models.py [--robots arm3,panda] [--out studies/out/tail_models.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from armguard.runtime.control import tailfit as TF
from armguard.runtime.control import thresholds as TH
from armguard.runtime.experiments.adaptive_identification import identification_scenario, identify_robot
from armguard.runtime.experiments.runs import calibration_segments
from armguard.runtime.model import load_model

ROBOTS = ("planar2", "arm3", "puma560", "ur5", "panda")
RUN_S, CAL_RUNS, HELD_RUNS = 20.0, 3, 15
RATES = (3600.0, 360.0, 60.0, 10.0, 0.1)
MODELS = {"gumbel": ("gumbel", 0), "gev": ("gev", 0), "upper": ("upper", 0), "gumbel+boot": ("gumbel", 200),
          "gev+boot": ("gev", 200), "upper+boot": ("upper", 200)}
CACHE = Path("/tmp/armguard_tail_models")


def maxima(segs, mu, sigma, dt):
    P = int(round(TH.STRUCTURE["persistence_s"] / dt))
    B = int(round(TH.BLOCK_S / dt))
    out, ymax = [], -np.inf
    for r, b in segs:
        y = TF.persistent_excursion((np.abs(r - mu) - b) / sigma, P)
        ymax = np.maximum(ymax, y.max(axis=0))
        out.append(TF.block_maxima(y, B))
    return np.vstack(out), ymax


def segments(robot, detectors):
    """(calibration, held-out) segments and dt, cached in CACHE (the runs are the costly part)."""
    import pickle

    f = CACHE / f"{robot}.pkl"
    if f.exists():
        return pickle.loads(f.read_bytes())
    m = load_model(robot)
    _, ident, _ = identify_robot(m, duration=60.0)
    sc = identification_scenario(m.name, duration=RUN_S, seed=100)
    cal, a, _, dt = calibration_segments(sc, m, ident["a_hat"], detectors, repeats=CAL_RUNS, seed0=100)
    held, _, _, _ = calibration_segments(sc, m, a, detectors, repeats=HELD_RUNS, seed0=5000)
    CACHE.mkdir(parents=True, exist_ok=True)
    f.write_bytes(pickle.dumps((cal, held, dt)))
    return cal, held, dt


def study(robot, detectors=("residual", "momentum", "id")):
    m = load_model(robot)
    cal, held, dt = segments(robot, detectors)
    res = {"robot": robot, "calibration_s": CAL_RUNS * (RUN_S - 0.2), "heldout_s": HELD_RUNS * (RUN_S - 0.2),
           "detectors": {}}
    for d in detectors:
        allr = np.vstack([r for r, _ in cal[d]])
        mu, sigma = allr.mean(axis=0), allr.std(axis=0, ddof=1)
        Mc, ymax = maxima(cal[d], mu, sigma, dt)
        Mh, _ = maxima(held[d], mu, sigma, dt)
        n = m.n
        hours = len(Mh) * TH.BLOCK_S / 3600.0
        rows = {}
        for name, (model, boot) in MODELS.items():
            rows[name] = []
            for rate in RATES:
                p = min(rate / n * TH.BLOCK_S / 3600.0, 0.5)
                k = np.array([TF.exceedance_level(Mc[:, i], p, model, boot, TH.BOOT_LEVEL, seed=i) for i in range(n)])
                obs = int(np.any(Mh > k, axis=1).sum())
                rows[name].append({"rate_per_h": rate, "expected": rate * hours, "observed": obs,
                                   "k": k.round(2).tolist()})
        km = np.maximum(3.0, 1.4 * ymax)
        rows["margin 1.4x"] = [{"rate_per_h": None, "expected": None, "observed": int(np.any(Mh > km, axis=1).sum()),
                                "k": km.round(2).tolist()}]
        res["detectors"][d] = {"blocks_cal": len(Mc), "blocks_heldout": len(Mh), "largest_heldout": Mh.max(axis=0)
                               .round(2).tolist(), "largest_cal": ymax.round(2).tolist(), "models": rows}
    return res


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--out", default="studies/out/tail_models.json")
    a = ap.parse_args(argv)
    out = []
    for robot in a.robots.split(","):
        t0 = time.time()
        r = study(robot)
        out.append(r)
        print(f"== {robot}: calibrated on {r['calibration_s']:.0f} s, held out {r['heldout_s']:.0f} s "
              f"({time.time() - t0:.0f} s wall)")
        for d, v in r["detectors"].items():
            print(f"  {d}: largest excursion cal {v['largest_cal']}, held-out {v['largest_heldout']}")
            for name, rows in v["models"].items():
                cells = "  ".join(f"{x['rate_per_h']:g}/h: {x['expected']:.2f} vs {x['observed']}"
                                  if x["rate_per_h"] else f"held-out blocks over k: {x['observed']}" for x in rows)
                print(f"    {name:12s} {cells}")
        sys.stdout.flush()
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
