"""Sequential tests (runtime.control.sequential) against known answers on synthetic signals: Siegmund's ARL
against a Monte Carlo of an independent scalar CUSUM, the delay for a known step, false alarms on white
noise at the designed ARL, GLR / Mahalanobis against brute force, AR whitening."""

from __future__ import annotations

import math

import numpy as np
import pytest

from armguard.runtime.control import sequential as S


def _run_lengths_scalar(z, nu, h):
    """Independent plain-Python one-sided CUSUM restarted after each alarm: the run lengths (steps)."""
    out, g, start = [], 0.0, 0
    for t, x in enumerate(z):
        g = max(0.0, g + x - nu)
        if g > h:
            out.append(t - start + 1)
            g, start = 0.0, t + 1
    return out


def test_siegmund_arl0_matches_monte_carlo():
    nu = 0.5
    h = S.cusum_threshold(200.0, nu)
    assert S.siegmund_arl(h, nu) == pytest.approx(200.0, rel=1e-6)
    z = np.random.default_rng(1).normal(size=400_000)
    rl = _run_lengths_scalar(z.tolist(), nu, h)
    assert len(rl) > 1000
    assert np.mean(rl) == pytest.approx(200.0, rel=0.12)


def test_delay_for_a_known_step_matches_siegmund_and_formula():
    """Step of 2 sigma from g = 0: mean delay = Siegmund's ARL1, ~ (h + 1.166) / D - 1 / (2 D^2), D = shift - nu."""
    nu, shift = 1.0, 2.0
    h = S.cusum_threshold(1e5, nu)
    rng = np.random.default_rng(2)
    delays = []
    for _ in range(3000):
        g, t = 0.0, 0
        while g <= h:
            g = max(0.0, g + rng.normal() + shift - nu)
            t += 1
        delays.append(t)
    expected = S.cusum_delay(h, nu, shift)
    assert np.mean(delays) == pytest.approx(expected, rel=0.08)
    D = shift - nu                                   # large-h form of Siegmund's ARL1
    assert expected == pytest.approx((h + S.SIEGMUND) / D - 1 / (2 * D * D), rel=1e-3)


def test_offline_cusum_equals_streaming_and_recursion():
    rng = np.random.default_rng(3)
    r = rng.normal(0.2, 1.5, (3000, 2))
    r[2000:, 1] += 3.0
    w = S.Whitener(mu=[0.2, 0.2], s=[1.5, 1.5])
    z = w.apply(r)
    g = S.cusum_stat(z, 0.75)
    c = S.Cusum(w, h=1e9, nu=0.75)
    gp = gm = 0.0
    for k in range(len(r)):
        c.update(r[k])
        gp, gm = max(0.0, gp + z[k, 1] - 0.75), max(0.0, gm - z[k, 1] - 0.75)
        assert max(c.gp[1], c.gm[1]) == pytest.approx(g[k, 1], abs=1e-9)
        assert max(gp, gm) == pytest.approx(g[k, 1], abs=1e-9)


@pytest.mark.slow
def test_designed_detector_false_alarms_on_white_noise():
    """A 3-joint two-sided CUSUM designed for an ARL of 400 steps (the whole detector) on white noise:
    its restarted false alarms come every ~400 steps (6 one-sided statistics, first of them)."""
    n, arl = 3, 400.0
    rng = np.random.default_rng(4)
    mu, sd = np.array([0.5, -1.0, 0.0]), np.array([2.0, 0.5, 1.0])
    r = mu + sd * rng.normal(size=(300_000, n))
    c = S.Cusum.design(S.Whitener(mu, sd), arl, shift=2.0)
    z = (r - mu) / sd
    ev = S.alarm_events(lambda a, b: S.cusum_stat(z[a:b], c.nu[0]), len(z), c.h[0])
    assert len(ev) > 500
    assert np.mean(np.diff(ev)) == pytest.approx(arl, rel=0.2)


@pytest.mark.slow
def test_glr_against_brute_force_and_conservative_design():
    rng = np.random.default_rng(5)
    z = rng.normal(size=(400, 1))
    z[300:] += 1.5
    g = S.glr_stat(z, 50)[:, 0]
    ws = S.windows(50)
    for t in (0, 10, 120, 310, 399):
        brute = max((z[max(t + 1 - w, 0):t + 1, 0].sum()) ** 2 / (2 * min(w, t + 1)) for w in ws)
        assert g[t] == pytest.approx(brute, rel=1e-9)
    arl = 300.0
    glr = S.Glr.design(S.Whitener([0.0], [1.0]), arl, 50)
    zn = rng.normal(size=(200_000, 1))
    ev = S.alarm_events(lambda a, b: S.glr_stat(zn[a:b], 50), len(zn), glr.h)
    observed = len(zn) / max(len(ev), 1)
    assert arl <= observed <= 20 * arl               # union bound: conservative, not absurdly so
    stream = S.Glr(S.Whitener([0.0], [1.0]), 1e9, 50)
    for k in range(400):
        stream.update(z[k])
        assert stream.stat * 1e9 == pytest.approx(g[k], rel=1e-9)


@pytest.mark.slow
def test_mahalanobis_uses_the_calibrated_covariance():
    """Correlated noise: the fitted covariance whitens it (stat = brute force ||sum x||^2 / 2w), false alarms
    at no more than the designed rate, and a shift against the correlation is seen sooner than per joint."""
    rng = np.random.default_rng(6)
    C = np.array([[1.0, 0.9], [0.9, 1.0]])
    Lc = np.linalg.cholesky(C)
    cal = rng.normal(size=(100_000, 2)) @ Lc.T
    w = S.fit_whitener([cal], p=0)
    assert w.Sigma == pytest.approx(C, abs=0.03)
    x = rng.normal(size=(200_000, 2)) @ Lc.T
    z = w.apply(x)
    m = S.mahalanobis_stat(z[:500], w.L_inv, 20)
    xw = z[:500] @ w.L_inv.T
    t = 200
    brute = max(float((xw[t + 1 - k:t + 1].sum(axis=0) ** 2).sum()) / (2 * k) for k in S.windows(20))
    assert m[t] == pytest.approx(brute, rel=1e-9)
    det = S.MahalanobisGlr.design(w, 500.0, 20)
    ev = S.alarm_events(lambda a, b: S.mahalanobis_stat(z[a:b], w.L_inv, 20), len(z), det.h)
    assert len(z) / max(len(ev), 1) >= 500.0
    step = np.zeros((2000, 2))
    step[1000:] = [0.6, -0.6]                      # against the correlation: 2.7 sigma in whitened units
    sig = w.apply(step + x[:2000])
    k_m = S.first_crossing(S.mahalanobis_stat(sig, w.L_inv, 20), det.h, 1000)
    glr = S.Glr.design(w, 500.0, 20)
    k_g = S.first_crossing(S.glr_stat(sig, 20), glr.h, 1000)
    assert k_m is not None and (k_g is None or k_m < k_g)
    stream = S.MahalanobisGlr(w, det.h, 20)
    hit = next(k for k in range(2000) if stream.update(step[k] + x[k]))
    assert hit == S.first_crossing(S.mahalanobis_stat(sig, w.L_inv, 20), det.h)


def test_ar_whitening_recovers_an_ar1_process():
    rng = np.random.default_rng(7)
    a, s = 0.8, 0.3
    e = rng.normal(0, s, 50_000)
    r = np.zeros(50_000)
    for t in range(1, len(r)):
        r[t] = a * r[t - 1] + e[t]
    w = S.fit_whitener([r[:, None] + 2.0], p=1)
    assert w.A[0, 0] == pytest.approx(a, abs=0.01) and w.s[0] == pytest.approx(s, rel=0.02)
    assert w.mu[0] == pytest.approx(2.0, abs=0.05)
    z = w.apply(r[:, None] + 2.0)[1:, 0]
    assert abs(np.corrcoef(z[1:], z[:-1])[0, 1]) < 0.02     # white after whitening
    assert np.std(z) == pytest.approx(1.0, rel=0.02)


def test_chi2_sf_closed_form():
    # known values: chi2_1 > 3.841 = 0.05, chi2_2 > 5.991 = 0.05, chi2_3 > 7.815 = 0.05, chi2_7 > 14.067 = 0.05
    for x, d in ((3.841459, 1), (5.991465, 2), (7.814728, 3), (14.06714, 7)):
        assert S.chi2_sf(x, d) == pytest.approx(0.05, rel=1e-5)
    assert S.chi2_sf(2.0, 2) == pytest.approx(math.exp(-1.0))


def test_benchmark_design_keeps_the_arl_threshold_on_white_noise_and_raises_it_on_drift():
    """seqdet.design: on white calibration noise the ARL design stands (the calibration maximum is far below
    it); a slow drift that the AR(1) whitening cannot remove raises h to margin x the calibration maximum."""
    from armguard.runtime.bench import seqdet as SQ

    rng = np.random.default_rng(10)
    runs = [rng.normal(0, 2.0, (20_000, 3)) for _ in range(3)]
    d = SQ.design(runs, "cusum", 1e-3, 1.4)
    assert d["h"] == pytest.approx(d["h_design"])
    m = SQ.design(runs, "mahal", 1e-3, 1.4)
    assert m["h"] == pytest.approx(m["h_design"])
    t = np.arange(20_000)[:, None] * 1e-3
    bursts = [r + 30.0 * (np.sin(2 * np.pi * 0.5 * t) > 0.999) for r in runs]   # short steps: stick-slip-like
    d2 = SQ.design(bursts, "cusum", 1e-3, 1.4)
    assert max(d2["h"]) > max(d2["h_design"]) and max(d2["h"]) == pytest.approx(1.4 * max(d2["cal_max"]))
