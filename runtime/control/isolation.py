"""Collision isolation (the paper's eq. 12; De Luca et al. 2006 sec. IV): which link is in contact, and how hard.

A force F (3,) N at a point p (3,) m of link i produces the joint torque tau = J_p(q)^T F, with
    tau_j = z_j . ((p - o_j) x F)   for joints j <= i,   tau_j = 0 for j > i      (revolute chain)
(o_j, z_j: joint j's axis point and unit direction from the DH spec, sim.kinematics). So a residual r (n,)
N m that estimates the external torque (De Luca's momentum residual r -> tau_ext; eps only after the loop
has settled) is explained by link i only if its components beyond i are noise.

`isolate` fits, for every link L and every candidate point p on L's capsule (points along the segment
between the joint axes, `candidate_points`), the force of least weighted squared error
    F = argmin || W (r - A_p F) ||^2,   A_p (n, 3) = J_p^T,  W = diag(1 / sigma)      (min-norm if rank < 3)
and names the lowest link whose best cost is within the chi^2_1 quantile at `confidence` of the best cost
over all links (a lower link is preferred unless a higher one explains the residual clearly better).
The force estimate is |F| of that fit (N; a lower bound when the fit is underdetermined: force components
through the joint axes produce no torque).
"""

from __future__ import annotations

import math

import numpy as np

RADIUS = 0.04          # m, link capsule radius (sim.urdf.DEFAULT_RADIUS)


def segments(spec, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint-axis points o (n, 3), unit axes z (n, 3) and the link segments' ends (n + 1, 3) at q (n,) rad:
    link i runs from o_i to o_{i+1} (the flange for i = n), m."""
    from armguard.sim.kinematics import forward_kinematics, joint_axes

    fr = forward_kinematics(spec, q)
    o, z = joint_axes(spec, fr)
    return o, z, np.vstack([o, fr[spec.n][:3, 3]])


def torque_matrix(o, z, link: int, point) -> np.ndarray:
    """(n, 3) A with tau = A F for a force F at world point (3,) m on link (1-based): rows j < link are
    z_j x (p - o_j) . (F) as a row ((p - o_j) x F . z_j = (z_j x (p - o_j)) . F), zero beyond."""
    A = np.zeros((len(o), 3))
    A[:link] = np.cross(z[:link], np.asarray(point, float) - o[:link])
    return A


def candidate_points(ends, link: int, n_axial: int = 8, n_radial: int = 4, radius: float = RADIUS,
                     z=None) -> np.ndarray:
    """(K, 3) world points on link `link`: n_axial positions along its segment (s in (0, 1]) on the axis and
    n_radial around it at `radius` (perpendicular to the segment). z (n, 3): joint axes, used to pick the
    radial basis when the segment is degenerate (coincident axes)."""
    a, b = ends[link - 1], ends[link]
    axis = b - a
    L = np.linalg.norm(axis)
    u = axis / L if L > 1e-6 else (z[link - 1] if z is not None else np.array([0.0, 0.0, 1.0]))
    e1 = np.cross(u, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 1e-3:
        e1 = np.cross(u, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    out = []
    for s in np.linspace(1.0 / n_axial, 1.0, n_axial):
        c = a + s * axis
        out.append(c)
        for k in range(n_radial):
            ang = 2 * math.pi * k / max(n_radial, 1)
            out.append(c + radius * (math.cos(ang) * e1 + math.sin(ang) * e2))
    return np.array(out)


def chi2_quantile(conf: float, d: int) -> float:
    """x with P(chi^2_d <= x) = conf (bisection on sequential.chi2_sf)."""
    from armguard.runtime.control.sequential import chi2_sf

    lo, hi = 0.0, 10.0 * d + 50.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if chi2_sf(mid, d) > 1 - conf else (lo, mid)
    return 0.5 * (lo + hi)


def fit_link(r, sigma, o, z, ends, link: int, **kw) -> dict:
    """Best force fit on one link: {'cost' (weighted squared error, sigma units), 'force' (3,) N,
    'magnitude' N, 'point' (3,) m}; among points of equal cost (within 1e-9 relative) the smallest |F|."""
    w = 1.0 / np.asarray(sigma, float)
    y = w * np.asarray(r, float)
    best = None
    for p in candidate_points(ends, link, z=z, **kw):
        A = w[:, None] * torque_matrix(o, z, link, p)
        F = np.linalg.lstsq(A, y, rcond=1e-9)[0]
        e = y - A @ F
        cost = float(e @ e)
        mag = float(np.linalg.norm(F))
        key = (round(cost, 9 - int(math.floor(math.log10(max(cost, 1e-12))))), mag)
        if best is None or key < best[0]:
            best = (key, cost, F, p)
    _, cost, F, p = best
    return {"cost": cost, "force": F, "magnitude": float(np.linalg.norm(F)), "point": p}


def isolate(r, q, spec, sigma, confidence: float = 0.99, **kw) -> dict:
    """Name the link in contact from a residual r (n,) N m at joint position q (n,) rad.

    sigma (n,) N m: the residual's noise per joint (calibration). Returns {'link' (1-based), 'magnitude' N
    (|F| of the fit on that link), 'force' (3,) N, 'point' (3,) m, 'costs' per link (sigma^2 units)}."""
    o, z, ends = segments(spec, q)
    n = spec.n
    fits = [fit_link(r, sigma, o, z, ends, L, **kw) for L in range(1, n + 1)]
    costs = np.array([f["cost"] for f in fits])
    tol = costs.min() + chi2_quantile(confidence, 1)
    link = int(np.flatnonzero(costs <= tol)[0]) + 1
    f = fits[link - 1]
    return {"link": link, "magnitude": f["magnitude"], "force": f["force"].tolist(), "point": f["point"].tolist(),
            "costs": costs.tolist()}


def lowest_consistent_link(r, thr) -> int:
    """The simplest rule: the last joint whose |r_j| exceeds thr_j (N m) bounds the link from below
    (a force on link i loads joints 1..i only); 1 if none does."""
    over = np.flatnonzero(np.abs(np.asarray(r, float)) > np.asarray(thr, float))
    return int(over[-1]) + 1 if over.size else 1


def floor_force(o, z, link: int, point, direction, thr) -> float:
    """The physical floor of one contact: the force (N) along unit `direction` at `point` on `link` whose
    joint torque just reaches the threshold on some joint, min_j thr_j / |J_j^T n| (inf if none loaded)."""
    a = np.abs(torque_matrix(o, z, link, point) @ np.asarray(direction, float))
    thr = np.asarray(thr, float)
    with np.errstate(divide="ignore"):
        f = np.where(a > 1e-12, thr / np.maximum(a, 1e-300), np.inf)
    return float(f.min())
