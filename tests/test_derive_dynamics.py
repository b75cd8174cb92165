"""The regressors satisfy the dynamics identities on every shipped robot (>= 20 states each).

The compiled model is checked against identities that do not assume it is right: H symmetric and
positive definite, Y_SL(q, qd, qd, qdd) = Y, Y_SL linear in (v, w) with the same H, C, G as Y,
H_dot - 2C skew-symmetric with H_dot from central differences of H, C from Christoffel symbols
(C(q, x) y = C(q, y) x), and the base reduction Y_b a_b = Y a with SymPy's full regressor.
"""

import numpy as np
import pytest

from armguard.runtime import load_model
from support import derivation, rel_close, states, sympy_functions


def _friction(m, a_b, vel, coulomb_vel=None):
    """Fv vel + Fc tanh(coulomb_vel / v_c): Y_SL puts viscous on qr_d and Coulomb on qd."""
    cvel = vel if coulomb_vel is None else coulomb_vel
    idx = {nm: k for k, nm in enumerate(m.base_param_names)}
    cv = m.manifest["coulomb_velocity"]
    return np.array([a_b[idx[f"Fv{i + 1}"]] * vel[i] + a_b[idx[f"Fc{i + 1}"]] * np.tanh(cvel[i] / cv)
                     for i in range(m.n)])


def test_regressor_equals_dynamics(robot):
    m = load_model(robot)
    a = m.nominal_base_params
    for q, qd, qdd, v, w in states(m.spec):
        H, C, G = m.H(q), m.C(q, qd), m.G(q)
        rel_close(m.regressor(q, qd, qdd) @ a, H @ qdd + C @ qd + G + _friction(m, a, qd))
        rel_close(m.inverse_dynamics(q, qd, qdd), H @ qdd + C @ qd + G + _friction(m, a, qd))
        rel_close(m.inverse_dynamics(q, qd, qdd, friction=False), H @ qdd + C @ qd + G)
        rel_close(H, H.T, 1e-12)
        assert np.linalg.eigvalsh(H).min() > 0


def test_slotine_li_regressor(robot):
    m = load_model(robot)
    a = m.nominal_base_params
    for q, qd, qdd, v, w in states(m.spec, seed=1):
        rel_close(m.regressor_sl(q, qd, qd, qdd), m.regressor(q, qd, qdd))
        rel_close(m.regressor_sl(q, qd, v, w) @ a,
                  m.H(q) @ w + m.C(q, qd) @ v + m.G(q) + _friction(m, a, v))


def test_christoffel_skew_symmetry(robot):
    m = load_model(robot)
    rng = np.random.default_rng(2)
    h = 1e-6
    for q, qd, qdd, v, w in states(m.spec, seed=2):
        Hdot = (m.H(q + h * qd) - m.H(q - h * qd)) / (2 * h)
        C = m.C(q, qd)
        S = Hdot - 2 * C
        scale = np.abs(Hdot).max() + np.abs(C).max()
        assert np.abs(S + S.T).max() <= 1e-6 * scale
        x = rng.normal(size=m.n)
        assert abs(x @ S @ x) <= 1e-6 * scale * (x @ x)
        # Christoffel symbols of the first kind are symmetric in the two velocity slots
        rel_close(m.C(q, v) @ w, m.C(q, w) @ v, 1e-10)


@pytest.mark.slow
def test_base_regressor_reproduces_full(robot):
    m = load_model(robot)
    _, bp = derivation(robot)
    f = sympy_functions(robot)["Y"]
    rng = np.random.default_rng(3)
    for q, qd, qdd, v, w in states(m.spec, seed=3):
        a = rng.normal(size=m.p)
        Y_full = np.array(f(q, qd, qdd), float)
        rel_close(m.regressor(q, qd, qdd) @ m.base_params(a), Y_full @ a)


def test_stacked_base_regressor_full_column_rank(robot):
    m = load_model(robot)
    W = np.vstack([m.regressor(q, qd, qdd) for q, qd, qdd, _, _ in states(m.spec, k=3 * m.p_b, seed=4)])
    W = W / np.linalg.norm(W, axis=0)
    sv = np.linalg.svd(W, compute_uv=False)
    assert np.linalg.matrix_rank(W) == m.p_b
    assert sv.min() / sv.max() > 1e-8, f"ill-conditioned base regressor: {sv.min() / sv.max():.2e}"
