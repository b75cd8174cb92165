"""Results of the detection benchmark (runtime.bench_detection): the tables behind results.json.

build_results(...) -> dict (config, identification, calibration, aggregate table per robot x detector x
scenario, headline, ROC, detection-vs-force, compute time, one record per run); write_results writes it
atomically. The markdown report and the plots are runtime.bench_report / runtime.bench_plots.
"""

from __future__ import annotations

import json
import math
import os
import platform
import time
from pathlib import Path

import numpy as np

from armguard.fileio import atomic_write
from armguard.runtime.bench import metrics as M

DETS = ("adaptive", "adaptive+", "pdff", "momentum")
HEAD = "full"                    # the headline condition: noise + friction + payload


def _cfg():
    from armguard.runtime.bench import cases as BC
    from armguard.runtime.bench import detection as B

    return {"ks": B.KS, "persistence_steps": B.PS, "persistence_ms": B.PERSISTENCE_MS, "margin": B.MARGIN,
            "reversal_velocity": B.REV_V, "adaptive_plus": B.ADAPTIVE_PLUS, "observer_gain": B.OBSERVER_GAIN,
            "arm_s": B.ARM_S, "grace_s": B.GRACE_S, "refractory_s": B.REFRACTORY_S, "controller": BC.CONTROLLER,
            "robots": BC.ROBOTS, "force_edges": B.FORCE_EDGES}


def _sel(records, robot, det, fam=None, cond=None):
    return [r for r in records if r["robot"] == robot and r["detector"] == det and not r.get("excluded")
            and (fam is None or r["scenario"] in (fam if isinstance(fam, tuple) else (fam,)))
            and (cond is None or r["condition"] == cond)]


def roc_tables(records, robot, ks, ps) -> dict:
    """Per detector: ROC over (k, P) from the impact runs (detection) and free runs (false alarms)."""
    out = {}
    for det in DETS:
        imp = _sel(records, robot, det, "impact", HEAD)
        free = _sel(records, robot, det, "free", HEAD)
        if not imp or not free:
            continue
        d = M.roc([np.asarray(r["roc_delay_ms"], float) for r in imp], [r["roc_alarms"] for r in free],
                  sum(r["exposure_s"] for r in free))
        d["zero_fa"] = M.operating_point(d, ks, ps, 0.0)
        d["zero_fa_p5"] = M.operating_point(d, ks, ps, 0.0, persistence=5)
        out[det] = d
    return out


def headline(records, robot) -> dict:
    """The figures the issue asks for, on the headline condition of one robot."""
    h = {}
    for det in DETS:
        row = {}
        free = _sel(records, robot, det, "free", HEAD)
        if free:
            expo = sum(r["exposure_s"] for r in free)
            row.update({"free_hours": expo / 3600, "false_alarms": sum(r["alarms"] for r in free),
                        "paper_rule_false_alarms": sum(r["paper_alarms"] for r in free)})
        imp = _sel(records, robot, det, "impact", HEAD)
        if imp:
            strong = [r for r in imp if r["strength"] >= 2.0]
            det_ = [r for r in imp if r["detected"]]
            row.update({"impacts": len(imp), "impacts_detected": len(det_), "strong_impacts": len(strong),
                        "strong_detected": sum(r["detected"] for r in strong),
                        "delay_ms": M.percentiles([r["delay_ms"] for r in det_]),
                        "strong_delay_ms": M.percentiles([r["delay_ms"] for r in strong if r["detected"]]),
                        "premature": sum(r["premature"] for r in imp)})
            row["min_detectable_N"] = {k: v["min_detectable_N"] for k, v in M.force_table(imp, _edges()).items()}
        push = _sel(records, robot, det, "push", HEAD)
        if push:
            row.update({"push_runs": len(push), "push_detected": sum(r["detected"] for r in push),
                        "push_strong": sum(r["strength"] >= 2.0 for r in push),
                        "push_strong_detected": sum(r["detected"] for r in push if r["strength"] >= 2.0),
                        "push_over_fraction": float(np.mean([r["over_fraction"] for r in push])),
                        "push_force_at_detect_N": M.percentiles([r.get("force_at_detect_N") for r in push])})
        if row:
            h[det] = row
    return h


def _edges():
    from armguard.runtime.bench.detection import FORCE_EDGES

    return FORCE_EDGES


def build_results(records, ctx, timing, cases, quick, wall_s, executor="") -> dict:
    from armguard.runtime.bench.detection import KS, PS

    robots = sorted({r["robot"] for r in records})
    sims = sum(3 + (2 if c.closed_loop else 0) - (c.family == "cold") for c in cases)
    summary = {"records": len(records), "cases": len(cases), "wall_s": wall_s, "executor": executor,
               "simulations": sims, "per_robot": {}}
    for rb in robots:
        cs = [c for c in cases if c.robot == rb]
        summary["per_robot"][rb] = {"cases": len(cs), "simulated_s": sum(c.duration for c in cs),
                                    "free_hours": sum(c.duration for c in cs if c.family == "free") / 3600}
    return {"format": 1, "suite": "quick" if quick else "default",
            "machine": {"python": platform.python_version(), "cpus": os.cpu_count(),
                        "date": time.strftime("%Y-%m-%d %H:%M:%S")},
            "summary": summary, "config": _cfg(), "identification": ctx["identification"],
            "calibration": ctx["calibration"], "compute_us": {t["robot"]: t for t in timing},
            "headline": {rb: headline(records, rb) for rb in robots},
            "roc": {rb: roc_tables(records, rb, KS, PS) for rb in robots},
            "force": {rb: {d: M.force_table(_sel(records, rb, d, "impact", HEAD), _edges()) for d in DETS
                           if _sel(records, rb, d, "impact", HEAD)} for rb in robots},
            "aggregate": M.aggregate(records), "records": records}


# --- writing ---------------------------------------------------------------------------------------

def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return None if not math.isfinite(x) else round(float(x), 6)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def _atomic(path: Path, write) -> None:
    atomic_write(path, write)


def write_results(path: Path, results: dict) -> None:
    """results.json: everything but the records indented; one record per line."""
    res = _clean(results)
    recs = res.pop("records")
    head = json.dumps(res, indent=1)[:-2]
    body = ",\n".join(json.dumps(r, separators=(",", ":")) for r in recs)
    text = f'{head},\n "records": [\n{body}\n ]\n}}\n'

    def w(tmp):
        Path(tmp).write_text(text)
    _atomic(Path(path), w)
