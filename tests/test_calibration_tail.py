"""The tail fit extrapolates a known exceedance rate (synthetic data whose block-maximum law is known)."""

import math

import numpy as np
import pytest

from armguard.runtime.control import tailfit as TF
from armguard.runtime.control.thresholds import choose_rule


def _exp_maxima(blocks, m, rng):
    """Block maxima of m iid Exp(1) samples: P(M > x) = 1 - (1 - e^-x)^m (Gumbel domain, heavier than Gauss)."""
    return rng.exponential(size=(blocks, m)).max(axis=1)


def _exact_exp(p, m):
    return -math.log(1 - (1 - p) ** (1 / m))


@pytest.mark.parametrize("model", ["gumbel", "upper"])
def test_gumbel_domain_quantile_far_beyond_the_window(model):
    """200 blocks fitted, the level exceeded once in 10^4 blocks predicted within 12 % of the exact one."""
    rng = np.random.default_rng(3)
    x = _exp_maxima(200, 1000, rng)
    p = 1e-4
    got = TF.exceedance_level(x, p, model)
    assert got == pytest.approx(_exact_exp(p, 1000), rel=0.12)


def test_heldout_exceedances_match_the_stated_rate():
    """Fit on 300 blocks, count on 40000 fresh ones: the observed share is within a factor 2 of p."""
    rng = np.random.default_rng(5)
    fit = _exp_maxima(300, 500, rng)
    p = 2e-3
    k = TF.exceedance_level(fit, p, "gumbel")
    fresh = _exp_maxima(40000, 500, rng)
    share = float(np.mean(fresh > k))
    assert 0.5 * p <= share <= 2.0 * p


def test_heavy_tail_shape_and_gev_quantile():
    """Pareto (alpha = 4) maxima: GEV shape c = -1/alpha (Hosking's sign), quantile within 30 %; the Gumbel
    fit under-reads that tail (the reason the default adds the bootstrap bound and the floor)."""
    rng = np.random.default_rng(7)
    alpha, m, blocks = 4.0, 200, 2000
    x = (rng.pareto(alpha, size=(blocks, m)) + 1).max(axis=1)
    m_, s_, c = TF.gev_fit(x)
    assert c == pytest.approx(-1 / alpha, abs=0.08)
    p = 1e-3
    exact = (1 - (1 - p) ** (1 / m)) ** (-1 / alpha)
    assert TF.exceedance_level(x, p, "gev") == pytest.approx(exact, rel=0.3)
    assert TF.exceedance_level(x, p, "gumbel") < exact


def test_bootstrap_bound_is_above_the_point_estimate():
    x = _exp_maxima(40, 1000, np.random.default_rng(1))
    assert TF.exceedance_level(x, 1e-5, "gumbel", boot=100) > TF.exceedance_level(x, 1e-5, "gumbel")


def test_persistent_excursion_and_block_maxima():
    z = np.array([[0.0], [5.0], [5.0], [1.0], [6.0], [6.0], [6.0], [0.0]])
    y = TF.persistent_excursion(z, 3)
    assert y[:, 0].tolist() == [0.0, 1.0, 1.0, 1.0, 6.0, 0.0]
    assert TF.block_maxima(y, 3)[:, 0].tolist() == [1.0, 6.0]
    assert TF.count_episodes(y, [0.5]).tolist() == [1] and TF.count_episodes(np.r_[y, y], [0.5]).tolist() == [2]


def test_choose_rule_meets_its_rate_on_gaussian_residuals():
    """choose_rule on 120 s of iid Gaussian residuals (1 kHz, persistence 5 ms, no band) at 3600 alarms per hour:
    on 600 s more of the same noise the rule fires in about the stated share of 1 s blocks."""
    rng = np.random.default_rng(11)
    dt, n = 1e-3, 2
    st = {"persistence_s": 5e-3, "prefilter_s": None, "reversal_band": False, "reversal_velocity": 0.05,
          "stick_band": 0.0, "stick_velocity": 0.5, "stick_width": 0.3, "friction_margin": 0.0, "arm_after_s": 0.0,
          "arm_settle_rate": None, "observer_gain": 50.0, "id_bandwidth": 120.0, "inertia_scaling": False}
    segs = [(rng.standard_normal((20000, n)), None) for _ in range(6)]
    out = choose_rule(segs, dt, rate_per_h=360.0, structure=st, boot=0, floor_k=0.0)
    k = np.asarray(out["rule"]["k"])
    fresh = rng.standard_normal((600000, n))
    y = TF.persistent_excursion(np.abs(fresh - out["mu"]) / out["sigma"], 5)
    blocks = TF.block_maxima(y, 1000)
    hits = int(np.any(blocks > k, axis=1).sum())
    expected = 360.0 * 600 / 3600            # 60 of 600 blocks
    assert 0.4 * expected <= hits <= 2.0 * expected
    assert out["rule"]["expected_false_alarms_per_h"] == pytest.approx(360.0, rel=0.05)
    assert all(c <= kk for c, kk in zip(out["rule"]["k_contact"], k))


def _structure():
    return {"persistence_s": 5e-3, "prefilter_s": None, "reversal_band": False, "reversal_velocity": 0.05,
            "stick_band": 0.0, "stick_velocity": 0.5, "stick_width": 0.3, "friction_margin": 0.0, "arm_after_s": 0.0,
            "arm_settle_rate": None, "observer_gain": 50.0, "id_bandwidth": 120.0, "inertia_scaling": False}


def test_segments_shorter_than_a_block_keep_their_data():
    """A log cut at its gaps into 0.6 s pieces: their excursions are joined before the 1 s blocks, so 30 pieces give
    17 blocks (not none, as when each piece's incomplete block was dropped)."""
    rng = np.random.default_rng(12)
    segs = [(rng.standard_normal((600, 2)), None) for _ in range(30)]
    out = choose_rule(segs, 1e-3, structure=_structure(), boot=0, floor_k=0.0)
    assert out["rule"]["tail"]["blocks"] == (30 * (600 - 4)) // 1000

