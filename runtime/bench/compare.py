"""The detection benchmark's headline against a labelled comparison run (`armguard bench report`).

`compare(new, old)` takes two results.json (e.g. bench/results/detection, the default rule chosen by
`armguard calibrate`, and bench/results/detection_margin, the former k = 1.4 x the largest deviation) and
recomputes both headlines with the current scoring (results.headline) on the cases both ran (a reduced run
is compared with the same cases of a full one). Per robot and detector: strong impacts detected, F90 per link,
the strong-impact delay median, false alarms per hour, and the check that strong detection and F90 are no
worse by more than TOLERANCE (10 %).
"""

from __future__ import annotations

import json
from pathlib import Path

TOLERANCE = 0.10
DETECTORS = ("adaptive", "adaptive+", "pdff", "momentum", "id")


def _load(path):
    p = Path(path)
    return json.loads(p.read_text()) if p.is_file() else None


def compare(new: dict, old: dict) -> dict:
    """{robot: {detector: {"new": row, "old": row, "checks": {...}}}} on the cases of `new` that `old` ran too."""
    from armguard.runtime.bench.results import headline

    if (new.get("suite") == "quick") != (old.get("suite") == "quick"):
        raise ValueError("a quick suite's cases are not the default suite's of the same id: compare like with like")

    def case_of(r):
        return r.get("run_case", r["case"])

    common = {case_of(r) for r in new["records"]} & {case_of(r) for r in old["records"]}
    recs_new = [r for r in new["records"] if case_of(r) in common]
    recs_old = [r for r in old["records"] if case_of(r) in common]
    out = {}
    for rb in sorted({r["robot"] for r in recs_new}):
        hn, ho = headline(recs_new, rb), headline(recs_old, rb)
        rows = {}
        for det in DETECTORS:
            if det not in hn or det not in ho:
                continue
            a, b = _row(hn[det]), _row(ho[det])
            rows[det] = {"new": a, "old": b, "checks": _checks(a, b)}
        out[rb] = rows
    return {"cases": len(common), "tolerance": TOLERANCE, "rule_new": new["config"].get("k_rule", "margin"),
            "rule_old": old["config"].get("k_rule", "margin"), "robots": out}


def _row(x: dict) -> dict:
    n, d = x.get("strong_impacts", 0), x.get("strong_detected", 0)
    return {"strong": [d, n], "strong_rate": d / n if n else None,
            "strong_delay_median_ms": (x.get("strong_delay_ms") or {}).get("median"),
            "F90_N": x.get("min_detectable_N") or {},
            "false_alarms": x.get("false_alarms"), "free_hours": x.get("free_hours"),
            "unarmed_max_s": (x.get("unarmed_s") or {}).get("max")}


def _checks(a: dict, b: dict) -> dict:
    """Strong detection no worse than (1 - TOLERANCE) x the old rate; F90 per link no more than (1 + TOLERANCE)
    x the old one (a link the old rule reached and the new one does not fails; one neither reached is skipped)."""
    ok_s = (a["strong_rate"] is None or b["strong_rate"] is None
            or a["strong_rate"] >= (1 - TOLERANCE) * b["strong_rate"] - 1e-12)
    worse = []
    for link, fo in b["F90_N"].items():
        fn = a["F90_N"].get(link)
        if fo is not None and (fn is None or fn > (1 + TOLERANCE) * fo):
            worse.append(link)
    return {"strong_within": bool(ok_s), "f90_worse_links": worse}


def _pct(x):
    return "–" if x is None else f"{100 * x:.0f} %"


def _num(x, nd=0):
    return "–" if x is None else f"{x:.{nd}f}"


def _f90(d):
    return ", ".join(f"{k}: {_num(v)}" for k, v in sorted(d.items(), key=lambda kv: int(kv[0]))) or "–"


def section(folder) -> list[str]:
    """The results page's comparison section from folder/detection and folder/detection_margin (empty when
    either is missing)."""
    folder = Path(folder)
    new, old = _load(folder / "detection" / "results.json"), _load(folder / "detection_margin" / "results.json")
    if new is None or old is None:
        return []
    c = compare(new, old)
    L = ["## Detection benchmark: the calibrated defaults against the former rule", "",
         f"From `detection/results.json` (rule: {c['rule_new']}) and `detection_margin/results.json` (rule: "
         f"{c['rule_old']}), both headlines recomputed on the {c['cases']} cases both ran "
         f"(`armguard bench report`, runtime/bench/compare.py). Checks: strong detection no worse than "
         f"{100 * (1 - c['tolerance']):.0f} % of the former rate, F90 per link no more than "
         f"{100 * (1 + c['tolerance']):.0f} % of the former one.", ""]
    for rb, rows in c["robots"].items():
        L += [f"### {rb}", "",
              "| detector | strong detected, new / former | strong delay median, ms | F90 at 100 ms per link, N, new "
              "| former | false alarms (h), new / former | longest unarmed time, s | checks |",
              "|---|---|---|---|---|---|---|---|"]
        for det, x in rows.items():
            a, b, ch = x["new"], x["old"], x["checks"]
            chk = ("strong OK" if ch["strong_within"] else "strong WORSE") + (
                "; F90 OK" if not ch["f90_worse_links"] else f"; F90 worse on links {', '.join(ch['f90_worse_links'])}")
            fa = (f"{a['false_alarms']} ({_num(a['free_hours'], 2)}) / {b['false_alarms']} "
                  f"({_num(b['free_hours'], 2)})")
            L.append(f"| {det} | {a['strong'][0]}/{a['strong'][1]} ({_pct(a['strong_rate'])}) / {b['strong'][0]}/"
                     f"{b['strong'][1]} ({_pct(b['strong_rate'])}) | {_num(a['strong_delay_median_ms'])} / "
                     f"{_num(b['strong_delay_median_ms'])} | {_f90(a['F90_N'])} | {_f90(b['F90_N'])} | {fa} | "
                     f"{_num(a['unarmed_max_s'], 3)} | {chk} |")
        L.append("")
    return L


def write_json(folder, out=None) -> Path | None:
    """folder/detection_compare.json (the comparison's figures), or None when a run is missing."""
    from armguard.fileio import atomic_write_text

    folder = Path(folder)
    new, old = _load(folder / "detection" / "results.json"), _load(folder / "detection_margin" / "results.json")
    if new is None or old is None:
        return None
    p = Path(out or folder / "detection_compare.json")
    atomic_write_text(p, json.dumps(compare(new, old), indent=1) + "\n")
    return p


def merge_runs(out_dir, *dirs) -> dict:
    """One results folder from runs of disjoint robots (e.g. one process per robot): records, identification,
    calibration, compute time and the per-robot summary joined, the derived tables recomputed (report.rebuild's
    way); wall_s the longest run's (they ran side by side). Writes out_dir's results.json, report.md, plots."""
    from armguard.runtime.bench import metrics as M
    from armguard.runtime.bench.detection import KS, PS
    from armguard.runtime.bench.report import write_all
    from armguard.runtime.bench.results import _cfg, force_tables, headline, roc_tables

    runs = [json.loads((Path(d) / "results.json").read_text()) for d in dirs]
    recs = [r for x in runs for r in x["records"]]
    robots = sorted({r["robot"] for r in recs})
    res = dict(runs[0])
    res["records"] = recs
    for key in ("identification", "calibration", "compute_us"):
        res[key] = {k: v for x in runs for k, v in x[key].items()}
    s = {k: v for k, v in runs[0]["summary"].items() if k != "per_robot"}
    s.update({"records": len(recs), "cases": sum(x["summary"]["cases"] for x in runs),
              "simulations": sum(x["summary"]["simulations"] for x in runs),
              "wall_s": max(x["summary"]["wall_s"] for x in runs),
              "executor": " + ".join(f"{x['summary']['executor']}" for x in runs) + " (side by side)",
              "per_robot": {k: v for x in runs for k, v in x["summary"]["per_robot"].items()}})
    res["summary"] = s
    res["suite"] = "; ".join(x["suite"] for x in runs)
    res.update({"config": {**_cfg(), "k_rule": runs[0]["config"].get("k_rule", "margin")},
                "headline": {rb: headline(recs, rb) for rb in robots},
                "roc": {rb: roc_tables(recs, rb, KS, PS) for rb in robots},
                "force": force_tables(recs, robots), "aggregate": M.aggregate(recs)})
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    write_all(Path(out_dir), res)
    return res


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description="detection benchmark: join per-robot runs; the comparison JSON")
    ap.add_argument("--merge", nargs="+", metavar="DIR", help="per-robot results folders to join into --out")
    ap.add_argument("--out", default="bench/results/detection")
    ap.add_argument("--results", default="bench/results", help="write RESULTS/detection_compare.json")
    a = ap.parse_args()
    if a.merge:
        r = merge_runs(a.out, *a.merge)
        print(f"wrote {a.out}: {r['summary']['records']} records of {', '.join(sorted(r['headline']))}")
    p = write_json(a.results)
    print(f"wrote {p}" if p else "no comparison: detection/ or detection_margin/ missing")
