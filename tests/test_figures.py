"""Figures: the recorder keeps the threshold the monitor applied; thinning for drawing keeps peaks."""

import numpy as np
import pytest

from armguard.runtime.experiments.plots import thin
from armguard.runtime.simulation.recorder import Recorder


class _Plant:
    true_state = (np.zeros(2), np.zeros(2))

    def state(self):
        return np.zeros(2), np.zeros(2)


def _step(rec, k, **kw):
    z = np.zeros(2)
    rec.step(k, k * 1e-3, z, z, z, z, z, z, _Plant(), z, z, z, z, None, None, **kw)


def test_recorder_keeps_the_applied_threshold_only_when_given():
    rec = Recorder(4, 2, record=True, momentum=False, noise_gain=False)
    for k in range(3):
        _step(rec, k, thr=np.array([1.0, 2.0]) * (k + 1))
    log = rec.arrays(3)
    np.testing.assert_array_equal(log["threshold"], [[1, 2], [2, 4], [3, 6]])
    rec = Recorder(4, 2, record=True, momentum=False, noise_gain=False)
    _step(rec, 0)
    assert "threshold" not in rec.arrays(1)              # never passed: absent, not zeros or NaN


def test_thin_keeps_extremes_and_order():
    rng = np.random.default_rng(0)
    t = np.arange(20000) * 1e-3
    y = rng.normal(size=20000)
    y[12345], y[777] = 50.0, -40.0
    tt, yy = thin(t, y, max_points=1000)
    assert len(tt) <= 1000 and np.all(np.diff(tt) > 0)
    assert yy.max() == 50.0 and yy.min() == -40.0
    short_t, short_y = thin(t[:10], y[:10])
    assert len(short_t) == 10


def test_collision_figure_with_the_applied_threshold(tmp_path):
    """The other figures are written by test_experiments (armguard run --plots) and `make demo`."""
    pytest.importorskip("matplotlib")
    from armguard.runtime.experiments import plots as P

    t = np.arange(1, 501) * 1e-3
    r = np.random.default_rng(1).normal(size=(500, 2))
    thr = np.full((500, 2), 3.0)
    thr[200:260] += 2.0                                              # a band: the threshold is not constant
    path = P.fig_collision(t, r, np.zeros(2), thr, tmp_path / "c.png", 0.3, 0.28, np.zeros(500), 0.31)
    assert path.stat().st_size > 1000 and path.read_bytes()[:4] == b"\x89PNG"


def test_recorder_rows_land_in_their_columns():
    """The recorder writes a step as one row: every field comes back under its own name, as contiguous arrays."""
    rec = Recorder(3, 2, record=True, momentum=True, noise_gain=True)
    names = ("qm", "qdm", "tau_mon", "qdes", "qddes", "qdddes", "cmd", "tau_d", "r", "eps", "r_mom")
    for k in range(3):
        v = {nm: np.array([10.0 * i + k, 10.0 * i + k + 0.5]) for i, nm in enumerate(names)}
        plant = _Plant()
        plant.true_state = (np.array([-1.0 - k, -2.0]), np.array([-3.0, -4.0 - k]))
        rec.step(k, k * 1e-3, v["qm"], v["qdm"], v["tau_mon"], v["qdes"], v["qddes"], v["qdddes"], plant, v["cmd"],
                 v["tau_d"], v["r"], v["eps"], v["r_mom"], np.array([7.0, 8.0]))
    log = rec.arrays(3)
    want = {"q_meas": "qm", "qd_meas": "qdm", "tau_mon": "tau_mon", "q_des": "qdes", "qd_des": "qddes",
            "qdd_des": "qdddes", "tau_a": "cmd", "tau_d": "tau_d", "r": "r", "eps": "eps", "r_mom": "r_mom"}
    for key, nm in want.items():
        i = names.index(nm)
        np.testing.assert_array_equal(log[key], [[10.0 * i + k, 10.0 * i + k + 0.5] for k in range(3)])
        assert log[key].flags.c_contiguous
    np.testing.assert_array_equal(log["q"], [[-1.0 - k, -2.0] for k in range(3)])
    np.testing.assert_array_equal(log["qd"], [[-3.0, -4.0 - k] for k in range(3)])
    np.testing.assert_array_equal(log["noise_gain"], [[7.0, 8.0]] * 3)
