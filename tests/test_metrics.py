"""Benchmark metrics on synthetic signals with known answers (runtime.metrics)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from armguard.runtime.bench import calibstats as CS
from armguard.runtime.bench import metrics as M
from armguard.runtime.control.detectors import ThresholdRule

DT = 1e-3


def test_delayed_step_gives_the_persistence_delay():
    """A step of 10 sigma at t = 1 s, rule k = 3 sigma for P = 5 steps: alarm at the 5th step over."""
    r = np.zeros((3000, 2))
    r[1000:, 1] = 10.0
    k_on = 1000
    k = M.first_alarm(M.deviation(r, 0.0, 1.0), 3.0, 5, start=0)
    assert k == k_on + 4
    t_contact = k_on * DT                               # truth: start of the first contact step
    assert M.delay_ms((k + 1) * DT, t_contact) == pytest.approx(5.0)


def test_first_order_response_gives_de_lucas_delay():
    """r = A (1 - exp(-K t)) crosses thr at -ln(1 - thr/A) / K (De Luca's first-order observer); + (P - 1) steps."""
    K, A, thr, P = 50.0, 10.0, 4.0, 3
    t = np.arange(2000) * DT
    r = np.where(t >= 0.5, A * (1 - np.exp(-K * (t - 0.5 + DT))), 0.0)[:, None]
    k = M.first_alarm(M.deviation(r, 0.0, 1.0), thr, P)
    expected = -math.log(1 - thr / A) / K * 1e3 + (P - 1)       # ms
    assert M.delay_ms((k + 1) * DT, 0.5) == pytest.approx(expected, abs=1.0)


def test_known_number_of_spurious_crossings():
    """7 bursts of 10 steps over the threshold count, 3 bursts of 3 steps (< persistence) do not, and two
    bursts 0.3 s apart are one alarm with a 1 s refractory time."""
    r = np.zeros((40000, 3))
    for i in range(7):
        r[2000 + 4000 * i: 2010 + 4000 * i, i % 3] = 5.0
    for i in range(3):
        r[30000 + 2000 * i: 30003 + 2000 * i, 0] = 5.0
    a = M.alarm_steps(M.deviation(r, 0.0, 1.0), 3.0, 5)
    assert len(M.alarm_events(a, 1000)) == 7
    r[2300:2310, 1] = 5.0                               # 0.3 s after the first burst
    a = M.alarm_steps(M.deviation(r, 0.0, 1.0), 3.0, 5)
    assert len(M.alarm_events(a, 1000)) == 7
    assert len(M.alarm_events(a, 100)) == 8
    assert M.rate_per_hour(7, 3600.0) == 7.0


def test_offline_rule_equals_threshold_rule_with_band():
    """metrics reproduces detectors.ThresholdRule step by step, reversal band included."""
    rng = np.random.default_rng(3)
    N, n = 4000, 3
    r = rng.normal(0.0, 1.0, (N, n))
    r[2500:2520, 2] += 6.0
    mu, sigma, k, P = np.array([0.1, 0.0, -0.1]), np.array([1.0, 0.8, 1.2]), np.array([4.0, 3.5, 3.5]), 5
    qd = np.sin(np.arange(N)[:, None] * DT * np.array([3.0, 5.0, 7.0]))
    extra = CS.reversal_extra(qd, np.array([1.0, 2.0, 0.5]), 0.05)
    rule = ThresholdRule(mu, sigma, k, P)
    k_loop = next((i for i in range(N) if rule.update(r[i], extra[i])), None)
    z = CS.excess(r, mu, sigma, extra) / k
    assert M.first_alarm(z, 1.0, P) == k_loop
    assert k_loop is not None


def test_roc_is_monotonic_on_a_constructed_example():
    rng = np.random.default_rng(0)
    ks, ps = (2.0, 3.0, 4.0, 5.0, 6.0), (1, 5, 20)
    contact, free = [], []
    for i in range(20):
        z = np.abs(rng.normal(0, 1, (3000, 2)))
        z[1500:1600, 0] += 2.0 + 0.3 * i                # contacts of growing strength
        first, _ = M.sweep(z, ks, ps, start=1500, stop=1700)
        contact.append(np.where(first >= 0, (first + 1 - 1500) * 1.0, np.nan))
        _, count = M.sweep(np.abs(rng.normal(0, 1, (3000, 2))), ks, ps, refractory=100)
        free.append(count)
    roc = M.roc(contact, free, exposure_s=20 * 3.0)
    rate, fa = np.asarray(roc["detection_rate"]), np.asarray(roc["fa_per_hour"])
    assert np.all(np.diff(rate, axis=0) <= 1e-12) and np.all(np.diff(fa, axis=0) <= 1e-12)   # over k
    assert np.all(np.diff(rate, axis=1) <= 1e-12) and np.all(np.diff(fa, axis=1) <= 1e-12)   # over P
    assert rate[0, 0] == 1.0 and fa[0, 0] > fa[-1, -1]
    op = M.operating_point(roc, ks, ps, fa_max=0.0)
    j = ps.index(op["persistence_steps"])
    assert fa[ks.index(op["k"]), j] == 0.0


def test_min_detectable_force_on_constructed_data():
    peaks = np.linspace(1.0, 100.0, 100)
    assert M.min_detectable_force(peaks, peaks >= 30.0, level=1.0) == pytest.approx(30.0)
    det = peaks >= 30.0
    det[60] = False                                     # one miss at 61 N among the strong ones (1 in 10)
    f90 = M.min_detectable_force(peaks, det, level=0.9)
    assert 28.0 <= f90 <= 31.0
    assert M.min_detectable_force(peaks, peaks < 0, level=0.9) is None
    curve = M.detection_curve(peaks, peaks >= 30.0, [0, 30, 200])
    assert curve["rate"] == [0.0, 1.0] and curve["n"] == [29, 71]


def test_calibration_k_from_the_largest_persistent_deviation():
    r = np.zeros((5000, 2))
    r[::2, :] = 1.0                                     # mean 0.5, sigma 0.5
    r[3000:3010, 0] = 4.0                               # a 10-step excursion of 3.5 over the mean
    keep = np.ones(5000, bool)
    st = CS.calib_stats(r, 0.0, keep, 5)
    assert st["pmax"][0] == pytest.approx(4.0 - r[:, 0].mean())
    pooled = CS.pool_stats([st], k_floor=[4.0, 3.0], margin=1.25)
    sd = pooled["sigma"][0]
    assert pooled["k"][0] == pytest.approx(1.25 * (4.0 - r[:, 0].mean()) / sd)
    assert pooled["k"][1] == 3.0                        # the floor: the paper's k


def test_small_helpers():
    t = np.arange(10.0)
    err = np.array([1.0, 0.5, 0.2, 0.05, 0.2, 0.08, 0.05, 0.04, 0.03, 0.02])
    assert M.convergence_time(t, err, 0.1) == 5.0
    assert M.convergence_time(t, err + 1.0, 0.1) is None
    pts = np.array([[0, 0, 0], [0.01, 0, 0], [0.03, 0, 0], [0.02, 0, 0]], float)
    assert M.stopping_distance(pts, 1) == pytest.approx(0.02)
    iso = M.iso_check(300.0, 100.0, "hand")
    assert iso["transient_limit_N"] == 280.0 and not iso["ok"]
    assert M.iso_check(200.0, 100.0, "chest")["ok"]
    assert M.strength(np.array([[0.0, 6.0], [2.0, -9.0]]), np.array([1.0, 3.0])) == 3.0
    s, f = M.time_over(np.array([[2.0], [0.5], [2.0], [2.0]]), 1.0, np.array([True, True, True, False]), DT)
    assert s == pytest.approx(2 * DT) and f == pytest.approx(2 / 3)


# --- scoring rules (runtime.bench.scoring, runtime.bench.evaluate) -----------------------------------

def test_an_alarm_up_at_onset_is_a_false_alarm_not_a_detection():
    """The residual is over threshold from 10 steps before the onset through the contact: the old rule (first
    alarm step at or after the onset) called it a detection at the onset; the event rule does not, and counts
    the alarm before the onset as premature. A fresh rise after the onset is detected."""
    from armguard.runtime.bench import scoring as SC
    from armguard.runtime.bench.evaluate import RuleSource

    z = np.zeros((4000, 2))
    k_on = 2000
    z[k_on - 10:k_on + 50, 0] = 5.0
    assert M.first_alarm(z, 3.0, 5, start=k_on) == k_on                 # the old scoring: a 1 ms "detection"
    src = RuleSource(z, [3.0, 3.0], 5, arm=200, refractory=1000)
    s = SC.score_window(src.events(), k_on, k_on + 200, 200)
    assert s["k_detect"] is None and s["premature"] == 1
    z2 = np.zeros((4000, 2))
    z2[k_on + 3:k_on + 50, 1] = 5.0
    s2 = SC.score_window(RuleSource(z2, [3.0, 3.0], 5, 200, 1000).events(), k_on, k_on + 200, 200)
    assert s2 == {"k_detect": k_on + 3 + 4, "premature": 0}


def test_rule_source_first_event_equals_the_loop_rule():
    rng = np.random.default_rng(8)
    r = rng.normal(0.0, 1.0, (3000, 3))
    r[2000:2030, 1] += 6.0
    mu, sigma, k, P = np.zeros(3), np.ones(3), np.array([4.0, 4.0, 4.0]), 5
    rule = ThresholdRule(mu, sigma, k, P)
    k_loop = next(i for i in range(3000) if i >= 200 and rule.update(r[i]))
    from armguard.runtime.bench.evaluate import RuleSource

    ev = RuleSource(M.deviation(r, mu, sigma), k, P, arm=200, refractory=1000).events()
    assert ev[0] == k_loop


def test_f90_recovers_a_known_logistic_law_with_its_interval():
    """Detection drawn from P = logistic(b0 + b1 ln F + b2 ln(w / 0.1)) with F90(100 ms) = 30 N: the fit finds
    it and the 95 % bootstrap interval covers it; an all-detected sample has no F90 (below the range)."""
    from armguard.runtime.bench import scoring as SC

    rng = np.random.default_rng(9)
    b1, b2 = 4.0, 1.5
    b0 = math.log(9.0) - b1 * math.log(30.0)
    F = np.exp(rng.uniform(math.log(5), math.log(150), 600))
    w = np.exp(rng.uniform(math.log(0.02), math.log(0.2), 600))
    p = 1 / (1 + np.exp(-(b0 + b1 * np.log(F) + b2 * np.log(w / 0.1))))
    det = rng.uniform(size=600) < p
    out = SC.f90(F, det, w, 0.1, boot=100)
    assert out["F90_N"] == pytest.approx(30.0, rel=0.15)
    assert out["ci_N"][0] <= 30.0 <= out["ci_N"][1]
    assert SC.f90(F, np.ones(600, bool), w)["F90_N"] is None
    never = SC.f90(F, F > 1e4, w)
    assert never["F90_N"] is None


def test_clopper_pearson_known_values():
    from armguard.runtime.bench import scoring as SC

    lo, hi = SC.clopper_pearson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.3085, abs=1e-4)
    lo, hi = SC.clopper_pearson(5, 10)
    assert lo == pytest.approx(0.1871, abs=1e-4) and hi == pytest.approx(0.8129, abs=1e-4)
    b = SC.binned_rates([1, 2, 12, 15], [False, True, True, True], [0, 10, 20])
    assert b["n"] == [2, 2] and b["rate"] == [0.5, 1.0]


def test_strong_is_one_definition_for_every_detector():
    """Two detectors with very different thresholds on the same run: the same pulses are 'strong' (shared
    reference), while each one's own `strength` differs."""
    from types import SimpleNamespace

    from armguard.derive.spec import load_spec
    from armguard.runtime.bench.cases import Case
    from armguard.runtime.bench.evaluate import RuleSource, score_contacts

    spec = load_spec("arm3")
    N, dt = 6000, 1e-3
    force = np.zeros((N, 3))
    tau = np.zeros((N, 3))
    pulses = []
    for j, (on, peak) in enumerate(((1.0, 60.0), (3.0, 8.0))):
        k = int(on / dt)
        force[k:k + 100, 2] = peak
        tau[k:k + 100] = [0.5 * peak, 0.4 * peak, 0.2 * peak]
        pulses.append({"link": 3, "peak_N": peak, "onset_s": on, "end_s": on + 0.1, "point": [0.0, 0.0, 0.0],
                       "direction": [0.0, 0.0, 1.0]})
    run = SimpleNamespace(dt=dt, t=(np.arange(N) + 1) * dt, t_detect=None, t_contact=1.0,
                          log={"contact_force": force, "tau_ext": tau, "q": np.zeros((N, 3))})
    case = Case("x", "arm3", "impact", 0, truth={**pulses[0], "pulses": pulses})
    ce = {"dt": dt, "arm": 200, "grace_s": 0.1, "spec": spec, "thr_ref": np.array([4.0, 3.0, 3.0]), "paper": None,
          "r_mom": None, "mom_mu": np.zeros(3), "mom_sigma": np.ones(3)}
    z = np.abs(tau) / 1.0
    out = {}
    for name, thr in (("low", np.array([1.0, 1.0, 1.0])), ("high", np.array([40.0, 40.0, 40.0]))):
        src = RuleSource(z, thr, 5, 200, 1000)
        out[name] = score_contacts(case, name, run, src, ([3.0], [5]), {**ce, "thr": thr})
    assert [b["strong"] for b in out["low"]] == [b["strong"] for b in out["high"]] == [True, False]
    assert out["low"][0]["strength"] == pytest.approx(40 * out["high"][0]["strength"])
    assert out["low"][0]["detected"] and not out["high"][0]["detected"]
    assert out["low"][0]["delay_ms"] == pytest.approx(5.0)


def test_oracle_delay_of_a_half_sine_pulse():
    """A half-sine of width w peaking at s thresholds first exceeds one at (w / pi) asin(1 / s); the oracle
    then needs P samples in a row, and reports (k + 1) dt like a detection at sample k."""
    from armguard.runtime.bench.metrics import oracle_delay_ms

    dt, w, P = 1e-3, 0.1, 5
    t = np.arange(0, 0.15, dt)
    for s in (1.5, 3.0, 10.0):
        tau = np.zeros((len(t), 3))
        tau[:, 1] = -s * 2.0 * np.where(t <= w, np.sin(np.pi * t / w), 0.0)     # joint 2, negative sign
        k0 = int(np.floor((w / np.pi) * np.arcsin(1.0 / s) / dt)) + 1             # first sample above
        assert oracle_delay_ms(tau, np.array([1.0, 2.0, 1.0]), P, dt) == pytest.approx((k0 + P) * dt * 1e3)
    assert oracle_delay_ms(np.full((50, 3), 0.5), np.ones(3), P, dt) is None    # never above
    on_off = np.tile([[2.0, 0, 0]] * 4 + [[0, 0, 0]], (10, 1))                    # 4 above, 1 below: P=5 never
    assert oracle_delay_ms(on_off, np.ones(3), P, dt) is None
