"""Sensor model on known signals: quantization step, noise statistics, finite differences, delay."""

from __future__ import annotations

import math

import numpy as np
import pytest

from armguard.sim.plant import Plant
from armguard.sim.sensors import SensorModel, Sensors

DT = 1e-3


def _run(model, qs, qds):
    s = Sensors(model, qs.shape[1], DT)
    s.reset(qs[0], qds[0])
    out_q, out_qd = [s.measure()[0]], [s.measure()[1]]
    for q, qd in zip(qs[1:], qds[1:]):
        s.sample(q, qd)
        qm, qdm = s.measure()
        out_q.append(qm)
        out_qd.append(qdm)
    return np.array(out_q), np.array(out_qd)


def _ramp(k=2000, rate=0.37):
    t = np.arange(k) * DT
    q = np.column_stack([rate * t + 0.1, -2 * rate * t])
    qd = np.column_stack([np.full(k, rate), np.full(k, -2 * rate)])
    return t, q, qd


def test_default_is_perfect():
    _, q, qd = _ramp()
    qm, qdm = _run(SensorModel(), q, qd)
    np.testing.assert_array_equal(qm, q)
    np.testing.assert_array_equal(qdm, qd)


def test_quantization_step():
    counts = 4096
    step = 2 * math.pi / counts
    _, q, qd = _ramp()
    qm, _ = _run(SensorModel(counts_per_rev=counts), q, qd)
    assert SensorModel(counts_per_rev=counts).q_step == pytest.approx(step)
    np.testing.assert_allclose(np.round(qm / step), qm / step, atol=1e-9)  # on the grid
    assert np.max(np.abs(qm - q)) <= step / 2 + 1e-12
    levels = np.unique(np.round(np.diff(qm[:, 0]) / step))
    assert set(levels) <= {0.0, 1.0}  # a slow ramp steps one count at a time


def test_noise_statistics():
    k = 20000
    q = np.zeros((k, 3))
    qd = np.ones((k, 3))
    qm, qdm = _run(SensorModel(q_noise=1e-3, qd_noise=2e-2, seed=7), q, qd)
    e_q, e_qd = qm[1:], qdm[1:] - 1.0
    assert abs(e_q.mean()) < 4 * 1e-3 / math.sqrt(e_q.size)
    assert e_q.std() == pytest.approx(1e-3, rel=0.03)
    assert e_qd.std() == pytest.approx(2e-2, rel=0.03)
    assert abs(np.corrcoef(e_q[:-1, 0], e_q[1:, 0])[0, 1]) < 0.05  # white
    qm2, _ = _run(SensorModel(q_noise=1e-3, qd_noise=2e-2, seed=7), q, qd)
    np.testing.assert_array_equal(qm, qm2)  # seeded
    qm3, _ = _run(SensorModel(q_noise=1e-3, seed=8), q, qd)
    assert not np.array_equal(qm, qm3)


def test_finite_difference_velocity():
    t, q, qd = _ramp()
    _, qdm = _run(SensorModel(velocity="fd"), q, qd)
    np.testing.assert_allclose(qdm, qd, atol=1e-9)  # exact on a ramp, from the first sample
    w = 3.0
    qs = np.column_stack([np.sin(w * t)])
    _, qdm = _run(SensorModel(velocity="fd"), qs, np.column_stack([w * np.cos(w * t)]))
    # backward difference = derivative half a step back, to O(dt^2)
    np.testing.assert_allclose(qdm[1:, 0], w * np.cos(w * (t[1:] - DT / 2)), atol=1e-5)
    counts = 2 ** 12
    _, qdm = _run(SensorModel(velocity="fd", counts_per_rev=counts), q, qd)
    step = 2 * math.pi / counts
    assert set(np.unique(np.round(qdm[1:, 0] * DT / step))) <= {0.0, 1.0}  # quantized velocity: 0 or 1 count/dt


@pytest.mark.parametrize("delay", [1, 3])
def test_delay(delay):
    _, q, qd = _ramp()
    qm, qdm = _run(SensorModel(delay_steps=delay), q, qd)
    np.testing.assert_array_equal(qm[delay:], q[:-delay])
    np.testing.assert_array_equal(qm[:delay], np.repeat(q[:1], delay, axis=0))
    np.testing.assert_array_equal(qdm[delay:], qd[:-delay])


def test_plant_measure_uses_the_model():
    model = SensorModel(counts_per_rev=1000, delay_steps=1, velocity="fd")
    with Plant("planar2", sensors=model, friction="none") as plant:
        plant.reset(np.array([0.3, -0.2]))
        prev_true = plant.state()[0]
        plant.step(np.array([1.0, 0.5]))
        qm, _ = plant.measure()
        step = 2 * math.pi / 1000
        np.testing.assert_allclose(qm, step * np.round(prev_true / step))  # one step late, quantized
        plant.step(np.array([1.0, 0.5]))
        assert not np.array_equal(plant.measure()[0], plant.state()[0])


def test_realistic_preset():
    m = SensorModel.realistic(seed=3)
    assert m.velocity == "fd" and m.delay_steps == 1 and m.counts_per_rev == 2 ** 17
    with pytest.raises(ValueError):
        SensorModel(velocity="kalman")


@pytest.mark.parametrize("velocity", ["true", "fd"])
def test_noise_stream_is_one_normal_draw_per_sample(velocity):
    """The block-drawn noise is the stream of one rng.normal(0, s, n) per sample (q, then qd), bit for bit,
    across a block boundary: the reference below draws per sample from its own generator of the same seed."""
    n, dt, steps = 3, 1e-3, Sensors.NOISE_BLOCK + 300
    m = SensorModel(q_noise=1e-4, qd_noise=2e-3 if velocity == "true" else 0.0, velocity=velocity, seed=7)
    s = Sensors(m, n, dt)
    rng = np.random.default_rng(7)
    q = np.cumsum(np.full((steps, n), 1e-3), axis=0)
    qd = np.ones((steps, n))
    s.reset(q[0], qd[0])
    prev = (q[0] - qd[0] * dt) + rng.normal(0.0, 1e-4, n)
    ref_q = q[0] + rng.normal(0.0, 1e-4, n)
    ref_qd = (ref_q - prev) / dt if velocity == "fd" else qd[0] + rng.normal(0.0, 2e-3, n)
    qm, qdm = s.measure()
    assert np.array_equal(qm, ref_q) and np.array_equal(qdm, ref_qd)
    prev = ref_q
    for k in range(1, steps):
        s.sample(q[k], qd[k])
        qm, qdm = s.measure()
        ref_q = q[k] + rng.normal(0.0, 1e-4, n)
        ref_qd = (ref_q - prev) / dt if velocity == "fd" else qd[k] + rng.normal(0.0, 2e-3, n)
        prev = ref_q
        assert np.array_equal(qm, ref_q), k
        assert np.array_equal(qdm, ref_qd), k


@pytest.mark.parametrize("noise_quanta, delay", [(0.5, 1), (0.0, 0), (2.0, 2)])
def test_fault_free_fast_path_is_the_general_sample(noise_quanta, delay):
    """Sensors.sample takes a shortcut without faults (finite-difference velocity); it must hand out exactly what
    the general path (_sample, the one faults go through) gives on the same stream."""
    counts = 2**18
    m = SensorModel(counts_per_rev=counts, q_noise=noise_quanta * 2 * math.pi / counts, velocity="fd",
                    delay_steps=delay, seed=3)
    fast, ref = Sensors(m, 3, 1e-3), Sensors(m, 3, 1e-3)
    rng = np.random.default_rng(0)
    q0, qd0 = rng.normal(size=3), rng.normal(size=3)
    fast.reset(q0, qd0)
    ref.reset(q0, qd0)
    for k in range(3000):
        q, qd = q0 + 1e-3 * k * qd0 + 0.01 * np.sin(k / 50.0), qd0
        fast.sample(q, qd)
        ref._k += 1
        ref._buf.append(ref._sample(np.asarray(q, float), np.asarray(qd, float)))
        a, b = fast.measure(), ref.measure()
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
