"""`armguard bench detection`: many seeded runs, four detectors, the metrics that decide which to trust.

Phases (each a list of independent jobs, run on a local process pool of `workers` cores, or on a
dask.distributed cluster with `dask=ADDRESS` / $ARMGUARD_DASK; every job is a pure function of its
case and seed, so the records do not depend on the executor):
  1. identification per robot (experiments.adaptive_identification, 60 s; a_hat shared by every run of the robot)
  2. calibration per (robot, condition) on collision-free runs with their own seeds: each detector's rule as
     `armguard calibrate` chooses it from them (calibrated_entry: thresholds.choose_rule, the tail fit at 0.1
     false alarms per hour with its floor and friction-band decision, and arming_choice.choose_arming, the
     quiet arming criterion; $ARMGUARD_BENCH_K_RULE=tail / margin: the former rules, for comparison)
     (stage 2: adaptive+ on the same runs, suspicion band on adaptive's sigma)
  3. evaluation cases (runtime.bench_cases): per case a warm-up on the same task (adaptation only), then
       A  = adaptive controller, eps recorded with De Luca's observer alongside (-> adaptive, momentum)
       A+ = adaptive with anti-masking (-> adaptive+)        P = PD+FF with a_bar = a_id (-> pdff)
     open loop (reaction none: detection does not change the run, so one stream serves the whole
     threshold sweep); closed-loop families (body, cup) run each detector with the stop reaction, plus
     a run without detection
  4. compute time of controller + detector per control step, per robot
Detection is the shared rule |r_i - mu_i| > k_i sigma_i + 2 Fc^_i exp(-(qd_d,i / REV_V)^2) for 5 ms
(detectors.ThresholdRule with the reversal band, when calibration kept it), applied offline as alarm events
(runtime.bench.evaluate; the first one equals the in-loop latch), armed by the calibrated quiet criterion
(calibrated.offline_arming; the comparison rules: 0.2 s after the start); the sequential tests of
runtime.bench.seqdet (adaptive+cusum, momentum+cusum, adaptive+mahal, momentum+mahal) run on the logged
residuals of the adaptive run, calibrated on the same collision-free runs (stage 1). Scoring rules:
runtime.bench.scoring / evaluate (every impact pulse on its own window). ablation() compares adaptive+ variants.
Outputs in out_dir: results.json, report.md, roc.png, delay_vs_fa.png, delays.png, detection_vs_force.png,
param_error.png (runtime.bench.report, runtime.bench.plots).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from armguard.runtime.bench import calibrated as CB
from armguard.runtime.bench import calibstats as CS
from armguard.runtime.bench import cases as BC
from armguard.runtime.bench import metrics as M
from armguard.runtime.bench.jobs import _model, job
from armguard.runtime.bench.settings import (  # noqa: F401  (re-exported: the benchmark's settings)
    ADAPTIVE_PLUS,
    ALL_DETECTORS,
    ARM_S,
    DETECTORS,
    FORCE_EDGES,
    GRACE_S,
    KS,
    MARGIN,
    OBSERVER_GAIN,
    PERSISTENCE_MS,
    PREFILTER_MS,
    PS,
    REFRACTORY_S,
    REV_V,
)

# --- execution -------------------------------------------------------------------------------------

class JobError(RuntimeError):
    """A benchmark job failed: which kind, which case, and the job's own error."""

    def __init__(self, kind, item, err):
        name = getattr(item, "id", None) or repr(item)[:120]
        super().__init__(f"benchmark job {kind} {name} failed: {type(err).__name__}: {err}")


class Runner:
    """Runs job lists on a local process pool (spawned workers), inline (workers <= 1) or on dask."""

    def __init__(self, workers: int = 2, dask=None, progress: bool = True):
        self.progress, self.pool, self.client, self._own = progress, None, None, False
        if dask is not None:
            from dask.distributed import Client

            self.client = dask if hasattr(dask, "submit") else Client(dask)
            self._own = self.client is not dask
        elif workers > 1:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            self.pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))

    def map(self, kind, items, ctx, desc=""):
        """Results of job(kind, item, ctx) for every item, in the order of items."""
        items = list(items)
        out = [None] * len(items)
        bar = self._bar(len(items), desc)
        if self.client is not None:
            from dask.distributed import as_completed

            futs = [self.client.submit(job, kind, it, ctx, pure=False) for it in items]
            where = {f.key: i for i, f in enumerate(futs)}
            for f in as_completed(futs):
                out[where[f.key]] = f.result()
                bar and bar.update(1)
        elif self.pool is not None:
            from concurrent.futures import as_completed

            futs = {self.pool.submit(job, kind, it, ctx): i for i, it in enumerate(items)}
            for f in as_completed(futs):
                try:
                    out[futs[f]] = f.result()
                except Exception as e:
                    # fail fast: cancel what has not started (a pool shut down normally would first run every
                    # pending job, hours of them, and then lose them all) and say which job failed
                    for g in futs:
                        g.cancel()
                    raise JobError(kind, items[futs[f]], e) from e
                bar and bar.update(1)
        else:
            for i, it in enumerate(items):
                try:
                    out[i] = job(kind, it, ctx)
                except Exception as e:
                    raise JobError(kind, it, e) from e
                bar and bar.update(1)
        bar and bar.close()
        return out

    def _bar(self, total, desc):
        if not self.progress:
            return None
        try:
            from tqdm import tqdm
        except ImportError:
            return None
        return tqdm(total=total, desc=desc, unit="run", leave=False)

    def close(self):
        if self.pool is not None:
            self.pool.shutdown(cancel_futures=True)
        if self._own:
            self.client.close()


K_RULES = ("calibrate", "tail", "margin")   # ARMGUARD_BENCH_K_RULE: the default first, then labelled comparisons


def k_rule() -> str:
    """The benchmark's threshold rule: "calibrate" (default: `armguard calibrate`'s rule choice, its k, contact
    level, band decision and arming criterion), "tail" (the tail fit's k floored at the paper's k, band always,
    armed 0.2 s after the start) or "margin" (the former k = 1.4 x the largest persistent deviation, band always,
    armed 0.2 s after the start); from $ARMGUARD_BENCH_K_RULE."""
    rule = os.environ.get("ARMGUARD_BENCH_K_RULE") or "calibrate"
    if rule not in K_RULES:
        from armguard.errors import InputError

        raise InputError("$ARMGUARD_BENCH_K_RULE", "ARMGUARD_BENCH_K_RULE", f"must be one of {', '.join(K_RULES)}, "
                                                                          f"got {rule!r}")
    return rule


def pool_calibration(parts: list[dict], n: int, dt: float = 1e-3) -> dict:
    """Per detector: mu, sigma, calibrated k (k_rule(): by default `armguard calibrate`'s choice, calibrated_entry;
    the comparisons: calibstats.pool_stats, floor the paper's k); with raw residual streams (stage 1), the
    sequential detectors' designs (seqdet.design)."""
    from armguard.runtime.bench import seqdet as SQ
    from armguard.runtime.scenarios.build import paper_k

    rule = k_rule()
    margin = MARGIN if rule == "margin" else None
    out = {det: CS.pool_stats([p[det] for p in parts], paper_k(n), margin) for det in parts[0]
           if not det.startswith("_")}
    if rule == "calibrate" and "_seg" in parts[0]:
        for det in parts[0]["_seg"]:
            e = CB.calibrated_entry([p["_seg"][det] for p in parts], dt)
            out[det] = {**out[det], **e}
    if "_raw" in parts[0]:
        for det, (res, test) in SQ.SEQ.items():
            out[det] = SQ.design([np.asarray(p["_raw"][res], float) for p in parts], test, dt, MARGIN)
    return out


def prepare(robots, quick, runner, identify_s=None) -> dict:
    """Phases 1-2: identification per robot and calibration per (robot, condition) -> ctx."""
    dur = identify_s or (20.0 if quick else 60.0)
    ids = runner.map("identify", [(r, dur) for r in robots], None, "identify")
    ctx = {"a_id": {i["robot"]: i["a_id"] for i in ids}, "identification": {i["robot"]: i for i in ids}}
    return ctx


def calibrate_all(cases, ctx, quick, runner) -> dict:
    """Calibration per (robot, condition) of the cases: stage 1 adaptive, momentum, pdff; stage 2 adaptive+."""
    keys = sorted({(c.robot, c.condition) for c in cases})
    jobs, owner = [], []
    for robot, cond in keys:
        for c in BC.calibration_cases(robot, cond, quick=quick):
            jobs.append(c)
            owner.append(f"{robot}/{cond}")
    cal = {}
    for stage in ("calib", "calib+"):
        parts = runner.map(stage, jobs, {**ctx, "calibration": cal}, "calibrate")
        for key in dict.fromkeys(owner):
            got = pool_calibration([p for p, o in zip(parts, owner) if o == key], _model(key.split("/")[0]).n)
            cal.setdefault(key, {"runs": owner.count(key)}).update(got)
    return cal


def run_suite(cases, ctx, runner) -> list[dict]:
    """Phase 3: every evaluation case (longest first for load balance); records in case order."""
    order = sorted(range(len(cases)), key=lambda i: -cases[i].duration * (5 if cases[i].closed_loop else 3))
    res = runner.map("eval", [cases[i] for i in order], ctx, "evaluate")
    by = {i: r for i, r in zip(order, res)}
    return [rec for i in range(len(cases)) for rec in by[i]]


def main(out_dir, quick: bool = False, dask=None, workers: int | None = None, robots=None, progress=None,
         counts=None) -> dict:
    """Run the benchmark and write results.json, report.md and the plots into out_dir; returns results."""
    from armguard.runtime.bench import report as R

    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    dask = dask or os.environ.get("ARMGUARD_DASK") or None
    workers = workers or int(os.environ.get("ARMGUARD_WORKERS", 2))
    if progress is None:
        from armguard.console import progress_enabled

        progress = progress_enabled()
    cases = BC.make_cases(quick=quick, robots=robots, counts=counts)
    robots_used = sorted({c.robot for c in cases})
    runner = Runner(workers, dask, progress)
    try:
        ctx = prepare(robots_used, quick, runner)
        ctx["calibration"] = calibrate_all(cases, ctx, quick, runner)
        records = run_suite(cases, ctx, runner)
        timing = runner.map("timing", robots_used, ctx, "timing")
    finally:
        runner.close()
    suite = None if counts is None else "reduced: " + ", ".join(
        f"{rb} " + " ".join(f"{f} {k}" for f, k in fams.items()) for rb, fams in counts.items())
    results = R.build_results(records, ctx, timing, cases, quick, time.perf_counter() - t0,
                              executor="dask" if dask else f"process pool x{workers}", suite=suite)
    R.write_all(out_dir, results)
    return results


ABLATION = {   # adaptive+ variants (runtime.loop: freeze while suspicious / after detection; lagged reference)
    "freeze k_suspect 2, hold 500 ms": {"antimasking": True, "k_suspect": 2.0, "freeze_hold_ms": 500.0},
    "freeze k_suspect 3, hold 200 ms": {"antimasking": True, "k_suspect": 3.0, "freeze_hold_ms": 200.0},
    "freeze k_suspect 1.5, hold 1000 ms": {"antimasking": True, "k_suspect": 1.5, "freeze_hold_ms": 1000.0},
    "freeze k_suspect 2, hold 500 ms + reference lag 2 s": {"antimasking": True, "k_suspect": 2.0,
                                                            "freeze_hold_ms": 500.0, "reference_lag_s": 2.0},
    "reference lag 2 s only": {"k_suspect": 2.0, "reference_lag_s": 2.0},
}


def ablation(out_dir, workers: int = 2, pushes: int = 10, frees: int = 6, dask=None) -> dict:
    """adaptive+ variants on arm3 (headline condition), on push and free cases that are not in the suite
    (indices 100+): each variant calibrated (stage 2) and evaluated; writes out_dir/ablation.json."""
    from armguard.runtime.bench.results import _atomic

    runner = Runner(workers, dask, progress=False)
    out = {}
    try:
        ctx = prepare(["arm3"], False, runner)
        cases = [BC.make_case("arm3", "push", 100 + i) for i in range(pushes)]
        cases += [BC.make_case("arm3", "free", 100 + i) for i in range(frees)]
        for name, v in ABLATION.items():
            c = {**ctx, "adaptive_plus": v}
            c["calibration"] = calibrate_all(cases[:1], c, False, runner)
            recs = run_suite(cases, c, runner)
            push = [r for r in recs if r["scenario"] == "push" and r["detector"] == "adaptive+"]
            free = [r for r in recs if r["scenario"] == "free" and r["detector"] == "adaptive+"]
            e = c["calibration"]["arm3/full"]["adaptive+"]
            out[name] = {"settings": v, "push_detected": sum(r["detected"] for r in push), "push_runs": len(push),
                         "push_delay_ms": M.percentiles([r["delay_ms"] for r in push]),
                         "push_over_fraction": sum(r.get("over_fraction", 0.0) for r in push) / len(push),
                         "push_force_at_detect_N": M.percentiles([r.get("force_at_detect_N") for r in push]),
                         "free_alarms": sum(r["alarms"] for r in free),
                         "free_hours": sum(r["exposure_s"] for r in free) / 3600,
                         "threshold_Nm": [k * s for k, s in zip(e["k"], e["sigma"])]}
    finally:
        runner.close()
    import json

    _atomic(Path(out_dir) / "ablation.json", lambda tmp: Path(tmp).write_text(json.dumps(out, indent=1) + "\n"))
    return out


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description="armguard detection benchmark")
    ap.add_argument("--out", default="bench/detection")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--dask", help="dask.distributed scheduler address")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--ablation", action="store_true", help="adaptive+ variants only (writes ablation.json)")
    a = ap.parse_args()
    if a.ablation:
        ablation(a.out, workers=a.workers or 2, dask=a.dask)
        raise SystemExit(0)
    res = main(a.out, quick=a.quick, dask=a.dask, workers=a.workers)
    print(f"wrote {a.out}: {res['summary']['records']} records in {res['summary']['wall_s']:.0f} s")
