"""Regressors on the full parameter vector (stage 3): Y, Y_SL, and the H, C, G building blocks.

Full parameter vector a, per joint i the block m{i} mx{i} my{i} mz{i} XX{i} XY{i} XZ{i} YY{i} YZ{i}
ZZ{i} Fv{i} Fc{i} (inertia about the DH frame origin, in DH frame i; SI units).

    Y(q, qd, qdd) a            = H qdd + C(q, qd) qd + G + Fv qd + Fc sgn(qd)          (eq. 2)
    Y_SL(q, qd, v, w) a        = H w + C(q, qd) v + G + Fv v + Fc sgn(v)       (eq. 3, v = qr_d, w = qr_dd)

Friction columns: viscous Fv_i * v_i and Coulomb Fc_i * sgn(v_i) on the *reference* velocity v = qr_d,
with the smooth sign sgn(x) = tanh(x / COULOMB_VELOCITY):

    Y_SL(q, qd, v, w) a = H w + C(q, qd) v + G + Fv v + Fc sgn(v)

Why this keeps the Lyapunov argument (V = 1/2 s^T H s + 1/2 a~^T Gamma a~, Slotine & Li 1987): the
plant's friction Fv qd + Fc sgn(qd) differs from the compensation by Fv s + Fc (sgn(qd) - sgn(qr_d))
plus Y a~. s^T Fv s >= 0, and s_i (sgn(qd_i) - sgn(qr_d_i)) >= 0 because sgn is monotone and
s = qd - qr_d: both only add dissipation, so V_dot <= -s^T K_D s still holds.
Why qr_d and not the measured qd (which would make the Coulomb term exactly linear in a~): qr_d =
qd_d - Lambda q~ is smooth, while a finite-difference velocity from a 17-bit encoder jumps by
~0.05 rad/s per count at 1 kHz, so tanh(qd / 0.01) chatters by +-Fc at low speed. Measured on the cup
demo (arm3, 30 s identification): Coulomb on qd gave a false alarm at motion start and 34 % parameter
error; on qr_d no false alarm, 22 % error, cup spared.
With v = qd, w = qdd this is the ordinary regressor: Y_SL(q, qd, qd, qdd) = Y(q, qd, qdd).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import sympy as sp

from armguard.derive.kinematics import exact, link_kinematics
from armguard.derive.newton_euler import N_INERTIAL, joint_axes_in_links, kinetic_energy_regressor, rne_regressor
from armguard.derive.program import Program
from armguard.derive.spec import PARAMS_PER_LINK, RobotSpec

COULOMB_VELOCITY = 0.01  # rad/s, smoothing of the Coulomb sign: sgn(x) = tanh(x / COULOMB_VELOCITY)
NP = len(PARAMS_PER_LINK)  # 12 parameters per joint


def smooth_sign(x):
    return sp.tanh(x / sp.Float(COULOMB_VELOCITY))


@dataclass
class Derivation:
    """All full-parameter regressors of one robot as one straight-line SymPy program.

    Matrices are nested lists of SymPy atoms in `prog`. Shapes: Y, Y_SL, G_cols (n, 12 n);
    H_cols[j], C_cols[j] (n, 12 n) so that H[:, j] = H_cols[j] a and C[:, j] = C_cols[j] a; T_row (12 n,) the
    kinetic energy T = T_row a = qd^T H qd / 2 (its friction entries 0).
    """

    spec: RobotSpec
    prog: Program
    q: list
    qd: list
    qdd: list
    v: list
    w: list
    Y: list
    Y_SL: list
    G_cols: list
    H_cols: list
    C_cols: list
    T_row: list
    timings: dict = field(default_factory=dict)

    @property
    def n(self):
        return self.spec.n


def _symbols(name, n):
    return [sp.Symbol(f"{name}{i + 1}", real=True) for i in range(n)]


def _with_friction(Yi, n, vel, coulomb_vel=None):
    """Insert the 2 friction columns per joint into a (n, 10 n) inertial regressor -> (n, 12 n).

    Viscous on `vel`, Coulomb on `coulomb_vel` (default `vel`); vel None: no friction columns.
    """
    coulomb_vel = vel if coulomb_vel is None else coulomb_vel
    out = []
    for r in range(n):
        row = []
        for i in range(n):
            row += Yi[r][N_INERTIAL * i:N_INERTIAL * (i + 1)]
            if vel is not None and r == i:
                row += [vel[i], smooth_sign(coulomb_vel[i])]
            else:
                row += [sp.Integer(0), sp.Integer(0)]
        out.append(row)
    return out


def is_friction_column(k: int) -> bool:
    """Whether column k of a full (n, 12 n) regressor is a friction column (`_with_friction`: each link's 10
    inertial columns, then its joint's viscous and Coulomb columns)."""
    return k % (N_INERTIAL + 2) >= N_INERTIAL


def derive(spec: RobotSpec) -> Derivation:
    """Build every regressor of `spec` (no base reduction yet). Seconds, not minutes, for 7 DOF."""
    n = spec.n
    t0 = time.perf_counter()
    prog = Program()
    q, qd, qdd, v, w = (_symbols(s, n) for s in ("q", "qd", "qdd", "qr_d", "qr_dd"))
    c = [prog.name(sp.cos(q[i] + exact(lk.theta))) for i, lk in enumerate(spec.links)]
    s = [prog.name(sp.sin(q[i] + exact(lk.theta))) for i, lk in enumerate(spec.links)]
    kin = link_kinematics(spec, c, s)
    g = [exact(x) for x in spec.gravity]
    zero = [sp.Integer(0)] * n
    timings = {}
    ax = joint_axes_in_links(prog, kin)     # shared by every pass below (q only)

    def timed(key, f):
        t = time.perf_counter()
        r = f()
        timings[key] = time.perf_counter() - t
        return r

    Y = timed("Y", lambda: _with_friction(rne_regressor(prog, kin, qd, qd, qdd, g, same=True, axes=ax), n, qd))
    Ysl = timed("Y_SL", lambda: _with_friction(rne_regressor(prog, kin, qd, v, w, g, axes=ax), n, v))
    G = timed("G", lambda: _with_friction(rne_regressor(prog, kin, zero, zero, zero, g, same=True, axes=ax), n, None))

    def unit(j):
        return [sp.Integer(1) if i == j else sp.Integer(0) for i in range(n)]

    H = timed("H", lambda: [_with_friction(rne_regressor(prog, kin, zero, zero, unit(j), None, same=True, axes=ax),
                                           n, None) for j in range(n)])
    C = timed("C", lambda: [_with_friction(rne_regressor(prog, kin, qd, unit(j), zero, None, axes=ax), n, None)
                            for j in range(n)])
    Ti = timed("T", lambda: kinetic_energy_regressor(prog, kin, qd))
    T = [x for i in range(n) for x in Ti[N_INERTIAL * i:N_INERTIAL * (i + 1)] + [sp.Integer(0)] * 2]
    timings["total"] = time.perf_counter() - t0
    return Derivation(spec=spec, prog=prog, q=q, qd=qd, qdd=qdd, v=v, w=w, Y=Y, Y_SL=Ysl,
                      G_cols=G, H_cols=H, C_cols=C, T_row=T, timings=timings)
