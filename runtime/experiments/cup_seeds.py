"""The demo's cup experiment over several plants: does the outcome hold when the plant changes?

Each plant is the nominal arm3 perturbed with a seed (sim/perturb.py). For every seed the whole method runs as
in the demo, from the nominal model: identification on that plant, calibration on the cup-free task, then the
task against the cup without and with detection (runs.cup_experiment, table off). A seed *agrees* when

    without detection: crushed, peak >= MARGIN_CRUSHED x crush force;
    with detection:    detected after contact, spared, peak <= MARGIN_SPARED x crush force.

The peak force is measured on a cup whose spring keeps acting after the crush (scenarios/cup.toml:
collapse = false), so it is the strongest cup the run would crush. The seeds run in `jobs` worker processes
(spawned: each builds its own PyBullet world and loads the compiled model itself).
"""

from __future__ import annotations

import numpy as np

MARGIN_CRUSHED = 1.25     # without detection: peak >= 1.25 x crush force
MARGIN_SPARED = 0.75      # with detection: peak <= 0.75 x crush force
DEMO_SEEDS = tuple(range(1, 11))   # 1 = sim.perturb.DEFAULT_PLANT_SEED, the demo's own plant


def trial_row(summary: dict) -> dict:
    """One seed's row from a cup_experiment summary: peaks (N), outcomes, delay (ms), agreement."""
    wo, wi = summary["without_detection"], summary["with_detection"]
    fc = float(summary["crush_force_N"])
    pw, pd = float(wo["peak_contact_force_N"] or 0.0), float(wi["peak_contact_force_N"] or 0.0)
    after = (wi["detected"] and wi["t_detect_s"] is not None and wi["t_contact_s"] is not None
             and wi["t_detect_s"] > wi["t_contact_s"])
    ok = bool(wo["cup_crushed"] and pw >= MARGIN_CRUSHED * fc and after and not wi["cup_crushed"]
              and pd <= MARGIN_SPARED * fc)
    return {"plant_seed": summary["plant_seed"], "crush_force_N": fc,
            "without_peak_N": round(pw, 2), "without_crushed": bool(wo["cup_crushed"]),
            "with_peak_N": round(pd, 2), "with_crushed": bool(wi["cup_crushed"]), "detected": bool(after),
            "delay_ms": None if not after else round(float(wi["delay_ms"]), 1),
            "identification_error": round(float(summary["identification"]["relative_error_final"]), 5),
            "agrees": ok}


def trial(seed: int, identify_s: float) -> dict:
    """The demo's pipeline on plant `seed` (worker entry point: top level, picklable arguments)."""
    from armguard.runtime.experiments.runs import cup_experiment

    summary, _, _ = cup_experiment("arm3", identify_s=identify_s, plant_seed=int(seed), table=False)
    return trial_row(summary)


def sweep(seeds, identify_s: float, jobs: int = 2, also=None) -> tuple[list, object]:
    """trial() for every seed on `jobs` worker processes, while `also()` (if given) runs in this process.

    Returns (rows sorted by seed, also's result). On any exception or interrupt the workers are terminated
    (they are this process's own children) before it propagates."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    seeds = list(seeds)
    if jobs <= 1 or not seeds:
        res = also() if also else None
        return [trial(s, identify_s) for s in seeds], res
    pool = ProcessPoolExecutor(max_workers=min(jobs, len(seeds)), mp_context=mp.get_context("spawn"))
    try:
        futs = [pool.submit(trial, s, identify_s) for s in seeds]
        res = also() if also else None
        rows = [f.result() for f in futs]
    except BaseException:
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            proc.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()
    return sorted(rows, key=lambda r: r["plant_seed"]), res


def spread(rows) -> dict:
    """Agreement count and min / median / max of the peaks; margins as fractions of the crush force:
    without: min peak / F_c - 1 (>= 0.25 wanted), with: 1 - max peak / F_c (>= 0.25 wanted)."""
    fc = rows[0]["crush_force_N"]
    wo = np.array([r["without_peak_N"] for r in rows])
    wi = np.array([r["with_peak_N"] for r in rows])
    dl = [r["delay_ms"] for r in rows if r["delay_ms"] is not None]
    stats = lambda a: {"min": float(a.min()), "median": float(np.median(a)), "max": float(a.max())}  # noqa: E731
    return {"seeds": [r["plant_seed"] for r in rows], "agree": int(sum(r["agrees"] for r in rows)),
            "of": len(rows), "crush_force_N": fc,
            "without_peak_N": stats(wo), "with_peak_N": stats(wi),
            "delay_ms": stats(np.array(dl)) if dl else None,
            "margin_without": float(wo.min() / fc - 1.0), "margin_with": float(1.0 - wi.max() / fc),
            "criteria": {"without": f"crushed, peak >= {MARGIN_CRUSHED:g} x crush force",
                         "with": f"detected after contact, spared, peak <= {MARGIN_SPARED:g} x crush force"}}


def seed_table(rows, sp: dict) -> str:
    """The per-seed table and the spread, as `armguard demo` prints them."""
    from armguard.console import grid_table

    body = [[str(r["plant_seed"]), f"{r['without_peak_N']:.1f}", "CRUSHED" if r["without_crushed"] else "spared",
             f"{r['with_peak_N']:.1f}", "CRUSHED" if r["with_crushed"] else "spared",
             "-" if r["delay_ms"] is None else f"{r['delay_ms']:.0f}", "yes" if r["agrees"] else "NO"] for r in rows]
    head = ["plant seed", "without, N", "cup", "with (stop), N", "cup", "delay, ms", "agrees"]
    wo, wi = sp["without_peak_N"], sp["with_peak_N"]
    fc = sp["crush_force_N"]
    lines = [grid_table(head, body),
             f"{sp['agree']} of {sp['of']} plant seeds agree (without detection crushed with peak >= "
             f"{MARGIN_CRUSHED * fc:.0f} N, with detection spared with peak <= {MARGIN_SPARED * fc:.0f} N; "
             f"crush force {fc:.0f} N)",
             f"peak without detection: min {wo['min']:.1f} / median {wo['median']:.1f} / max {wo['max']:.1f} N "
             f"(margin {sp['margin_without']:+.0%} over the crush force)",
             f"peak with detection:    min {wi['min']:.1f} / median {wi['median']:.1f} / max {wi['max']:.1f} N "
             f"(margin {sp['margin_with']:.0%} under the crush force)"]
    if sp["delay_ms"]:
        d = sp["delay_ms"]
        lines.append(f"detection delay after contact: min {d['min']:.0f} / median {d['median']:.0f} / "
                     f"max {d['max']:.0f} ms")
    return "\n".join(lines)
