"""Collision isolation (the paper's eq. 12; De Luca et al. 2006 sec. IV): which link is in contact, and how hard.

A force F (3,) N at a point p (3,) m of link i produces the joint torque tau = J_p(q)^T F, with
    tau_j = z_j . ((p - o_j) x F)   for joints j <= i,   tau_j = 0 for j > i      (revolute chain)
(o_j, z_j: joint j's axis point and unit direction from the DH spec, sim.kinematics). So a residual r (n,)
N m that estimates the external torque (De Luca's momentum residual r -> tau_ext; eps only after the loop
has settled) is explained by link i only if its components beyond i are noise.

`isolate` fits, for every link L and every candidate point p on L's capsule (points along the segment
between the joint axes, `candidate_points`), the force of least weighted squared error
    F = argmin || W (r - A_p F) ||^2,   A_p (n, 3) = J_p^T,  W = diag(1 / sigma)      (min-norm if rank < 3)
Two rules name the link from these fits:
- `rule="nested"` (default): the lowest link whose best cost is within the chi^2_1 quantile at `confidence`
  of the best cost over all links (a lower link is preferred unless a higher one explains the residual
  clearly better). When the last loaded joint sees the force clearly, this names its link.
- `rule="evidence"`: the link of largest Bayesian evidence. With a force prior F ~ N(0, s^2 I_3) and the
  noise N(0, diag(sigma^2)), r on point p is Gaussian, N(0, s^2 A_p A_p^T + diag(sigma^2)); the evidence
  of link L is its mean over L's candidate points (a uniform prior over the link's surface) and over the
  scales FORCE_SCALES_N (5-160 N, equal weight; a coarse log-uniform prior on |F|), and the links have
  equal prior weight. The evidence pays for a link's extra freedom, and it weighs a short link (all its
  points near one spot) above a long one whose end only is near that spot. Measured with exact torques
  and the calibrated noise (`armguard bench isolation`, Panda, detectable contacts): links 5 and 7 right
  about twice as often as the nested rule (0.72 and 0.57 against 0.35 and 0.28), link 3 0.60 against 0.50,
  and links 2 and 4 less often (0.63 and 0.64 against 0.92 and 0.93).

The force estimate is |F| of the least-squares fit on the named link (N; a lower bound when the fit is
underdetermined: force components through the joint axes produce no torque).

A limit no rule removes: a force on a link that sits on its own joint's axis (on the Panda's DH capsules
links 1, 5 and 7 are spheres at a joint origin, links 3 and 6 short stubs) loads that joint only through
the capsule radius, and the torque it leaves on the joints below is what a force on the link below could
also produce. `runtime.bench.isolation_accuracy` measures the accuracy this leaves with exact torques.
"""

from __future__ import annotations

import math

import numpy as np

RADIUS = 0.04          # m, link capsule radius (sim.urdf.DEFAULT_RADIUS)
FORCE_SCALES_N = (5.0, 10.0, 20.0, 40.0, 80.0, 160.0)   # N, the evidence rule's prior scales (equal weight)
RULES = ("evidence", "nested")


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


def _whitened(r, sigma, o, z, ends, link: int, **kw) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(y = r / sigma (n,), the candidate points (K, 3) m, B = A_p / sigma stacked (K, n, 3))."""
    w = 1.0 / np.asarray(sigma, float)
    pts = candidate_points(ends, link, z=z, **kw)
    B = np.zeros((len(pts), len(o), 3))
    B[:, :link] = np.cross(z[None, :link], pts[:, None, :] - o[None, :link]) * w[None, :link, None]
    return w * np.asarray(r, float), pts, B


def fit_link(r, sigma, o, z, ends, link: int, **kw) -> dict:
    """Best force fit on one link: {'cost' (weighted squared error, sigma units), 'force' (3,) N,
    'magnitude' N, 'point' (3,) m}; among points of equal cost (within 1e-9 relative) the smallest |F|.
    Per point F = pinv(B) y (min-norm least squares, singular values below 1e-9 of the largest dropped)."""
    y, pts, B = _whitened(r, sigma, o, z, ends, link, **kw)
    F = np.einsum("kin,n->ki", np.linalg.pinv(B, rcond=1e-9), y)                   # (K, 3)
    e = y - np.einsum("kni,ki->kn", B, F)
    cost = np.einsum("kn,kn->k", e, e)
    mag = np.linalg.norm(F, axis=1)
    digits = 9 - np.floor(np.log10(np.maximum(cost, 1e-12)))
    key = np.round(cost * 10.0 ** digits) / 10.0 ** digits
    k = int(np.lexsort((mag, key))[0])
    return {"cost": float(cost[k]), "force": F[k], "magnitude": float(mag[k]), "point": pts[k]}


def link_log_evidence(r, sigma, o, z, ends, link: int, scales, **kw) -> tuple[float, np.ndarray]:
    """log p(r | link) up to a constant shared by all links, with F ~ N(0, s^2 I_3) N, s uniform over
    `scales` (N; a float or a sequence) and the point uniform over the link's candidate points:
    (log evidence, the point (3,) m of largest likelihood).

    Whitened y = r / sigma, B = A_p / sigma (n, 3): y ~ N(0, S), S = s^2 B B^T + I_n, evaluated through
    the 3x3 M = I_3 + s^2 B^T B (det S = det M; y^T S^-1 y = y^T y - s^2 y^T B M^-1 B^T y)."""
    y, pts, B = _whitened(r, sigma, o, z, ends, link, **kw)
    s2 = np.atleast_1d(np.asarray(scales, float)) ** 2                              # (S,)
    G = np.einsum("kni,knj->kij", B, B)                                              # (K, 3, 3)
    M = np.eye(3) + s2[:, None, None, None] * G                                      # (S, K, 3, 3)
    b = np.einsum("kni,n->ki", B, y)                                                 # (K, 3)
    bb = np.broadcast_to(b, M.shape[:-1])[..., None]
    quad = float(y @ y) - s2[:, None] * np.einsum("ski,ski->sk", bb[..., 0], np.linalg.solve(M, bb)[..., 0])
    ll = -0.5 * (quad + np.linalg.slogdet(M)[1])                                     # (S, K)
    m = float(ll.max())
    return m + math.log(float(np.mean(np.exp(ll - m)))), pts[int(np.argmax(ll.max(axis=0)))]


def isolate(r, q, spec, sigma, confidence: float = 0.99, rule: str = "nested", force_scale: float | None = None,
            **kw) -> dict:
    """Name the link in contact from a residual r (n,) N m at joint position q (n,) rad.

    sigma (n,) N m: the residual's noise per joint (calibration). rule: "nested" or "evidence" (module
    docstring); force_scale N (or a sequence of N): the evidence rule's prior scale(s) (default
    FORCE_SCALES_N). Returns {'link' (1-based), 'magnitude' N (|F| of the least-squares fit on that link),
    'force' (3,) N, 'point' (3,) m, 'costs' per link (sigma^2 units), 'log_evidence' per link (evidence
    rule; else None), 'rule'}."""
    if rule not in RULES:
        raise ValueError(f"isolation rule {rule!r}: expected one of {RULES}")
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(q))):
        raise ValueError("isolate: the residual r and the position q must be finite")
    o, z, ends = segments(spec, q)
    n = spec.n
    fits = [fit_link(r, sigma, o, z, ends, L, **kw) for L in range(1, n + 1)]
    costs = np.array([f["cost"] for f in fits])
    ev = None
    if rule == "nested":
        tol = costs.min() + chi2_quantile(confidence, 1)
        link = int(np.flatnonzero(costs <= tol)[0]) + 1
    else:
        scales = FORCE_SCALES_N if force_scale is None else force_scale
        ev = [link_log_evidence(r, sigma, o, z, ends, L, scales, **kw)[0] for L in range(1, n + 1)]
        link = int(np.argmax(ev)) + 1
    f = fits[link - 1]
    return {"link": link, "magnitude": f["magnitude"], "force": f["force"].tolist(), "point": f["point"].tolist(),
            "costs": costs.tolist(), "log_evidence": ev, "rule": rule}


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
