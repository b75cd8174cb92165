"""-march=native on the hot kernels against the same build without it, in one process, calls alternated
(compile.NATIVE; issue #13). Both libraries come from the same generated C; the second is built with
ARMGUARD_NATIVE=0 into a cache of its own. Per function: median of REPS blocks of CALLS bound calls each
(CFunction.bind, the zero-copy path), and the raw C call (`f.raw()`) the same way.

Run: python studies/native_vs_plain.py [ROBOT] -> bench/results/native_vs_plain_ROBOT.json
"""
from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FUNCS = ("regressor_sl", "regressor", "inverse_dynamics", "adaptive_step")
REPS, CALLS = 41, 2000


def _load(robot, native: bool, cache: str):
    from armguard.runtime.model import compiled

    os.environ["ARMGUARD_NATIVE"] = "1" if native else "0"
    os.environ["ARMGUARD_CACHE"] = cache
    compiled._FILES.clear()
    t = time.perf_counter()
    m = compiled.load_model(robot)
    return m, time.perf_counter() - t


def _bound(f, rng):
    xs = [np.asfortranarray(rng.normal(size=sh)) if sh[1] > 1 else rng.normal(size=sh[0]) for sh in f.in_shapes]
    outs = [np.zeros(sh, order="F") if sh[1] > 1 else np.zeros(sh[0]) for sh in f.out_shapes]
    return f.bind(*xs, out=outs[0] if len(outs) == 1 else outs), xs, outs


def _block(call) -> float:
    t = time.perf_counter()
    for _ in range(CALLS):
        call()
    return (time.perf_counter() - t) / CALLS * 1e6


def main(robot="panda"):
    caches = {True: tempfile.mkdtemp(prefix="ag-native-"), False: tempfile.mkdtemp(prefix="ag-plain-")}
    models, build = {}, {}
    for nat in (True, False):
        models[nat], build[nat] = _load(robot, nat, caches[nat])
    same = {}
    rows = []
    for name in FUNCS:
        fs = {nat: models[nat].functions[name] for nat in (True, False)}
        b = {nat: _bound(fs[nat], np.random.default_rng(1)) for nat in (True, False)}
        for nat in (True, False):
            b[nat][0]()
        same[name] = float(max(np.max(np.abs(np.asarray(o1) - np.asarray(o2)) / (1.0 + np.abs(np.asarray(o2))))
                               for o1, o2 in zip(b[True][2], b[False][2])))
        t = {(nat, kind): [] for nat in (True, False) for kind in ("bound", "raw")}
        for _ in range(REPS):
            for nat in (True, False):
                t[(nat, "bound")].append(_block(b[nat][0]))
                t[(nat, "raw")].append(_block(b[nat][0]._call))
        med = {k: float(np.median(v)) for k, v in t.items()}
        rows.append({"function": name, "native_bound_us": med[(True, "bound")], "plain_bound_us": med[(False, "bound")],
                     "native_raw_us": med[(True, "raw")], "plain_raw_us": med[(False, "raw")],
                     "ratio_raw_native_over_plain": med[(True, "raw")] / med[(False, "raw")],
                     "max_rel_diff_outputs": same[name]})
        print(rows[-1], flush=True)
    res = {"robot": robot, "method": __doc__.split("\n\n")[0], "reps": REPS, "calls_per_block": CALLS,
           "cold_load_s": {"native": build[True], "plain": build[False]}, "load_average": os.getloadavg(),
           "date": time.strftime("%Y-%m-%d %H:%M:%S"), "rows": rows,
           "note": "the raw row calls the bound ctypes entry directly (no Python method around it)"}
    from armguard.fileio import atomic_write_text

    atomic_write_text(ROOT / f"bench/results/native_vs_plain_{robot}.json", json.dumps(res, indent=1) + "\n")
    import shutil

    for d in caches.values():                  # the two throw-away caches (the libraries stay mapped)
        shutil.rmtree(d, ignore_errors=True)
    return res


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "panda")
