"""Issue 9: the base-parameter count equals the numerical rank of the stacked full regressor.

Rank is decided against the largest column's scale (no per-column normalisation, which lifted the
Panda's numerically zero mz2 column to unit norm and kept 58). The reference rank here is numpy's own
`matrix_rank` (SVD, default tolerance S_max * max(N, p) * eps) on a stacked full regressor drawn with a
different seed than derive/base.py uses; SymPyBotics' count for the Panda DH is 57 (43 inertial + 14 friction).
"""

import json

import numpy as np
import pytest

from armguard.derive.base import base_parameters, stacked_regressor
from armguard.derive.regressor import derive
from armguard.derive.spec import ROBOTS_DIR, load_spec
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
