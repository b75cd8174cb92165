"""The replay's C kernel alone (`armguard_momentum_rule`, runtime/native/csrc/observer.c): ns per sample.

`armguard bench replay` times the whole replay (the model terms, the fault checks run ahead, the Python around
the kernel); the kernel is a few percent of it. This times the one C call on the bench's synthetic Panda log
(`bench.replay.synthetic_log`, 20 s, 7 joints): the observer's (p, beta) from `Monitor.momentum_terms_batch`,
mu = 0 and thr = 2 x the residual's standard deviation per joint (from a first pass with the rule off), armed
from the first sample. Each library given with --lib (another build of the same kernel, e.g. an older tree's
cached model library: its path is `load_model("panda").lib._name` there) is timed in alternation with this
tree's, on the same arrays, and its outputs compared with this tree's.

    .venv/bin/python studies/replay_kernel_timing.py [--lib PATH ...] [--reps 300] [--default-file]

Prints per library: median and minimum ns per sample over the reps, and whether residual and active equal
this tree's (max |difference| of the residual).

--default-file: the replay (`run_monitor`, us per sample, median of 5) on the thresholds a plain calibration
writes (`calibrate_log` on the bench log's motion, 30 s with regular stamps: the default rule structure,
thresholds.STRUCTURE, with the file's arming), then with its features turned off one at a time (the reversal
band, the prefilter, the uncertainty terms, the calibrated arming) until the C kernel takes it, and the bench's
plain k = 5 options; each row says which path ran (`replay_kernel.supports`: the first reason it declines).
"""

from __future__ import annotations

import argparse
import ctypes
import statistics
import time

import numpy as np

from armguard.runtime.bench.replay import synthetic_log
from armguard.runtime.control.monitor import Monitor, MonitorOptions
from armguard.runtime.logs.replay_kernel import _kernel
from armguard.runtime.logs.replay_kernel import _p as p
from armguard.runtime.model import load_model


def inputs(model):
    """The kernel's inputs on the bench log: dt (N,), tau, P, B (N, n), K (n,)."""
    log = synthetic_log(model, 20.0)
    mon = Monitor(model, None, MonitorOptions(detector="momentum", k=5.0, dt0=1e-3, check_faults=False))
    P, B = mon.momentum_terms_batch(log.q, log.qd)
    dt = np.diff(log.t, prepend=log.t[0] - 1e-3)
    return dt, np.ascontiguousarray(log.tau), np.ascontiguousarray(P), np.ascontiguousarray(B), \
        np.ascontiguousarray(mon.observer.K, float)


def call(f, dt, tau, P, B, K, thr):
    """One pass of the kernel from a fresh state; returns (wall s, residual (N, n), active (N,))."""
    N, n = tau.shape
    mu, armed = np.zeros(n), np.ones(N, np.uint8)
    p0, integral, r, held = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    have, hmax, det, kdet = ctypes.c_int(0), ctypes.c_double(0.0), ctypes.c_int(0), ctypes.c_long(-1)
    R, act, joints = np.zeros((N, n)), np.zeros(N, np.uint8), np.zeros(n, np.uint8)
    t0 = time.perf_counter()
    f(N, n, p(dt), p(tau), p(P), p(B), p(K), p(mu), p(thr), p(armed), 0.05, p(p0), ctypes.byref(have),
      p(integral), p(r), p(held), ctypes.byref(hmax), ctypes.byref(det), p(R), p(act), p(joints),
      ctypes.byref(kdet), 1)
    return time.perf_counter() - t0, R, act.astype(bool)


def default_file_paths(model, reps=5) -> None:
    """The replay's cost on the default thresholds file and with its features off one at a time (see --default-file)."""
    from dataclasses import replace

    from armguard.runtime.logs import replay_kernel
    from armguard.runtime.logs.calibrate import calibrate_log
    from armguard.runtime.logs.replay import run_monitor

    log0 = synthetic_log(model, 30.0)
    log = replace(log0, t=np.arange(len(log0.t)) * 1e-3 + np.random.default_rng(1).normal(0, 2e-5, len(log0.t)))
    cal = calibrate_log(log, model, "momentum", ())
    bench = synthetic_log(model, 20.0)
    rule = dict(cal.rule)
    steps = [("the default file", dict(rule)), ("- reversal band", {"reversal_band": False}),
             ("- prefilter", {"prefilter_s": None}), ("- uncertainty terms", {"viscous_margin": 0.0}),
             ("- calibrated arming", {"arming": None})]
    print(f"replay of the bench log ({len(bench.t)} samples), momentum detector, us per sample (median of {reps}):")
    for name, change in steps:
        rule.update(change)
        c = replace(cal, rule={k: v for k, v in rule.items() if v is not None or k != "arming"})
        _report(name, model, bench, MonitorOptions(detector="momentum", dt0=1e-3), c, reps, run_monitor, replay_kernel)
    _report("the bench's k = 5, no file", model, bench, MonitorOptions(detector="momentum", k=5.0, dt0=1e-3), None,
            reps, run_monitor, replay_kernel)


def _report(name, model, log, opts, cal, reps, run_monitor, replay_kernel):
    ok, why = replay_kernel.supports(Monitor(model, cal, opts))
    w = statistics.median(run_monitor(log, model, opts, cal)[4] for _ in range(reps)) / len(log.t) * 1e6
    print(f"  {name:30s} {w:8.2f} us/sample  {'C kernel' if ok else 'per sample: ' + why}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lib", action="append", default=[], help="another library with armguard_momentum_rule")
    ap.add_argument("--reps", type=int, default=300)
    ap.add_argument("--default-file", action="store_true", help="also the replay on the default thresholds file")
    a = ap.parse_args(argv)
    model = load_model("panda")
    if a.default_file:
        default_file_paths(model)
    dt, tau, P, B, K = inputs(model)
    libs = {"this tree": _kernel(model.lib)} | {path: _kernel(ctypes.CDLL(path)) for path in a.lib}
    _, R0, _ = call(libs["this tree"], dt, tau, P, B, K, np.full(model.n, np.inf))
    thr = np.ascontiguousarray(2.0 * R0.std(axis=0))
    ref = call(libs["this tree"], dt, tau, P, B, K, thr)
    wall = {k: [] for k in libs}
    for _ in range(a.reps):
        for k, f in libs.items():
            wall[k].append(call(f, dt, tau, P, B, K, thr)[0] / len(dt) * 1e9)
    print(f"armguard_momentum_rule, {len(dt)} samples x {model.n} joints, {ref[2].sum()} active, {a.reps} reps")
    for k, f in libs.items():
        _, R, act = call(f, dt, tau, P, B, K, thr)
        same = np.array_equal(R, ref[1]) and np.array_equal(act, ref[2])
        print(f"  {k}: median {statistics.median(wall[k]):.1f} ns/sample, min {min(wall[k]):.1f}; "
              f"outputs equal to this tree's: {same} (max |dr| {np.abs(R - ref[1]).max():.3g} N m)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
