"""`armguard bench loop|kernels|replay` side by side: this tree against another checkout (its own venv), alternated.

Wall time (the rule's measure): `armguard -q bench BENCH --out DIR/<bench>_<tree>_<r>.json` in each tree in turn,
`--runs` times, and the load (`os.getloadavg`) after each run. The table gives, per tree, the median over the runs
of every figure the bench compares: for `loop` and `kernels` its ratios (each one measured within one run, e.g. a
loop row's us per step over the bare PyBullet step of the same process), for `replay` the us per sample of every
row; and new/old of the medians. On a shared host the wall figures follow the other jobs' load; for `replay`, --cpu
also times the same rows (the bench's own functions: `run_monitor`, `_user_loop`, the bench log) by the process's CPU
time (`time.process_time`), which a busy neighbour moves far less: each run there is --reps passes per row, in
a fresh process of each tree in turn; the table gives the median and the minimum over all passes.

    .venv/bin/python studies/bench_side_by_side.py --old /path/to/old/checkout [--bench loop] [--runs 5]
        [--cpu] [--reps 5] [--out /tmp/sbs]

The other checkout needs `.venv/bin/armguard` (`make setup` there); each tree runs from its own folder.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# the rows by CPU time; run with each tree's own Python in its own folder (uses only what both trees have)
CPU_ROWS = r"""
import json, sys, time
from armguard.runtime.bench.replay import _user_loop, synthetic_log
from armguard.runtime.control.monitor import MonitorOptions
from armguard.runtime.logs.replay import run_monitor
from armguard.runtime.model import load_model
reps = int(sys.argv[2])
model = load_model("panda")
log = synthetic_log(model, 20.0)
out = {}
for det, checks, mode in (("momentum", True, "batch"), ("momentum", False, "batch"), ("momentum", True, "per_sample"),
                          ("momentum", False, "per_sample"), ("id", True, "batch")):
    opts = MonitorOptions(detector=det, k=5.0, dt0=1e-3, check_faults=checks)
    ws = []
    for _ in range(reps):
        c0 = time.process_time()
        run_monitor(log, model, opts) if mode == "batch" else _user_loop(log, model, opts)
        ws.append((time.process_time() - c0) / len(log.t) * 1e6)
    out[f"replay_{det}" + ("" if checks else "_no_fault_checks") + ("" if mode == "batch" else "_per_sample")] = ws
with open(sys.argv[1], "w") as fh:
    json.dump(out, fh)
"""


def _figures(bench: str, result: dict) -> dict:
    """The figures a bench run compares, by name: `replay` its rows' us per sample, the others their ratios."""
    if bench == "replay":
        return {row["mode"]: row["us_per_sample"] for row in result["rows"] if "us_per_sample" in row}
    return {" ".join(str(r[k]) for k in ("robot", "function", "ratio") if k in r): r["value"]
            for r in result["ratios"] if r.get("value") is not None}


def _table(per_tree: dict, stat) -> list[str]:
    width = max([len(m) for m in per_tree["old"]] + [44])
    lines = [f"{'row':{width}s} {'old':>9s} {'new':>9s} {'new/old':>8s}  runs"]
    for mode in per_tree["old"]:
        o, n = per_tree["old"][mode], per_tree["new"].get(mode, [])
        if not n:
            continue
        a, b = stat(o), stat(n)
        lines.append(f"{mode:{width}s} {a:9.3f} {b:9.3f} {b / a:8.3f}  {len(o)}/{len(n)}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", required=True, help="the other checkout (with its .venv)")
    ap.add_argument("--bench", choices=("loop", "kernels", "replay"), default="loop")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--cpu", action="store_true", help="replay: also the rows by CPU time")
    ap.add_argument("--reps", type=int, default=5, help="passes per row and run with --cpu")
    ap.add_argument("--out", default="/tmp/sbs")
    a = ap.parse_args(argv)
    trees = {"old": Path(a.old).resolve(), "new": ROOT}
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    wall = {k: {} for k in trees}
    cpu = {k: {} for k in trees}
    loads = []
    for r in range(1, a.runs + 1):
        for tree, root in trees.items():
            f = out / f"{a.bench}_{tree}_{r}.json"
            subprocess.run([str(root / ".venv/bin/armguard"), "-q", "bench", a.bench, "--out", str(f)], cwd=root,
                           check=True)
            loads.append(f"{tree} {r}: load {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
            for name, value in _figures(a.bench, json.loads(f.read_text())).items():
                wall[tree].setdefault(name, []).append(value)
            if a.cpu and a.bench == "replay":
                g = out / f"cpu_{tree}_{r}.json"
                subprocess.run([str(root / ".venv/bin/python"), "-c", CPU_ROWS, str(g), str(a.reps)], cwd=root,
                               check=True)
                for mode, ws in json.loads(g.read_text()).items():
                    cpu[tree].setdefault(mode, []).extend(ws)
    what = "us per sample" if a.bench == "replay" else "ratio"
    print(f"armguard bench {a.bench}, wall, median {what} over {a.runs} alternated runs "
          f"(old: {trees['old']}, new: {trees['new']})")
    print("\n".join(_table(wall, statistics.median)))
    if a.cpu and a.bench == "replay":
        print(f"\nthe same rows by CPU time, us per sample over {a.runs} x {a.reps} passes: median")
        print("\n".join(_table(cpu, statistics.median)))
        print("minimum")
        print("\n".join(_table(cpu, min)))
    print("\nload (1, 5, 15 min) after each run:\n  " + "\n  ".join(loads))
    return 0


if __name__ == "__main__":
    sys.exit(main())
