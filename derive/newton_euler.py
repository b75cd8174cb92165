"""Recursive (Newton-Euler) regressor with the Christoffel-consistent Slotine-Li term.

Spatial vectors are [angular; linear] in link coordinates at the link origin (Featherstone). With
V_i the link velocity from qd, U_i the one from the reference velocity v = qr_d and A_i the
reference acceleration from w = qr_dd (eq. 3),

    V_i = X_i V_{i-1} + S_i qd_i
    U_i = X_i U_{i-1} + S_i v_i
    A_i = X_i A_{i-1} + S_i w_i + V_i x (S_i v_i)            (A_0 = -g: gravity as base acceleration)
    F_i = I_i (A_i - 1/2 V_i x U_i) + 1/2 (V_i x* I_i U_i + U_i x* I_i V_i)
    tau_j = S_j^T sum_{i >= j} X_{j<-i}^* F_i

gives tau = H(q) w + C(q, qd) v + G(q) with the C of the Christoffel symbols: C(q, x) y = C(q, y) x
and H_dot - 2C is skew-symmetric (the body term I(A - V x U/2) + ... is the factorisation of
Echeandia & Wensing, "Numerical methods to compute the Coriolis matrix and Christoffel symbols for
rigid-body systems", J. Comput. Nonlinear Dyn. 2021). With v = qd, w = qdd it is the ordinary RNEA,
F_i = I_i A_i + V_i x* I_i V_i. tests/test_derive_lagrange.py checks it against the Lagrangian.

Every F_i is linear in the link's 10 inertial parameters [m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ]
(inertia about the link origin), so each link contributes a (6, 10) block Phi_i and the regressor row
block Y[j, i] = S_j^T X_{j<-i}^* Phi_i = (X_{i<-j} S_j)^T Phi_i: the axis of joint j carried UP to link i
(the motion transform is the dual of the force transform, (X m).f = m.(X^* f)) and dotted with Phi_i's
columns. Those axes depend on q
only, so `joint_axes_in_links` computes them once per derivation and every pass (Y, Y_SL, G and the n
columns each of H and C) reuses them: 6 products per regressor entry, where carrying each of Phi_i's 10
columns down the chain cost a force transform (~45 products) per column and level. Measured on a 12-joint
chain, against carrying the columns down: the SymPy stage 18.0 -> 5.1 s at load 3.5; the whole derive 26.2 -> 7.4 s idle
(`armguard bench compile`, with sums as one sp.Add in derive/program.py).
"""

from __future__ import annotations

import sympy as sp

from armguard.derive.kinematics import LinkKinematics
from armguard.derive.program import Program, add, cross, matTvec

N_INERTIAL = 10


def inertia_times(prog: Program, x) -> list[list]:
    """K(x) (6, 10) with I x = K(x) phi for phi = [m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ].

    x = [w; v] (6,). Rows: n = I_o w + mc x v ; f = m v - mc x w.
    Returned as 10 columns of 6 entries.
    """
    wx, wy, wz, vx, vy, vz = x
    z = sp.Integer(0)
    cols = [
        [z, z, z, vx, vy, vz],                          # m
        [z, -vz, vy, z, wz, -wy],                       # mx
        [vz, z, -vx, -wz, z, wx],                       # my
        [-vy, vx, z, wy, -wx, z],                       # mz
        [wx, z, z, z, z, z],                            # XX
        [wy, wx, z, z, z, z],                           # XY
        [wz, z, wx, z, z, z],                           # XZ
        [z, wy, z, z, z, z],                            # YY
        [z, wz, wy, z, z, z],                           # YZ
        [z, z, wz, z, z, z],                            # ZZ
    ]
    return [prog.vec(c) for c in cols]


def motion_cross(prog, a, b):
    """a x b for motion vectors (6,): [wa x wb ; wa x vb + va x wb]."""
    return cross(prog, a[:3], b[:3]) + add(prog, cross(prog, a[:3], b[3:]), cross(prog, a[3:], b[:3]))


def force_cross(prog, a, f):
    """a x* f for a motion vector a and force f = [n; f] (6,): [wa x n + va x f ; wa x f]."""
    return add(prog, cross(prog, a[:3], f[:3]), cross(prog, a[3:], f[3:])) + cross(prog, a[:3], f[3:])


def motion_to_child(prog, k: LinkKinematics, m):
    """Motion vector from parent to child coordinates: w' = R^T w, v' = R^T (v + w x p)."""
    w = matTvec(prog, k.R, m[:3])
    v = matTvec(prog, k.R, add(prog, m[3:], cross(prog, m[:3], list(k.p))))
    return w + v


def _axpy(prog, base, S, x):
    """base + S x for a spatial axis S (6,) and scalar x."""
    return prog.vec([b + s * x for b, s in zip(base, S)])


def joint_axes_in_links(prog: Program, kin: list[LinkKinematics]) -> list[list]:
    """ax[i][j] (j <= i): joint j's axis S_j (6,) as a motion vector in link-i coordinates, X_{i<-j} S_j."""
    n = len(kin)
    ax = [[None] * n for _ in range(n)]
    for j in range(n):
        m = list(kin[j].S)
        ax[j][j] = m
        for i in range(j + 1, n):
            m = motion_to_child(prog, kin[i], m)
            ax[i][j] = m
    return ax


def rne_regressor(prog: Program, kin: list[LinkKinematics], qd, v, w, gravity, same: bool = False, axes=None):
    """Inertial part of the regressor: rows tau_j, 10 columns per link, (n, 10 n) nested lists.

    qd, v, w: (n,) SymPy atoms or exact numbers (joint velocity, reference velocity, reference
    acceleration); gravity (3,) m/s^2 or None. same=True means v is qd (the ordinary regressor).
    axes: `joint_axes_in_links(prog, kin)`, shared by the passes of one derivation (computed if None).
    """
    n = len(kin)
    zero6 = [sp.Integer(0)] * 6
    V, U = zero6, zero6
    A = [sp.Integer(0)] * 3 + ([-sp.sympify(g) for g in gravity] if gravity is not None else [0, 0, 0])
    phis = []
    for i, k in enumerate(kin):
        V = _axpy(prog, motion_to_child(prog, k, V), k.S, qd[i])
        Sv = prog.vec([s * v[i] for s in k.S])
        if same:
            U = V
        else:
            U = _axpy(prog, motion_to_child(prog, k, U), k.S, v[i])
        A = add(prog, _axpy(prog, motion_to_child(prog, k, A), k.S, w[i]), motion_cross(prog, V, Sv))
        if same:
            base = inertia_times(prog, A)
            extra = [force_cross(prog, V, c) for c in inertia_times(prog, V)]
            phi = [add(prog, b, e) for b, e in zip(base, extra)]
        else:
            half = sp.Rational(1, 2)
            acc = add(prog, A, [-half * x for x in motion_cross(prog, V, U)])
            base = inertia_times(prog, acc)
            kv, ku = inertia_times(prog, V), inertia_times(prog, U)
            phi = [add(prog, b, [half * x for x in force_cross(prog, V, cu)],
                       [half * x for x in force_cross(prog, U, cv)])
                   for b, cu, cv in zip(base, ku, kv)]
        phis.append(phi)
    if axes is None:
        axes = joint_axes_in_links(prog, kin)
    Y = [[sp.Integer(0)] * (N_INERTIAL * n) for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            a = axes[i][j]
            for p, c in enumerate(phis[i]):
                Y[j][N_INERTIAL * i + p] = prog.name(sp.Add(*[s * x for s, x in zip(a, c) if s != 0]))
    return Y


def kinetic_energy_regressor(prog: Program, kin: list[LinkKinematics], qd) -> list:
    """The kinetic energy T = sum_i V_i . (I_i V_i) / 2 as a row linear in the inertial parameters, (10 n,):
    entry 10 i + p is V_i . K(V_i)[:, p] / 2 (`inertia_times`), V_i the link velocity from qd. T = qd^T H qd / 2,
    so it depends on the base parameters only (H's columns share Y's linear dependencies); the momentum
    kernel takes p = dT/dqd and C^T qd = dT/dq from it in one reverse sweep."""
    zero6 = [sp.Integer(0)] * 6
    V = zero6
    half = sp.Rational(1, 2)
    row = []
    for i, k in enumerate(kin):
        V = _axpy(prog, motion_to_child(prog, k, V), k.S, qd[i])
        for c in inertia_times(prog, V):
            row.append(prog.name(half * sp.Add(*[x * y for x, y in zip(V, c) if y != 0 and x != 0])))
    return row
