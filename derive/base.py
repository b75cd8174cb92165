"""Base (identifiable) parameters by numerical QR (stage 4; Gautier 1990, Khalil & Dombre 2002 sec. 12.3).

The full regressor is stacked over random states, W (N n, p), and W = Q R (no pivoting): column k
depends on the columns before it iff |R_kk| is ~0. "~0" is decided against the scale of the *largest*
column, |R_kk| <= RANK_TOL * max_j ||W_j||. Columns are deliberately NOT normalised one by one: that lifts
a numerically zero column (norm ~1e-15, e.g. the Panda's mz2) to unit norm and keeps it as a spurious
base parameter. The count is checked against the numerical rank of W (SVD, same tolerance). The independent
columns a_1 are kept in their natural order; the others a_2 satisfy W_2 = W_1 K_d, so

    Y a = Y_1 a_1 + Y_2 a_2 = Y_1 (a_1 + K_d a_2) = Y_b a_b,       a_b = a_1 + K_d a_2

and the base regressor Y_b is the column selection Y[:, base_idx]. The paper's convergence argument
(eq. 6-9: Y xi = 0 has only xi = 0) holds on a_b, not on a, which is why the adaptive law runs on a_b.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from armguard.derive.regressor import Derivation

N_SAMPLES_PER_PARAM = 3       # states per full parameter, at least 60
RANK_TOL = 1e-9               # |R_kk| below RANK_TOL * (largest column norm): dependent
SEED = 20260101               # fixed, so `make derive` is reproducible
# QR keeps the earliest independent columns. Khalil's regrouping keeps ZZ, XX, XY, XZ, YZ, mx, my and
# folds YY, mz and m of link j into link j-1's parameters; ordering the columns so the regroupable ones
# come last makes the numerical choice match that familiar set (names like "ZZ1" then mean ZZ1R).
PREFERRED = ("ZZ", "XX", "XY", "XZ", "YZ", "mx", "my", "Fv", "Fc")
REGROUPED = ("YY", "mz", "m")


@dataclass(frozen=True)
class BaseParams:
    """base_idx (p_b,) indices into the full vector; dep_idx (p - p_b,); K_d (p_b, p - p_b)."""

    base_idx: tuple[int, ...]
    dep_idx: tuple[int, ...]
    K_d: np.ndarray
    names: tuple[str, ...]
    expressions: tuple[str, ...]
    residual: float           # max |W_1 K_d - W_2| / max |W|, a check on the fit
    rank_margin: float        # smallest kept |R_kk| / largest dropped |R_kk| (bigger is clearer)

    def reduce(self, full: np.ndarray) -> np.ndarray:
        """Full parameter vector (p,) -> base parameters a_b (p_b,)."""
        full = np.asarray(full, float)
        return full[list(self.base_idx)] + self.K_d @ full[list(self.dep_idx)]


def stacked_regressor(d: Derivation, n_samples: int, rng: np.random.Generator) -> np.ndarray:
    """W (n_samples n, 12 n): the full regressor Y(q, qd, qdd) at random states within the limits."""
    lim = d.spec.limits()
    n = d.n
    q = rng.uniform(lim["q_min"], lim["q_max"], size=(n_samples, n)).T
    qd = rng.uniform(-lim["qd_max"], lim["qd_max"], size=(n_samples, n)).T
    qdd = rng.normal(0.0, 3.0, size=(n, n_samples))
    f = d.prog.lambdify([d.q, d.qd, d.qdd], d.Y)
    Y = f(list(q), list(qd), list(qdd))
    W = np.array([[np.broadcast_to(np.asarray(x, float), (n_samples,)) for x in row] for row in Y])
    return W.transpose(2, 0, 1).reshape(n_samples * n, -1)   # (N, n, p) -> (N n, p)


def numerical_rank(W: np.ndarray, rel_tol: float = RANK_TOL) -> int:
    """Rank of W (N, p): singular values above rel_tol * (largest column norm), the QR's own scale."""
    sv = np.linalg.svd(W, compute_uv=False)
    return int(np.sum(sv > rel_tol * float(np.linalg.norm(W, axis=0).max())))


def column_order(n: int) -> list[int]:
    """Full-vector indices in QR order: PREFERRED of every link (base to tip), then REGROUPED."""
    from armguard.derive.spec import PARAMS_PER_LINK

    idx = {name: k for k, name in enumerate(PARAMS_PER_LINK)}
    first = [12 * i + idx[nm] for i in range(n) for nm in PREFERRED]
    last = [12 * i + idx[nm] for i in range(n) for nm in REGROUPED]
    return first + last


def base_parameters(d: Derivation) -> BaseParams:
    names = d.spec.param_names()
    p = len(names)
    rng = np.random.default_rng(SEED)
    W = stacked_regressor(d, max(60, N_SAMPLES_PER_PARAM * p), rng)
    norms = np.linalg.norm(W, axis=0)
    tol = RANK_TOL * float(norms.max())
    order = column_order(d.spec.n)
    R = np.linalg.qr(W[:, order], mode="r")
    diag = np.empty(p)
    diag[order] = np.abs(np.diag(R))
    keep = diag > tol
    base_idx = tuple(int(i) for i in np.flatnonzero(keep))
    dep_idx = tuple(int(i) for i in np.flatnonzero(~keep))
    W1, W2 = W[:, base_idx], W[:, dep_idx]
    K_d = np.linalg.lstsq(W1, W2, rcond=None)[0] if dep_idx else np.zeros((len(base_idx), 0))
    K_d[np.abs(K_d) < 1e-10] = 0.0
    resid = float(np.abs(W1 @ K_d - W2).max() / np.abs(W).max()) if dep_idx else 0.0
    rank = numerical_rank(W)
    if rank != len(base_idx):
        raise RuntimeError(f"{d.spec.name}: {len(base_idx)} base parameters kept but the stacked regressor "
                           f"has numerical rank {rank}; adjust RANK_TOL")
    margin = float(diag[keep].min() / max(diag[~keep].max(), 1e-300)) if dep_idx else float("inf")
    exprs = []
    for r, bi in enumerate(base_idx):
        terms = [names[bi]]
        for c, di in enumerate(dep_idx):
            k = K_d[r, c]
            if k != 0.0:
                terms.append(f"{'+' if k > 0 else '-'} {abs(k):.6g}*{names[di]}")
        exprs.append(" ".join(terms))
    return BaseParams(base_idx=base_idx, dep_idx=dep_idx, K_d=K_d,
                      names=tuple(names[i] for i in base_idx), expressions=tuple(exprs),
                      residual=resid, rank_margin=margin)
