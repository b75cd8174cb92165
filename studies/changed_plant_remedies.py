"""Remedies for the changed plant of studies/changed_plant_long.py, compared offline: each arm's free run and pulse
run (reaction none, so the thresholds never act on the plant) are recorded once with the uncertainty terms off
(the calibration's friction band alone), then the collision rule is re-evaluated on the recorded residual with
each remedy's extra threshold e(t) (runtime/control/uncertainty.py, evaluated every 20 samples as the monitor
does, on the recorded desired state, measured velocity and the estimate sampled every 50 ms): false alarms
(episodes of the rule's condition, free run) and pulses detected (an episode within 260 ms of a pulse's start).

A remedy is (viscous_margin, coulomb_margin, payload_kg, payload_radius, adapt_margin): "none" is the
calibration's rule without terms, "default" the terms of thresholds.STRUCTURE.

    nice -n 5 .venv/bin/python studies/changed_plant_remedies.py [--robots arm3] [--seconds 120]
        [--work /tmp/armguard_default_arms] [--rec /tmp/armguard_remedies] [--out studies/out/remedies.json]

--nominal WORK: instead, the nominal plant's pulse runs of studies/default_arms.py in WORK (recorded with the
thresholds of WORK/ROBOT/thr.json, `recorded` = its rule's terms, default "payload allowance"): the detection of
each remedy whose thresholds are nowhere above the recorded ones (a run stopped at its detection is then judged on
the samples it has; a detection can only come earlier).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
import changed_plant_long as C  # noqa: E402

REMEDIES = {
    "none": (0.0, 0.0, 0.0, 0.1, 0.0),
    "friction 0.5": (0.5, 0.2, 0.0, 0.1, 0.0),       # 0.5 |Fv^ qd| + (0.3 band + 0.2) Fc^
    "payload 1 kg": (0.0, 0.0, 1.0, 0.1, 0.0),
    "payload 1 kg at the flange": (0.0, 0.0, 1.0, 0.0, 0.0),
    "default": None,                                  # thresholds.STRUCTURE
    "default + adaptation 1.0": "adapt",
    "default, Coulomb +0.4": "coulomb",
    "friction 0.5 + payload 1 kg": (0.5, 0.2, 1.0, 0.1, 0.0),
}


def record(robot, seconds, work: Path, rec: Path):
    """The two runs' records (npz per run) with the terms off; reused when present."""
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.control.thresholds import TERMS_OFF
    from armguard.runtime.model import load_model
    from armguard.runtime.simulation.loop import simulate

    m = load_model(robot)
    cal = load_calibration(work / robot / "thr.json", m, detector="residual")
    cal = dataclasses.replace(cal, rule={**cal.rule, **TERMS_OFF})
    out = {}
    for tag, ev in (("free", ()), ("hit", C.pulses(m.n, seconds))):
        path = rec / f"{robot}_{tag}_{seconds:g}.npz"
        if not path.exists():
            res = simulate(C.scenario(robot, seconds, ev), model=m, calibration=cal, record=True)
            rec.mkdir(parents=True, exist_ok=True)
            np.savez_compressed(path, t=res.t, a_t=res.a_log_t, a_log=res.a_log,
                                **{k: res.log[k] for k in ("r", "threshold", "q_des", "qd_des", "qdd_des", "qd_meas")})
        out[tag] = dict(np.load(path))
    return m, cal, out


def extra(m, d, terms) -> np.ndarray:
    """(N, n) N m: the terms along a record, as the monitor holds them between evaluations (every 20 samples)."""
    from armguard.runtime.control.uncertainty import UncertaintyTerms

    vm, cm, pk, pr, am = terms
    t = d["t"]
    ex = np.zeros((len(t), m.n))
    if not (vm or cm or pk or am):
        return ex
    T = UncertaintyTerms(m, vm, cm, pk, pr, am, 1.0)
    at, al = d["a_t"], d["a_log"]
    for k in range(0, len(t), 20):
        j = int(np.clip(np.searchsorted(at, t[k] - 1e-9, side="right") - 1, 0, len(al) - 1))
        ex[k:k + 20] = T.update(d["q_des"][k], d["qd_des"][k], d["qdd_des"][k], d["qd_meas"][k], al[j], t[k])
    return ex


def episodes(m, cal, d, ex) -> np.ndarray:
    """Rising edges of the rule's condition |r - mu| > threshold + e for persistence_s (armed after arm_after_s)."""
    t = d["t"]
    over = np.abs(d["r"] - np.asarray(cal.mu)) > d["threshold"] + ex
    over[t < cal.rule["arm_after_s"] - 1e-9] = False
    dt = float(np.median(np.diff(t)))
    need = int(np.ceil(cal.rule["persistence_s"] * (1 - 1e-6) / dt - 1e-9))
    run, act = np.zeros(m.n, np.int64), np.zeros(len(t), bool)
    for k in range(len(t)):
        run = (run + 1) * over[k]
        act[k] = run.max() >= need
    return C.episodes(t, act)


def terms_of(name):
    from armguard.runtime.control.thresholds import STRUCTURE as S

    base = (S["viscous_margin"], S["coulomb_margin"], S["payload_kg"], S["payload_radius"], S["adapt_margin"])
    v = REMEDIES[name]
    if v is None:
        return base
    if v == "adapt":
        return base[:4] + (1.0,)
    if v == "coulomb":
        return (base[0], base[1] + 0.4) + base[2:]
    return v


def nominal(robots, work: Path, recorded: str):
    """Detection delays (ms, None: missed) per remedy on default_arms' runs (see the module docstring)."""
    from armguard.runtime.control.calibration import load_calibration
    from armguard.runtime.model import load_model

    base_terms = terms_of(recorded)
    print("| arm | remedy | pulses detected | delays, ms (distal x, distal y, middle x, middle y) |")
    print("|---|---|---|---|")
    rows = []
    for robot in robots:
        m = load_model(robot)
        cal = load_calibration(work / robot / "thr.json", m, detector="residual")
        runs = [dict(np.load(p / "log.npz")) for p in sorted((work / robot).glob("run_*_residual_s0"))]
        for d in runs:
            d["a_t"] = d["a_log_t"]
        for name in REMEDIES:
            terms = terms_of(name)
            if any(x > y + 1e-12 for x, y in zip(terms[:3] + terms[4:], base_terms[:3] + base_terms[4:])):
                continue
            delays = []
            for d in runs:
                thr = d["threshold"] - extra(m, d, base_terms) + extra(m, d, terms)
                ep = episodes(m, cal, {**d, "threshold": thr}, 0.0)
                if len(ep) and ep[0] < 5.0 - 1e-9:
                    delays.append("false alarm")          # before the contact: that run would have stopped there
                    continue
                delays.append(round((ep[0] - 5.0) * 1e3) if len(ep) and ep[0] < 5.26 else None)
            rows.append({"robot": robot, "remedy": name, "terms": terms, "delays_ms": delays})
            print(f"| {robot} | {name} | {sum(x is not None for x in delays)}/{len(delays)} | "
                  f"{', '.join('-' if x is None else str(x) for x in delays)} |", flush=True)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", default=",".join(C.ROBOTS))
    ap.add_argument("--seconds", type=float, default=120.0)
    ap.add_argument("--work", default="/tmp/armguard_default_arms")
    ap.add_argument("--rec", default="/tmp/armguard_remedies")
    ap.add_argument("--out", default="studies/out/changed_plant_remedies.json")
    ap.add_argument("--nominal", help="default_arms work folder to judge instead (see the module docstring)")
    ap.add_argument("--recorded", default="friction 0.5 + payload 1 kg", choices=list(REMEDIES),
                    help="with --nominal: the remedy the runs were recorded with")
    a = ap.parse_args(argv)
    if a.nominal:
        rows = nominal(a.robots.split(","), Path(a.nominal), a.recorded)
        Path(a.out).parent.mkdir(parents=True, exist_ok=True)
        Path(a.out).write_text(json.dumps(rows, indent=1))
        return
    rows = []
    print("| arm | remedy | false alarms (before / after the payload) | pulses detected | median delay, ms |")
    print("|---|---|---|---|---|")
    for robot in a.robots.split(","):
        m, cal, D = record(robot, a.seconds, Path(a.work), Path(a.rec))
        ps = C.pulses(m.n, a.seconds)
        for name in REMEDIES:
            terms = terms_of(name)
            ef = episodes(m, cal, D["free"], extra(m, D["free"], terms))
            eh = episodes(m, cal, D["hit"], extra(m, D["hit"], terms))
            win = [[e - p["start"] for e in eh if p["start"] <= e < p["start"] + p["duration"] + C.GRACE_S]
                   for p in ps]
            delays = [min(w) * 1e3 for w in win if w]
            r = {"robot": robot, "remedy": name, "terms": terms, "false_alarms": int(len(ef)),
                 "before_payload": int((ef < a.seconds / 2).sum()), "after_payload": int((ef >= a.seconds / 2).sum()),
                 "detected": len(delays), "pulses": len(ps),
                 "median_delay_ms": float(np.median(delays)) if delays else None}
            rows.append(r)
            print(f"| {robot} | {name} | {r['false_alarms']} ({r['before_payload']} / {r['after_payload']}) | "
                  f"{r['detected']}/{r['pulses']} | {r['median_delay_ms'] or float('nan'):.0f} |", flush=True)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
