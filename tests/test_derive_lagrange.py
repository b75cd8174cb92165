"""The recursive derivation equals the Lagrangian one (H from K, G from P, C from Christoffel).

Compared column by column (random parameter vectors, not just the robot's own), on both DH
conventions: planar2 and arm3 (standard) and a 3-link modified-DH arm made here.
"""

import numpy as np
import pytest

from armguard.derive.lagrange import lagrangian_functions
from armguard.derive.regressor import derive
from armguard.derive.spec import load_spec
from support import rel_close, states

MODIFIED3 = """
name = "mod3"
convention = "modified"
gravity = [0.3, -0.2, -9.81]
[sources]
dh = "test"
inertial = "test"
friction = "test"
limits = "test"
""" + "".join(f"""
[[link]]
name = "l{i}"
joint = "revolute"
alpha = {al}
a = {a}
d = {d}
theta = {th}
q_min = -3.0
q_max = 3.0
qd_max = 2.0
tau_max = 50.0
mass = {1.0 + i}
com = [0.05, {-0.02 * i}, 0.1]
inertia = [0.02, 0.03, 0.025, 0.001, -0.002, 0.0015]
Fv = 0.1
Fc = 0.2
""" for i, (al, a, d, th) in enumerate([(0.0, 0.0, 0.3, 0.1), (-1.5707963267948966, 0.05, 0.0, 0.0),
                                         (1.2, 0.3, 0.1, -0.4)]))


@pytest.mark.parametrize("robot", ["planar2", "arm3", "mod3"])
@pytest.mark.slow
def test_newton_euler_equals_lagrange(robot, tmp_path):
    if robot == "mod3":
        path = tmp_path / "mod3.toml"
        path.write_text(MODIFIED3)
        robot = str(path)
    spec = load_spec(robot)
    d = derive(spec)
    fSL = d.prog.lambdify([d.q, d.qd, d.v, d.w], d.Y_SL)
    fH, fC, fG = lagrangian_functions(spec)
    rng = np.random.default_rng(5)
    cv = 0.01
    for q, qd, qdd, v, w in states(spec, k=20, seed=5):
        a = rng.normal(size=12 * spec.n)
        fr = np.array([a[12 * i + 10] * v[i] + a[12 * i + 11] * np.tanh(v[i] / cv) for i in range(spec.n)])
        lag = (np.array(fH(q, a), float) @ w + np.array(fC(q, qd, a), float) @ v
               + np.array(fG(q, a), float).ravel() + fr)
        rel_close(np.array(fSL(q, qd, v, w), float) @ a, lag, 1e-11)
