"""The detection benchmark end to end (--quick), and the same records on a dask LocalCluster."""

from __future__ import annotations

import json

import pytest

from armguard.runtime.bench import cases as BC
from armguard.runtime.bench import detection as B
from armguard.runtime.bench.results import _clean

pytest.importorskip("pybullet")


pytestmark = pytest.mark.slow     # closed-loop runs of tens of seconds each


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("detection")
    return out, B.main(out, quick=True, workers=2, progress=False)


def _key(rec):
    return json.dumps(_clean({k: v for k, v in rec.items() if k != "timing"}), sort_keys=True)


def test_quick_suite_end_to_end(quick):
    out, res = quick
    for name in ("results.json", "report.md", "roc.png", "delay_vs_fa.png", "delays.png", "detection_vs_force.png",
                 "param_error.png"):
        assert (out / name).stat().st_size > 0, name
    data = json.loads((out / "results.json").read_text())
    assert data["suite"] == "quick" and len(data["records"]) == res["summary"]["records"]
    cases = BC.make_cases(quick=True)
    assert res["summary"]["cases"] == len(cases)
    assert {r["detector"] for r in data["records"]} == set(B.ALL_DETECTORS)
    assert {r["detector"] for r in data["records"] if r["closed_loop"]} == set(B.DETECTORS)
    assert {r["scenario"] for r in data["records"]} == {c.family for c in cases}
    head = data["headline"]["arm3"]
    assert set(head) == set(B.ALL_DETECTORS)
    for row in head.values():
        for key in ("false_alarms", "free_hours", "impacts", "impacts_detected", "strong_delay_ms",
                    "min_detectable_N", "isolation_accuracy", "floor_N", "floor_ref_N"):
            assert key in row, key
        assert "median" in row["strong_delay_ms"] and set(row["min_detectable_N"]) == set(row["floor_ref_N"])
    pulses = [r for r in data["records"] if r["scenario"] == "impact" and r["detector"] == "adaptive"]
    assert len(pulses) == sum(len(c.truth["pulses"]) for c in cases if c.family == "impact")
    for r in pulses:                   # every pulse scored on its own window; the shared strong definition
        same = [x for x in data["records"] if x["case"] == r["case"] and x["scenario"] == "impact"]
        scored = [x for x in same if not x.get("excluded")]    # excluded: a run that never reached the pulse
        assert len(same) == len(B.ALL_DETECTORS) and len({x["strong"] for x in scored}) <= 1
        assert r["detected"] == (r["delay_ms"] is not None) and (r["delay_ms"] or 0) >= 0
        assert "oracle_delay_ms" in r and (r["oracle_delay_ms"] is None or r["oracle_delay_ms"] > 0)
    assert "median" in head["adaptive"]["strong_oracle_delay_ms"]
    for det, d in data["roc"]["arm3"].items():
        assert d["curve"] and all("fa_per_hour" in c for c in d["curve"]), det
    assert (out / "report.md").read_text().startswith("# armguard detection benchmark (quick suite)")
    for a in data["aggregate"]:
        assert a["runs"] >= 1 and a["detector"] in B.ALL_DETECTORS


def test_offline_rule_matches_the_loop(quick):
    """Open-loop runs: the rule applied offline fires where the in-loop ThresholdRule latched."""
    _, res = quick
    recs = [r for r in res["records"] if not r["closed_loop"] and r["detector"] in ("adaptive", "pdff")]
    assert recs
    same = [r for r in recs if (r["first_alarm_s"] is None) == (r["in_loop_t_detect_s"] is None)
            and (r["first_alarm_s"] is None or abs(r["first_alarm_s"] - r["in_loop_t_detect_s"]) < 1.5e-3)]
    assert len(same) >= len(recs) - 1            # the offline band uses Fc^ sampled every 10 ms


def test_dask_local_cluster_gives_identical_records(quick):
    distributed = pytest.importorskip("dask.distributed")
    _, res = quick
    ctx = {"a_id": {rb: i["a_id"] for rb, i in res["identification"].items()},
           "identification": res["identification"], "calibration": res["calibration"]}
    cases = [BC.make_case("arm3", "impact", 0, quick=True), BC.make_case("arm3", "push", 1, quick=True)]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as lc, \
            distributed.Client(lc) as client:
        runner = B.Runner(dask=client, progress=False)
        got = B.run_suite(cases, ctx, runner)
        runner.close()
    ids = {c.id for c in cases}
    local = [r for r in res["records"] if r["case"].split("#")[0] in ids]
    assert len(got) == len(local) == len(B.ALL_DETECTORS) * (1 + len(cases[0].truth["pulses"]))
    assert sorted(map(_key, got)) == sorted(map(_key, local))


def test_isolation_record_of_a_contact_without_a_planned_link():
    """The cup's truth names no link (the contact is found by the ground truth): its isolation is recorded
    with correct = None and left out of isolation_accuracy, instead of a KeyError that ended the default
    suite after 2.5 CPU-hours (measured). An impact's truth names the link and is scored."""
    import numpy as np

    from armguard.runtime.bench.evaluate import isolation_record
    from armguard.runtime.model import load_model

    m = load_model("arm3")
    N, n = 400, m.n
    rng = np.random.default_rng(0)
    q = np.tile([0.2, 0.5, -0.4], (N, 1))
    r = rng.normal(0, 0.1, (N, n))
    r[200:260] += [3.0, 2.0, 1.0]                       # a torque on joints 1..3: a force on link 3
    c = {"r_mom": r, "spec": m.spec, "mom_mu": np.zeros(n), "mom_sigma": np.full(n, 0.1)}
    force = np.zeros(N)
    force[200:260] = 20.0
    cup = isolation_record(c, q, 205, {"kind": "cup"}, force, 1e-3)
    assert cup["correct"] is None and cup["link"] == 3      # eq. 12: torque on joints 1..3 -> link 3
    hit = isolation_record(c, q, 205, {"kind": "pulse", "link": 3}, force, 1e-3)
    assert hit["correct"] is True and hit["true_N"] == 20.0
    assert isolation_record(c, q, 205, {"kind": "pulse", "link": 2}, force, 1e-3)["correct"] is False
    assert cup["by_rule"]["evidence"]["correct"] is None and "point_error_m" not in cup
    r3 = r.copy()
    r3[200:260] = np.nan                                  # a residual that blew up: no link named, not scored
    bad = isolation_record({**c, "r_mom": r3}, q, 205, {"kind": "pulse", "link": 3}, force, 1e-3)
    assert bad["link"] is None and bad["correct"] is None and bad["by_rule"]["evidence"]["correct"] is None
    from armguard.runtime.control.contact_link import isolate

    with pytest.raises(ValueError, match="finite"):
        isolate(r3[205], q[205], m.spec, np.full(n, 0.1))
    assert hit["by_rule"]["nested"]["correct"] is True and set(hit["by_rule"]) == {"nested", "evidence"}
    r2 = r.copy()
    r2[200:260, 2] = rng.normal(0, 0.1, 60)              # no torque on joint 3: a force on link 2 at most
    assert isolation_record({**c, "r_mom": r2}, q, 205, {"kind": "pulse", "link": 2}, force, 1e-3)["correct"]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_failing_job_stops_the_suite_at_once_and_names_itself(workers):
    """A job that raises ends the run with the job's kind, case and error (the pool cancels what has not
    started: before, a shut-down pool first ran every pending job, then lost them all)."""
    import time

    from armguard.runtime.bench.detection import JobError, Runner

    runner = Runner(workers, progress=False)
    t0 = time.perf_counter()
    try:
        with pytest.raises(JobError, match=r"identify .*no_such_robot.* failed"):
            runner.map("identify", [("no_such_robot", 60.0)] * 6, {})
    finally:
        runner.close()
    assert time.perf_counter() - t0 < 60.0


def test_id_residual_is_the_monitors_own_and_skips_the_braking_tail():
    """jobs.id_residual equals Monitor(detector "id") fed the same samples, and is 0 on the samples the monitor
    never saw (braking after a fault: the log has no stamp there), instead of failing on them."""
    from types import SimpleNamespace

    import numpy as np

    from armguard.runtime.bench.jobs import id_residual
    from armguard.runtime.control.monitor import Monitor, MonitorOptions
    from armguard.runtime.model import load_model

    m = load_model("arm3")
    rng = np.random.default_rng(3)
    N, n = 300, m.n
    q = np.cumsum(rng.normal(0, 1e-3, (N, n)), axis=0)
    qd, tau = rng.normal(0, 0.2, (N, n)), rng.normal(0, 2.0, (N, n))
    t = np.arange(N) * 1e-3
    t[250:] = np.nan                                           # the fault at sample 250, then braking
    run = SimpleNamespace(dt=1e-3, log={"q_meas": q, "qd_meas": qd, "tau_mon": tau, "t_meas": t})
    a = m.nominal_base_params
    from armguard.runtime.bench.jobs import PREFILTER_MS
    from armguard.runtime.control.prefilter import moving_average

    got = id_residual(run, m, a, bandwidth=120.0)
    mon = Monitor(m, None, MonitorOptions(detector="id", id_bandwidth=120.0, check_faults=False, dt0=1e-3,
                                          prefilter_s=PREFILTER_MS * 1e-3), a_hat=a.copy())
    want = np.array([mon.update(t[k], q[k], qd[k], tau[k]).residual.copy() for k in range(250)])
    assert np.array_equal(got[:250], want) and np.all(got[250:] == 0.0)
    # the prefilter is on: the residual is the moving average of the unfiltered one (to round-off)
    raw = Monitor(m, None, MonitorOptions(detector="id", id_bandwidth=120.0, check_faults=False, dt0=1e-3),
                  a_hat=a.copy())
    r0 = np.array([raw.update(t[k], q[k], qd[k], tau[k]).residual.copy() for k in range(250)])
    assert np.allclose(got[:250], moving_average(r0, round(PREFILTER_MS)), rtol=0, atol=1e-12)
    assert not np.allclose(got[:250], r0)
