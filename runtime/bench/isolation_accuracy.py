"""`armguard bench isolation`: how often one residual sample can name the link in contact, with exact torques.

The detection benchmark scores isolation on simulated runs, where the residual also carries the model's
error and the observer's lag. This bench removes both, so it measures what the geometry and the noise alone
allow. For each link L of a robot and each trial:
- a configuration q from the benchmark's own task motion (`cases.task`, a random time of a seeded run);
- a contact drawn as the benchmark draws its pulses (`cases.link_point`: s ~ U(0.3, 1) along the capsule,
  a random radial side, a uniform random direction), with |F| log-uniform in FORCE_N;
- the exact joint torque tau = J_p(q)^T F (`contact_link.torque_matrix`, tested against sim.kinematics),
  plus Gaussian noise of `noise_scale` x sigma per joint;
- `contact_link.isolate` under each rule, scored against L.

sigma (n,) N m is the momentum residual's calibrated noise from the detection benchmark's results (the
residual it isolates on) when they exist; otherwise 1 N m per joint, and the row says which.
Rows: accuracy per link and over links (links weighted equally, as the benchmark draws them), the same over
the detectable contacts only (the true torque above the calibrated k sigma on some joint; pooled over links,
as the benchmark pools its detected pulses), the confusion counts (how often each link was named), and the
median distance between the fitted and the true point.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

FORCE_N = (20.0, 150.0)        # N, log-uniform |F| (the strong impacts: peak >= 20 N; pulses up to 150 N)
NOISE_SCALES = (1.0, 0.25)     # x sigma: the calibrated noise, and a 16x longer average of it
ROBOTS = ("arm3", "panda")


def sigma_for(robot: str, detection_results: Path | None) -> tuple[np.ndarray | None, np.ndarray | None, str]:
    """(sigma (n,) N m or None, k (n,) or None, source): the momentum residual's calibrated sigma and k from a
    detection benchmark's results.json (its '{robot}/full' calibration), when present."""
    if detection_results is None or not Path(detection_results).is_file():
        return None, None, "unit"
    cal = json.loads(Path(detection_results).read_text()).get("calibration", {}).get(f"{robot}/full")
    if not cal or "momentum" not in cal:
        return None, None, "unit"
    m = cal["momentum"]
    return (np.asarray(m["sigma"], float), np.asarray(m["k"], float),
            f"{detection_results} calibration {robot}/full momentum")


def draws(robot: str, trials: int, seed: int = 0) -> list[tuple[int, np.ndarray, np.ndarray, np.ndarray]]:
    """trials contacts per link: (link, q (n,) rad, world point (3,) m, force (3,) N)."""
    from armguard.derive.spec import load_spec
    from armguard.runtime.bench import cases as BC

    spec = load_spec(robot)
    rng = np.random.default_rng([seed, 12])
    traj = BC._traj(robot, spec, 7000 + seed, 20.0, BC.task(robot))
    out = []
    for link in range(1, spec.n + 1):
        for _ in range(trials):
            q = traj.q[int(rng.integers(0, len(traj.q)))]
            _, p = BC.link_point(spec, link, float(rng.uniform(0.3, 1.0)), rng.normal(size=3), q)
            mag = math.exp(rng.uniform(math.log(FORCE_N[0]), math.log(FORCE_N[1])))
            out.append((link, q, p, mag * BC._unit(rng.normal(size=3))))
    return out


def score(robot: str, sigma, contacts, rule: str, noise_scale: float, seed: int = 0, k=None) -> dict:
    """isolate() on every contact's exact torque plus noise (noise_scale x sigma): one result row. With k (n,),
    also the accuracy over the detectable contacts only (|tau_j| > k_j sigma_j on some joint, at the
    calibrated sigma): the detection benchmark isolates detected contacts only."""
    from armguard.derive.spec import load_spec
    from armguard.runtime.control import contact_link as I

    spec = load_spec(robot)
    n = spec.n
    s = np.asarray(sigma, float) * noise_scale
    rng = np.random.default_rng([seed, 13, int(round(noise_scale * 1000))])
    named = np.zeros((n, n), int)
    seen = np.zeros((n, 2), int)                   # per link: detectable contacts, of them named right
    perr: list[list[float]] = [[] for _ in range(n)]
    t0 = time.perf_counter()
    for link, q, p, F in contacts:
        o, z, _ = I.segments(spec, q)
        r = I.torque_matrix(o, z, link, p) @ F + rng.normal(size=n) * s
        got = I.isolate(r, q, spec, s, rule=rule, n_axial=6, n_radial=4)
        named[link - 1, got["link"] - 1] += 1
        if k is not None and np.any(np.abs(I.torque_matrix(o, z, link, p) @ F) > np.asarray(k) * np.asarray(sigma)):
            seen[link - 1] += (1, got["link"] == link)
        perr[link - 1].append(float(np.linalg.norm(np.asarray(got["point"]) - p)))
    acc = (np.diag(named) / np.maximum(named.sum(axis=1), 1)).round(4)
    return {"robot": robot, "rule": rule, "noise_scale": noise_scale, "trials_per_link": int(named[0].sum()),
            "force_N": list(FORCE_N), "accuracy_per_link": acc.tolist(), "accuracy": round(float(acc.mean()), 4),
            "named": named.tolist(), "point_error_m_median": [round(float(np.median(e)), 4) if e else None
                                                              for e in perr],
            "detectable": seen[:, 0].tolist() if k is not None else None,
            "accuracy_detectable_per_link": ([round(float(a / m), 4) if m else None for m, a in seen]
                                             if k is not None else None),
            "accuracy_detectable": (round(float(seen[:, 1].sum() / max(seen[:, 0].sum(), 1)), 4)
                                    if k is not None else None),
            "ms_per_call": round(1e3 * (time.perf_counter() - t0) / max(len(contacts), 1), 3)}


def run(quick: bool = False, detection_results: Path | None = None, robots=ROBOTS) -> list[dict]:
    """Every (robot, rule, noise scale) row; the same contacts and noise for both rules."""
    from armguard.runtime.control.contact_link import RULES

    rows = []
    for robot in robots:
        sigma, k, src = sigma_for(robot, detection_results)
        contacts = draws(robot, 8 if quick else 60)
        if sigma is None:
            sigma = np.ones(len(contacts[0][1]))
        for scale in NOISE_SCALES:
            for rule in RULES:
                row = score(robot, sigma, contacts, rule, scale, k=k)
                row["sigma_N_m"] = np.round(sigma, 6).tolist()
                row["sigma_source"] = src
                row["method"] = ("exact J^T F + Gaussian noise (noise_scale x sigma), contact_link.isolate; contacts "
                                 "drawn as cases.link_point on the task motion")
                rows.append(row)
    return rows
