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
from armguard.runtime.bench import scoring as SC
from armguard.runtime.bench.seqdet import SEQ  # noqa: E402

DETS = ("adaptive", "adaptive+", "pdff", "momentum", "id") + tuple(SEQ)
HEAD = "full"                    # the headline condition: noise + friction + payload
LEVELS_FA = (0.0, 1.0, 5.0)      # false alarms per hour at which detectors are compared
W_REF = 0.1                      # s, the pulse width at which F90 is reported (the target)


def _cfg():
    from armguard.runtime.bench import cases as BC
    from armguard.runtime.bench import detection as B
    from armguard.runtime.bench import evaluate as EV
    from armguard.runtime.bench import seqdet as SQ

    return {"ks": B.KS, "persistence_steps": B.PS, "persistence_ms": B.PERSISTENCE_MS, "margin": B.MARGIN,
            "k_rule": B.k_rule(),
            "reversal_velocity": B.REV_V, "adaptive_plus": B.ADAPTIVE_PLUS, "observer_gain": B.OBSERVER_GAIN,
            "arm_s": B.ARM_S, "grace_s": B.GRACE_S, "refractory_s": B.REFRACTORY_S, "controller": BC.CONTROLLER,
            "robots": BC.ROBOTS, "force_edges": B.FORCE_EDGES, "pulse_N": BC.PULSE_N, "pulse_s": BC.PULSE_S,
            "pulses_per_run": BC.PULSES, "strong": {"peak_N": EV.STRONG_N, "x_reference_threshold": EV.STRONG_REF,
                                                   "reference": "k_paper x calibration sigma of adaptive's raw eps"},
            "prefilter_ms": B.PREFILTER_MS,
            "sequential": {"detectors": SQ.SEQ, "ar_order": SQ.AR_ORDER, "shift_sigma": SQ.SHIFT,
                           "max_window": SQ.MAX_WINDOW, "arl_hours": SQ.ARL_HOURS, "threshold_scales": SQ.HS},
            "f90_width_s": W_REF}


def _sel(records, robot, det, fam=None, cond=None):
    return [r for r in records if r["robot"] == robot and r["detector"] == det and not r.get("excluded")
            and (fam is None or r["scenario"] in (fam if isinstance(fam, tuple) else (fam,)))
            and (cond is None or r["condition"] == cond)]


def _grid(det, ks, ps):
    from armguard.runtime.bench.seqdet import HS

    return (HS, (1,)) if det in SEQ else (ks, ps)


def roc_tables(records, robot, ks, ps) -> dict:
    """Per detector: ROC over its grid (k x P for the threshold rule, threshold scales for sequential tests)
    from the impact pulses (detection) and free runs (false alarms), the delay-against-false-alarm curve on the
    strong pulses (the same denominator for every detector), and the operating points at LEVELS_FA."""
    out = {}
    for det in DETS:
        imp = _sel(records, robot, det, "impact", HEAD)
        free = _sel(records, robot, det, "free", HEAD)
        if not imp or not free:
            continue
        gk, gp = _grid(det, ks, ps)
        expo = sum(r["exposure_s"] for r in free)
        d = M.roc([np.asarray(r["roc_delay_ms"], float) for r in imp], [r["roc_alarms"] for r in free], expo)
        strong = [np.asarray(r["roc_delay_ms"], float) for r in imp if r.get("strong")]
        ds = M.roc(strong, [r["roc_alarms"] for r in free], expo) if strong else None
        d["grid"] = {"k": list(gk), "persistence_steps": list(gp)}
        j = list(gp).index(5) if 5 in gp else 0
        fa, rate = np.asarray(d["fa_per_hour"], float)[:, j], np.asarray(d["detection_rate"], float)[:, j]
        srate = np.asarray(ds["detection_rate"], float)[:, j] if ds else np.full(len(gk), np.nan)
        sdel = np.asarray(ds["median_delay_ms"], float)[:, j] if ds else np.full(len(gk), np.nan)
        d["curve"] = [{"k": float(k), "fa_per_hour": float(f), "detection_rate": float(x), "strong_rate": float(y),
                       "strong_median_delay_ms": None if not np.isfinite(z) else float(z)}
                      for k, f, x, y, z in zip(gk, fa, rate, srate, sdel)]
        d["zero_fa"] = M.operating_point(d, gk, gp, 0.0)
        d["zero_fa_p5"] = M.operating_point(d, gk, gp, 0.0, persistence=5) if 5 in gp else d["zero_fa"]
        d["at_fa"] = {}
        for lv in LEVELS_FA:
            ok = [c for c in d["curve"] if c["fa_per_hour"] <= lv]
            d["at_fa"][str(lv)] = min(ok, key=lambda c: c["k"]) if ok else None
        d["strong_pulses"] = len(strong)
        out[det] = d
    return out


def force_table(imp, edges) -> dict:
    """Per link of the impact pulses: binned detection rates (Clopper-Pearson), F90 at W_REF with its
    bootstrap interval (scoring.f90, width as a covariate) and the physical floors (90th percentile over the
    link's pulses of the force whose torque just reaches the threshold: the detector's own, and the shared
    reference)."""
    out = {}
    for link in sorted({r["truth"]["link"] for r in imp}):
        rs = [r for r in imp if r["truth"]["link"] == link]
        F = [r["truth"]["peak_N"] for r in rs]
        det = [bool(r["detected"]) for r in rs]
        w = [r["truth"].get("width_s", r["truth"]["end_s"] - r["truth"]["onset_s"]) for r in rs]
        f9 = SC.f90(F, det, w, W_REF)
        fl = [r.get("floor_N") for r in rs if r.get("floor_N") is not None]
        flr = [r.get("floor_ref_N") for r in rs if r.get("floor_ref_N") is not None]
        p90 = lambda v: float(np.percentile(np.minimum(v, 1e6), 90)) if v else None  # noqa: E731
        out[str(link)] = {"curve": SC.binned_rates(F, det, edges), "f90": f9, "min_detectable_N": f9["F90_N"],
                          "floor_N": p90(fl), "floor_ref_N": p90(flr), "runs": len(rs),
                          "widths_s": [float(min(w)), float(max(w))] if w else None}
    return out


def _iso_by_link(recs) -> dict:
    """Per true link: {'n', 'named' (how often each link was named, default rule), and each rule's accuracy}."""
    out: dict = {}
    for r in recs:
        link = str(r["truth"]["link"])
        e = out.setdefault(link, {"n": 0, "named": {}, "correct": {}})
        e["n"] += 1
        got = str(r["isolation"]["link"])
        e["named"][got] = e["named"].get(got, 0) + 1
        for rule, x in (r["isolation"].get("by_rule") or {"nested": r["isolation"]}).items():
            e["correct"][rule] = e["correct"].get(rule, 0) + bool(x["correct"])
    return {k: {"n": v["n"], "named": v["named"], "accuracy": {ru: c / v["n"] for ru, c in v["correct"].items()}}
            for k, v in sorted(out.items(), key=lambda kv: int(kv[0]))}


def headline(records, robot) -> dict:
    """The figures the issue asks for, on the headline condition of one robot."""
    h = {}
    for det in DETS:
        row = {}
        free = _sel(records, robot, det, "free", HEAD)
        if free:
            expo = sum(r["exposure_s"] for r in free)
            row.update({"free_hours": expo / 3600, "false_alarms": sum(r["alarms"] for r in free),
                        # of them, in runs the fail-safe stopped for a fault (e.g. a velocity-limit overshoot)
                        "false_alarms_in_fault_runs": sum(r["alarms"] for r in free if r.get("fault")),
                        "free_runs_with_fault": sum(bool(r.get("fault")) for r in free)})
            if all(r.get("paper_alarms") is not None for r in free):
                row["paper_rule_false_alarms"] = sum(r["paper_alarms"] for r in free)
        imp = _sel(records, robot, det, "impact", HEAD)
        if imp:
            strong = [r for r in imp if r.get("strong")]
            det_ = [r for r in imp if r["detected"]]
            iso = [r["isolation"] for r in det_ if r.get("isolation") and r["isolation"]["correct"] is not None]
            row.update({"impacts": len(imp), "impacts_detected": len(det_), "strong_impacts": len(strong),
                        "strong_detected": sum(r["detected"] for r in strong),
                        "delay_ms": M.percentiles([r["delay_ms"] for r in det_]),
                        "strong_delay_ms": M.percentiles([r["delay_ms"] for r in strong if r["detected"]]),
                        # the same detected strong impacts: an oracle's delay on the true external torque at
                        # this detector's threshold (metrics.oracle_delay_ms), and the detector's excess over it
                        "strong_oracle_delay_ms": M.percentiles([r.get("oracle_delay_ms") for r in strong
                                                                 if r["detected"]]),
                        "strong_excess_delay_ms": M.percentiles(
                            [r["delay_ms"] - r["oracle_delay_ms"] for r in strong
                             if r["detected"] and r.get("oracle_delay_ms") is not None]),
                        "premature": sum(bool(r["premature"]) for r in imp),
                        "isolation_accuracy": (sum(i["correct"] for i in iso) / len(iso)) if iso else None,
                        "isolated": len(iso),
                        "isolation_accuracy_by_rule": {
                            rule: sum(i["by_rule"][rule]["correct"] for i in iso) / len(iso)
                            for rule in (iso[0].get("by_rule") or {})} if iso else None,
                        "isolation_point_error_m": M.percentiles([i.get("point_error_m") for i in iso]),
                        "isolation_by_link": _iso_by_link([r for r in det_ if r.get("isolation")
                                                           and r["isolation"]["correct"] is not None]),
                        "force_estimate_rel_error": M.percentiles(
                            [abs(i["magnitude_N"] - i["true_N"]) / i["true_N"] for i in iso if i["true_N"] > 0])})
            ft = force_table(imp, _edges())
            row["min_detectable_N"] = {k: v["min_detectable_N"] for k, v in ft.items()}
            row["F90_ci_N"] = {k: v["f90"]["ci_N"] for k, v in ft.items()}
            row["floor_N"] = {k: v["floor_N"] for k, v in ft.items()}
            row["floor_ref_N"] = {k: v["floor_ref_N"] for k, v in ft.items()}
        runs = {r.get("run_case", r["case"]): r["armed"] for r in free + imp if r.get("armed")}
        if runs:                 # the calibrated arming: how long the rule stayed at its unarmed level
            row["unarmed_s"] = M.percentiles([a["after_s"] for a in runs.values()])
            row["arm_timeouts"] = sum(a["by"] == "quiet-timeout" for a in runs.values())
        push = _sel(records, robot, det, "push", HEAD)
        if push:
            row.update({"push_runs": len(push), "push_detected": sum(r["detected"] for r in push),
                        "push_strong": sum(bool(r.get("strong")) for r in push),
                        "push_strong_detected": sum(r["detected"] for r in push if r.get("strong")),
                        "push_over_fraction": float(np.mean([r.get("over_fraction", 0.0) for r in push])),
                        "push_force_at_detect_N": M.percentiles([r.get("force_at_detect_N") for r in push])})
        if row:
            h[det] = row
    return h


def _edges():
    from armguard.runtime.bench.detection import FORCE_EDGES

    return FORCE_EDGES


def force_tables(records, robots) -> dict:
    return {rb: {d: force_table(_sel(records, rb, d, "impact", HEAD), _edges()) for d in DETS
                 if _sel(records, rb, d, "impact", HEAD)} for rb in robots}


def build_results(records, ctx, timing, cases, quick, wall_s, executor="", suite=None) -> dict:
    from armguard.runtime.bench.detection import KS, PS

    robots = sorted({r["robot"] for r in records})
    sims = sum(3 + (2 if c.closed_loop else 0) - (c.family == "cold") for c in cases)
    summary = {"records": len(records), "cases": len(cases), "wall_s": wall_s, "executor": executor,
               "simulations": sims, "per_robot": {}}
    for rb in robots:
        cs = [c for c in cases if c.robot == rb]
        summary["per_robot"][rb] = {"cases": len(cs), "simulated_s": sum(c.duration for c in cs),
                                    "free_hours": sum(c.duration for c in cs if c.family == "free") / 3600}
    return {"format": 1, "suite": suite or ("quick" if quick else "default"),
            "machine": {"python": platform.python_version(), "cpus": os.cpu_count(),
                        "date": time.strftime("%Y-%m-%d %H:%M:%S")},
            "summary": summary, "config": _cfg(), "identification": ctx["identification"],
            "calibration": ctx["calibration"], "compute_us": {t["robot"]: t for t in timing},
            "headline": {rb: headline(records, rb) for rb in robots},
            "roc": {rb: roc_tables(records, rb, KS, PS) for rb in robots},
            "force": force_tables(records, robots),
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
