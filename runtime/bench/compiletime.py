"""`armguard bench compile`: cold derive and cold compile time against joint count, and the kernels' speed.

Rows (every figure measured in this run, none computed from another row):
  {"what": "compile", "robot", "n", "mode", "compile_s"}   first `load_model` compile into an empty cache:
      mode "split_parallel" (the shipped build: one translation unit per function, all cores, -O2 for the
      hot kernels and -Og for the rest, `compile.HOT`) or
      "single_O2" (the previous build: one translation unit, -O2; the issue's baseline), wall seconds
  {"what": "derive", "robot", "n", "derive_s"}             `derive_robot` wall seconds (SymPy -> C)
  {"what": "kernel_build", "robot", "function", "mode", "min_us", "median_us"}   raw C time of the hot
      functions in the library of each build mode (C timing loop; min and median of 41 short runs, since
      the machine is shared); "no loss in kernel speed" compares these two modes
Chains: `chain_spec(n)` writes an n-joint spatial chain (alternating +-90 deg twists, decreasing links).
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

HOT = ("regressor", "regressor_sl", "adaptive_step", "momentum", "inverse_dynamics")


def chain_spec(n: int, folder: Path) -> Path:
    """An n-joint revolute chain spec (standard DH), written to folder/chain<n>.toml."""
    lines = [f'name = "chain{n}"', 'convention = "standard"', "gravity = [0.0, 0.0, -9.81]",
             f'description = "{n}-joint benchmark chain"', "",
             "[sources]", 'dh = "benchmark chain"', 'inertial = "benchmark chain"',
             'friction = "benchmark chain"', 'limits = "benchmark chain"', ""]
    for i in range(n):
        s = 0.85 ** i
        lines += ["[[link]]", f'name = "j{i + 1}"', 'joint = "revolute"',
                  f"alpha = {1.5707963267948966 if i % 2 == 0 else -1.5707963267948966}",
                  f"a = {0.05 * s:.6f}", f"d = {0.3 * s if i % 2 == 0 else 0.0:.6f}", "theta = 0.0",
                  "q_min = -2.8", "q_max = 2.8", "qd_max = 2.0", f"tau_max = {200.0 * s:.4f}",
                  f"mass = {5.0 * s:.4f}", f"com = [0.01, {-0.04 * s:.5f}, {0.02 * s:.5f}]",
                  f"inertia = [{0.03 * s:.5f}, {0.025 * s:.5f}, {0.02 * s:.5f}, 0.0005, 0.0, 0.0003]",
                  "Fv = 1.0", "Fc = 1.5", ""]
    path = Path(folder) / f"chain{n}.toml"
    path.write_text("\n".join(lines))
    return path


@contextlib.contextmanager
def _env(**kw):
    old = {k: os.environ.get(k) for k in kw}
    os.environ.update({k: v for k, v in kw.items()})
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _single_o2(c_file: Path, out: Path) -> float:
    """The previous build: one translation unit at -O2 (same timing shim), wall seconds."""
    from armguard.runtime.model.compile import find_compiler
    from armguard.runtime.native import calls_source

    shim = out.with_suffix(".shim.c")
    shim.write_text(calls_source() + '\nconst char armguard_build_key[] = "x";\n')
    t = time.perf_counter()
    subprocess.run(find_compiler() + ["-O2", "-fPIC", "-shared", "-o", str(out), str(c_file), str(shim), "-lm"],
                   check=True, capture_output=True)
    return time.perf_counter() - t


def _kernel_times(lib_path: Path, manifest: dict, names=HOT, runs: int = 41, iters: int = 300) -> dict:
    lib = ctypes.CDLL(str(lib_path))
    tn = lib.armguard_time_ns
    tn.restype, tn.argtypes = ctypes.c_double, [ctypes.c_void_p] * 5 + [ctypes.c_long]
    rng = np.random.default_rng(0)
    out = {}
    for sig in manifest["functions"]:
        if sig["name"] not in names:
            continue
        ins = [rng.uniform(-1, 1, a["shape"][0] * a["shape"][1]) for a in sig["inputs"]]
        outs = [np.zeros(a["shape"][0] * a["shape"][1]) for a in sig["outputs"]]
        arg = (ctypes.c_void_p * 64)(*[b.ctypes.data for b in ins])
        res = (ctypes.c_void_p * 64)(*[b.ctypes.data for b in outs])
        iw, w = np.zeros(4096, np.int64), np.zeros(1 << 16)
        fa = ctypes.cast(getattr(lib, sig["name"]), ctypes.c_void_p).value
        t = [tn(fa, ctypes.addressof(arg), ctypes.addressof(res), iw.ctypes.data, w.ctypes.data, iters) / 1e3
             for _ in range(runs)]
        out[sig["name"]] = (min(t), statistics.median(t))
    return out


def compile_rows(name: str, gen: Path, tmp: Path, baseline: bool = True, kernels: bool = True) -> list[dict]:
    """Cold compile rows (and kernel rows) of the generated code in `gen` (model.c + manifest.json)."""
    from armguard.runtime.model.compile import compile_library

    rows = []
    c_file = Path(gen) / "model.c"
    manifest = json.loads((Path(gen) / "manifest.json").read_text())
    n = manifest["n"]
    with _env(ARMGUARD_CACHE=str(tmp / f"cache-{name}")):
        t = time.perf_counter()
        lib = compile_library(c_file, name)
        rows.append({"what": "compile", "robot": name, "n": n, "mode": "split_parallel",
                     "compile_s": time.perf_counter() - t, "jobs": os.cpu_count(),
                     "load_average_1min": os.getloadavg()[0],
                     "how": "compile_library into an empty cache, wall time"})
    base = None
    if baseline:
        base = tmp / f"{name}-O2.so"
        rows.append({"what": "compile", "robot": name, "n": n, "mode": "single_O2",
                     "compile_s": _single_o2(c_file, base), "load_average_1min": os.getloadavg()[0],
                     "how": "cc -O2 -shared on the one generated file (the previous build), wall time"})
    if kernels:
        for mode, path in (("split_parallel", lib), ("single_O2", base)):
            if path is None:
                continue
            for fn, (mn, med) in _kernel_times(path, manifest).items():
                rows.append({"what": "kernel_build", "robot": name, "function": fn, "mode": mode,
                             "min_us": mn, "median_us": med, "how": "armguard_time_ns C loop, 300 calls x 41 runs"})
    return rows


def bench_compile(robots=("planar2", "arm3", "panda"), chains=(4, 6, 8, 10, 12), baseline_max_n: int = 8,
                  kernels: bool = True, on_rows=None) -> list[dict]:
    """Cold compile (and derive for the chains) per robot; the -O2 single-unit baseline up to baseline_max_n.

    on_rows(rows): called with all rows so far after each item (to write partial results)."""
    from armguard.runtime.model.compiled import GENERATED_DIR

    rows = []
    with tempfile.TemporaryDirectory(prefix="armguard-bench-compile-") as tmp:
        tmp = Path(tmp)
        items = [(r, GENERATED_DIR / r) for r in robots]
        if chains:
            from armguard.derive.pipeline import derive_robot

            for n in chains:
                spec = chain_spec(n, tmp)
                t = time.perf_counter()
                mf = derive_robot(spec, out_dir=tmp / f"gen{n}")
                rows.append({"what": "derive", "robot": f"chain{n}", "n": n, "derive_s": time.perf_counter() - t,
                             "base_params": len(mf["base_param_names"]),
                             "how": "derive_robot wall time, this run"})
                items.append((f"chain{n}", tmp / f"gen{n}"))
        for name, gen in items:
            n = json.loads((gen / "manifest.json").read_text())["n"]
            rows += compile_rows(name, gen, tmp, baseline=n <= baseline_max_n, kernels=kernels)
            if on_rows is not None:
                on_rows(rows)
    return rows
