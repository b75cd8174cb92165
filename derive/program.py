"""Straight-line SymPy programs: the factored form that keeps the derivation fast.

A naive SymPy Lagrangian with `expand` explodes (measured on a 2-core machine: 3 DOF ~18 s, 4 DOF ~257 s). The
recursive derivation instead names every non-trivial intermediate result with a fresh symbol, so no
expression ever grows beyond a few terms. The result is a `Program`: an ordered list of assignments
`x_k = f(inputs, x_0..x_{k-1})` and output expressions in those symbols. Exact zeros and ones (from
DH angles that are multiples of pi/2) are kept exact, so structurally zero terms vanish on the spot.

Programs are consumed two independent ways: `lambdify` (SymPy's own NumPy printer, used as the test
oracle) and `to_casadi` in the emit stage (CasADi SX, CSE, then C).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp


@dataclass
class Program:
    """Assignments (symbol, expr) in evaluation order; `inputs` maps names to symbol lists."""

    assigns: list[tuple[sp.Symbol, sp.Expr]] = field(default_factory=list)
    prefix: str = "x"

    def __post_init__(self):
        self._count = 0
        self._memo: dict[sp.Expr, sp.Symbol] = {}

    def name(self, expr) -> sp.Expr:
        """Return `expr` itself if atomic, else a symbol bound to it (memoised on the expression)."""
        expr = sp.sympify(expr)
        if expr.is_Atom or (expr.is_Mul and len(expr.args) == 2 and expr.args[0] == -1
                            and expr.args[1].is_Symbol):
            return expr
        hit = self._memo.get(expr)
        if hit is not None:
            return hit
        sym = sp.Symbol(f"{self.prefix}{self._count}", real=True)
        self._count += 1
        self.assigns.append((sym, expr))
        self._memo[expr] = sym
        return sym

    def vec(self, exprs) -> list:
        return [self.name(e) for e in exprs]

    def lambdify(self, args, outputs, correctly_rounded: bool = False):
        """NumPy function of `args` (lists of symbols) computing `outputs`, through SymPy's printer.

        correctly_rounded: sin, cos and tanh from `crmath` (the same bits on every host, 10-25 us a value)
        instead of NumPy's CPU-dispatched loops; any other function in the program is refused then."""
        used = _needed(self.assigns, outputs)

        def _cse(exprs):
            return used, exprs

        if not correctly_rounded:
            return sp.lambdify(args, outputs, modules="numpy", cse=_cse)
        from armguard.derive import crmath

        funcs = {f.func.__name__ for _, e in used for f in e.atoms(sp.Function)}
        funcs |= {f.func.__name__ for e in _flatten(outputs) for f in sp.sympify(e).atoms(sp.Function)}
        if funcs - set(crmath.MODULE):
            raise NotImplementedError(f"no correctly rounded version of {sorted(funcs - set(crmath.MODULE))}")
        return sp.lambdify(args, outputs, modules=[crmath.MODULE, "numpy"], cse=_cse)


def _needed(assigns, outputs):
    """The assignments the outputs depend on, in order (dead-code elimination)."""
    need = set()
    stack = [s for e in _flatten(outputs) for s in sp.sympify(e).free_symbols]
    table = dict(assigns)
    while stack:
        s = stack.pop()
        if s in need or s not in table:
            continue
        need.add(s)
        stack.extend(table[s].free_symbols)
    return [(s, e) for s, e in assigns if s in need]


def _flatten(obj):
    if isinstance(obj, (list, tuple)):
        for o in obj:
            yield from _flatten(o)
    elif isinstance(obj, sp.MatrixBase):
        yield from obj
    else:
        yield obj


# --- small vector algebra on lists, every result named in the program ---------------------------
# (sums as one sp.Add(*terms): Python's sum() builds and flattens an Add per term)

def cross(prog: Program, a, b):
    return prog.vec([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def matvec(prog: Program, m, v):
    m = m.tolist() if isinstance(m, sp.MatrixBase) else m
    return prog.vec([sp.Add(*[m[i][j] * v[j] for j in range(3)]) for i in range(3)])


def matTvec(prog: Program, m, v):
    m = m.tolist() if isinstance(m, sp.MatrixBase) else m
    return prog.vec([sp.Add(*[m[j][i] * v[j] for j in range(3)]) for i in range(3)])


def add(prog: Program, *vs):
    return prog.vec([sp.Add(*c) for c in zip(*vs)])


def scale(prog: Program, k, v):
    return prog.vec([k * x for x in v])
