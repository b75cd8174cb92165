"""`armguard bench kernels`: median microseconds per call of every generated function, per robot.

Modes (one JSON row each: {"robot", "function", "mode", "median_us"}):
  c          raw C: a tight loop inside C (armguard_time_ns) over the same preallocated buffers
  python     through the Python API (Model.regressor_sl(...) etc., inputs copied in, outputs copied out)
  casadi     casadi.external on the same compiled library, called from Python
  casadi_vm  the CasADi SX function in CasADi's virtual machine, called from Python
  pinocchio  pinocchio.computeJointTorqueRegressor / rnea on the same robot (built from the DH spec),
             when `pinocchio` is importable; measured in the same run
Medians over repeats; ratios are only meaningful between rows of one run (the machine is noisy).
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
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t) / number * 1e6)
    return statistics.median(times)


def _inputs(m, f, rng):
    return [rng.normal(size=int(np.prod(s))) for s in f.in_shapes]


def bench_robot(robot: str, quick: bool = False) -> list[dict]:
    m = load_model(robot)
    rng = np.random.default_rng(0)
    rows = []
    number = 2000 if quick else 20000
    x = {"q": rng.normal(size=m.n), "qd": rng.normal(size=m.n), "qdd": rng.normal(size=m.n),
         "a": m.true_base_params}
    for name, f in m.functions.items():
        ins = _inputs(m, f, rng)
        f(*ins)
        raw = [m.time_ns(f.fn_address, *f._args[:4], number * 5) / 1e3 for _ in range(7)]
        rows.append({"robot": robot, "function": name, "mode": "c", "median_us": statistics.median(raw),
                     "n_instructions": f.sig["n_instructions"]})
        call = (lambda f=f, ins=ins: f(*ins)) if name not in API else (lambda name=name: API[name](m, x))
        rows.append({"robot": robot, "function": name, "mode": "python", "median_us": _median_us(call, number)})
    rows += _casadi_rows(m, robot, rng, number // 4)
    rows += _pinocchio_rows(m, robot, rng, number)
    return rows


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
        ext = ca.external(name, str(m.lib_path))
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
                 "median_us": _median_us(lambda: pin.computeJointTorqueRegressor(model, data, q, v, a), number)})
    rows.append({"robot": robot, "function": "inverse_dynamics", "mode": "pinocchio",
                 "median_us": _median_us(lambda: pin.rnea(model, data, q, v, a), number)})
    # Pinocchio has no Slotine-Li regressor; the usual construction needs 3 regressor calls
    rows.append({"robot": robot, "function": "regressor_sl", "mode": "pinocchio",
                 "median_us": 3 * rows[0]["median_us"], "note": "3 x computeJointTorqueRegressor"})
    return rows


def run(robots, quick=False) -> list[dict]:
    rows = []
    for r in robots:
        rows += bench_robot(r, quick=quick)
    return rows
