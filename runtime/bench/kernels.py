"""`armguard bench kernels`: microseconds per call of every generated function, per robot.

Modes (one JSON row each: {"robot", "function", "mode", "median_us", "how"}; every figure measured here):
  c               raw C: a tight loop inside C (armguard_time_ns) over the same preallocated buffers
  python_checked  the checked API (Model.regressor_sl(...) etc.: count, shapes, finite values checked,
                  inputs copied into the C buffers, a new output array returned)
  python_fast     the unchecked path `f.fast(*xs, out=buf)`: inputs written straight into the C buffers, C
                  writes straight into the caller's `out` array (no copy)
  python_bound    `b = f.bind(*xs, out=buf)` once, then `b()`: C reads the caller's arrays and writes its `out`
                  (no copy at all; what a loop whose state already lives in numpy arrays pays per call)
  python_bound_raw  the same through `b.raw()`: the C entry itself, which returns the status to check
  batch           `f.batch(..., threads=1)` on N states (one C loop, one thread), microseconds per state;
                  "single_loop": the same N states as N checked calls in a Python loop, per state (the
                  batch's baseline); "batch_large" / "batch_threads": 10 N states on one thread and split over
                  2 threads (`threads=2`, opt-in), alternating
  casadi          casadi.external on the same compiled library, called from Python
  casadi_vm       the CasADi SX function in CasADi's virtual machine, called from Python
  pinocchio       pinocchio (when importable; `pip install pin`) on the same robot built from the DH spec:
                  computeJointTorqueRegressor, rnea, and the Slotine-Li regressor with friction columns built
                  from 3 regressor calls (see `_pinocchio_sl`), each timed itself
Medians over repeats, and the minimum (on an oversubscribed machine the run is preempted for whole scheduler
slices, which inflates even medians; the minimum is the figure closest to the CPU cost). Ratios are only
meaningful between rows of one run.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from armguard.runtime.model import load_model

API = {
    "regressor": lambda m, x: m.regressor(x["q"], x["qd"], x["qdd"]),
    "regressor_sl": lambda m, x: m.regressor_sl(x["q"], x["qd"], x["qd"], x["qdd"]),
    "H": lambda m, x: m.H(x["q"], x["a"]),
    "C": lambda m, x: m.C(x["q"], x["qd"], x["a"]),
    "G": lambda m, x: m.G(x["q"], x["a"]),
    "inverse_dynamics": lambda m, x: m.inverse_dynamics(x["q"], x["qd"], x["qdd"], x["a"]),
}


def _median_us(fn, number, repeat=7):
    return _time_us(fn, number, repeat)["median_us"]


def _time_us(fn, number, repeat=7) -> dict:
    """{"median_us", "min_us"} of the time per call (us) over short chunks of 50 calls (number * repeat in all).

    Short chunks: on a shared machine a long timing loop is usually cut by the scheduler, and a chunk that
    was preempted is an outlier the median drops, while a long loop's mean keeps it."""
    chunk = 50 if number >= 50 else max(number, 1)
    times = []
    for _ in range(max(repeat * number // chunk, 7)):
        t = time.perf_counter()
        for _ in range(chunk):
            fn()
        times.append((time.perf_counter() - t) / chunk * 1e6)
    return {"median_us": statistics.median(times), "min_us": min(times)}


def _inputs(m, f, rng):
    out = []
    for nm, s in zip(f.in_names, f.in_shapes):
        x = rng.uniform(-1.0, 1.0, size=int(np.prod(s)))
        if nm in ("a_hat", "a_b", "a_bar"):
            x = m.nominal_base_params.copy()
        elif nm == "a_min":
            x = np.full(x.size, -np.inf)
        elif nm == "tau_max":
            x = np.full(x.size, 1e3)
        elif nm in ("dt",):
            x = np.array([1e-3])
        elif nm == "adapt":
            x = np.array([1.0])
        out.append(x)
    return out


def _out_buffers(f):
    return [np.empty(s, order="F") if s[1] > 1 else np.empty(s[0]) for s in f.out_shapes]


def bench_robot(robot: str, quick: bool = False, batch_n: int = 1000, casadi: bool = True) -> list[dict]:
    m = load_model(robot)
    rng = np.random.default_rng(0)
    rows = []
    number = 2000 if quick else 20000
    x = {"q": rng.normal(size=m.n), "qd": rng.normal(size=m.n), "qdd": rng.normal(size=m.n),
         "a": m.nominal_base_params}
    for name, f in m.functions.items():
        ins = _inputs(m, f, rng)
        f(*ins)
        raw = [m.time_ns(f.fn_address, *f.work, 1000) / 1e3 for _ in range(max(number // 200, 10))]
        rows.append({"robot": robot, "function": name, "mode": "c", "median_us": statistics.median(raw),
                     "min_us": min(raw),
                     "n_instructions": f.sig["n_instructions"],
                     "how": f"armguard_time_ns C loop, median of {len(raw)} runs of 1000 calls"})
        call = (lambda f=f, ins=ins: f(*ins)) if name not in API else (lambda name=name, x=x: API[name](m, x))
        rows.append({"robot": robot, "function": name, "mode": "python_checked", **_time_us(call, number),
                     "how": "Model method (or f(*xs)) from Python, new output arrays; median of 50-call chunks"})
        outs = _out_buffers(f)
        out = outs[0] if len(outs) == 1 else tuple(outs)
        fast = f.fast
        rows.append({"robot": robot, "function": name, "mode": "python_fast",
                     **_time_us(lambda fast=fast, ins=ins, out=out: fast(*ins, out=out), number),
                     "how": "f.fast(*xs, out=preallocated) from Python; median of 50-call chunks"})
        bxs = [np.array(v) if v.ndim == 1 else np.asfortranarray(v) for v in (np.asarray(x, float) for x in ins)]
        bouts = [np.zeros((r, c), order="F") if c > 1 else np.zeros(r) for r, c in f.out_shapes]
        bound = f.bind(*bxs, out=bouts[0] if len(bouts) == 1 else tuple(bouts))
        rows.append({"robot": robot, "function": name, "mode": "python_bound", **_time_us(bound, number),
                     "how": "b = f.bind(*xs, out=preallocated) once, then b() from Python (zero copies); "
                            "median of 50-call chunks"})
        rows.append({"robot": robot, "function": name, "mode": "python_bound_raw", **_time_us(bound.raw, number),
                     "how": "the same bound call through b.raw() (the C entry, status returned, no Python "
                            "method around it); median of 50-call chunks"})
        if name in ("regressor", "regressor_sl", "inverse_dynamics", "H", "momentum"):
            rows += _batch_rows(m, robot, name, f, rng, batch_n, max(number // 2000, 3))
    if casadi:
        rows += _casadi_rows(m, robot, rng, number // 4)
    rows += _pinocchio_rows(m, robot, rng, number)
    return rows


def _alternating(fns: dict, n_states: int, rounds: int) -> dict:
    """{name: {"median_us", "min_us"}} per state for each callable in `fns` (each one call on n_states states),
    timed in turn over `rounds` rounds (7 calls each per round): the host's drift falls on every row alike.
    The median is over the rounds' medians, the min over all calls."""
    acc = {k: {"median_us": [], "min_us": []} for k in fns}
    for fn in fns.values():
        fn()
    for _ in range(rounds):
        for k, fn in fns.items():
            for stat, v in _time_us(fn, 1, repeat=1).items():
                acc[k][stat].append(v / n_states)
    return {k: {"median_us": statistics.median(a["median_us"]), "min_us": min(a["min_us"])} for k, a in acc.items()}


def _batch_rows(m, robot, name, f, rng, N, repeat) -> list[dict]:
    ins = _inputs(m, f, rng)
    per_state = {"q", "qd", "qdd", "qr_d", "qr_dd"}
    batch_ins = [rng.uniform(-1, 1, (N, x.size)) if nm in per_state else x for nm, x in zip(f.in_names, ins)]
    singles = [[b[k] if nm in per_state else b for nm, b in zip(f.in_names, batch_ins)] for k in range(N)]

    def loop():
        for xs in singles:
            f(*xs)

    rounds = max(repeat, 15)
    t = _alternating({"batch": lambda: f.batch(*batch_ins, threads=1), "single_loop": loop}, N, rounds)
    # threads (opt-in) on ten times the states, against one thread on the same states
    nt, NL = 2, 10 * N
    big = [np.tile(x, (10, 1)) if nm in per_state else x for nm, x in zip(f.in_names, batch_ins)]
    t.update(_alternating({"batch_large": lambda: f.batch(*big, threads=1),
                           "batch_threads": lambda: f.batch(*big, threads=nt)}, NL, max(rounds // 2, 3)))
    how = f"{N} states, per state; timed in turn with the single_loop row ({rounds} rounds of 7 calls each, " \
          "median of the rounds' medians)"
    how_l = f"{NL} states (the batch's states ten times), per state; timed in turn with the other of " \
            f"batch_large / batch_threads ({max(rounds // 2, 3)} rounds of 7 calls, median of the rounds' medians)"
    return [{"robot": robot, "function": name, "mode": "batch", **t["batch"], "n_states": N, "threads": 1,
             "how": "f.batch(..., threads=1) one C loop on one thread, " + how},
            {"robot": robot, "function": name, "mode": "single_loop", **t["single_loop"], "n_states": N,
             "how": "N checked f(...) calls in a Python loop, " + how.replace("single_loop", "batch")},
            {"robot": robot, "function": name, "mode": "batch_large", **t["batch_large"], "n_states": NL,
             "threads": 1, "how": "f.batch(..., threads=1), " + how_l},
            {"robot": robot, "function": name, "mode": "batch_threads", **t["batch_threads"], "n_states": NL,
             "threads": nt, "how": f"f.batch(..., threads={nt}), the states in {nt} contiguous chunks, one thread "
                                   "each, " + how_l}]


def _casadi_rows(m, robot, rng, number):
    try:
        import casadi as ca
    except ImportError:
        return []
    from armguard.derive.base import base_parameters
    from armguard.derive.emit import sx_functions
    from armguard.derive.regressor import derive

    d = derive(m.spec)
    vm = {f.name(): f for f in sx_functions(d, base_parameters(d))}
    rows = []
    for name, f in m.functions.items():
        ins = _inputs(m, f, rng)
        ext = ca.external(name, f.library._name)     # the function's own library (C: the lazy one)
        ext(*ins)
        rows.append({"robot": robot, "function": name, "mode": "casadi",
                     "median_us": _median_us(lambda ext=ext, ins=ins: ext(*ins), number)})
        g = vm[name]
        g(*ins)
        rows.append({"robot": robot, "function": name, "mode": "casadi_vm",
                     "median_us": _median_us(lambda g=g, ins=ins: g(*ins), max(number // 10, 50))})
    return rows


def pinocchio_model(spec):
    """A Pinocchio model of the spec, built from its DH rows (not from a URDF)."""
    import pinocchio as pin

    def tf(R, p):
        return pin.SE3(np.asarray(R, float), np.asarray(p, float))

    def rz(t):
        return tf([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]], [0, 0, 0])

    def rx(t):
        return tf([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]], [0, 0, 0])

    def tr(x, y, z):
        return tf(np.eye(3), [x, y, z])

    model = pin.Model()
    model.gravity.linear = np.array(spec.gravity)
    parent, prev_fixed = 0, pin.SE3.Identity()
    for i, lk in enumerate(spec.links):
        if spec.convention == "standard":
            placement = prev_fixed * rz(lk.theta)
            body = tr(0, 0, lk.d) * tr(lk.a, 0, 0) * rx(lk.alpha)     # joint frame -> DH frame i
            prev_fixed = body
        else:
            placement = rx(lk.alpha) * tr(lk.a, 0, 0) * rz(lk.theta) * tr(0, 0, lk.d)
            body = pin.SE3.Identity()
        jid = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{i + 1}")
        inertia = pin.Inertia(lk.mass, np.asarray(lk.com), lk.inertia_matrix())
        model.appendBodyToJoint(jid, body.act(inertia), pin.SE3.Identity())
        parent = jid
    return model


def _pinocchio_sl(pin, model, data, q, qd, v, w, out):
    """Slotine-Li regressor with friction columns from 3 Pinocchio regressor calls -> out (n, 12 n).

    Christoffel C(q, x) y is symmetric in x and y, so C(q, qd) v = [Q(qd + v) - Q(qd - v)] / 4 with
    Q(x) = C(q, x) x; gravity cancels in that difference:
        Y_SL = Y(q, 0, w) + [Y(q, qd + v, 0) - Y(q, qd - v, 0)] / 4,   then Fv, Fc columns Fv v, Fc tanh(v / v_c)
    """
    n = len(q)
    z = np.zeros(n)
    Y = np.array(pin.computeJointTorqueRegressor(model, data, q, z, w))
    Y += 0.25 * np.array(pin.computeJointTorqueRegressor(model, data, q, qd + v, z))
    Y -= 0.25 * np.array(pin.computeJointTorqueRegressor(model, data, q, qd - v, z))
    out[:] = 0.0
    out.reshape(n, n, 12)[:, :, :10] = Y.reshape(n, n, 10)
    idx = np.arange(n)
    out[idx, 12 * idx + 10] = v
    out[idx, 12 * idx + 11] = np.tanh(v / 0.01)
    return out


def _pinocchio_rows(m, robot, rng, number):
    try:
        import pinocchio as pin
    except ImportError:
        return []
    model = pinocchio_model(m.spec)
    data = model.createData()
    q, v, a = (rng.normal(size=m.n) for _ in range(3))
    rows = []
    pin.computeJointTorqueRegressor(model, data, q, v, a)
    rows.append({"robot": robot, "function": "regressor", "mode": "pinocchio",
                 **_time_us(lambda: pin.computeJointTorqueRegressor(model, data, q, v, a), number),
                 "how": "pinocchio.computeJointTorqueRegressor (10 n columns, no friction); median of 50-call chunks"})
    rows.append({"robot": robot, "function": "inverse_dynamics", "mode": "pinocchio",
                 **_time_us(lambda: pin.rnea(model, data, q, v, a), number),
                 "how": "pinocchio.rnea; median of 50-call chunks"})
    vr, wr = rng.normal(size=m.n), rng.normal(size=m.n)
    out = np.zeros((m.n, 12 * m.n))
    _pinocchio_sl(pin, model, data, q, v, vr, wr, out)
    # check the construction: Pinocchio's parameters (its joint frames) + friction give our torque
    pi = np.concatenate([np.r_[np.asarray(model.inertias[i + 1].toDynamicParameters()), lk.Fv, lk.Fc]
                         for i, lk in enumerate(m.spec.links)])
    err = float(np.abs(out @ pi - m.regressor_sl(q, v, vr, wr) @ m.nominal_base_params).max())
    rows.append({"robot": robot, "function": "regressor_sl", "mode": "pinocchio",
                 **_time_us(lambda: _pinocchio_sl(pin, model, data, q, v, vr, wr, out), number // 2),
                 "how": "3 x computeJointTorqueRegressor + 2 adds + friction columns (n, 12 n), measured; "
                        "median of 50-call chunks", "check_max_abs_err_Nm": err})
    return rows


def run(robots, quick=False, casadi=True) -> list[dict]:
    from armguard.console import progress

    rows = []
    for r in progress(list(robots), desc="bench kernels", unit="robot"):
        rows += bench_robot(r, quick=quick, casadi=casadi)
    return rows


def ratios(rows) -> list[dict]:
    """Same-run ratios of measured rows, per robot and function (medians; each side a row of this run):
    single_loop / batch (the batch's throughput gain: target >= 10), batch_large / batch_threads (the
    threads' gain), python_fast / c and python_bound / c (the Python call's cost in units of the kernel's own),
    pinocchio / python_checked (the checked API against Pinocchio's construction; regressor_sl: >= 8)."""
    out = []
    keys = sorted({(r["robot"], r["function"]) for r in rows})
    for robot, fn in keys:
        us = {r["mode"]: r["median_us"] for r in rows if r["robot"] == robot and r["function"] == fn}
        for num, den, target in (("single_loop", "batch", 10.0), ("batch_large", "batch_threads", None),
                                 ("python_fast", "c", None),
                                 ("python_bound", "c", None), ("python_bound_raw", "c", None),
                                 ("pinocchio", "python_checked", 8.0 if fn == "regressor_sl" else None)):
            if num in us and den in us and us[den] > 0:
                out.append({"robot": robot, "function": fn, "ratio": f"{num} / {den}", "value": us[num] / us[den],
                            "target": target})
    return out
