"""Base (identifiable) parameters by QR with a rank gap, K_d on a decimal grid (stage 4; Gautier 1990,
Khalil & Dombre 2002 sec. 12.3). docs/derivation.md states the rules and the reproducibility guarantee.

The full regressor is stacked over random states, W (N n, p), with sin, cos, tanh correctly rounded
(crmath), so W has the same bits on every host. W = Q R without pivoting, columns in `column_order`:
column k depends on the columns before it iff |R_kk| ~ 0, judged against the largest column norm s:

    |R_kk| >= KEEP_MIN s   independent (kept),      |R_kk| <= DROP_MAX s   dependent,

and anything between is refused (SpecError): the decision would hang on round-off. Columns are NOT
normalised one by one, which would lift a numerically zero column (norm ~1e-15 s, the Panda's mz2) to
unit norm. The singular values of W must show the same split. The kept columns a_1 stay in their
natural order; the others a_2 satisfy W_2 = W_1 K_d, so

    Y a = Y_1 a_1 + Y_2 a_2 = Y_1 (a_1 + K_d a_2) = Y_b a_b,       a_b = a_1 + K_d a_2

and the base regressor Y_b is the column selection Y[:, base_idx]. The paper's convergence argument
(eq. 6-9: Y xi = 0 has only xi = 0) holds on a_b, not on a, which is why the adaptive law runs on a_b.

K_d from least squares is rounded to K_DECIMALS decimal places. Its true entries are polynomials in the DH
lengths (0.2025 = 0.45^2, 0.10666225 = 0.316^2 + 0.0825^2), so with lengths of <= 5 decimals the rounding
returns them exactly; the least-squares round-off (~1e-14) is 5 000 times smaller than half the grid step.
The rounded K_d is then checked on W: max |W_1 K_d - W_2| <= FIT_BOUND max |W|.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from armguard.derive.regressor import Derivation

N_SAMPLES_PER_PARAM = 3       # states per full parameter, at least 60
SEED = 20260101               # fixed, so `make derive` is reproducible
QDD_MAX = 5.0                 # rad/s^2, accelerations drawn uniform in +-QDD_MAX (uniform: IEEE ops only)
KEEP_MIN = 1e-9               # |R_kk| / s at or above: independent column (round-off in R_kk: ~1e-16)
DROP_MAX = 1e-12              # |R_kk| / s at or below: dependent column; between the two: refused
K_DECIMALS = 11               # K_d is rounded to 11 decimal places (a 1e-11 grid)
HALFWAY_GUARD = 1e-12         # an entry this close to a grid half-way point (or 100 times K_d's estimated
                              # round-off, when larger) may round either way on another host: warned
FIT_BOUND = 1e-8              # checked: max |W_1 K_d - W_2| <= FIT_BOUND max |W| for the rounded K_d
# QR keeps the earliest independent columns. Khalil's regrouping keeps ZZ, XX, XY, XZ, YZ, mx, my and
# folds YY, mz and m of link j into link j-1's parameters; ordering the columns so the regroupable ones
# come last makes the numerical choice match that familiar set (names like "ZZ1" then mean ZZ1R).
PREFERRED = ("ZZ", "XX", "XY", "XZ", "YZ", "mx", "my", "Fv", "Fc")
REGROUPED = ("YY", "mz", "m")


@dataclass(frozen=True)
class BaseParams:
    """base_idx (p_b,) indices into the full vector; dep_idx (p - p_b,); K_d (p_b, p - p_b) on the 1e-11 grid.

    Diagnostics (not written to the manifest, they carry round-off): fit_error = max |W_1 K_d - W_2| / max |W|
    (<= FIT_BOUND, checked); rank_gap = (smallest kept, largest dropped) |R_kk| / s; grid_offset = max
    |K_d(least squares) - K_d| (~1e-14 when every true entry is a number of at most 11 decimals)."""

    base_idx: tuple[int, ...]
    dep_idx: tuple[int, ...]
    K_d: np.ndarray
    names: tuple[str, ...]
    expressions: tuple[str, ...]
    fit_error: float
    rank_gap: tuple[float, float]
    grid_offset: float

    def reduce(self, full: np.ndarray) -> np.ndarray:
        """Full parameter vector (p,) -> base parameters a_b (p_b,)."""
        full = np.asarray(full, float)
        return full[list(self.base_idx)] + self.K_d @ full[list(self.dep_idx)]


def stacked_regressor(d: Derivation, n_samples: int, rng: np.random.Generator) -> np.ndarray:
    """W (n_samples n, 12 n): the full regressor Y(q, qd, qdd) at random states within the limits.

    q, qd uniform within the joint limits, qdd uniform in +-QDD_MAX; sin, cos, tanh correctly rounded, so
    W is bit-identical on every host for a given rng stream."""
    lim = d.spec.limits()
    n = d.n
    q = rng.uniform(lim["q_min"], lim["q_max"], size=(n_samples, n)).T
    qd = rng.uniform(-lim["qd_max"], lim["qd_max"], size=(n_samples, n)).T
    qdd = rng.uniform(-QDD_MAX, QDD_MAX, size=(n, n_samples))
    f = d.prog.lambdify([d.q, d.qd, d.qdd], d.Y, correctly_rounded=True)
    Y = f(list(q), list(qd), list(qdd))
    W = np.array([[np.broadcast_to(np.asarray(x, float), (n_samples,)) for x in row] for row in Y])
    return W.transpose(2, 0, 1).reshape(n_samples * n, -1)   # (N, n, p) -> (N n, p)


def column_order(n: int) -> list[int]:
    """Full-vector indices in QR order: PREFERRED of every link (base to tip), then REGROUPED."""
    from armguard.derive.spec import PARAMS_PER_LINK

    idx = {name: k for k, name in enumerate(PARAMS_PER_LINK)}
    first = [12 * i + idx[nm] for i in range(n) for nm in PREFERRED]
    last = [12 * i + idx[nm] for i in range(n) for nm in REGROUPED]
    return first + last


def _gap_error(spec, what: str):
    from armguard.derive.spec import SpecError

    return SpecError(spec.path, "link", f"the base parameters have no clear rank gap: {what}, between "
                     f"{DROP_MAX:g} (dependent) and {KEEP_MIN:g} (independent) of the largest column norm, so "
                     "the choice would depend on round-off. A nearly degenerate geometry (a DH length, offset or "
                     "twist close to but not at 0 or a multiple of pi/2)? Make it exact or clearly larger")


def rank_split(W: np.ndarray, order: list[int], spec, names) -> tuple[np.ndarray, np.ndarray]:
    """keep (p,) bool: column k is independent of the columns before it in `order` (the QR rule above), and
    |R_kk| / s (p,) by column.

    Raises SpecError when a |R_kk| or a singular value lies in the gap (DROP_MAX, KEEP_MIN) s, or when the
    singular values count a different rank."""
    s = float(np.linalg.norm(W, axis=0).max())
    R = np.linalg.qr(W[:, order], mode="r")
    diag = np.empty(W.shape[1])
    diag[order] = np.abs(np.diag(R)) / s
    unclear = np.flatnonzero((diag > DROP_MAX) & (diag < KEEP_MIN))
    if unclear.size:
        k = int(unclear[0])
        raise _gap_error(spec, f"|R_kk| of column {names[k]} is {diag[k]:.3g}")
    keep = diag >= KEEP_MIN
    sv = np.linalg.svd(W, compute_uv=False) / s
    mid = sv[(sv > DROP_MAX) & (sv < KEEP_MIN)]
    if mid.size:
        raise _gap_error(spec, f"a singular value of the stacked regressor is {mid[0]:.3g}")
    if int(np.sum(sv >= KEEP_MIN)) != int(keep.sum()):
        raise _gap_error(spec, f"QR keeps {int(keep.sum())} columns but the singular values give rank "
                               f"{int(np.sum(sv >= KEEP_MIN))}")
    return keep, diag


def round_to_grid(K: np.ndarray, decimals: int = K_DECIMALS) -> np.ndarray:
    """K rounded to `decimals` places, each entry the double nearest the decimal (Python's correctly rounded
    formatting, host-independent); -0.0 becomes 0.0."""
    flat = [float(f"{x:.{decimals}f}") + 0.0 for x in np.asarray(K, float).ravel()]
    return np.array(flat, dtype=float).reshape(np.shape(K))


def kd_roundoff(W1: np.ndarray, K_raw: np.ndarray) -> float:
    """Estimated round-off of the least-squares K_d: eps cond(W_1) max(1, max |K_d|) (first-order bound)."""
    sv = np.linalg.svd(W1, compute_uv=False)
    return float(np.finfo(float).eps * sv[0] / sv[-1] * max(1.0, float(np.abs(K_raw).max())))


def _warn_halfway(spec, names, base_idx, dep_idx, K_raw, K, roundoff):
    """A warning for entries within max(HALFWAY_GUARD, 100 roundoff) of a grid half-way point: another host's
    round-off could round them the other way."""
    half = 0.5 * 10.0 ** -K_DECIMALS
    guard = max(HALFWAY_GUARD, 100.0 * roundoff)
    near = np.abs(np.abs(K_raw - K) - half) < guard
    if not near.any():
        return
    from armguard.console import LOG

    if guard >= half:
        LOG.warning(f"{spec.name}: K_d's estimated round-off (~{roundoff:.1g}, a poorly conditioned base regressor) "
                    f"is not small against its {2 * half:g} grid: another host may round entries differently "
                    "(a change within the checked fit)")
        return
    r, c = (int(x[0]) for x in np.nonzero(near))
    LOG.warning(f"{spec.name}: K_d[{names[base_idx[r]]}, {names[dep_idx[c]]}] = {K_raw[r, c]:.15g} lies within "
                f"{guard:.1g} of a half-way point of its {2 * half:g} grid ({int(near.sum())} entries): another host "
                "may round it the other way (a change within the checked fit; its true value has more than "
                f"{K_DECIMALS} decimals)")


def base_parameters(d: Derivation) -> BaseParams:
    names = d.spec.param_names()
    p = len(names)
    W = stacked_regressor(d, max(60, N_SAMPLES_PER_PARAM * p), np.random.default_rng(SEED))
    keep, diag = rank_split(W, column_order(d.spec.n), d.spec, names)
    base_idx = tuple(int(i) for i in np.flatnonzero(keep))
    dep_idx = tuple(int(i) for i in np.flatnonzero(~keep))
    W1, W2 = W[:, base_idx], W[:, dep_idx]
    if dep_idx:
        K_raw = np.linalg.lstsq(W1, W2, rcond=None)[0]
        K_d = round_to_grid(K_raw)
        _warn_halfway(d.spec, names, base_idx, dep_idx, K_raw, K_d, kd_roundoff(W1, K_raw))
        fit = float(np.abs(W1 @ K_d - W2).max() / np.abs(W).max())
        grid_offset = float(np.abs(K_raw - K_d).max())
    else:
        K_d, fit, grid_offset = np.zeros((len(base_idx), 0)), 0.0, 0.0
    if not fit <= FIT_BOUND:
        raise RuntimeError(f"{d.spec.name}: the rounded K_d reproduces the dependent columns to {fit:.3g} of "
                           f"max |W|, more than the bound {FIT_BOUND:g}")
    gap = (float(diag[keep].min()), float(diag[~keep].max()) if dep_idx else 0.0)
    exprs = []
    for r, bi in enumerate(base_idx):
        terms = [names[bi]]
        for c, di in enumerate(dep_idx):
            k = K_d[r, c]
            if k != 0.0:
                terms.append(f"{'+' if k > 0 else '-'} {abs(k):.10g}*{names[di]}")
        exprs.append(" ".join(terms))
    return BaseParams(base_idx=base_idx, dep_idx=dep_idx, K_d=K_d,
                      names=tuple(names[i] for i in base_idx), expressions=tuple(exprs),
                      fit_error=fit, rank_gap=gap, grid_offset=grid_offset)


def _main(argv=None) -> None:
    """`python -m armguard.derive.base [robot ...]`: the margins of the decisions above, one line a robot."""
    import sys

    from armguard.derive.regressor import derive
    from armguard.derive.spec import SHIPPED, load_spec

    print(f"{'robot':10s} {'p_b':>4s} {'min kept':>9s} {'max dropped':>11s} {'K_d offset':>10s} {'K_d roundoff':>12s} "
          f"{'fit':>9s}   (|R_kk| / s; rule: kept >= {KEEP_MIN:g}, dropped <= {DROP_MAX:g}; grid "
          f"{10.0 ** -K_DECIMALS:g}, fit bound {FIT_BOUND:g})")
    for robot in (argv if argv is not None else sys.argv[1:]) or SHIPPED:
        d = derive(load_spec(robot))
        bp = base_parameters(d)
        W = stacked_regressor(d, max(60, N_SAMPLES_PER_PARAM * 12 * d.n), np.random.default_rng(SEED))
        ro = kd_roundoff(W[:, list(bp.base_idx)], bp.K_d) if bp.dep_idx else 0.0
        print(f"{d.spec.name:10s} {len(bp.names):4d} {bp.rank_gap[0]:9.2e} {bp.rank_gap[1]:11.2e} "
              f"{bp.grid_offset:10.1e} {ro:12.1e} {bp.fit_error:9.1e}")


if __name__ == "__main__":
    _main()
