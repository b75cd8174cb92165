"""Alternatives to identify's noise classes that were measured on the log study's identification logs and not
taken (docs/identification.md). All are run with one noise class per joint (V_SLOW = 0), the rule they were
meant to repair.

    python studies/identify_alternatives.py [--robots puma560,ur5,arm3] [--seeds 0,7]

Per arm, seed and rate (holdout 0.5: the fitted half never moves the last joint), the largest held-out ratio
fit / nominal spec over the excited joints, and which joints exceed 1, for:
  base        identify's fit with one class (the still joint's parameters held at nominal);
  per-joint   prior scale a_scale_j = min_i RMS(tau_i) / RMS(Y_ij) instead of the pooled 10 % rule;
  marginal    the still joint's parameters fitted with their prior, then reported at nominal;
  collinear   the free directions collinear with the still joint's columns (SVD of the least-squares map from
              the free columns onto the still ones, singular values > 0.1, in prior-whitened units) held at
              nominal;
  cv          prior strength x {0.1, 0.3, 1, 3} chosen by 5-fold cross-validation over contiguous blocks of
              fitted segments (the smallest worst fold ratio over the excited joints);
  accept      the held-out half split in time: per joint from the last, a shrink of its own parameters towards
              nominal (1, 0.75, 0.5, 0.25, 0) chosen on the first quarter, judged on the last (the 'base' and
              'accept' test-quarter ratios are printed).
About 1 min per arm and seed on one core.
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np


def _rms(Y, tau, a):
    return np.sqrt(np.mean((tau - np.einsum("kip,p->ki", Y, a)) ** 2, axis=0))


def per_joint_scale(Y, tau, a_nom):
    """a_scale_j = min_i RMS(tau_i) / RMS(Y_ij)."""
    rt = np.sqrt(np.mean(tau**2, axis=0))
    col = np.sqrt(np.mean(Y**2, axis=0))
    with np.errstate(divide="ignore", invalid="ignore"):
        room = np.where(col > 0, rt[:, None] / col, np.inf).min(axis=0)
    return np.where(np.isfinite(room) & (room > 0), room, np.abs(a_nom) + 1.0)


def collinear_fit(ident, Y, tau, a_nom, fixed, thr=0.1):
    """The one-class fit restricted to the complement of the free directions that stand in for the still
    parameters' columns (prior-whitened, unit ridge)."""
    a0, _, s, sd, _, _ = ident.fit(Y, tau, a_nom, fixed)
    M, n, p = Y.shape
    A = (Y / sd[:, :, None]).reshape(-1, p) * s[None, :]
    b = ((tau - np.einsum("kip,p->ki", Y, a_nom)) / sd).reshape(-1)
    Af, AF = A[:, ~fixed], A[:, fixed]
    B = np.linalg.lstsq(Af, AF, rcond=None)[0]
    U, sv, _ = np.linalg.svd(B, full_matrices=True)
    N = U[:, int(np.sum(sv > thr)):]
    An = Af @ N
    w = np.linalg.solve(An.T @ An + np.eye(N.shape[1]), An.T @ b)
    a = a_nom.copy()
    a[~fixed] += s[~fixed] * (N @ w)
    return a


def cv_fit(ident, Y, tau, a_nom, fixed, seg, exc, kappas=(0.1, 0.3, 1.0, 3.0), k=5):
    """Prior strength chosen by k-fold CV over contiguous blocks of segments."""
    u, idx = np.unique(seg, return_inverse=True)
    counts = np.cumsum(np.bincount(idx))
    cuts = np.searchsorted(counts, np.linspace(0, len(seg), k + 1)[1:-1])
    grp = np.zeros(len(seg), int)
    for c in cuts:
        grp[idx > c] += 1
    best = None
    for kap in kappas:
        num, den = np.zeros(Y.shape[1]), np.zeros(Y.shape[1])
        for f in np.unique(grp):
            tr, te = grp != f, grp == f
            a = ident.fit(Y[tr], tau[tr], a_nom, fixed, prior_rel=ident.PRIOR_REL * kap)[0]
            num += np.sum((tau[te] - np.einsum("kip,p->ki", Y[te], a)) ** 2, axis=0)
            den += np.sum((tau[te] - np.einsum("kip,p->ki", Y[te], a_nom)) ** 2, axis=0)
        score = float(np.sqrt(num / den)[exc].max())
        if best is None or score < best[0]:
            best = (score, kap)
    return ident.fit(Y, tau, a_nom, fixed, prior_rel=ident.PRIOR_REL * best[1])[0]


def accept(a, a_nom, Y, tau, va, pj, n, betas=(1.0, 0.75, 0.5, 0.25, 0.0)):
    """Per-joint shrink of its own parameters towards nominal, chosen on the rows va."""
    nv = _rms(Y[va], tau[va], a_nom)
    a = a.copy()
    for i in range(n - 1, -1, -1):
        if _rms(Y[va], tau[va], a)[i] / nv[i] <= 1.0:
            continue
        sel = pj == i + 1
        cands = []
        for b in betas:
            ab = a.copy()
            ab[sel] = a_nom[sel] + b * (a[sel] - a_nom[sel])
            cands.append(((_rms(Y[va], tau[va], ab) / nv).max(), ab))
        a = min(cands, key=lambda x: x[0])[1]
    return a


def one_log(ident, model, log):
    """{variant: (max ratio over the excited joints, joints > 1)} for one identification log."""
    r = ident.rows(log, model)
    Y, tau = ident.regressor_rows(model, r), r["tau"]
    M = len(r["t"])
    split = int(round(M * 0.5))
    q4 = (split + M) // 2
    fi, va, v1, v2 = slice(0, split), slice(split, M), slice(split, q4), slice(q4, M)
    a_nom = np.array(model.nominal_base_params, float)
    qf = r["q"][fi]
    still = np.flatnonzero(qf.max(axis=0) - qf.min(axis=0) < ident.MIN_RANGE) + 1
    names = model.base_param_names
    fixed = np.array([ident.param_joint(nm) in still for nm in names])
    pj = np.array([ident.param_joint(nm) for nm in names])
    exc = ~np.isin(np.arange(model.n) + 1, still)
    Yf, tf = Y[fi], tau[fi]
    out = {}
    base = ident.fit(Yf, tf, a_nom, fixed)[0]
    out["base"] = base
    pooled = ident.parameter_scale
    ident.parameter_scale = per_joint_scale
    try:
        out["per-joint"] = ident.fit(Yf, tf, a_nom, fixed)[0]
    finally:
        ident.parameter_scale = pooled
    m = ident.fit(Yf, tf, a_nom, None)[0]
    m[fixed] = a_nom[fixed]
    out["marginal"] = m
    out["collinear"] = collinear_fit(ident, Yf, tf, a_nom, fixed) if fixed.any() else base
    out["cv"] = cv_fit(ident, Yf, tf, a_nom, fixed, r["segment"][fi], exc)
    nom = _rms(Y[va], tau[va], a_nom)
    res = {}
    for k, a in out.items():
        x = _rms(Y[va], tau[va], a) / nom
        res[k] = (float(x[exc].max()), ",".join(str(i + 1) for i in range(model.n) if exc[i] and x[i] > 1) or "-")
    nom2 = _rms(Y[v2], tau[v2], a_nom)
    for k, a in (("base, last quarter", base), ("accept, last quarter", accept(base, a_nom, Y, tau, v1, pj,
                                                                                      model.n))):
        x = _rms(Y[v2], tau[v2], a) / nom2
        res[k] = (float(x[exc].max()), ",".join(str(i + 1) for i in range(model.n) if exc[i] and x[i] > 1) or "-")
    return res


def main(argv=None) -> int:
    import armguard.runtime.logs.identify as ident
    from armguard.console import grid_table
    from armguard.runtime.logs.degrade import degrade_real, simulated_log
    from armguard.runtime.model import load_model

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robots", default="puma560,ur5,arm3")
    p.add_argument("--seeds", default="0,7")
    a = p.parse_args(argv)
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    ident.V_SLOW = 0.0
    body, head = [], None
    for robot in a.robots.split(","):
        model = load_model(robot)
        for seed in map(int, a.seeds.split(",")):
            base, _ = simulated_log(robot, 40.0, seed, still_joint=model.n, still_until=0.55, model=model)
            for rate in (100.0, 1000.0):
                res = one_log(ident, model, degrade_real(base, model.spec, rate, seed=seed + 10))
                head = ["arm", "seed", "Hz"] + list(res)
                body.append([robot, str(seed), str(int(rate))] + [f"{v:.3f} ({j})" for v, j in res.values()])
                print(grid_table(head, body[-1:]), flush=True)
    print("\nlargest held-out ratio over the excited joints (joints > 1), one noise class per joint:\n"
          + grid_table(head, body))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
