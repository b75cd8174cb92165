"""Composite adaptation's filtered torque prediction (runtime/control/composite.py) against the plant, and the
least-squares projection onto the friction bounds (runtime/control/controllers.project_lower).

- At the TRUE parameters (read back from PyBullet) the filtered samples must be explained about as well as by
  their own least-squares fit: a systematic mismatch in the sampling (e.g. the momentum sampled half a segment
  off the torque it is compared with) shows as a truth residual well above the fit's and biases the estimate.
  Measured (20 s, default sensors) with the momentum at the segment's end: Panda truth / fit residual 1.55,
  the fit 0.9 % from the truth; with the momentum at the segment's midpoint 2.13 and 2.5 %.
- project_lower: the projection satisfies the bounds and the KKT conditions of
  min (a - a_ls)^T P^-1 (a - a_ls) s.t. a >= lower, checked through P^-1 (an independent solve).
"""

import numpy as np
import pytest

import armguard.runtime.control.composite as composite
from armguard.runtime import load_model
from armguard.runtime.control.controllers import project_lower
from armguard.runtime.experiments.adaptive_identification import identification_scenario
from armguard.runtime.simulation.loop import simulate


@pytest.mark.parametrize("robot", ["panda", "arm3"])
def test_true_parameters_explain_the_filtered_samples(robot, monkeypatch):
    rec = []
    sample = composite.FilteredPrediction.sample       # every filtered sample (Python or the controller's C step)

    def recording(self, tick):
        fresh = sample(self, tick)
        if fresh and self.ready:
            rec.append((self.W.copy(), self.tau_f.copy(), self.valid.copy()))
        return fresh

    monkeypatch.setattr(composite.FilteredPrediction, "sample", recording)
    m = load_model(robot)
    sc = identification_scenario(robot, duration=20.0)
    r = simulate(sc, model=m, record=False)
    w = 1.0 / np.array(r.setup["composite"]["sigma_e_Nm"])   # the RLS's own whitening (1 / sigma_e per joint)
    W = np.concatenate([Wk[v] * w[v, None] for Wk, _, v in rec])
    T = np.concatenate([tk[v] * w[v] for _, tk, v in rec])
    fit = np.linalg.lstsq(W, T, rcond=None)[0]
    truth = np.sqrt(np.mean((W @ r.a_true - T) ** 2))
    best = np.sqrt(np.mean((W @ fit - T) ** 2))
    fit_error = np.linalg.norm(fit - r.a_true) / np.linalg.norm(r.a_true)
    print("RES", robot, truth / best, fit_error)
    assert len(rec) > 1000
    # measured (20 s, default sensors): Panda 1.55 and 0.9 % (with the momentum at the midpoint: 2.13 and 2.5 %)
    assert truth < 1.8 * best, (robot, truth, best)
    assert fit_error < 0.015, (robot, fit_error)


def test_projection_meets_the_bounds_and_kkt():
    rng = np.random.default_rng(3)
    for _ in range(50):
        p = 8
        A = rng.standard_normal((p, p))
        P = A @ A.T + 0.1 * np.eye(p)
        a_ls = rng.standard_normal(p)
        lower = np.full(p, -np.inf)
        idx = rng.choice(p, 3, replace=False)
        lower[idx] = a_ls[idx] + rng.uniform(-0.5, 0.5, 3)   # some bounds violated, some not
        a = a_ls.copy()
        project_lower(a, lower, P)
        assert np.all(a >= lower - 1e-12)
        g = np.linalg.solve(P, a - a_ls)          # gradient of the objective / 2
        active = np.isclose(a, lower, atol=1e-9)
        assert np.allclose(g[~active], 0.0, atol=1e-7), g
        if not np.all(a_ls >= lower):
            assert active.any()
        # the multipliers of the active bounds push up (g_i >= 0 for a >= lower)
        assert np.all(g[active] >= -1e-9), g[active]


def test_projection_is_a_no_op_inside_the_bounds():
    P = np.diag([1.0, 2.0, 3.0])
    a = np.array([1.0, 2.0, 3.0])
    project_lower(a, np.zeros(3), P)
    assert np.array_equal(a, [1.0, 2.0, 3.0])


def test_projection_kernel_equals_the_python_loop():
    """controllers.ProjectLowerC (one active bound in C, else the Python loop) against project_lower without it:
    equal bit for bit on 400 random problems with none, one, two and three violated bounds, and every return
    code of the kernel is exercised (1 none violated, 0 done in C, 2 handed back)."""
    from armguard.runtime.control.controllers import ProjectLowerC
    from armguard.runtime.model import load_model

    m = load_model("arm3")
    rng = np.random.default_rng(11)
    p = 9
    a, lower, P = np.zeros(p), np.zeros(p), np.zeros((p, p))
    k = ProjectLowerC.bind(m, a, lower, P)
    assert k is not None
    codes = set()
    for trial in range(400):
        A = rng.standard_normal((p, p))
        P[:] = A @ A.T + 0.1 * np.eye(p)
        a_ls = rng.standard_normal(p)
        lower[:] = -np.inf
        nv = trial % 4
        idx = rng.choice(p, 4, replace=False)
        lower[idx] = a_ls[idx] + np.where(np.arange(4) < nv, rng.uniform(0.01, 0.5, 4), -rng.uniform(0.01, 0.5, 4))
        ref = a_ls.copy()
        project_lower(ref, lower, P)
        a[:] = a_ls
        codes.add(k())
        a[:] = a_ls
        project_lower(a, lower, P, kernel=k)
        assert np.array_equal(a, ref), trial
    assert codes == {0, 1, 2}


def test_a_one_by_one_solve_is_a_division():
    """project_lower's one-bound shortcut (and its C kernel) divides where the general loop calls
    np.linalg.solve on the 1 x 1 system: the two agree to round-off. Not bit for bit: that depends on the LAPACK
    build and kernel (OpenBLAS's trsm may multiply by the reciprocal, <= 1 ulp away)."""
    rng = np.random.default_rng(0)
    A = rng.uniform(0.1, 10.0, 5000) * np.exp(rng.normal(size=5000) * 5)
    B = rng.normal(size=5000) * np.exp(rng.normal(size=5000) * 5)
    got = np.array([np.linalg.solve(np.array([[a]]), np.array([b]))[0] for a, b in zip(A, B)])
    np.testing.assert_allclose(got, B / A, rtol=4.5e-16, atol=0)    # 2 ulp
