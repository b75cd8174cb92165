"""Emit stage: SymPy program -> CasADi SX (with CSE) -> C source + manifest in generated/<robot>/.

Functions, all on the base parameters a_b (p_b,); matrices are dense and column-major in C:

    regressor(q, qd, qdd) -> Y (n, p_b)                         eq. (2):  tau = Y a_b
    regressor_sl(q, qd, qr_d, qr_dd) -> Y (n, p_b)              eq. (3):  Y_SL a_b = H qr_dd + C qr_d + G + f(qr_d)
    H(q, a_b) -> H (n, n);  C(q, qd, a_b) -> C (n, n);  G(q, a_b) -> G (n,)
    inverse_dynamics(q, qd, qdd, a_b) -> tau (n,)
    adaptive_step(...)  the fused Slotine-Li controller + residual step, see `fused_functions`
    pdff_step(...)      the fused PD + feed-forward baseline step (eq. 18-19)
    momentum(q, qd, a_b) -> p = H qd, beta = G + f(qd) - C^T qd  (De Luca's observer terms)

Every file states its argument order and the hash of its inputs (spec + derivation source). Files are
written to a temporary directory and renamed into place, so an interrupted derive leaves the old ones.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import casadi as ca
import sympy as sp

from armguard.derive.base import BaseParams
from armguard.derive.regressor import Derivation, is_friction_column
from armguard.derive.spec import RobotSpec

DERIVE_DIR = Path(__file__).resolve().parent
GENERATED_DIR = DERIVE_DIR.parent / "generated"
FORMAT = 1


def derive_source_hash() -> str:
    """sha256 over the derivation's own source files (derive/*.py, sorted by name)."""
    h = hashlib.sha256()
    for f in sorted(DERIVE_DIR.glob("*.py")):
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


def input_hash(spec: RobotSpec) -> str:
    """The hash every generated file is stamped with: spec bytes + derivation source."""
    return hashlib.sha256((spec.sha256 + derive_source_hash()).encode()).hexdigest()


# --- SymPy -> CasADi ---------------------------------------------------------------------------

class _ToSX:
    def __init__(self, table: dict):
        self.table = table      # Symbol -> SX
        self.memo: dict = {}

    def __call__(self, e):
        if e.is_Symbol:
            return self.table[e]
        hit = self.memo.get(e)
        if hit is not None:
            return hit
        r = self._conv(e)
        self.memo[e] = r
        return r

    def _conv(self, e):
        if e.is_Number or e is sp.pi or e.is_NumberSymbol:
            return ca.SX(float(e))
        if e.is_Add:
            out = self(e.args[0])
            for a in e.args[1:]:
                out = out + self(a)
            return out
        if e.is_Mul:
            out = self(e.args[0])
            for a in e.args[1:]:
                out = out * self(a)
            return out
        if e.is_Pow:
            base, ex = e.args
            if ex == 2:
                b = self(base)
                return b * b
            if ex == sp.Rational(1, 2):
                return ca.sqrt(self(base))
            if ex == -1:
                return 1.0 / self(base)
            return self(base) ** float(ex)
        fn = {sp.sin: ca.sin, sp.cos: ca.cos, sp.tanh: ca.tanh}.get(e.func)
        if fn is not None:
            return fn(self(e.args[0]))
        raise TypeError(f"cannot convert {e.func} to CasADi")


def to_sx(d: Derivation, inputs: dict) -> _ToSX:
    """Converter bound to SX inputs {'q': SX (n,), ...}; evaluates the program's assignments lazily."""
    table = {}
    for name in ("q", "qd", "qdd", "v", "w"):
        for k, sym in enumerate(getattr(d, name)):
            if name in inputs:
                table[sym] = inputs[name][k]
    conv = _ToSX(table)
    assigns = dict(d.prog.assigns)

    class _Lazy(dict):
        def __missing__(self, sym):
            if sym not in assigns:
                raise KeyError(sym)
            val = conv(assigns[sym])
            self[sym] = val
            return val

    conv.table = _Lazy(table)
    return conv


def _mat(conv, rows, cols_idx):
    return ca.vertcat(*[ca.horzcat(*[conv(sp.sympify(r[c])) for c in cols_idx]) for r in rows])


def sx_functions(d: Derivation, bp: BaseParams) -> list[ca.Function]:
    """The CasADi functions of the module docstring, named inputs and outputs, dense outputs."""
    n, pb = d.n, len(bp.base_idx)
    sym = {k: ca.SX.sym(k, n) for k in ("q", "qd", "qdd", "qr_d", "qr_dd")}
    a_b = ca.SX.sym("a_b", pb)
    cols = list(bp.base_idx)
    opts = {"cse": True}

    def conv(**bind):
        return to_sx(d, bind)

    c_y = conv(q=sym["q"], qd=sym["qd"], qdd=sym["qdd"])
    Y = _mat(c_y, d.Y, cols)
    c_sl = conv(q=sym["q"], qd=sym["qd"], v=sym["qr_d"], w=sym["qr_dd"])
    Ysl = _mat(c_sl, d.Y_SL, cols)
    c_q = conv(q=sym["q"])
    G = _mat(c_q, d.G_cols, cols) @ a_b
    H = ca.horzcat(*[_mat(c_q, Hj, cols) @ a_b for Hj in d.H_cols])
    c_qqd = conv(q=sym["q"], qd=sym["qd"])
    C = ca.horzcat(*[_mat(c_qqd, Cj, cols) @ a_b for Cj in d.C_cols])
    q, qd, qdd, qr_d, qr_dd = (sym[k] for k in ("q", "qd", "qdd", "qr_d", "qr_dd"))
    f_Y = ca.Function("regressor", [q, qd, qdd], [ca.densify(Y)], ["q", "qd", "qdd"], ["Y"], opts)
    f_sl = ca.Function("regressor_sl", [q, qd, qr_d, qr_dd], [ca.densify(Ysl)],
                       ["q", "qd", "qr_d", "qr_dd"], ["Y"], opts)
    f_H = ca.Function("H", [q, a_b], [ca.densify(H)], ["q", "a_b"], ["H"], opts)
    f_C = ca.Function("C", [q, qd, a_b], [ca.densify(C)], ["q", "qd", "a_b"], ["C"], opts)
    f_G = ca.Function("G", [q, a_b], [ca.densify(G)], ["q", "a_b"], ["G"], opts)
    f_id = ca.Function("inverse_dynamics", [q, qd, qdd, a_b], [ca.densify(Y @ a_b)],
                       ["q", "qd", "qdd", "a_b"], ["tau"], opts)
    fric = [j for j, k in enumerate(cols) if is_friction_column(k)]
    T = _mat(c_qqd, [d.T_row], cols) @ a_b
    f_T = ca.Function("kinetic_energy", [q, qd, a_b], [T], ["q", "qd", "a_b"], ["T"], opts)   # not emitted
    return [f_Y, f_sl, f_H, f_C, f_G, f_id] + fused_functions(f_Y, f_sl, f_H, f_C, n, pb, fric, f_T)


def nan_max(x, lo):
    """max(x, lo) elementwise that keeps NaN: fmax(NaN, lo) = lo would turn a NaN into the bound.

    (x < lo) is false for x = NaN, so NaN passes; lo = -inf leaves x free."""
    return ca.if_else(x < lo, lo, x)


def nan_clip(x, hi):
    """x clipped to [-hi, hi] elementwise, NaN kept (fmin/fmax would return the bound for NaN)."""
    return ca.if_else(x > hi, hi, ca.if_else(x < -hi, -hi, x))


def nan_guard(args) -> ca.SX:
    """0 when every entry of `args` is finite, NaN otherwise (added to each output of a fused step).

    The test is |sum| < inf on the sum of all entries: NaN or +-inf anywhere makes the sum non-finite (a
    finite sum beyond 1.8e308 counts as non-finite too, equally a fault)."""
    total = ca.sum1(ca.vertcat(*[ca.vec(a) for a in args]))
    return ca.if_else(ca.fabs(total) < ca.inf, 0.0, float("nan"))


def fused_functions(f_Y, f_sl, f_H, f_C, n, pb, friction_pos, f_T) -> list[ca.Function]:
    """The per-control-step work in one call each (controller issue).

    adaptive_step(q, qd, q_des, qd_des, qdd_des, a_hat, lam, kd, gamma_inv, dt, adapt, a_min, tau_max)
        -> tau_a, tau_d, s, a_next, eps, tau_cmd
      e = q - q_des; qr_d = qd_des - lam e; qr_dd = qdd_des - lam (qd - qd_des); s = qd - qr_d
      tau_a = Y_SL(q, qd, qr_d, qr_dd) a_hat - kd s                        eq. (3)/(11)/(16)
      tau_d = Y(q_des, qd_des, qdd_des) a_hat                              eq. (15)
      a_next = max(a_hat - adapt dt gamma_inv Y_SL^T s, a_min)             eq. (4)/(17), explicit Euler,
                                                                           projected onto a >= a_min
      eps = tau_a - tau_d (the paper's residual); tau_cmd = tau_a clipped to +-tau_max
      NaN safety: the max and the clip keep NaN (`nan_max`, `nan_clip`; never fmin/fmax, which return the
      bound for a NaN), and a non-finite entry in any input but a_min/tau_max makes every output NaN
      (`nan_guard`), so the runtime's fault check sees it instead of a torque at the bound.
      (lam, kd (n,) and gamma_inv (p_b,) are diagonals; adapt is 1 to adapt, 0 to freeze; a_min = -inf
      leaves a parameter free.)
    pdff_step(q, qd, q_des, qd_des, qdd_des, a_bar, kp, kd) -> tau_a, tau_d                 eq. (18)-(19)
      tau_a = Y(q_des, qd_des, qdd_des - kp e - kd (qd - qd_des)) a_bar
    momentum(q, qd, a_b) -> p = H(q) qd, beta = G(q) + f(qd) - C^T(q, qd) qd                (De Luca's terms)
      from the kinetic energy T(q, qd) = qd^T H qd / 2 (its own regressor, `f_T`): p = dT/dqd and
      C^T qd = dT/dq ((C^T qd)_i = qd^T dH/dq_i qd / 2), one reverse sweep; f from the friction columns alone
    """
    S = {k: ca.SX.sym(k, n) for k in ("q", "qd", "q_des", "qd_des", "qdd_des", "lam", "kd", "kp")}
    a = ca.SX.sym("a_hat", pb)
    gamma_inv = ca.SX.sym("gamma_inv", pb)
    dt, adapt = ca.SX.sym("dt"), ca.SX.sym("adapt")
    q, qd, q_des, qd_des, qdd_des = (S[k] for k in ("q", "qd", "q_des", "qd_des", "qdd_des"))
    e, edot = q - q_des, qd - qd_des
    qr_d = qd_des - S["lam"] * e
    qr_dd = qdd_des - S["lam"] * edot
    s = qd - qr_d
    Ysl = f_sl(q, qd, qr_d, qr_dd)
    tau_a = Ysl @ a - S["kd"] * s
    tau_d = f_Y(q_des, qd_des, qdd_des) @ a
    a_min = ca.SX.sym("a_min", pb)
    tau_max = ca.SX.sym("tau_max", n)
    a_next = nan_max(a - adapt * dt * gamma_inv * (Ysl.T @ s), a_min)
    tau_cmd = nan_clip(tau_a, tau_max)
    # a non-finite state, desired state, estimate or gain makes every output NaN (the runtime's fault check)
    bad = nan_guard([q, qd, q_des, qd_des, qdd_des, a, S["lam"], S["kd"], gamma_inv, dt, adapt])
    opts = {"cse": True}
    f_ad = ca.Function("adaptive_step",
                       [q, qd, q_des, qd_des, qdd_des, a, S["lam"], S["kd"], gamma_inv, dt, adapt, a_min, tau_max],
                       [x + bad for x in (tau_a, tau_d, s, a_next, tau_a - tau_d, tau_cmd)],
                       ["q", "qd", "q_des", "qd_des", "qdd_des", "a_hat", "lam", "kd", "gamma_inv", "dt",
                        "adapt", "a_min", "tau_max"], ["tau_a", "tau_d", "s", "a_next", "eps", "tau_cmd"], opts)
    a_bar = ca.SX.sym("a_bar", pb)
    tau_a_pd = f_Y(q_des, qd_des, qdd_des - S["kp"] * e - S["kd"] * edot) @ a_bar
    tau_d_pd = f_Y(q_des, qd_des, qdd_des) @ a_bar
    bad_pd = nan_guard([q, qd, q_des, qd_des, qdd_des, a_bar, S["kp"], S["kd"]])
    f_pd = ca.Function("pdff_step", [q, qd, q_des, qd_des, qdd_des, a_bar, S["kp"], S["kd"]],
                       [tau_a_pd + bad_pd, tau_d_pd + bad_pd],
                       ["q", "qd", "q_des", "qd_des", "qdd_des", "a_bar", "kp", "kd"], ["tau_a", "tau_d"], opts)
    # momentum from the kinetic energy: T = sum_i V_i . I_i V_i / 2 from the link velocities alone (no
    # accelerations, no axes carried to every link), and both of its gradients in one reverse sweep. G is
    # Y(q, 0, 0) a and f the friction columns of Y(q, qd, 0) a. The same terms as H(q) qd and G + f - C^T qd to
    # round-off, in fewer instructions than before (Panda: from Y alone, p = d/dv Y(q, 0, v) a along qd and
    # C^T qd = dT/dq with T = qd . p / 2: 3.3k; p = Y(q, 0, qd) a - G, beta = Y(q, qd, 0) a - H_dot qd: 5.1k;
    # from H and C: 16.7k)
    a_b = ca.SX.sym("a_b", pb)
    z = ca.SX.zeros(n)
    dT = ca.gradient(f_T(q, qd, a_b), ca.vertcat(q, qd))
    p = dT[n:]
    fpos = list(friction_pos)
    fric = f_Y(q, qd, z)[:, fpos] @ a_b[fpos] if fpos else ca.SX.zeros(n)
    beta = f_Y(q, z, z) @ a_b + fric - dT[:n]
    f_mo = ca.Function("momentum", [q, qd, a_b], [p, beta], ["q", "qd", "a_b"], ["p", "beta"], opts)
    return [f_ad, f_pd, f_mo]
