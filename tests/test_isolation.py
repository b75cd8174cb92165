"""Collision isolation (runtime.control.contact_link) on single-link forces: synthetic tau = J^T F + noise."""

from __future__ import annotations

import numpy as np
import pytest

from armguard.derive.spec import load_spec
from armguard.runtime.control import contact_link as I
from armguard.sim.kinematics import forward_kinematics, joint_axes, joint_torque_of_force


def _contact(spec, rng, link, q):
    """A random point on link's capsule surface (s in 0.3..1 along the segment) and a random direction."""
    o, z, ends = I.segments(spec, q)
    a, b = ends[link - 1], ends[link]
    u = rng.normal(size=3)
    ax = b - a
    if np.linalg.norm(ax) > 1e-6:
        u -= ax * (u @ ax) / (ax @ ax)
    p = a + rng.uniform(0.3, 1.0) * ax + I.RADIUS * u / np.linalg.norm(u)
    d = rng.normal(size=3)
    return o, z, p, d / np.linalg.norm(d)


def test_torque_matrix_equals_the_sim_kinematics():
    spec = load_spec("panda")
    rng = np.random.default_rng(0)
    q = rng.uniform(-1, 1, spec.n)
    o, z = joint_axes(spec, forward_kinematics(spec, q))
    for link in range(1, spec.n + 1):
        p, F = rng.normal(size=3), rng.normal(size=3) * 20
        assert I.torque_matrix(o, z, link, p) @ F == pytest.approx(joint_torque_of_force(o, z, link, p, F),
                                                                   abs=1e-12)


@pytest.mark.parametrize("robot", ["arm3", "panda"])
def test_isolation_names_the_link_of_a_single_force(robot):
    """Forces of 30-150 N on a random link, point and direction, noise 1 N m per joint: the named link is
    right whenever the last loaded joint sees more than 6 sigma; over all trials >= 85 % on arm3. On the Panda
    distal links (o_5 = o_6; link 7 is 4 cm around joint 7's axis) a force often loads its own joint less than
    the noise and is then indistinguishable from one on the link below: >= 45 % there."""
    spec = load_spec(robot)
    rng = np.random.default_rng(1)
    sigma = np.full(spec.n, 1.0)
    right, clear_right, clear = 0, 0, 0
    trials = 60 if robot == "arm3" else 40
    for _ in range(trials):
        q = rng.uniform(-1.2, 1.2, spec.n)
        link = int(rng.integers(1, spec.n + 1))
        o, z, p, d = _contact(spec, rng, link, q)
        F = rng.uniform(30, 150) * d
        tau = joint_torque_of_force(o, z, link, p, F)
        r = tau + rng.normal(0.0, sigma)
        got = I.isolate(r, q, spec, sigma, n_axial=6, n_radial=4)
        right += got["link"] == link
        if abs(tau[link - 1]) > 6.0:
            clear += 1
            clear_right += got["link"] == link
    assert clear >= trials // 4
    assert clear_right == clear
    assert right >= (0.85 if robot == "arm3" else 0.45) * trials


def test_force_magnitude_estimate_on_a_long_link():
    """Panda link 4 (0.39 m; 4 equations, 3 unknowns): |F| within 15 % for a force normal to the link at its
    middle, 1 % noise."""
    spec = load_spec("panda")
    rng = np.random.default_rng(2)
    errs = []
    for _ in range(10):
        q = rng.uniform(-1.0, 1.0, spec.n)
        o, z, ends = I.segments(spec, q)
        p = ends[3] + 0.5 * (ends[4] - ends[3])
        ax = (ends[4] - ends[3]) / np.linalg.norm(ends[4] - ends[3])
        d = np.cross(ax, rng.normal(size=3))
        F = 80.0 * d / np.linalg.norm(d)
        tau = joint_torque_of_force(o, z, 4, p, F)
        sigma = np.full(7, 0.01 * np.abs(tau).max())
        got = I.isolate(tau + rng.normal(0, sigma), q, spec, sigma, n_axial=8, n_radial=0)
        assert got["link"] == 4
        errs.append(abs(got["magnitude"] - 80.0) / 80.0)
    assert np.median(errs) < 0.15


def test_lowest_consistent_link_and_floor():
    assert I.lowest_consistent_link([5.0, 0.1, 0.2], [1.0, 1.0, 1.0]) == 1
    assert I.lowest_consistent_link([5.0, 3.0, 0.2], [1.0, 1.0, 1.0]) == 2
    spec = load_spec("arm3")
    q = np.array([0.3, -0.5, 0.8])
    o, z, ends = I.segments(spec, q)
    p = ends[3]
    n = np.cross(z[2], p - o[2])
    n /= np.linalg.norm(n)
    thr = np.array([10.0, 8.0, 3.0])
    f = I.floor_force(o, z, 3, p, n, thr)
    tau = joint_torque_of_force(o, z, 3, p, f * n)
    assert np.max(np.abs(tau) / thr) == pytest.approx(1.0)        # the floor force just reaches a threshold


def test_fit_link_equals_a_per_point_least_squares_loop():
    """The vectorised fit (pinv over all candidate points at once) against np.linalg.lstsq point by point."""
    spec = load_spec("panda")
    rng = np.random.default_rng(4)
    for _ in range(5):
        q = rng.uniform(-1, 1, spec.n)
        r, sig = rng.normal(size=spec.n) * 3, rng.uniform(0.2, 1.0, spec.n)
        o, z, ends = I.segments(spec, q)
        for link in range(1, spec.n + 1):
            costs = []
            for p in I.candidate_points(ends, link, z=z):
                A = I.torque_matrix(o, z, link, p) / sig[:, None]
                F = np.linalg.lstsq(A, r / sig, rcond=1e-9)[0]
                costs.append(float(np.sum((r / sig - A @ F) ** 2)))
            assert I.fit_link(r, sig, o, z, ends, link)["cost"] == pytest.approx(min(costs), rel=1e-9, abs=1e-12)


def test_link_evidence_is_the_gaussian_marginal_likelihood():
    """link_log_evidence against the direct density N(r; 0, s^2 A A^T + diag(sigma^2)) averaged over the
    candidate points (up to the constant shared by all links), and a two-scale prior against the average of
    the two single-scale evidences."""
    spec = load_spec("panda")
    rng = np.random.default_rng(3)
    sig = rng.uniform(0.2, 1.5, spec.n)
    const = -0.5 * np.log(sig ** 2).sum()
    for _ in range(3):
        q, r = rng.uniform(-1, 1, spec.n), rng.normal(size=spec.n) * 3
        o, z, ends = I.segments(spec, q)
        for link in range(1, spec.n + 1):
            ll = []
            for p in I.candidate_points(ends, link, z=z, n_axial=6, n_radial=4):
                A = I.torque_matrix(o, z, link, p)
                S = 40.0 ** 2 * A @ A.T + np.diag(sig ** 2)
                ll.append(-0.5 * (r @ np.linalg.solve(S, r) + np.linalg.slogdet(S)[1]))
            ref = np.logaddexp.reduce(ll) - np.log(len(ll))
            got = I.link_log_evidence(r, sig, o, z, ends, link, 40.0, n_axial=6, n_radial=4)[0]
            assert got + const == pytest.approx(ref, abs=1e-9)
            e1, e2 = (I.link_log_evidence(r, sig, o, z, ends, link, s)[0] for s in (10.0, 40.0))
            both = I.link_log_evidence(r, sig, o, z, ends, link, [10.0, 40.0])[0]
            assert both == pytest.approx(np.logaddexp(e1, e2) - np.log(2.0), abs=1e-9)


def test_evidence_rule_beats_the_nested_rule_on_the_panda():
    """Exact J^T F + noise at the Panda's momentum sigma (bench/detection's calibration), contacts drawn as
    the detection benchmark draws them, the same draws for both rules: the evidence rule names more links
    right overall and on the on-axis links 3, 5 and 7 (the nested rule names the link below there)."""
    from armguard.runtime.bench import isolation_accuracy as B

    sigma = np.array([0.98, 1.51, 0.89, 0.80, 0.46, 0.17, 0.33])
    contacts = B.draws("panda", 30, seed=5)
    ev = B.score("panda", sigma, contacts, "evidence", 1.0, seed=5)
    nested = B.score("panda", sigma, contacts, "nested", 1.0, seed=5)
    assert ev["accuracy"] > nested["accuracy"] + 0.05                  # measured 0.71 against 0.59
    for link in (3, 5, 7):                                            # the links on their own joint's axis
        assert ev["accuracy_per_link"][link - 1] > nested["accuracy_per_link"][link - 1]
    with pytest.raises(ValueError, match="isolation rule"):
        I.isolate(np.ones(7), np.zeros(7), load_spec("panda"), sigma, rule="lowest")


def test_isolation_bench_reads_the_calibrated_noise_and_scores_detectable_contacts(tmp_path):
    """bench isolation takes sigma and k from a detection results file (unit sigma without one), and counts
    a contact as detectable only when its exact torque passes k sigma on some joint."""
    import json

    from armguard.runtime.bench import isolation_accuracy as B

    assert B.sigma_for("arm3", tmp_path / "missing.json") == (None, None, "unit")
    f = tmp_path / "results.json"
    f.write_text(json.dumps({"calibration": {"arm3/full": {"momentum": {"sigma": [1.0, 2.0, 0.5], "k": [3, 3, 4]}}}}))
    sigma, k, src = B.sigma_for("arm3", f)
    assert sigma.tolist() == [1.0, 2.0, 0.5] and k.tolist() == [3, 3, 4] and "arm3/full" in src
    contacts = B.draws("arm3", 4)
    every = B.score("arm3", sigma, contacts, "nested", 1.0, k=np.zeros(3))
    assert every["detectable"] == [4, 4, 4] and every["accuracy_detectable"] == pytest.approx(
        np.mean(every["accuracy_per_link"]), abs=1e-4)
    none = B.score("arm3", sigma, contacts, "nested", 1.0, k=np.full(3, 1e9))
    assert none["detectable"] == [0, 0, 0] and none["accuracy_detectable_per_link"] == [None, None, None]
