"""The base-parameter count equals the numerical rank of the stacked full regressor, and the choice and K_d do
not hang on round-off (a clear rank gap, K_d on its decimal grid with margin; docs/derivation.md).

Rank is decided against the largest column's scale (no per-column normalisation, which lifted the
Panda's numerically zero mz2 column to unit norm and kept 58). The reference rank here is numpy's own
`matrix_rank` (SVD, default tolerance S_max * max(N, p) * eps) on a stacked full regressor drawn with a
different seed than derive/base.py uses; SymPyBotics' count for the Panda DH is 57 (43 inertial + 14 friction).
"""

import json

import numpy as np
import pytest

from armguard.derive import base as B
from armguard.derive.base import base_parameters, stacked_regressor
from armguard.derive.regressor import derive
from armguard.derive.spec import ROBOTS_DIR, load_spec
from armguard.errors import InputError
from armguard.generated import __file__ as _gen

GEN = __import__("pathlib").Path(_gen).parent


def _rank_check(spec):
    d = derive(spec)
    bp = base_parameters(d)
    W = stacked_regressor(d, 4 * len(spec.param_names()), np.random.default_rng(12345))
    assert np.linalg.matrix_rank(W) == len(bp.names)
    # the kept columns are independent and the dropped ones are reproduced by them
    assert np.linalg.matrix_rank(W[:, list(bp.base_idx)]) == len(bp.names)
    return bp


@pytest.mark.parametrize("robot", ["planar2", "arm3"])
def test_base_count_equals_rank_small(robot):
    _rank_check(load_spec(robot))


def test_shipped_manifests_counts():
    """Generated manifests: the counts derive/base.py wrote (Panda: 57 = 43 inertial + 14 friction)."""
    expect = {"planar2": 10, "arm3": 21, "puma560": 48, "ur5": 48, "panda": 57}
    for robot, nb in expect.items():
        man = json.loads((GEN / robot / "manifest.json").read_text())
        names = man["base_param_names"]
        assert len(names) == nb, robot
        if robot == "panda":
            assert sum(nm[:2] in ("Fv", "Fc") for nm in names) == 14
            assert "mz2" not in names


@pytest.mark.slow
def test_eight_joint_chain(tmp_path):
    """A synthetic 8R chain (alternating twists, offsets, small links): count == numerical rank."""
    src = (ROBOTS_DIR / "panda.toml").read_text()
    head = src[:src.index("[[link]]")]
    rng = np.random.default_rng(3)
    rows = []
    for i in range(8):
        alpha = [np.pi / 2, -np.pi / 2][i % 2]
        rows.append(f"""[[link]]
name = "j{i + 1}"
joint = "revolute"
alpha = {alpha}
a = {0.0 if i % 3 == 0 else 0.08}
d = {0.3 if i % 2 == 0 else 0.0}
theta = 0.0
q_min = -2.8
q_max = 2.8
qd_max = 2.0
tau_max = 80.0
mass = {2.0 - 0.15 * i}
com = [{rng.uniform(-0.03, 0.03):.4f}, {rng.uniform(-0.05, 0.05):.4f}, {rng.uniform(-0.05, 0.05):.4f}]
inertia = [0.02, 0.018, 0.015, 0.001, 0.0, 0.0005]
Fv = 0.5
Fc = 0.8
""")
    f = tmp_path / "chain8.toml"
    f.write_text(head.replace('name = "panda"', 'name = "chain8"') + "\n".join(rows))
    _rank_check(load_spec(f))


# --- the rank gap and the K_d grid ------------------------------------------------------------------------

@pytest.mark.parametrize("robot", ["planar2", "arm3"])
def test_decisions_are_far_from_their_thresholds(robot):
    """Measured margins: kept |R_kk| >= 1e-2 s and dropped <= 1e-15 s (rule: >= 1e-9, <= 1e-12); the least-squares
    K_d lies <= 1e-13 from its 1e-10 grid (half a step is 5e-11) and the rounded K_d fits W to round-off."""
    bp = base_parameters(derive(load_spec(robot)))
    kept, dropped = bp.rank_gap
    assert kept >= 1e-2 and dropped <= 1e-15
    assert bp.grid_offset <= 1e-13
    assert bp.fit_error <= 1e-14 < B.FIT_BOUND


def test_shipped_K_d_is_on_its_grid_and_no_residual_is_written():
    """Every K_d entry of every shipped manifest is a 10-decimal number (its own rounding) and the manifest states
    the checked bound instead of the measured, round-off-dependent fit."""
    for robot in ("planar2", "arm3", "puma560", "ur5", "panda"):
        man = json.loads((GEN / robot / "manifest.json").read_text())
        K = np.array(man["K_d"], float)
        assert np.array_equal(B.round_to_grid(K, man["K_d_decimals"]), K), robot
        assert man["base_fit_bound"] == B.FIT_BOUND and "base_fit_residual" not in man
        assert {abs(x) for x in K.ravel()} >= {1.0}                       # exact ones, not 0.9999999999999998


def test_round_to_grid():
    quarter_step = 0.25 * 10.0 ** -B.K_DECIMALS                    # rounds to 0 on the grid
    K = np.array([[0.9999999999999998, -1.0000000000000013, 0.10666224999999928], [-1e-15, quarter_step, 0.0]])
    got = B.round_to_grid(K)
    assert got.tolist() == [[1.0, -1.0, 0.10666225], [0.0, 0.0, 0.0]]
    assert all(str(x) != "-0.0" for x in got.ravel())


def test_rank_split_refuses_an_unclear_gap():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(2, 50))
    spec = load_spec("planar2")
    clear = np.column_stack([a, b, a + 2 * b])
    keep, diag = B.rank_split(clear, [0, 1, 2], spec, ["a", "b", "c"])
    assert keep.tolist() == [True, True, False] and diag[2] < 1e-15
    unclear = np.column_stack([a, b, a + 2 * b + 1e-10 * rng.normal(size=50)])
    with pytest.raises(InputError, match="no clear rank gap: .R_kk. of column c is"):
        B.rank_split(unclear, [0, 1, 2], spec, ["a", "b", "c"])


def _planar2_twisted(tmp_path, alpha):
    src = (ROBOTS_DIR / "planar2.toml").read_text().replace("alpha = 0.0", f"alpha = {alpha}", 1)
    f = tmp_path / "twisted.toml"
    f.write_text(src.replace('name = "planar2"', 'name = "twisted"'))
    return f


def test_nearly_degenerate_spec_is_refused_through_the_cli(tmp_path):
    """A 1e-5 rad twist makes XX2 identifiable at |R_kk| ~ 2e-11 s, inside the gap: refused, exit 2, naming
    the file; a 1e-3 twist (R_kk ~ 2e-7 s) and an exact 0 are clear."""
    import subprocess
    import sys

    f = _planar2_twisted(tmp_path, 1e-5)
    r = subprocess.run([sys.executable, "-m", "armguard.cli", "derive", str(f), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert str(f) in r.stderr and "no clear rank gap" in r.stderr and "XX2" in r.stderr
    assert not (tmp_path / "o").exists()
    assert len(base_parameters(derive(load_spec(_planar2_twisted(tmp_path, 1e-3)))).names) == 14


def test_rounding_too_coarse_fails_the_fit_check(monkeypatch):
    """The fit check is live: K_d on a 0.1 grid does not reproduce arm3's dependent columns (0.2025 = 0.45^2)."""
    monkeypatch.setattr(B, "K_DECIMALS", 1)
    monkeypatch.setattr(B.round_to_grid, "__defaults__", (1,))
    with pytest.raises(RuntimeError, match="rounded K_d reproduces"):
        base_parameters(derive(load_spec("arm3")))


def test_stacked_regressor_is_correctly_rounded():
    """W with sin, cos, tanh from crmath equals NumPy's to ~1 ulp, and crmath agrees with mpmath at 300 bits."""
    import mpmath

    from armguard.derive import crmath

    d = derive(load_spec("arm3"))
    W = stacked_regressor(d, 40, np.random.default_rng(5))
    x = np.random.default_rng(6).uniform(-4, 4, 300)
    for name in ("sin", "cos", "tanh"):
        with mpmath.workprec(300):
            ref = [float(getattr(mpmath, name)(mpmath.mpf(float(v)))) for v in x]
        assert getattr(crmath, name)(x).tolist() == ref, name
        np.testing.assert_allclose(getattr(crmath, name)(x), getattr(np, name)(x), rtol=1e-15, atol=1e-300)
    f = d.prog.lambdify([d.q, d.qd, d.qdd], d.Y)
    rng = np.random.default_rng(5)
    lim = d.spec.limits()
    q = rng.uniform(lim["q_min"], lim["q_max"], size=(40, 3)).T
    qd = rng.uniform(-lim["qd_max"], lim["qd_max"], size=(40, 3)).T
    qdd = rng.uniform(-B.QDD_MAX, B.QDD_MAX, size=(3, 40))
    ref = np.array([[np.broadcast_to(np.asarray(v, float), (40,)) for v in row] for row in f(list(q), list(qd),
                                                                                                list(qdd))])
    np.testing.assert_allclose(W, ref.transpose(2, 0, 1).reshape(120, -1), rtol=1e-12, atol=1e-12 * np.abs(W).max())
