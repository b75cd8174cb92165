"""Shared fixtures: the shipped robots, cached SymPy derivations, random states within limits."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from armguard.derive.spec import SHIPPED, load_spec

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = [r for r in SHIPPED if (ROOT / "robots" / f"{r}.toml").exists()]
N_STATES = 20


@functools.lru_cache(maxsize=None)
def derivation(robot: str):
    """(Derivation, BaseParams) from SymPy, computed once per test session."""
    from armguard.derive.base import base_parameters
    from armguard.derive.regressor import derive

    d = derive(load_spec(robot))
    return d, base_parameters(d)


@functools.lru_cache(maxsize=None)
def sympy_functions(robot: str):
    """NumPy callables lambdified from the SymPy program (the oracle for the compiled C)."""
    d, _ = derivation(robot)
    lam = d.prog.lambdify
    return {
        "Y": lam([d.q, d.qd, d.qdd], d.Y),
        "Y_SL": lam([d.q, d.qd, d.v, d.w], d.Y_SL),
        "G": lam([d.q], d.G_cols),
        "H": lam([d.q], d.H_cols),
        "C": lam([d.q, d.qd], d.C_cols),
    }


def states(spec, k=N_STATES, seed=0):
    """k random (q, qd, qdd, v, w) within the joint position/velocity limits."""
    rng = np.random.default_rng(seed)
    lim = spec.limits()
    for _ in range(k):
        q = rng.uniform(lim["q_min"], lim["q_max"])
        qd = rng.uniform(-lim["qd_max"], lim["qd_max"])
        v = rng.uniform(-lim["qd_max"], lim["qd_max"])
        qdd, w = rng.normal(0, 3, size=(2, spec.n))
        yield q, qd, qdd, v, w


def rel_close(actual, expected, rtol=1e-10):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    scale = max(np.abs(expected).max(), 1e-12)
    err = np.abs(actual - expected).max() / scale
    assert err <= rtol, f"relative error {err:.3e} > {rtol:.1e}"


def smooth_stream(model, t):
    """A smooth 3-joint motion q(t) and its exact joint torque (the nominal model as the 'plant'): q, qd, qdd,
    tau (N, 3) on stamps t (N,) s. For the monitor's tests (residuals against known answers)."""
    import numpy as np

    w = np.array([1.3, 0.9, 1.7])
    q = 0.4 * np.sin(np.outer(t, w)) + np.array([0.1, -0.3, 0.5])
    qd = 0.4 * w * np.cos(np.outer(t, w))
    qdd = -0.4 * w**2 * np.sin(np.outer(t, w))
    tau = np.array([model.inverse_dynamics(a, b, c) for a, b, c in zip(q, qd, qdd)])
    return q, qd, qdd, tau
